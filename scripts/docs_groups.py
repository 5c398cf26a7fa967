"""The groups ``calibration``, ``dynamics`` and ``realtime`` of scripts/make_docs.py.

Each takes the run's context (``make_docs.Context``: ``quick``, ``repeat``, ``params``)
and returns the Markdown of its section of docs/measured.md.
"""

from __future__ import annotations

import contextlib
import io
import json

import bench_dynamics
import calibration_study
import profile_torques
from docs_common import ms, table, timed


def group_calibration(ctx) -> str:
    """scripts/calibration_study.py: synthetic calibrations of random robots (errors
    before and after, held-out error, identifiability, CPU time of one calibration)."""
    robots = 1 if ctx.quick else 10
    stats = calibration_study.study(robots)
    rows = [
        [
            case,
            f"{m['rms_before_m'] * 1e3:.2f}",
            f"{m['max_before_m'] * 1e3:.2f}",
            f"{m['rms_after_m'] * 1e6:.1f}",
            f"{m['max_after_m'] * 1e6:.1f}",
            f"{m['held_out_max_m'] * 1e6:.1f}",
            f"{m['max_abs_z']:.2f}",
            f"{m['identified']:.0f}",
            f"{m['condition_number']:.3g}",
            ms(m["cpu_s"]),
        ]
        for case, m in stats.items()
    ]
    return "\n".join(
        [
            f"### Synthetic calibrations (`python scripts/calibration_study.py --robots "
            f"{robots}`), medians over {robots} robots",
            "",
            "Each robot: the drawing plus normal deviations (1 mm per anchor coordinate, "
            "2 mm per leg offset), 60 measured poses with 10 um / 20 urad noise, 40 more "
            "held out.",
            "",
            table(
                [
                    "data, configurations",
                    "RMS before (mm)",
                    "max before (mm)",
                    "RMS after (um)",
                    "max after (um)",
                    "held-out max (um)",
                    "max abs z",
                    "identified",
                    "condition number",
                    "CPU of one calibration (s)",
                ],
                rows,
            ),
        ]
    )


def group_dynamics(ctx) -> str:
    """The Fig. 15 maxima (static, dynamic at 0.2 and 0.5 m/s), the s-curve against the
    trapezoid (scripts/profile_torques.py) and the dynamics timings
    (scripts/bench_dynamics.py)."""
    import numpy as np

    import dpra_pin
    from dpra_pin.control.velocity_control import LinePath
    from dpra_pin.mechanics.torques import DEFAULT_POINTS, torques_along_path
    from dpra_pin.params import ACTUATOR_NAMES

    dm = dpra_pin.load()
    peaks = {}
    for speed in (0.2, 0.5):
        prof = torques_along_path(dm, LinePath(speed=speed), points=DEFAULT_POINTS)
        peaks["static"] = np.abs(prof.static_motor_torques).max(axis=0)
        peaks[speed] = np.abs(prof.dynamic_motor_torques).max(axis=0)
    fig15 = [
        [name, *(f"{peaks[k][i]:.3f}" for k in ("static", 0.2, 0.5))]
        for i, name in enumerate(ACTUATOR_NAMES)
    ]
    spacings = (8e-3, 4e-3) if ctx.quick else (2e-3, 1e-3)
    (rows, _), cpu, wall = timed(lambda: profile_torques.measure(spacings), 1)
    n_states, reps = (20, 5) if ctx.quick else (200, 20)
    bench = bench_dynamics.measure(n_states, reps)
    base = next(iter(bench["median_us"].values()))
    speed_rows = [[k, f"{v:.1f}", f"{v / base:.1f}"] for k, v in bench["median_us"].items()]
    return "\n".join(
        [
            f"### Fig. 15: maxima of |motor torque| along the path (N m, {DEFAULT_POINTS} "
            "instants, `dpra torques`)",
            "",
            table(["motor", "static", "dynamic, 0.2 m/s", "dynamic, 0.5 m/s"], fig15),
            "",
            "### S-curve against the trapezoid at 0.2 m/s (`python scripts/profile_torques.py`)",
            "",
            *profile_torques.table_lines(rows),
            "",
            f"({ms(cpu)} s CPU, {ms(wall)} s wall.)",
            "",
            f"### Speed (`python scripts/bench_dynamics.py`): medians over {n_states} states "
            f"along the path x {reps} calls",
            "",
            table(["step", "median (us)", "x rnea (same run)"], speed_rows),
        ]
    )


def bench_json(ctx) -> dict:
    """``dpra bench --json`` (``--quick`` in quick mode), run once per make_docs run."""
    if getattr(ctx, "bench", None) is None:
        from dpra_pin.cli import main as dpra

        buf = io.StringIO()
        argv = ["bench", "--json"] + (["--quick"] if ctx.quick else [])
        with contextlib.redirect_stdout(buf):
            dpra(argv)
        ctx.bench = json.loads(buf.getvalue())
        ctx.bench_argv = argv
    return ctx.bench


def group_realtime(ctx) -> str:
    """The generated C kernel (dpra codegen) timed in a C harness by ``dpra bench``:
    DK, Jacobian, control cycle cold and warm, against the Python cycle and Pinocchio."""
    from dpra_pin.paper import PERIODS

    shared = ctx.bench is not None
    c = bench_json(ctx).get("compiled", {})
    head = f"### The compiled C kernel (`dpra {' '.join(ctx.bench_argv)}`, section `compiled`)"
    if not c.get("available"):
        return f"{head}\n\nnot timed: {c.get('reason', 'no C compiler')}"
    rows = [
        ["direct kinematics, cold", f"{c['dk_us']:.2f}", f"{c['dk_wall_us']:.2f}"],
        ["direct kinematics, warm", f"{c['dk_warm_us']:.2f}", f"{c['dk_warm_wall_us']:.2f}"],
        ["Jacobian (with its DK)", f"{c['jacobian_us']:.2f}", f"{c['jacobian_wall_us']:.2f}"],
        ["control cycle, cold", f"{c['cycle_us']:.2f}", f"{c['cycle_wall_us']:.2f}"],
        ["control cycle, warm", f"{c['cycle_warm_us']:.2f}", f"{c['cycle_warm_wall_us']:.2f}"],
        [
            "Python control cycle (baseline)",
            f"{c['python_cycle_us']:.2f}",
            f"{c['python_cycle_wall_us']:.2f}",
        ],
        [
            "Pinocchio warm closed-loop solve (baseline)",
            f"{c['pinocchio_warm_us']:.2f}",
            f"{c['pinocchio_warm_wall_us']:.2f}",
        ],
    ]
    return "\n".join(
        [
            head,
            "",
            f"Thread CPU time, median over {c['configurations']} configurations x "
            f"{c['reps']} calls in {c['rounds']} rounds"
            + (" (the `dpra bench` run of the `bench` section)." if shared else "."),
            "",
            table(["kernel function", "CPU (us)", "wall (us)"], rows),
            "",
            f"Ratios in the same run: Pinocchio's warm solve / the compiled cycle "
            f"**{c['pinocchio_warm_over_cycle']:.0f}x** cold, "
            f"{c['pinocchio_warm_over_cycle_warm']:.0f}x warm; the Python cycle / the "
            f"compiled cycle {c['python_cycle_over_cycle']:.0f}x; the paper's full-J period "
            f"/ the cold cycle {PERIODS['full'] * 1e6 / c['cycle_us']:.0f}x. Generated code: "
            f"{c['lines']} lines, {c['bytes']} bytes.",
        ]
    )
