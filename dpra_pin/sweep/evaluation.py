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

import contextlib
import dataclasses
import hashlib
import itertools
import json
import math
import sys
import time
import uuid
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import DpraError, InputError, InputTypeError, ParameterError, SingularityError
from ..paper import LOAD_CASE
from ..params import Params, load_params
from .cluster import (
    DEFAULT_TIMEOUT,
    check_workers,
    dask_available,
    dask_client,
    require_distributed,
)

__all__ = [
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_POINTS",
    "DEFAULT_STEP",
    "DEFAULT_TIMEOUT",
    "ERROR_KINDS",
    "MAX_DESIGNS",
    "MAX_POINTS",
    "METRICS",
    "PARAMETER_NAMES",
    "DesignResult",
    "SweepSettings",
    "VaryRange",
    "config_fingerprint",
    "dask_available",
    "dask_client",
    "design_grid",
    "design_metrics",
    "design_points",
    "design_samples",
    "evaluate_design",
    "run_sweep",
]

#: The names a sweep may vary: every field of :class:`~dpra_pin.params.Params`.
PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Params))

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
#: Largest number of designs in one sweep.
MAX_DESIGNS = 1_000_000
MAX_POINTS = 100_000
_MAX_STEP = 0.25  # m, as ``dpra workspace``

#: ``DesignResult.error_kind`` values: the design itself failed (a DpraError, such as
#: parameters out of range or no configuration within the limits), the evaluation
#: raised something unexpected, or the execution engine lost the task.
ERROR_KINDS = ("design", "crash", "worker")


# ------------------------------------------------------------------------------------
# the designs
# ------------------------------------------------------------------------------------


def _finite(value: object, what: str) -> float:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError(what, value, "must be a number") from None
    if not math.isfinite(x):
        raise InputError(what, value, "must be finite")
    return x


@dataclass(frozen=True)
class VaryRange:
    """One varied parameter: ``count`` values from ``start`` to ``stop`` (SI).

    Attributes:
        name: A :class:`~dpra_pin.params.Params` field, e.g. ``"rB1"``.
        start, stop: The range, ``start <= stop``.
        count: Grid values (>= 1; 1 needs ``start == stop``). ``None`` for a random
            sample, which draws uniformly in ``[start, stop]``.

    Raises:
        ParameterError: An unknown name.
        InputError: A non-finite bound, ``start > stop``, a count < 1, or several
            grid values of an empty range.
    """

    name: str
    start: float
    stop: float
    count: int | None = None

    def __post_init__(self) -> None:
        if self.name not in PARAMETER_NAMES:
            raise ParameterError(
                self.name, None, "unknown parameter; known: " + ", ".join(PARAMETER_NAMES)
            )
        start = _finite(self.start, f"{self.name} start")
        stop = _finite(self.stop, f"{self.name} stop")
        if start > stop:
            raise InputError(
                self.name, (start, stop), f"START = {start:g} must not exceed STOP = {stop:g}"
            )
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "stop", stop)
        if self.count is not None:
            c = self.count
            if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or c < 1:
                raise InputError(self.name, c, "COUNT must be an integer >= 1")
            if c > MAX_DESIGNS:
                raise InputError(self.name, c, f"COUNT must be at most {MAX_DESIGNS}")
            if c > 1 and start == stop:
                raise InputError(self.name, c, "COUNT must be 1 when START = STOP")
            if c == 1 and start != stop:
                raise InputError(self.name, c, "COUNT = 1 needs START = STOP")
            object.__setattr__(self, "count", int(c))

    @classmethod
    def parse(cls, text: str, *, need_count: bool = True) -> VaryRange:
        """Parse ``NAME=START:STOP:COUNT`` (``:COUNT`` optional unless ``need_count``).

        Raises:
            ParameterError, InputError: As the constructor, or a malformed text.
        """
        name, sep, spec = str(text).partition("=")
        name = name.strip()
        parts = spec.split(":")
        if not sep or not name or len(parts) not in (2, 3):
            raise InputError("--vary", text, f"expected NAME=START:STOP:COUNT, got {text!r}")
        if len(parts) == 2 and need_count:
            raise InputError("--vary", text, f"{name}: COUNT missing (NAME=START:STOP:COUNT)")
        start, stop = (_number(name, p) for p in parts[:2])
        count = None
        if len(parts) == 3:
            try:
                count = int(parts[2])
            except ValueError:
                raise InputError(name, parts[2], "COUNT must be an integer >= 1") from None
        return cls(name, start, stop, count)

    def values(self) -> np.ndarray:
        """The grid values (``count`` of them, ``numpy.linspace``)."""
        if self.count is None:
            raise InputError(self.name, None, "a grid needs a COUNT")
        return np.linspace(self.start, self.stop, self.count)


def _number(name: str, text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise InputError(name, text, f"{text!r} is not a number (SI units)") from None
    return _finite(x, name)


def _check_names(ranges: Sequence[VaryRange]) -> list[str]:
    if not ranges:
        raise InputError("--vary", None, "give at least one NAME=START:STOP:COUNT")
    names = [r.name for r in ranges]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError("--vary", dup[0], f"{dup[0]} is varied twice")
    return names


def design_grid(ranges: Sequence[VaryRange]) -> list[dict[str, float]]:
    """Every combination of the ranges' values (the first range varies slowest).

    Raises:
        InputError: No range, a name twice, a range without a count, or more than
            :data:`MAX_DESIGNS` designs.
    """
    names = _check_names(ranges)
    grids = [r.values() for r in ranges]
    n = math.prod(g.size for g in grids)
    if n > MAX_DESIGNS:
        raise InputError("--vary", n, f"gives {n} designs (limit {MAX_DESIGNS})")
    return [
        dict(zip(names, (float(v) for v in combo), strict=True))
        for combo in itertools.product(*grids)
    ]


def design_samples(ranges: Sequence[VaryRange], n: int, seed: int = 0) -> list[dict[str, float]]:
    """``n`` designs drawn uniformly in the box of the ranges (seeded).

    Raises:
        InputError: No range, a name twice, or ``n`` not in ``[1, MAX_DESIGNS]``.
    """
    names = _check_names(ranges)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_DESIGNS:
        raise InputError("--samples", n, f"must be an integer in [1, {MAX_DESIGNS}]")
    rng = np.random.default_rng(np.random.SeedSequence(_seed(seed), spawn_key=(0,)))
    lo = np.array([r.start for r in ranges])
    hi = np.array([r.stop for r in ranges])
    x = rng.uniform(lo, hi, size=(int(n), len(ranges)))
    return [dict(zip(names, (float(v) for v in row), strict=True)) for row in x]


def _seed(seed: object) -> int:
    from ..validation import check_seed

    return check_seed(seed)


# ------------------------------------------------------------------------------------
# settings and results
# ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepSettings:
    """How each design is evaluated (the same for every design of a sweep).

    Attributes:
        step: Voxel edge of the positional workspace (m), as ``dpra workspace --step``;
            default 2 cm (the volume within 0.1 % of its converged value, and the
            interference-free sweep ~2 s a design).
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
        from ..workspace import check_step

        step = check_step(self.step, "step")
        if step > _MAX_STEP:
            raise InputError("step", step, f"is too coarse (must be <= {_MAX_STEP} m)")
        check_step(self.angle_step, "angle step", minimum=math.radians(0.01))
        if self.angle_step > math.radians(10.0):
            raise InputError("angle step", self.angle_step, "must be <= 10 deg")
        p = self.points
        if isinstance(p, bool) or not isinstance(p, (int, np.integer)) or not 1 <= p <= MAX_POINTS:
            raise InputError("points", p, f"must be an integer in [1, {MAX_POINTS}]")
        _seed(self.seed)
        if not isinstance(self.interference, bool):
            raise InputError("interference", self.interference, "must be True or False")
        from ..validation import MAX_FORCE, MAX_MOMENT, MAX_PAYLOAD, check_real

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
    from .. import __version__

    fixed = {k: v for k, v in base.as_dict().items() if k not in names}
    text = json.dumps(
        {
            "fixed": fixed,
            "varied": list(names),
            "settings": settings.as_dict(),
            "version": __version__,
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


def _nan_metrics() -> dict[str, float]:
    return dict.fromkeys(_METRIC_KEYS, math.nan)


def _cond(J: np.ndarray) -> float:
    if not np.all(np.isfinite(J)):
        return math.inf
    c = float(np.linalg.cond(J))
    return c if math.isfinite(c) else math.inf


def design_points(params: Params, settings: SweepSettings, dm: object = None) -> np.ndarray:
    """The workspace points of a design's conditioning and loads: ``settings.points``
    central-joint vectors theta1..theta6 within every joint limit and, with
    ``settings.interference``, free of collisions, shape (points, 6).

    Drawn by :func:`dpra_pin.workspace.sampling.sample_central_joints` from a generator seeded by
    ``settings.seed`` alone, so every design sees the same random numbers.

    Args:
        params: The design.
        settings: Points, seed and whether to avoid collisions.
        dm: The design's :class:`~dpra_pin.model.robot.DpraModel` (built if ``None`` and
            needed for the collisions).

    Raises:
        SamplingError: The design has (almost) no such configuration.
    """
    from ..model.collision import BatchCollision
    from ..model.robot import load
    from ..workspace.sampling import sample_central_joints

    collision = None
    if settings.interference:
        collision = BatchCollision(load(params) if dm is None else dm)
    rng = np.random.default_rng(np.random.SeedSequence(settings.seed, spawn_key=(1,)))
    return sample_central_joints(params, settings.points, rng, collision=collision)


def design_metrics(
    params: Params, settings: SweepSettings, out: dict[str, float] | None = None
) -> dict[str, float]:
    """The metrics of one design (see the module docstring).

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
    from ..jacobians import velocity_jacobian
    from ..kinematics import leg_joints_batch
    from ..mechanics.drives import motor_torques
    from ..mechanics.statics import static_forces, worst_case_loads
    from ..model.robot import load
    from ..workspace import orientational_workspace, orientational_workspaces, positional_workspace

    if out is None:
        out = _nan_metrics()
    free = settings.interference
    volumes = positional_workspace(params, settings.step, interference=free)
    out["positional_volume_m3"] = volumes[0].volume
    out["positional_volume_limits_m3"] = volumes[1].volume
    if free:
        out["positional_volume_interference_free_m3"] = volumes[2].volume
    if free:  # the three regions from one grid
        regions = orientational_workspaces(params, step=settings.angle_step)
    else:
        regions = tuple(
            orientational_workspace(params, step=settings.angle_step, limits=lim)
            for lim in (False, True)
        )
    for suffix, orient in zip(("", "_limits", "_interference_free"), regions, strict=False):
        out[f"orientational_area{suffix}_rad2"] = orient.area
        out[f"orientational_half_square{suffix}_rad"] = orient.half_square
    dm = load(params)
    theta = design_points(params, settings, dm)
    legs = leg_joints_batch(params, theta)
    conds = []
    for th in theta:
        try:
            conds.append(_cond(velocity_jacobian(params, th, threshold=math.inf)))
        except SingularityError:
            conds.append(math.inf)
    out["jacobian_cond_median"] = float(np.median(conds))
    out["jacobian_cond_max"] = float(np.max(conds))
    data, cdatas = dm.create_data()
    torques = []
    for th, lg in zip(theta, legs, strict=True):
        try:
            s = static_forces(
                dm,
                dm.configuration(th, lg),
                payload=settings.payload,
                data=data,
                cdatas=cdatas,
            )
        except SingularityError:
            torques.append(math.inf)
            continue
        loads = worst_case_loads(s, settings.force, settings.moment)
        torques.append(float(np.max(motor_torques(params, loads)[:5])))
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
    metrics = _nan_metrics()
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


# ------------------------------------------------------------------------------------
# execution: in this process, or through a Dask client (local cluster or scheduler)
# ------------------------------------------------------------------------------------


def _progress_bar(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(
        total=total,
        desc="sweep",
        unit="design",
        file=sys.stderr,
        disable=not enabled,
        dynamic_ncols=True,
        smoothing=0.05,
    )


def _lost(index: int, values: Mapping[str, float], exc: BaseException) -> DesignResult:
    text = str(exc) or type(exc).__name__
    return DesignResult(
        index, dict(values), _nan_metrics(), math.nan, f"{type(exc).__name__}: {text}", "worker"
    )


def _dask_results(client, designs, todo, base, settings) -> Iterator[DesignResult]:
    distributed = require_distributed()
    token = uuid.uuid4().hex[:8]
    futures = {}
    for i in todo:
        fut = client.submit(
            evaluate_design,
            i,
            designs[i],
            base,
            settings,
            key=f"dpra-design-{token}-{i}",
            pure=False,
        )
        futures[fut] = i
    try:
        for fut in distributed.as_completed(futures, loop=client.loop):
            i = futures.pop(fut)
            try:
                result = fut.result()
            except (KeyboardInterrupt, SystemExit):
                raise
            except BaseException as exc:  # KilledWorker, CancelledError, lost comms
                result = _lost(i, designs[i], exc)
            fut.release()
            yield result
    finally:
        for fut in futures:
            fut.cancel()


def run_sweep(
    designs: Sequence[Mapping[str, float]],
    base: Params | None = None,
    settings: SweepSettings | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: object | None = None,
    timeout: float = DEFAULT_TIMEOUT,
    skip: Collection[int] = (),
    on_result: Callable[[DesignResult], None] | None = None,
    progress: bool = False,
) -> list[DesignResult]:
    """Evaluate designs, in this process or through Dask, as the results come.

    Args:
        designs: One ``{name: value}`` per design (from :func:`design_grid` or
            :func:`design_samples`), all with the same names.
        base: The parameters the designs change (default the packaged ones).
        settings: Steps, points, seed and load case (default :class:`SweepSettings`).
        workers: Local worker processes (default all cores); ``0``: in this process,
            one design after the other (no Dask needed).
        scheduler: Address of a Dask scheduler (e.g. ``tcp://10.0.0.5:8786``); its
            workers must have ``dpra_pin`` installed. Overrides ``workers``.
        client: An existing :class:`distributed.Client` to use instead (overrides both).
        timeout: Seconds to wait for the scheduler and its first worker.
        skip: Indices of designs not to evaluate (already done, ``--resume``).
        on_result: Called with each result as it arrives (in completion order).
        progress: Show a tqdm bar on stderr: designs done, failed, time left.

    Returns:
        The results of the designs evaluated, in index order.

    Raises:
        InputError: Designs with other names than the first's, or bad options.
        SchedulerError: As :func:`dask_client`.
    """
    base = load_params() if base is None else base
    settings = SweepSettings() if settings is None else settings
    if not isinstance(designs, Sequence) or isinstance(designs, (str, bytes)):
        raise InputTypeError("designs", designs, "must be a sequence of {name: value} mappings")
    for d in designs:
        if not isinstance(d, Mapping):
            raise InputTypeError("designs", d, "each design must be a {name: value} mapping")
    designs = [dict(d) for d in designs]
    if len(designs) > MAX_DESIGNS:
        raise InputError("designs", len(designs), f"at most {MAX_DESIGNS}")
    if designs:
        names = list(designs[0])
        for d in designs:
            if list(d) != names:
                raise InputError("designs", d, f"every design must vary {names}")
    skipped = set(skip)
    todo = [i for i in range(len(designs)) if i not in skipped]
    out: list[DesignResult] = []
    failed = 0
    with contextlib.ExitStack() as stack:
        if client is not None:
            results: Iterator[DesignResult] = stack.enter_context(
                contextlib.closing(_dask_results(client, designs, todo, base, settings))
            )
        elif scheduler is None and check_workers(workers) == 0:
            results = (evaluate_design(i, designs[i], base, settings) for i in todo)
        else:
            c = stack.enter_context(dask_client(workers, scheduler, timeout))
            # closed before the client: cancels what is left while the client is up
            results = stack.enter_context(
                contextlib.closing(_dask_results(c, designs, todo, base, settings))
            )
        bar = stack.enter_context(_progress_bar(len(todo), progress and bool(todo)))
        for result in results:
            out.append(result)
            failed += not result.ok
            if on_result is not None:
                on_result(result)
            bar.set_postfix_str(f"failed {failed}", refresh=False)
            bar.update(1)
    out.sort(key=lambda r: r.index)
    return out
