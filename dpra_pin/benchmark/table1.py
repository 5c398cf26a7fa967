"""Timings of the velocity-control computation against the paper's Table 1.

Everything here measures; nothing asserts a speed. Figures are medians over many calls
at seeded random feasible configurations, in microseconds of thread CPU time (wall time
beside, :mod:`.timing`), with ratios against baselines measured in the same run and
the same clock (the machine is shared and noisy: CPU-time ratios do not move with its
load).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..kinematics import direct_kinematics
from ..paper import TABLE1_MS
from ..params import Params
from ..validation import check_bool, check_seed
from ..workspace.sampling import sample_actuators
from .timing import (
    CycleTiming,
    control_cycle,
    machine_info,
    measure_cycle,
    measure_tracking_cycle,
    median_us,
    time_call,
)

__all__ = [
    "BenchmarkReport",
    "CycleTiming",
    "compiled_lines",
    "control_cycle",
    "format_report",
    "machine_info",
    "measure_cycle",
    "run_benchmark",
    "time_call",
]


#: Runs of the batch direct kinematics (N = 100 000 each) whose median rate is reported.
BATCH_REPEATS = 5


@dataclass(frozen=True)
class BenchmarkReport:
    """Everything ``dpra bench`` measured, in one run.

    Every time is thread CPU time (:mod:`.timing`), the wall time beside it under a
    ``wall`` key; the ratios are of CPU times.

    Attributes:
        rows: Table 1 steps: ``{"name", "median_us", "wall_us", "paper_ms", "speedup"}``.
        total_full_us: Sum of steps 1-7 with the full Jacobian.
        total_simplified_us: Sum of steps 1-4, 5s-7s.
        cycles: Whole control cycles (median, p99 and wall median, us) per Jacobian path.
        pinocchio: Baselines (us): closed-loop solve warm and cold, closed-loop
            Jacobian, the paper's DK; each with its ``*_wall_us``.
        ratios: Ratios of the baselines to the paper's method (CPU time; and
            ``wall_pinocchio_warm_over_paper_dk``, the wall-clock one, for comparison).
        batch_solves_per_s: Batch direct kinematics throughput (its default method; the
            median over :data:`BATCH_REPEATS` runs, 3 with ``quick``),
            solves per CPU second.
        batch_n: Size of the batch.
        machine: :func:`machine_info`.
        methods: The two direct-kinematics methods side by side: per method
            (``"paper"``, ``"newton"``) the scalar time cold and warm (us), the
            iterations per mechanism (median, p99, max) and the batch throughput.
        compiled: The generated C kernel timed in C (:mod:`.compiled`), with the Python
            cycle and Pinocchio's warm solve in CPU time and their ratios.
        batch_solves_per_s_wall: :attr:`batch_solves_per_s` by the wall clock.
    """

    rows: list[dict]
    total_full_us: float
    total_simplified_us: float
    cycles: dict
    pinocchio: dict
    ratios: dict
    batch_solves_per_s: float
    batch_n: int
    machine: dict
    methods: dict = field(default_factory=dict)
    compiled: dict = field(default_factory=dict)
    batch_solves_per_s_wall: float = float("nan")

    def as_dict(self) -> dict:
        """JSON-ready form (the keys of ``dpra bench --json``)."""
        return {
            "rows": self.rows,
            "total_full_us": self.total_full_us,
            "total_simplified_us": self.total_simplified_us,
            "cycles": self.cycles,
            "pinocchio_solve_us": self.pinocchio["solve_warm_us"],
            "pinocchio": self.pinocchio,
            "ratio_paper_vs_pinocchio": self.ratios["pinocchio_warm_over_paper_dk"],
            "ratios": self.ratios,
            "batch_solves_per_s": self.batch_solves_per_s,
            "batch_solves_per_s_wall": self.batch_solves_per_s_wall,
            "batch_n": self.batch_n,
            "machine": self.machine,
            "methods": self.methods,
            "compiled": self.compiled,
        }


def _median_us(
    fns: list[Callable[[], object]], reps: int, walls: dict | None = None, key: str = ""
) -> float:
    """Median over configurations of the per-call CPU time (us); one closure each. The
    wall-clock median goes to ``walls[key]``."""
    cpu, wall = median_us(fns, reps)
    if walls is not None:
        walls[key] = wall
    return cpu


def _batch_rates(run: Callable[[], object], n: int, repeats: int) -> tuple[float, float]:
    """``(solves/s in CPU time, solves/s by the wall clock)`` of ``run`` (``n`` solves),
    each the median over ``repeats`` runs."""
    cpu, wall = [], []
    for _ in range(repeats):
        c0, w0 = time.thread_time(), time.perf_counter()
        run()
        cpu.append(n / (time.thread_time() - c0))
        wall.append(n / (time.perf_counter() - w0))
    return statistics.median(cpu), statistics.median(wall)


def _table_rows(params: Params, A: np.ndarray, reps: int) -> list[dict]:
    """Time the steps of Table 1 at each configuration of ``A``."""
    from .. import jacobians as jm
    from ..kinematics.constraints import FIRST, SECOND
    from ..kinematics.geometry import constants, leg_joints, tool_pose
    from ..kinematics.newton import DEFAULT_FTOL, DEFAULT_MAX_ITER, DEFAULT_TOL, Probe, ScalarStop
    from ..kinematics.xp import SCALAR

    k = constants(params)
    tol, ftol, it = DEFAULT_TOL, DEFAULT_FTOL, DEFAULT_MAX_ITER
    dks = [direct_kinematics(params, a) for a in A]
    steps: dict[str, list[Callable[[], object]]] = {name: [] for name in TABLE1_MS}
    j0_fns: list[Callable[[], object]] = []
    for a, dk in zip(A, dks, strict=True):
        L = a.tolist()
        Lsq1 = [v * v for v in L[:3]]
        Lsq2 = [v * v for v in L[3:5]]
        x1 = FIRST.initial(SCALAR, k, *L[:3])
        x2 = SECOND.initial(SCALAR, k, *L[3:5])
        th = dk.central_joints
        legs = dk.leg_joints

        def initial(L=L, Lsq1=Lsq1, Lsq2=Lsq2):
            # X^0 and J^0 (its inverse, and with them the first step)
            FIRST.iterate(SCALAR, k, FIRST.initial(SCALAR, k, *L[:3]), Lsq1, True, Probe())
            SECOND.iterate(SCALAR, k, SECOND.initial(SCALAR, k, *L[3:5]), Lsq2, True, Probe())

        def newton(x1=x1, x2=x2, Lsq1=Lsq1, Lsq2=Lsq2):
            FIRST.iterate(SCALAR, k, x1, Lsq1, False, ScalarStop(tol, ftol, it))
            SECOND.iterate(SCALAR, k, x2, Lsq2, False, ScalarStop(tol, ftol, it))

        def jacobian0(x1=x1, x2=x2, Lsq1=Lsq1, Lsq2=Lsq2):
            FIRST.iterate(SCALAR, k, x1, Lsq1, True, Probe())
            SECOND.iterate(SCALAR, k, x2, Lsq2, True, Probe())

        steps["1 initial value X_p^0, J_p^0"].append(initial)
        steps["2 Newton's iterations"].append(newton)
        j0_fns.append(jacobian0)
        t = th.tolist()
        steps["3 Kin_center"].append(
            lambda t=t, th=th: (tool_pose(SCALAR, k, *t), leg_joints(params, th))
        )
        steps["4 J_c^-1"].append(lambda th=th: jm.central_jacobian_inverse(params, th))
        steps["5 A"].append(lambda th=th, legs=legs: jm.matrix_A(params, th, legs))
        steps["6 B"].append(lambda th=th: jm.matrix_B(params, th))
        Af, Bf = jm.matrix_A(params, th, legs), jm.matrix_B(params, th)
        As, Bs = jm.matrix_A_s(params, th), jm.matrix_B_s(params, th)
        Jci = jm.central_jacobian_inverse(params, th)[1]
        steps["7 A B J_c^-1"].append(lambda Af=Af, Bf=Bf, Jci=Jci: (Af @ Bf) @ Jci)
        steps["5s A_s"].append(lambda th=th: jm.matrix_A_s(params, th))
        steps["6s B_s"].append(lambda th=th: jm.matrix_B_s(params, th))
        steps["7s A_s B_s J_c^-1"].append(lambda As=As, Bs=Bs, Jci=Jci: (As @ Bs) @ Jci)
    rows = []
    for name, fns in steps.items():
        if not fns:
            continue
        walls: dict = {}
        us = _median_us(fns, reps, walls, "step")
        if name.startswith("2 "):
            # the Newton function evaluates J_p^0 (and F(X^0), the first step) first:
            # that is step 1's, take it out, so that steps 1 + 2 are what the DK spends
            us -= _median_us(j0_fns, reps, walls, "j0")
            walls["step"] -= walls["j0"]
        rows.append(
            {"name": name, "median_us": us, "wall_us": walls["step"], "paper_ms": TABLE1_MS[name]}
        )
    common = ("1 initial value X_p^0, J_p^0", "2 Newton's iterations", "3 Kin_center", "4 J_c^-1")
    totals = {
        "total full": (*common, "5 A", "6 B", "7 A B J_c^-1"),
        "total simplified": (*common, "5s A_s", "6s B_s", "7s A_s B_s J_c^-1"),
    }
    for total, names in totals.items():
        row = {"name": total, "paper_ms": TABLE1_MS[total]}
        for key in ("median_us", "wall_us"):
            times = {r["name"]: r[key] for r in rows}
            row[key] = sum(times[n] for n in names)
        rows.append(row)
    for r in rows:
        r["speedup"] = r["paper_ms"] * 1e3 / r["median_us"]
    return rows


def run_benchmark(
    params: Params | None = None,
    *,
    quick: bool = False,
    seed: int = 0,
    progress: Callable[[float], None] | None = None,
) -> BenchmarkReport:
    """Time every step of Table 1, whole cycles, Pinocchio baselines and the batch DK.

    Args:
        params: Design parameters (``None``: defaults).
        quick: Few configurations and repetitions, a small batch (a smoke run).
        seed: Seed of the configurations.
        progress: Called with the fraction of the benchmark done.
    """
    done = progress if progress is not None else (lambda fraction: None)
    from ..jacobians import closed_loop_jacobians
    from ..kinematics import direct_kinematics_batch
    from ..model.closed_loop import solve_closed_loop
    from ..model.robot import load

    dm = load(params)
    p = dm.params
    seed = check_seed(seed)
    quick = check_bool(quick, "quick")
    n_cfg, reps, n_cycle, n_batch = (10, 3, 200, 10_000) if quick else (200, 20, 5000, 100_000)
    batch_repeats = 3 if quick else BATCH_REPEATS
    rng = np.random.default_rng(seed)
    A = sample_actuators(p, n_cfg, rng)
    rows = _table_rows(p, A, reps)
    by_name = {r["name"]: r for r in rows}
    done(0.25)

    # whole cycles, each at a new configuration (p99 from the same samples)
    cycles = {}
    for kind in ("full", "simplified"):
        for inspectable in (True, False):
            c = measure_cycle(p, kind, n_cycle, seed, inspectable=inspectable)
            name = f"{kind}, {'paper_jacobian pieces' if inspectable else 'velocity_jacobian'}"
            cycles[name] = {
                "median_us": c.median_s * 1e6,
                "p99_us": c.p99_s * 1e6,
                "wall_median_us": c.wall_median_s * 1e6,
            }
    c = measure_tracking_cycle(p, n_cycle)
    done(0.55)
    cycles["full, velocity_jacobian, warm DK (1 kHz path)"] = {
        "median_us": c.median_s * 1e6,
        "p99_us": c.p99_s * 1e6,
        "wall_median_us": c.wall_median_s * 1e6,
    }

    # Pinocchio baselines: warm start from the previous control cycle's solution
    data, cdatas = dm.create_data()
    dk_fns, dk_warm_fns, warm_fns, cold_fns, jac_fns, warm_cases = [], [], [], [], [], []
    step = np.array([1.0, -1.0, 0.5, 0.3, -0.2, 0.1]) * 2e-4  # one 1 ms cycle at 0.2 m/s
    for a in A:
        q_prev = solve_closed_loop(dm, a, data=data, cdatas=cdatas).q
        a2 = np.clip(a + step, p.stroke_low, p.stroke_high)
        q2 = solve_closed_loop(dm, a2, q_prev, data=data, cdatas=cdatas).q
        th_prev = q_prev[dm.central_idx]
        warm_cases.append((a2, th_prev))
        dk_fns.append(lambda a2=a2: direct_kinematics(p, a2))
        dk_warm_fns.append(lambda a2=a2, th=th_prev: direct_kinematics(p, a2, initial=th))
        warm_fns.append(
            lambda a2=a2, q=q_prev: solve_closed_loop(
                dm, a2, q, tol=1e-12, data=data, cdatas=cdatas
            )
        )
        cold_fns.append(
            lambda a2=a2: solve_closed_loop(dm, a2, tol=1e-12, data=data, cdatas=cdatas)
        )
        jac_fns.append(lambda q2=q2: closed_loop_jacobians(dm, q2, data, cdatas))
    walls: dict = {}
    dk_us = _median_us(dk_fns, reps, walls, "paper_dk_wall_us")
    pin_base = {
        "solve_warm_us": _median_us(warm_fns, reps, walls, "solve_warm_wall_us"),
        "solve_cold_us": _median_us(cold_fns, reps, walls, "solve_cold_wall_us"),
        "closed_loop_jacobian_us": _median_us(jac_fns, reps, walls, "closed_loop_jacobian_wall_us"),
        "paper_dk_us": dk_us,
        "paper_dk_warm_us": _median_us(dk_warm_fns, reps, walls, "paper_dk_warm_wall_us"),
    }
    pin_base.update(walls)
    ratios = {
        "pinocchio_warm_over_paper_dk": pin_base["solve_warm_us"] / dk_us,
        "pinocchio_cold_over_paper_dk": pin_base["solve_cold_us"] / dk_us,
        "pinocchio_warm_over_paper_dk_warm": pin_base["solve_warm_us"]
        / pin_base["paper_dk_warm_us"],
        "pinocchio_jacobian_over_paper_full_J": pin_base["closed_loop_jacobian_us"]
        / (
            by_name["4 J_c^-1"]["median_us"]
            + by_name["5 A"]["median_us"]
            + by_name["6 B"]["median_us"]
            + by_name["7 A B J_c^-1"]["median_us"]
        ),
        # the same by the wall clock, which moves with the machine's load
        "wall_pinocchio_warm_over_paper_dk": walls["solve_warm_wall_us"]
        / walls["paper_dk_wall_us"],
    }

    from .compiled import measure_compiled

    compiled = measure_compiled(
        p,
        np.array([a2 for a2, _ in warm_cases]),
        np.array([th for _, th in warm_cases]),
        (0.2, 0.0, 0.0, 0.0, 0.0, 0.0),
        reps=100 if quick else 1000,
        rounds=2 if quick else 5,
        python_cycle=control_cycle(p),
        pinocchio_warm=warm_fns,
        python_reps=reps,
    )

    done(0.75)
    # the two methods side by side: scalar cold and warm, iterations, batch
    Ab = sample_actuators(p, n_batch, np.random.default_rng(seed + 2))
    methods = {}
    for method in ("paper", "newton"):
        direct_kinematics_batch(p, Ab[:1000], method=method)
        solved: dict = {}

        def solve(m: str = method, out: dict = solved) -> None:
            out["last"] = direct_kinematics_batch(p, Ab, method=m)

        batch_rate, batch_wall = _batch_rates(solve, n_batch, batch_repeats)
        its = solved["last"].iterations
        mw: dict = {}
        methods[method] = {
            "dk_us": _median_us(
                [
                    lambda a2=a2, m=method: direct_kinematics(p, a2, method=m)
                    for a2, _ in warm_cases
                ],
                reps,
                mw,
                "dk_wall_us",
            ),
            "dk_warm_us": _median_us(
                [
                    lambda a2=a2, th=th, m=method: direct_kinematics(p, a2, initial=th, method=m)
                    for a2, th in warm_cases
                ],
                reps,
                mw,
                "dk_warm_wall_us",
            ),
            **mw,
            "batch_solves_per_s": batch_rate,
            "batch_solves_per_s_wall": batch_wall,
            "iterations_median": np.median(its, axis=0).tolist(),
            "iterations_p99": np.percentile(its, 99, axis=0).tolist(),
            "iterations_max": its.max(axis=0).tolist(),
        }
    batch, batch_wall = _batch_rates(lambda: direct_kinematics_batch(p, Ab), n_batch, batch_repeats)
    done(1.0)
    return BenchmarkReport(
        rows=rows,
        total_full_us=by_name["total full"]["median_us"],
        total_simplified_us=by_name["total simplified"]["median_us"],
        cycles=cycles,
        pinocchio=pin_base,
        ratios=ratios,
        batch_solves_per_s=batch,
        batch_n=n_batch,
        machine=machine_info(),
        methods=methods,
        batch_solves_per_s_wall=batch_wall,
        compiled=compiled,
    )


def compiled_lines(c: dict) -> list[str]:
    """The ``compiled`` section of :func:`format_report`."""
    if not c:
        return []
    if not c.get("available"):
        return ["", f"compiled C kernel: not timed ({c.get('reason', 'no C compiler')})"]
    return [
        "",
        "compiled C kernel (dpra codegen), timed in C: thread CPU time, median us (wall):",
        f"  direct kinematics  cold {c['dk_us']:6.2f} ({c['dk_wall_us']:.2f})"
        f"   warm {c['dk_warm_us']:6.2f} ({c['dk_warm_wall_us']:.2f})",
        f"  Jacobian (with DK)      {c['jacobian_us']:6.2f} ({c['jacobian_wall_us']:.2f})",
        f"  control cycle      cold {c['cycle_us']:6.2f} ({c['cycle_wall_us']:.2f})"
        f"   warm {c['cycle_warm_us']:6.2f} ({c['cycle_warm_wall_us']:.2f})",
        f"  Python control cycle    {c['python_cycle_us']:6.2f} ({c['python_cycle_wall_us']:.2f})"
        f"   {c['python_cycle_over_cycle']:.0f}x the compiled cycle",
        f"  Pinocchio warm solve    {c['pinocchio_warm_us']:6.2f} "
        f"({c['pinocchio_warm_wall_us']:.2f})   {c['pinocchio_warm_over_cycle']:.0f}x the "
        f"compiled cycle ({c['pinocchio_warm_over_cycle_warm']:.0f}x the warm one)",
        f"  generated code: {c['lines']} lines, {c['bytes']} bytes",
    ]


def format_report(report: BenchmarkReport) -> str:
    """The human-readable table of ``dpra bench``."""
    lines = [
        "Table 1 (paper: 1998 controller, ms) vs this implementation "
        "(us, median thread CPU time; wall beside)",
        f"{'step':<26}{'ours (us)':>11}{'wall (us)':>11}{'paper (ms)':>12}{'speed-up':>10}",
    ]
    for r in report.rows:
        lines.append(
            f"{r['name']:<26}{r['median_us']:>11.2f}{r.get('wall_us', math.nan):>11.2f}"
            f"{r['paper_ms']:>12.2f}{r['speedup']:>9.0f}x"
        )
    lines.append("")
    lines.append("whole control cycles (DK + Jacobian + velocity map), us CPU (wall median):")
    for name, c in report.cycles.items():
        lines.append(
            f"  {name:<48} median {c['median_us']:8.2f}   p99 {c['p99_us']:8.2f}"
            f"   ({c.get('wall_median_us', math.nan):.2f})"
        )
    pb = report.pinocchio
    ra = report.ratios

    def wall(key: str) -> str:
        return f"({pb.get(key.replace('_us', '_wall_us'), math.nan):.2f})"

    lines.append("")
    lines.append("Pinocchio baselines, same run, us (median CPU time, wall beside):")
    lines.append(
        f"  paper direct kinematics (cold)   {pb['paper_dk_us']:9.2f} {wall('paper_dk_us')}"
    )
    lines.append(
        f"  paper direct kinematics (warm)   {pb['paper_dk_warm_us']:9.2f} "
        f"{wall('paper_dk_warm_us')}   (initial = previous cycle's joints)"
    )
    lines.append(
        f"  closed-loop solve, warm start    {pb['solve_warm_us']:9.2f} {wall('solve_warm_us')}"
        f"   ({ra['pinocchio_warm_over_paper_dk']:.1f}x the cold paper DK, "
        f"{ra['pinocchio_warm_over_paper_dk_warm']:.1f}x the warm one; by the wall clock "
        f"{ra.get('wall_pinocchio_warm_over_paper_dk', math.nan):.1f}x)"
    )
    lines.append(
        f"  closed-loop solve, cold start    {pb['solve_cold_us']:9.2f} {wall('solve_cold_us')}"
        f"   ({ra['pinocchio_cold_over_paper_dk']:.1f}x)"
    )
    lines.append(
        f"  closed-loop Jacobian             {pb['closed_loop_jacobian_us']:9.2f} "
        f"{wall('closed_loop_jacobian_us')}"
        f"   ({ra['pinocchio_jacobian_over_paper_full_J']:.1f}x the paper J)"
    )
    lines.append("")
    lines.append(
        f"batch direct kinematics: {report.batch_solves_per_s:,.0f} solves per CPU second "
        f"({report.batch_solves_per_s_wall:,.0f} by the wall clock; N = {report.batch_n}, "
        "median of its runs)"
    )
    if report.methods:
        lines.append("")
        lines.append("direct kinematics by method (iterations per mechanism: median / p99 / max):")
        for name, m in report.methods.items():
            its = " ".join(
                f"{a:g}/{b:g}/{c:g}"
                for a, b, c in zip(
                    m["iterations_median"], m["iterations_p99"], m["iterations_max"], strict=True
                )
            )
            lines.append(
                f"  {name:<7} cold {m['dk_us']:7.2f} us  warm {m['dk_warm_us']:7.2f} us  "
                f"batch {m['batch_solves_per_s']:>11,.0f} solves/s  iterations {its}"
            )
    lines += compiled_lines(report.compiled)
    m = report.machine
    lines.append(
        f"machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}, "
        f"numpy {m['numpy']}, pinocchio {m['pinocchio']}"
    )
    return "\n".join(lines)
