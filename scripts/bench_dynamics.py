"""Time one inverse-dynamics step of the closed-loop DPRA (a benchmark, not a test).

Medians over many states along the velocity-control path, in microseconds, with
baselines measured in the same run (the machine is shared and noisy): Pinocchio's bare
``rnea`` on the open tree, the statics' solve, the warm-started closed-loop Newton, and
MuJoCo's ``mj_inverse`` and ``mj_step`` on the generated MJCF.

Usage: python scripts/bench_dynamics.py [--quick] [--json]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys

import numpy as np
import pinocchio as pin

import dpra_pin
from dpra_pin.benchmark.table1 import time_call
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.mechanics.dynamic_model import closed_loop_dynamics
from dpra_pin.mechanics.dynamics import inverse_dynamics
from dpra_pin.mechanics.integration import forward_dynamics
from dpra_pin.mechanics.motion import closed_loop_state, tool_state
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.model.closed_loop import solve_closed_loop


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few repetitions")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    n_states, reps = (20, 5) if args.quick else (200, 20)
    report = measure(n_states, reps)
    med = report["median_us"]
    base = next(iter(med.values()))
    if args.json:
        sys.stdout.write(json.dumps(report, indent=2) + "\n")
    else:
        lines = [f"{'step':<66}{'median us':>10}{'x rnea':>8}"]
        lines += [f"{k:<66}{v:10.1f}{v / base:8.1f}" for k, v in med.items()]
        lines.append(f"({n_states} states along the path x {reps} calls each; {report['machine']})")
        sys.stdout.write("\n".join(lines) + "\n")
    return 0


def measure(n_states: int, reps: int) -> dict:
    """Medians (us) over ``n_states`` states along the path x ``reps`` calls, the first
    row (``rnea``) the baseline of ``ratio_to_rnea``."""

    dm = dpra_pin.load()
    dyn = closed_loop_dynamics(dm, payload=50.0)
    ws = dyn.create_workspace()
    data, cdatas = dm.create_data()
    path = LinePath()
    f, m = np.array([0.0, 0.0, 300.0]), np.array([0.0, 0.0, 60.0])
    times = np.linspace(0.0, path.duration, n_states)
    states, taus = [], []
    for t in times:
        s = path.speed_at(t)
        acc = (path.speed_at(t + 1e-7) - path.speed_at(max(t - 1e-7, 0.0))) / 2e-7
        twist = np.r_[s * path.direction, 0, 0, 0]
        st = tool_state(dyn, path.pose(t), twist, np.r_[acc * path.direction, 0, 0, 0])
        states.append(st)
        taus.append(inverse_dynamics(dyn, st, force=f, moment=m).tau_a)

    rows: dict[str, list[float]] = {
        k: []
        for k in (
            "rnea (open tree, bare)",
            "solve_closed_loop (warm)",
            "static_forces",
            "closed_loop_state (a, da, dda -> q, dq, ddq)",
            "inverse_dynamics (given the state)",
            "inverse-dynamics step (closed_loop_state + inverse_dynamics)",
            "tool_state + inverse_dynamics (tool trajectory through the IK)",
            "forward_dynamics (pin.constraintDynamics)",
        )
    }
    keys = list(rows)
    for st, tau in zip(states, taus, strict=True):
        pose = st.tool_pose
        rows[keys[0]].append(
            time_call(lambda st=st: pin.rnea(dyn.model, ws.data, st.q, st.dq, st.ddq), reps)
        )
        rows[keys[1]].append(
            time_call(
                lambda st=st: solve_closed_loop(
                    dm, st.a, st.q, data=ws.kin_data, cdatas=ws.kin_cdatas
                ),
                reps,
            )
        )
        rows[keys[2]].append(
            time_call(
                lambda st=st: static_forces(
                    dm, st.q, force=f, moment=m, payload=50.0, data=data, cdatas=cdatas
                ),
                reps,
            )
        )
        rows[keys[3]].append(
            time_call(
                lambda st=st: closed_loop_state(dyn, st.a, st.da, st.dda, q0=st.q, ws=ws), reps
            )
        )
        rows[keys[4]].append(
            time_call(lambda st=st: inverse_dynamics(dyn, st, force=f, moment=m, ws=ws), reps)
        )
        rows[keys[5]].append(
            time_call(
                lambda st=st: inverse_dynamics(
                    dyn,
                    closed_loop_state(dyn, st.a, st.da, st.dda, q0=st.q, ws=ws),
                    force=f,
                    moment=m,
                    ws=ws,
                ),
                reps,
            )
        )
        rows[keys[6]].append(
            time_call(
                lambda st=st, pose=pose: inverse_dynamics(
                    dyn,
                    tool_state(dyn, pose, st.tool_twist, st.tool_acceleration, ws=ws),
                    force=f,
                    moment=m,
                    ws=ws,
                ),
                reps,
            )
        )
        rows[keys[7]].append(
            time_call(
                lambda st=st, tau=tau: forward_dynamics(
                    dyn, st.q, st.dq, tau, force=f, moment=m, ws=ws
                ),
                reps,
            )
        )

    try:
        import mujoco

        from dpra_pin.mjcf import build_spec, mujoco_indices

        mj = build_spec(dm=dm, payload=50.0).compile()
        md = mujoco.MjData(mj)
        names = [dm.model.names[j] for j in range(1, dm.model.njoints)]
        iq, iv = mujoco_indices(mj, names)
        rows["MuJoCo mj_inverse"] = []
        rows["MuJoCo mj_step (1 ms)"] = []
        for st in states:
            md.qpos[iq], md.qvel[iv], md.qacc[iv] = st.q, st.dq, st.ddq
            rows["MuJoCo mj_inverse"].append(time_call(lambda: mujoco.mj_inverse(mj, md), reps))
            rows["MuJoCo mj_step (1 ms)"].append(time_call(lambda: mujoco.mj_step(mj, md), reps))
    except ImportError:
        pass

    med = {k: float(np.median(v)) * 1e6 for k, v in rows.items()}
    base = med[keys[0]]
    report = {
        "machine": f"{platform.machine()}, Python {platform.python_version()}",
        "states": n_states,
        "reps": reps,
        "median_us": med,
        "ratio_to_rnea": {k: v / base for k, v in med.items()},
    }
    return report


if __name__ == "__main__":
    raise SystemExit(main())
