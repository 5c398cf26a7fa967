"""Design sweeps: the workspace, dexterity and loads of many DPRA designs, in parallel.

A sweep varies some design parameters of :class:`~dpra_pin.params.Params` over a grid
(:func:`design_grid`) or a seeded random sample (:func:`design_samples`) of ranges
(:class:`VaryRange`, the CLI's ``--vary NAME=START:STOP:COUNT``), evaluates every design
(:func:`evaluate_design`) and returns one :class:`DesignResult` per design.

Metrics of a design (:data:`METRICS`, SI, units in the names):

* ``positional_volume_m3``, ``positional_volume_limits_m3``,
  ``positional_volume_interference_free_m3``: the positional workspace by voxel
  counting (:func:`dpra_pin.workspace.positional_workspace`): strokes only (the paper's
  definition), with every joint limit, and interference-free (limits and no collision
  among the links, the paper's "excluding the regions of interferences");
* ``orientational_area_rad2``, ``orientational_half_square_rad`` and their ``_limits``
  and ``_interference_free`` twins: the ``(theta4, theta5)`` region and the half width
  of its largest centred square (:func:`dpra_pin.workspace.orientational_workspace`),
  strokes only, with every joint limit, and interference-free;
* ``jacobian_cond_median``, ``jacobian_cond_max``: the 2-norm condition number of the
  paper's velocity Jacobian ``J`` (:func:`dpra_pin.jacobians.velocity_jacobian`; twist
  ``(v, w)`` in m/s and rad/s to ``da/dt``) over ``points`` seeded configurations within
  every joint limit and free of collisions (:func:`design_points`; the same seed for
  every design, so the designs are compared on common random numbers); ``inf`` at a
  singular point;
* ``motor_torque_median_Nm``, ``motor_torque_max_Nm``: the largest ball-screw motor
  torque of legs 1-5 at each of those points (median and worst over the points) for
  the paper's load case (section 5, Fig. 15: 300 N and 60 N m at the tool in their
  worst directions, :func:`dpra_pin.mechanics.statics.worst_case_loads`, a 50 kg payload and the
  robot's own weight).

``SweepSettings(interference=False)`` skips the collision checks (about 20 times
faster: the interference-free metrics are NaN and the points need only the limits).

A design that fails (parameters out of range, no configuration within the limits) is
a result with its ``error`` and whatever metrics were computed before the failure, not
a failed sweep.

Execution (:func:`run_sweep`): in this process (``workers=0``), or through Dask
``distributed`` (the optional extra ``dpra_pin[dask]``; :mod:`dpra_pin.sweep.cluster`):
a :class:`distributed.Client` on a local cluster of worker processes (``workers=N``,
default all cores), or on the scheduler at ``scheduler=ADDRESS``. Both run the same
code: one task per design, results taken as they complete. A worker that dies
mid-task is replaced by the scheduler, which runs the task again on another worker
(Dask's ``allowed-failures``, 3 by default); only a task that kills its workers that
often becomes an error row.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib.metadata import version

import numpy as np

from ..errors import DpraError
from ..jacobians.velocity import compute_velocity_conditions
from ..kinematics import leg_joints_batch
from ..kinematics.geometry import constants
from ..mechanics.statics import compute_worst_leg_motor_torques
from ..model.collision import BatchCollision
from ..model.robot import load
from ..paper import LOAD_CASE
from ..params import Params, load_params
from ..validation import (
    MAX_FORCE,
    MAX_MOMENT,
    MAX_PAYLOAD,
    check_bool,
    check_int,
    check_real,
    check_seed,
)
from ..workspace.dpra import (
    DEFAULT_THETA123,
    compute_orientational_workspaces,
    compute_positional_workspace,
)
from ..workspace.grid import MAX_ANGLE_STEP, MAX_STEP, MIN_ANGLE_STEP, MIN_STEP
from ..workspace.sampling import sample_central_joints

__all__ = [
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_POINTS",
    "DEFAULT_STEP",
    "ERROR_KINDS",
    "MAX_POINTS",
    "METRICS",
    "DesignResult",
    "SweepSettings",
    "config_fingerprint",
    "design_metrics",
    "design_points",
    "evaluate_design",
    "nan_metrics",
]

#: The metrics of a design, in table order: ``(key, description)``.
METRICS: tuple[tuple[str, str], ...] = (
    ("positional_volume_m3", "positional workspace volume, strokes only"),
    ("positional_volume_limits_m3", "positional workspace volume with the joint limits"),
    ("positional_volume_interference_free_m3", "limits and no collision among the links"),
    ("orientational_area_rad2", "orientational workspace area (theta4, theta5)"),
    ("orientational_half_square_rad", "half width of the largest centred square"),
    ("orientational_area_limits_rad2", "orientational area with the joint limits"),
    ("orientational_half_square_limits_rad", "the same, largest centred square"),
    ("orientational_area_interference_free_rad2", "limits and no collision among the links"),
    ("orientational_half_square_interference_free_rad", "the same, largest centred square"),
    ("jacobian_cond_median", "median 2-norm condition number of J"),
    ("jacobian_cond_max", "worst 2-norm condition number of J"),
    ("motor_torque_median_Nm", "median over the points of the largest leg motor torque"),
    ("motor_torque_max_Nm", "worst leg motor torque, paper's load case"),
)
_METRIC_KEYS = tuple(k for k, _ in METRICS)

#: Default voxel edge of a sweep's positional workspace (m).
DEFAULT_STEP = 0.02
#: Default pixel edge of a sweep's orientational workspace (rad): 0.5 deg.
DEFAULT_ANGLE_STEP = math.radians(0.5)
#: Workspace points per design for the conditioning and the loads.
DEFAULT_POINTS = 200
MAX_POINTS = 100_000

#: ``DesignResult.error_kind`` values: the design itself failed (a DpraError, such as
#: parameters out of range or no configuration within the limits), the evaluation
#: raised something unexpected, or the execution engine lost the task.
ERROR_KINDS = ("design", "crash", "worker")
#: The suffixes of the workspace metrics: strokes only, with the joint limits,
#: interference-free.
VARIANTS = ("", "_limits", "_interference_free")


@dataclass(frozen=True)
class SweepSettings:
    """How each design is evaluated (the same for every design of a sweep).

    Attributes:
        step: Voxel edge of the positional workspace (m), as ``dpra workspace --step``;
            default 2 cm (the volume within 0.1 % of its converged value; the cost of
            a design is measured in docs/measured.md).
        angle_step: Pixel edge of the orientational workspace (rad), default 0.5 deg.
        points: Seeded configurations for the conditioning and the loads.
        seed: Seed of those configurations (and of a random sample of designs).
        interference: Compute the interference-free metrics, and draw the points free of
            collisions (the costly part of a design).
        force, moment: The tool wrench's magnitudes (N, N m), in its worst directions.
        payload: Point mass at the tool (kg).

    Raises:
        InputError: A value out of range.
    """

    step: float = DEFAULT_STEP
    angle_step: float = DEFAULT_ANGLE_STEP
    points: int = DEFAULT_POINTS
    seed: int = 0
    interference: bool = True
    force: float = LOAD_CASE.force
    moment: float = LOAD_CASE.moment
    payload: float = LOAD_CASE.payload

    def __post_init__(self) -> None:
        check_real(self.step, "step", MIN_STEP, MAX_STEP, unit="m")
        check_real(self.angle_step, "angle step", MIN_ANGLE_STEP, MAX_ANGLE_STEP, unit="rad")
        check_int(self.points, "points", 1, MAX_POINTS)
        check_seed(self.seed)
        check_bool(self.interference, "interference")
        for name, bound, unit in (
            ("force", MAX_FORCE, "N"),
            ("moment", MAX_MOMENT, "N m"),
            ("payload", MAX_PAYLOAD, "kg"),
        ):
            check_real(getattr(self, name), name, 0.0, bound, unit=unit)

    def as_dict(self) -> dict[str, float]:
        """The settings as ``{name: value}`` (SI)."""
        return dataclasses.asdict(self)


def config_fingerprint(base: Params, names: Sequence[str], settings: SweepSettings) -> str:
    """A short hash of what a sweep's rows depend on besides the varied values.

    The parameters that are not varied, the varied names, the settings and the version
    of ``dpra_pin``: two runs with the same fingerprint give the same row for the same
    design (``--resume`` relies on it and refuses a table of another version).
    """
    fixed = {k: v for k, v in base.as_dict().items() if k not in names}
    text = json.dumps(
        {
            "fixed": fixed,
            "varied": list(names),
            "settings": settings.as_dict(),
            "version": version("dpra_pin"),
        },
        sort_keys=True,
    )
    return hashlib.sha1(text.encode()).hexdigest()[:12]


@dataclass(frozen=True)
class DesignResult:
    """One design's metrics.

    Attributes:
        index: Position in the sweep's list of designs.
        values: The varied parameters, ``{name: value}`` (SI).
        metrics: ``{key: value}`` for every key of :data:`METRICS`; NaN where not
            computed (the design failed before).
        seconds: Wall time of the evaluation (s); NaN if the engine lost it.
        error: ``""``, or why the design failed.
        error_kind: ``""``, or one of ``"design"`` (the design itself: parameters out of
            range, no configuration within the limits), ``"crash"`` (an unexpected
            exception) or ``"worker"`` (the execution engine lost the task).
    """

    index: int
    values: Mapping[str, float]
    metrics: Mapping[str, float] = field(default_factory=dict)
    seconds: float = math.nan
    error: str = ""
    error_kind: str = ""

    @property
    def ok(self) -> bool:
        """Whether every metric was computed."""
        return not self.error_kind


def nan_metrics() -> dict[str, float]:
    return dict.fromkeys(_METRIC_KEYS, math.nan)


def design_points(
    params: Params, settings: SweepSettings, collision: BatchCollision | None = None
) -> np.ndarray:
    """The workspace points of a design's conditioning and loads: ``settings.points``
    central-joint vectors theta1..theta6 within every joint limit and, with
    ``settings.interference``, free of collisions, shape (points, 6).

    Drawn by :func:`dpra_pin.workspace.sampling.sample_central_joints` from a generator
    seeded by ``settings.seed`` alone, so every design sees the same random numbers.

    Args:
        params: The design.
        settings: Points, seed and whether to avoid collisions.
        collision: The design's batch collision model (built if ``None`` and needed).

    Raises:
        SamplingError: The design has (almost) no such configuration.
    """
    if settings.interference and collision is None:
        collision = BatchCollision(load(params))
    elif not settings.interference:
        collision = None
    rng = np.random.default_rng(np.random.SeedSequence(settings.seed, spawn_key=(1,)))
    return sample_central_joints(params, settings.points, rng, collision=collision)


def design_metrics(
    params: Params, settings: SweepSettings, out: dict[str, float] | None = None
) -> dict[str, float]:
    """The metrics of one design (see the module docstring).

    The model is built once (its xacro is the costly part); the workspaces, the points,
    the conditioning and the loads share it.

    Args:
        params: The design.
        settings: Steps, points, seed and load case.
        out: A dict to fill as the metrics are computed (so a caller keeps those done
            before an exception); a new one if ``None``.

    Returns:
        ``out``, with every key of :data:`METRICS`.

    Raises:
        SamplingError: No configuration within the limits (the workspace metrics are
            in ``out`` by then).
        DpraError: Other failures of the underlying computations.
    """
    if out is None:
        out = nan_metrics()
    dm = load(params)  # the model stage
    collision = BatchCollision(dm) if settings.interference else None
    volumes = compute_positional_workspace(params, settings.step, collision)  # the workspace
    for suffix, volume in zip(VARIANTS, volumes, strict=False):
        out[f"positional_volume{suffix}_m3"] = volume.volume
    regions = compute_orientational_workspaces(
        params, DEFAULT_THETA123, settings.angle_step, collision
    )
    for suffix, orient in zip(VARIANTS, regions, strict=False):
        out[f"orientational_area{suffix}_rad2"] = orient.area
        out[f"orientational_half_square{suffix}_rad"] = orient.half_square
    theta = design_points(params, settings, collision)  # the points
    conds = compute_velocity_conditions(constants(params), theta)  # the conditioning
    out["jacobian_cond_median"] = float(np.median(conds))
    out["jacobian_cond_max"] = float(np.max(conds))
    legs = leg_joints_batch(params, theta)  # the loads
    qs = dm.assemble(theta, legs)
    data, cdatas = dm.create_data()
    torques = compute_worst_leg_motor_torques(
        dm, data, cdatas, qs, settings.force, settings.moment, settings.payload
    )
    out["motor_torque_median_Nm"] = float(np.median(torques))
    out["motor_torque_max_Nm"] = float(np.max(torques))
    return out


def evaluate_design(
    index: int,
    values: Mapping[str, float],
    base: Params | None = None,
    settings: SweepSettings | None = None,
) -> DesignResult:
    """Evaluate one design: ``base`` with ``values`` replaced. Never raises for a bad
    design: the error is in the result (this is the task a sweep runs on its workers).
    """
    t0 = time.perf_counter()
    metrics = nan_metrics()
    error = kind = ""
    try:
        base = load_params() if base is None else base
        settings = SweepSettings() if settings is None else settings
        design_metrics(base.replace(**values), settings, metrics)
    except DpraError as exc:
        error, kind = f"{type(exc).__name__}: {exc}", "design"
    except Exception as exc:  # a bug must not end the sweep: record it
        error, kind = f"{type(exc).__name__}: {exc}", "crash"
    return DesignResult(index, dict(values), metrics, time.perf_counter() - t0, error, kind)
