"""What MuJoCo's solver settings cost in accuracy on the closed-loop DPRA (a measurement
for docs/dynamics.md, not a test).

For each setting: 20 seeded configurations within the limits that the drives can hold;
start 1 cm / 10 mrad off the loops, command the actuators to position servos, settle;
report the largest loop gap, the tool site's distance (and angle) from the paper's
direct kinematics of the settled actuators, the held forces against the statics, the
servo sag and the settling time. Then a dynamic run: force motors driven open-loop with
the Pinocchio inverse dynamics of a smooth trajectory, MuJoCo's actuators against the
plan after 0.5 s, and the loop gap during the motion.

Usage: python scripts/mujoco_accuracy.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time

import mujoco
import numpy as np
import pinocchio as pin

import dpra_pin
from dpra_pin.kinematics import direct_kinematics, leg_joints
from dpra_pin.mechanics.dynamic_model import closed_loop_dynamics
from dpra_pin.mechanics.dynamics import inverse_dynamics
from dpra_pin.mechanics.motion import closed_loop_state
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.mjcf import MujocoSettings, build_spec, mujoco_indices, settle
from dpra_pin.model.home import home_actuators
from dpra_pin.workspace.sampling import sample_actuators

AMP = 0.5 * np.array([0.02, -0.015, 0.01, 0.01, -0.01, 0.3])
OM = np.array([3.0, 4.0, 5.0, 6.0, 7.0, 2.0])
OFFSET = np.array([0.03, -0.02, 0.04, 0.02, -0.01, 0.2])


def holdable(dm, n: int, seed: int = 7) -> list[tuple[np.ndarray, np.ndarray]]:
    p, out = dm.params, []
    for a in sample_actuators(p, 20 * n, np.random.default_rng(seed)):
        if np.any(a - p.stroke_low < 5e-3) or np.any(p.stroke_high - a < 5e-3):
            continue
        th = direct_kinematics(p, a).central_joints
        q = dm.configuration(th, leg_joints(p, th))
        if np.all(np.abs(static_forces(dm, q).tau_a) < 0.8 * p.actuator_force_limits):
            out.append((a, q))
        if len(out) == n:
            break
    return out


def gap(m, d, dm) -> float:
    return max(
        np.linalg.norm(d.site(c.frame1).xpos - d.site(c.frame2).xpos) for c in dm.closures.closures
    )


def settle_check(dm, settings: MujocoSettings, configs, rng) -> dict:
    m = build_spec(dm=dm, settings=settings).compile()
    d = mujoco.MjData(m)
    names = [dm.model.names[j] for j in range(1, dm.model.njoints)]
    iq, _ = mujoco_indices(m, names)
    act = iq[dm.actuated_idx]
    worst = dict(gap=0.0, pos=0.0, rot=0.0, force=0.0, sag=0.0, time=0.0)
    for a, q in configs:
        mujoco.mj_resetData(m, d)
        d.qpos[iq] = q + rng.uniform(-0.01, 0.01, 21)
        d.ctrl[:] = a
        t = settle(m, d, max_time=6.0, velocity_tol=1e-9)
        dk = direct_kinematics(dm.params, d.qpos[act])
        tool = d.site("tool")
        qk = dm.configuration(dk.central_joints, leg_joints(dm.params, dk.central_joints))
        ref = static_forces(dm, qk).tau_a
        R = tool.xmat.reshape(3, 3)
        for key, value in (
            ("gap", gap(m, d, dm)),
            ("pos", np.linalg.norm(tool.xpos - dk.pose.translation)),
            ("rot", np.linalg.norm(pin.log3(dk.pose.rotation.T @ R))),
            ("force", np.abs(d.actuator_force - ref).max() / np.abs(ref).max()),
            ("sag", np.abs(d.qpos[act] - a)[:5].max()),
            ("time", t),
        ):
            worst[key] = max(worst[key], float(value))
    return worst


def dynamic_check(dm, settings: MujocoSettings, duration: float = 0.5) -> dict:
    m = build_spec(dm=dm, settings=settings, actuators="motor", payload=50.0).compile()
    d = mujoco.MjData(m)
    names = [dm.model.names[j] for j in range(1, dm.model.njoints)]
    iq, iv = mujoco_indices(m, names)
    dyn = closed_loop_dynamics(dm, payload=50.0)
    ws = dyn.create_workspace()
    a0 = home_actuators(dm.params) + OFFSET

    def plan(t):
        s, c = np.sin(OM * t), np.cos(OM * t)
        return a0 + AMP * s, AMP * OM * c, -AMP * OM**2 * s

    st = closed_loop_state(dyn, *plan(0.0), ws=ws)
    d.qpos[iq], d.qvel[iv] = st.q, st.dq
    worst_gap = load = 0.0
    dt = m.opt.timestep
    for k in range(round(duration / dt)):
        t = k * dt
        mid = closed_loop_state(dyn, *plan(t + 0.5 * dt), ws=ws)  # midpoint of the step
        d.ctrl[:] = inverse_dynamics(dyn, mid, ws=ws).tau_a
        load = max(load, float(np.abs(d.ctrl / m.actuator_ctrlrange[:, 1]).max()))
        mujoco.mj_step(m, d)
        worst_gap = max(worst_gap, gap(m, d, dm))
    err = np.abs(d.qpos[iq[dm.actuated_idx]] - plan(duration)[0])
    if load >= 1.0:
        raise RuntimeError(f"the trajectory needs {load:.2f} x the drive limits: motors saturate")
    return {"gap": worst_gap, "leg_error": float(err[:5].max()), "roll_error": float(err[5])}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 configurations")
    args = parser.parse_args(argv)
    dm = dpra_pin.load()
    configs = holdable(dm, 5 if args.quick else 20)
    runs = [
        ("default of this package", MujocoSettings()),
        ("timestep 0.5 ms", MujocoSettings(timestep=5e-4)),
        ("timestep 2 ms", MujocoSettings(timestep=2e-3)),
        ("solimp 0.99", MujocoSettings(solimp=(0.99, 0.99, 0.001, 0.5, 2.0))),
        ("solref 0.01 s", MujocoSettings(solref=(0.01, 1.0))),
        (
            "MuJoCo defaults (0.02 s, 0.9-0.95)",
            MujocoSettings(solref=(0.02, 1.0), solimp=(0.9, 0.95, 0.001, 0.5, 2.0)),
        ),
        ("integrator RK4", MujocoSettings(integrator="rk4")),
    ]
    out = [
        f"{len(configs)} configurations; static: settle from 1 cm / 10 mrad off; dynamic: "
        "open-loop "
        "motors along a 0.5 s trajectory",
        f"{'setting':<36}{'gap m':>9}{'tool m':>9}{'tool rad':>9}{'force':>9}{'sag m':>9}"
        f"{'settle s':>9}{'dyn gap':>9}{'dyn leg m':>10}{'s run':>7}",
    ]
    for label, s in runs:
        t0 = time.perf_counter()
        w = settle_check(dm, s, configs, np.random.default_rng(3))
        dyn = dynamic_check(dm, s)
        out.append(
            f"{label:<36}{w['gap']:9.1e}{w['pos']:9.1e}{w['rot']:9.1e}{w['force']:9.1e}"
            f"{w['sag']:9.1e}{w['time']:9.2f}{dyn['gap']:9.1e}{dyn['leg_error']:10.1e}"
            f"{time.perf_counter() - t0:7.1f}"
        )
    sys.stdout.write("\n".join(out) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
