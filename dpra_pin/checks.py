"""The closed-loop checks behind ``dpra check``: the paper's method against Pinocchio.

Each check runs over seeded random configurations within every joint limit
(:mod:`dpra_pin.workspace.sampling`: central joints drawn uniformly, kept when the closed
configuration respects the limits) and reports its worst error next to its
tolerance. :func:`run_checks` returns a
:class:`CheckReport`; the CLI prints it and exits non-zero if any row fails.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .errors import DpraError
from .jacobians import closed_loop_jacobians, paper_jacobian
from .kinematics import (
    direct_kinematics,
    direct_kinematics_batch,
    inverse_kinematics,
    kin_center,
    leg_joints,
)
from .model.closed_loop import closure_distances, solve_closed_loop
from .model.collision import BatchCollision, clearance, make_geometry_data
from .model.home import home_actuators
from .model.robot import DpraModel, check_model
from .paper import LOAD_CASE
from .validation import check_int, check_real, check_seed
from .verification import check_jacobians, fd_inverse_jacobian
from .workspace.sampling import sample_actuators

__all__ = [
    "DEFAULT_COND_THRESHOLD",
    "MAX_CHECK_SAMPLES",
    "CheckReport",
    "CheckRow",
    "format_report",
    "run_checks",
]


@dataclass(frozen=True)
class CheckRow:
    """One check: its worst value over the samples and the tolerance it must meet.

    Attributes:
        name: What is compared.
        worst: The worst value found (``unit``).
        tolerance: The largest value accepted.
        unit: Unit of ``worst`` and ``tolerance``.
    """

    name: str
    worst: float
    tolerance: float
    unit: str

    @property
    def passed(self) -> bool:
        """True when ``worst <= tolerance`` (NaN fails)."""
        return bool(self.worst <= self.tolerance)


@dataclass(frozen=True)
class CheckReport:
    """All rows of ``dpra check`` and the statistics that have no tolerance.

    Attributes:
        rows: The checks.
        stats: Figures reported alongside (iteration counts, fallback rates, ...).
        samples: Number of random actuator vectors.
        seed: Seed of the random generator.
    """

    rows: tuple[CheckRow, ...]
    stats: dict = field(default_factory=dict)
    samples: int = 0
    seed: int = 0

    @property
    def passed(self) -> bool:
        """True when every row passes."""
        return all(r.passed for r in self.rows)

    def as_dict(self) -> dict:
        """JSON-ready form."""
        return {
            "passed": self.passed,
            "samples": self.samples,
            "seed": self.seed,
            "rows": [
                {
                    "name": r.name,
                    "worst": r.worst,
                    "tolerance": r.tolerance,
                    "unit": r.unit,
                    "passed": r.passed,
                }
                for r in self.rows
            ],
            "stats": self.stats,
        }


def _rotation_error(Ra: np.ndarray, Rb: np.ndarray) -> float:
    return float(np.linalg.norm(pin.log3(Ra.T @ Rb)))


def _pose_rows(dm: DpraModel, A: np.ndarray) -> tuple[list[CheckRow], dict]:
    """Paper DK vs the Pinocchio closed-loop solve on the same actuators."""
    model = dm.model
    data, cdatas = dm.create_data()
    pos_err = rot_err = closure_paper = closure_pin = 0.0
    iters_pin = []
    for a in A:
        dk = direct_kinematics(dm.params, a)
        sol = solve_closed_loop(dm, a, data=data, cdatas=cdatas)
        iters_pin.append(sol.iterations)
        pin.framesForwardKinematics(model, data, sol.q)
        tool = data.oMf[dm.tool_frame]
        pos_err = max(pos_err, float(np.linalg.norm(tool.translation - dk.pose.translation)))
        rot_err = max(rot_err, _rotation_error(tool.rotation, dk.pose.rotation))
        q_paper = dm.assemble(dk.central_joints, dk.leg_joints)
        closure_paper = max(closure_paper, float(closure_distances(dm, q_paper, data).max()))
        closure_pin = max(closure_pin, sol.residual)
    rows = [
        CheckRow("paper DK vs Pinocchio solve: tool position", pos_err, 1e-9, "m"),
        CheckRow("paper DK vs Pinocchio solve: tool rotation", rot_err, 1e-9, "rad"),
        CheckRow("paper DK q closes the loops in Pinocchio", closure_paper, 1e-10, "m"),
        CheckRow("Pinocchio closed-loop solve residual", closure_pin, 1e-12, "m"),
    ]
    stats = {
        "pinocchio_iterations_median": float(np.median(iters_pin)),
        "pinocchio_iterations_max": int(np.max(iters_pin)),
    }
    return rows, stats


def _round_trip_rows(dm: DpraModel, A: np.ndarray) -> list[CheckRow]:
    """Direct then inverse, and inverse then direct."""
    p = dm.params
    err_da = err_pose = 0.0
    for a in A:
        dk = direct_kinematics(p, a)
        ik = inverse_kinematics(p, dk.pose)
        err_da = max(err_da, float(np.abs(ik.actuators - a).max()))
        # inverse then direct: a pose made by the central chain, not by the DK
        frames = kin_center(p, dk.central_joints)
        ik2 = inverse_kinematics(p, frames.tool)
        dk2 = direct_kinematics(p, ik2.actuators)
        err_pose = max(
            err_pose,
            float(np.linalg.norm(dk2.pose.translation - frames.O6)),
            _rotation_error(dk2.pose.rotation, frames.R6),
        )
    return [
        CheckRow("direct then inverse kinematics: actuators", err_da, 1e-9, "m|rad"),
        CheckRow("inverse then direct kinematics: tool pose", err_pose, 1e-9, "m|rad"),
    ]


def _batch_rows(dm: DpraModel, A: np.ndarray) -> list[CheckRow]:
    p = dm.params
    batch = direct_kinematics_batch(p, A, method="paper")
    err = 0.0
    for k, a in enumerate(A):
        dk = direct_kinematics(p, a)
        err = max(
            err,
            float(np.abs(batch.positions[k] - dk.pose.translation).max()),
            float(np.abs(batch.central_joints[k] - dk.central_joints).max()),
        )
    return [CheckRow("batch DK equals scalar DK", err, 1e-12, "m|rad")]


def _convergence(dm: DpraModel, A: np.ndarray, levels: int) -> tuple[list[CheckRow], dict]:
    """Constant-Jacobian Newton: fallback rate in the interior and on a stroke grid.

    The grid spans every actuator from its minimum to its maximum; some of its corners
    are no assembly at all. A grid point where the paper's method fails counts as a
    failure only if the Pinocchio closed-loop solve finds an assembly there.
    """
    p = dm.params
    interior = direct_kinematics_batch(p, A, method="paper")
    lo, hi = p.stroke_low, p.stroke_high
    axes = [np.linspace(lo[k], hi[k], levels) for k in range(5)]
    grid = np.array([[*c, 0.0] for c in itertools.product(*axes)])
    on_grid = direct_kinematics_batch(p, grid, method="paper")
    missed = 0
    for a in grid[~on_grid.converged]:
        try:
            solve_closed_loop(dm, a)
        except DpraError:
            continue  # no assembly: Pinocchio finds none either
        missed += 1
    ok = on_grid.converged
    it = on_grid.iterations[ok].max(axis=1)
    stats = {
        "interior_iterations_median": float(np.median(interior.iterations.max(axis=1))),
        "interior_iterations_max": int(interior.iterations.max()),
        "interior_fallback_rate": float(interior.fallback.mean()),
        "grid_levels_per_actuator": levels,
        "grid_points": len(grid),
        "grid_iterations_median": float(np.median(it)),
        "grid_iterations_max": int(it.max()),
        "grid_fallback_rate": float(on_grid.fallback[ok].mean()),
        "grid_no_assembly": int((~ok).sum()) - missed,
    }
    rows = [
        CheckRow(
            "constant-Jacobian Newton fallback rate (random samples)",
            float(interior.fallback.mean()),
            0.0,
            "fraction",
        ),
        CheckRow(
            "stroke grid: DK fails where Pinocchio assembles",
            float(missed),
            0.0,
            "count",
        ),
    ]
    return rows, stats


def _jacobian_rows(
    dm: DpraModel, A: np.ndarray, rng: np.random.Generator, cond_threshold: float
) -> tuple[list[CheckRow], dict]:
    """The paper's Jacobians against Pinocchio and finite differences; statics.

    Up to 500 configurations for the Jacobian comparison (:func:`check_jacobians`), 20
    for the finite differences of the inverse kinematics, 50 for the statics (a random
    pure wrench mapped by Pinocchio's loop-closure statics against ``-J^-T w``) and the
    condition numbers over every sample.
    """
    from .jacobians import condition_numbers
    from .mechanics.statics import compute_static_forces

    p = dm.params
    jac = check_jacobians(dm, min(len(A), 500), rng)
    data, cdatas = dm.create_data()
    fd_pin = statics_err = 0.0
    conds = {"J": [], "mechanism_1": [], "mechanism_2": [], "K_p": []}
    flagged = 0
    for k, a in enumerate(A):
        dk = direct_kinematics(p, a)
        q = dm.assemble(dk.central_joints, dk.leg_joints)
        c = condition_numbers(
            dm, dk.central_joints, dk.leg_joints, threshold=np.inf, data=data, cdatas=cdatas
        )
        for name in conds:
            conds[name].append(getattr(c, name))
        flagged += cond_threshold < c.J
        if k < 20:
            cl = closed_loop_jacobians(dm, q, data, cdatas)
            fd = fd_inverse_jacobian(dm, q, data=data, cdatas=cdatas)
            fd_pin = max(fd_pin, float(np.linalg.norm(cl.J_inverse - fd) / np.linalg.norm(fd)))
        if k < 50:
            w = rng.normal(size=6) * np.repeat([LOAD_CASE.force, LOAD_CASE.moment], 3)
            res = compute_static_forces(dm, data, cdatas, q, w, 0.0, False)
            J = paper_jacobian(p, dk.central_joints, dk.leg_joints).J
            expected = -np.linalg.solve(J.T, w)
            statics_err = max(
                statics_err, float(np.linalg.norm(res.tau_a - expected) / np.linalg.norm(expected))
            )
    rows = [
        CheckRow(
            "paper J vs Pinocchio closed-loop J^-1 (rel.)", jac["paper_vs_pinocchio"], 1e-8, "1"
        ),
        CheckRow("paper J vs finite differences of the IK (rel.)", jac["paper_vs_fd"], 1e-6, "1"),
        CheckRow("Pinocchio J^-1 vs finite differences (rel.)", fd_pin, 1e-6, "1"),
        CheckRow(
            "paper J_c vs Pinocchio tool frame Jacobian", jac["Jc_vs_frame_jacobian"], 1e-12, "m|1"
        ),
        CheckRow("statics: Pinocchio vs -J^-T w, pure wrench (rel.)", statics_err, 1e-9, "1"),
        CheckRow(
            f"configurations with cond(J) > {cond_threshold:.3g}", float(flagged), 0.0, "count"
        ),
    ]
    stats = {
        "simplified_J_rate_error_median": jac["simplified_median"],
        "simplified_J_rate_error_max": jac["simplified_max"],
        "jacobian_samples": jac["n_samples"],
    }
    for name, values in conds.items():
        stats[f"cond_{name}_range"] = [float(np.min(values)), float(np.max(values))]
    return rows, stats


def _feasibility_rows(dm: DpraModel, A: np.ndarray, n_coal: int) -> tuple[list[CheckRow], dict]:
    """Collisions and joint limits: home and the velocity-control path apart (coal), the
    direct kinematics of every sample within the limits (the samples are drawn within
    them, so the unique solution there must be found), the batch distances against coal.
    """
    from .control.velocity_control import LinePath

    p = dm.params
    data, gd = dm.model.createData(), make_geometry_data(dm)
    home = direct_kinematics(p, home_actuators(dm=dm))
    ch = clearance(
        dm, dm.assemble(home.central_joints, home.leg_joints), data=data, geometry_data=gd
    )
    path = LinePath()
    worst_path, worst_pair = math.inf, ("", "")
    for t in np.linspace(0.0, path.duration, 25):
        theta = inverse_kinematics(p, path.pose(t)).central_joints
        c = clearance(dm, dm.assemble(theta, leg_joints(p, theta)), data=data, geometry_data=gd)
        if c.min_distance < worst_path:
            worst_path, worst_pair = c.min_distance, c.closest_pair
    outside = sum(not direct_kinematics(p, a).within_limits for a in A)
    batch = BatchCollision(dm)
    sub = A[:n_coal]
    qs = []
    for a in sub:
        dk = direct_kinematics(p, a)
        qs.append(dm.assemble(dk.central_joints, dk.leg_joints))
    qs = np.array(qs)
    D = batch.link_distances(qs)
    diff, signs = 0.0, 0
    for n, q in enumerate(qs):
        c = clearance(dm, q, data=data, geometry_data=gd)
        ref = np.array([c.distances[pair] for pair in batch.pairs])
        apart = batch.exact & (ref > 0.0)
        diff = max(diff, float(np.abs(D[n][apart] - ref[apart]).max()))
        signs += int(np.sum((D[n] <= 0.0) != (ref <= 0.0)))
    rows = [
        CheckRow("home: minus the smallest link distance", -ch.min_distance, 0.0, "m"),
        CheckRow("velocity-control path: minus the smallest link distance", -worst_path, 0.0, "m"),
        CheckRow("direct kinematics of the samples outside the joint limits", outside, 0, "count"),
        CheckRow("batch link distances vs coal (pairs apart)", diff, 1e-8, "m"),
        CheckRow("batch vs coal: collision verdicts that differ", signs, 0, "count"),
    ]
    stats = {
        "home_clearance_m": ch.min_distance,
        "home_closest_pair": list(ch.closest_pair),
        "path_clearance_m": worst_path,
        "path_closest_pair": list(worst_pair),
        "coal_configurations": len(qs),
    }
    return rows, stats


#: Largest 2-norm condition number of the paper's J accepted by ``dpra check``.
DEFAULT_COND_THRESHOLD = 1e3
#: Most samples :func:`run_checks` takes (the time per sample: ``dpra bench``, docs/measured.md).
MAX_CHECK_SAMPLES = 100_000


def run_checks(
    dm: DpraModel,
    samples: int = 1000,
    seed: int = 0,
    *,
    cond_threshold: float = DEFAULT_COND_THRESHOLD,
    coal_samples: int = 200,
    progress: Callable[[float], None] | None = None,
) -> CheckReport:
    """Run every closed-loop check.

    Args:
        dm: The model.
        samples: Random feasible actuator vectors
            (:func:`dpra_pin.workspace.sampling.sample_actuators`).
        seed: Seed of ``numpy.random.default_rng``.
        cond_threshold: Configurations whose Jacobian ``J`` has a larger 2-norm
            condition number are counted as (near-)singular and fail the check.
        coal_samples: How many of the samples compare the batch distances with coal.
        progress: Called with the fraction of the checks done.

    Returns:
        The :class:`CheckReport`.

    Raises:
        InputError: ``samples`` not an integer in [1, MAX_CHECK_SAMPLES], a seed not in
            [0, 2^63 - 1], ``cond_threshold`` not in (1, 1e16], ``coal_samples`` not in
            [1, MAX_CHECK_SAMPLES].
        SamplingError: The design leaves (almost) no configuration within the limits.
    """
    check_model(dm)
    samples = check_int(samples, "samples", 1, MAX_CHECK_SAMPLES)
    seed = check_seed(seed)
    cond_threshold = check_real(cond_threshold, "cond_threshold", 1.0, 1e16, low_open=True)
    coal_samples = check_int(coal_samples, "coal_samples", 1, MAX_CHECK_SAMPLES)
    done = progress if progress is not None else (lambda fraction: None)
    rng = np.random.default_rng(seed)
    A = sample_actuators(dm.params, samples, rng)
    home = home_actuators(dm=dm)
    home_dk = direct_kinematics(dm.params, home)
    home_q = dm.assemble(home_dk.central_joints, home_dk.leg_joints)
    home_gap = float(closure_distances(dm, home_q).max())
    rows = [CheckRow("home configuration closes", home_gap, 1e-12, "m")]
    stats: dict = {"home_actuators": home.tolist()}
    pose_rows, pose_stats = _pose_rows(dm, A)
    rows += pose_rows
    stats.update(pose_stats)
    done(0.3)
    rows += _round_trip_rows(dm, A[: max(1, samples // 2)])
    rows += _batch_rows(dm, A[: max(1, samples // 4)])
    done(0.4)
    conv_rows, conv_stats = _convergence(dm, A, levels=5 if samples >= 100 else 3)
    rows += conv_rows
    stats.update(conv_stats)
    done(0.55)
    jac_rows, jac_stats = _jacobian_rows(dm, A, rng, cond_threshold)
    rows += jac_rows
    stats.update(jac_stats)
    done(0.75)
    feas_rows, feas_stats = _feasibility_rows(dm, A, min(samples, coal_samples))
    rows += feas_rows
    stats.update(feas_stats)
    done(1.0)
    return CheckReport(tuple(rows), stats, samples, seed)


def _figure(value: object) -> str:
    """A statistic for the table: floats to 4 significant digits, lists element-wise."""
    if isinstance(value, float) and not math.isnan(value):
        return f"{value:.4g}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_figure(v) for v in value) + "]"
    return str(value)


def _stat_unit(key: str) -> str:
    """The unit of a statistic of :func:`run_checks`, as the table prints it."""
    if key == "home_actuators":
        return " m (theta6: rad)"
    if key.endswith("_m"):
        return " m"
    if "iterations" in key:
        return " iterations"
    if key.endswith("_rate"):
        return " (fraction)"
    if key.startswith("cond_"):
        return " (condition number, 2-norm)"
    if "error" in key:
        return " (relative)"
    for word, unit in (("levels", "levels"), ("points", "points"), ("samples", "samples")):
        if word in key:
            return f" {unit}"
    if key.endswith(("configurations", "no_assembly")):
        return " configurations"
    return ""


def format_report(report: CheckReport) -> str:
    """The human-readable table of ``dpra check``."""
    width = max(len(r.name) for r in report.rows)
    lines = [
        f"dpra check: {report.samples} random actuator vectors (seed {report.seed})",
        f"{'check':<{width}}  {'worst':>10}  {'tolerance':>10}  unit      result",
    ]
    for r in report.rows:
        status = "ok" if r.passed else "FAIL"
        lines.append(
            f"{r.name:<{width}}  {r.worst:>10.3g}  {r.tolerance:>10.3g}  {r.unit:<8}  {status}"
        )
    lines.append("")
    for key, value in report.stats.items():
        lines.append(f"  {key}: {_figure(value)}{_stat_unit(key)}")
    lines.append("")
    lines.append("all checks passed" if report.passed else "SOME CHECKS FAILED")
    return "\n".join(lines)
