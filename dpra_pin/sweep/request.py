"""A sweep as a request (``dpra sweep``): what was asked, read once into a plan (the
designs and the parameters they change), then into the :class:`~.job.SweepJob` that
:func:`~.job.run_job` runs.

:func:`read_sweep_plan` parses the ranges (:class:`~.designs.VaryRange`), draws the
designs (a grid or a seeded sample) and loads the base parameters; :func:`sweep_job`
adds the files (the table, the plots' folder) and the engine (in this process when
Dask is missing for a sweep that would have used it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from ..params import Params, load_params, parse_overrides
from .cluster import DEFAULT_TIMEOUT, dask_available
from .designs import VaryRange, design_grid, design_samples
from .evaluation import SweepSettings
from .job import SweepJob
from .run import LOCAL_CLUSTER_MIN_SECONDS, estimated_seconds

__all__ = ["SweepPlan", "SweepRequest", "read_sweep_plan", "sweep_job"]


@dataclass(frozen=True)
class SweepRequest:
    """A sweep as asked for (the command line's options, SI units).

    Attributes:
        vary: ``NAME=START:STOP:COUNT`` ranges (``COUNT`` optional with ``samples``).
        samples: A seeded random sample of that many designs, or ``None`` for the grid.
        settings: How each design is evaluated (its seed also draws the sample).
        params_file: A YAML file of base parameters, or ``None`` for the defaults.
        overrides: ``NAME=VALUE`` strings applied to the base parameters.
        output: The table (CSV).
        plots: The plots' folder (default: the table's name with ``_plots``).
        no_plots: Write no plots (not with ``plots``).
        resume, overwrite, workers, scheduler, timeout, progress: As :class:`SweepJob`'s
            (``workers=None``: chosen for the sweep's length).
    """

    vary: tuple[str, ...]
    samples: int | None = None
    settings: SweepSettings = field(default_factory=SweepSettings)
    params_file: str | None = None
    overrides: tuple[str, ...] = ()
    output: str = "sweep.csv"
    plots: str | None = None
    no_plots: bool = False
    resume: bool = False
    overwrite: bool = False
    workers: int | None = None
    scheduler: str | None = None
    timeout: float = DEFAULT_TIMEOUT
    progress: bool = False


@dataclass(frozen=True)
class SweepPlan:
    """The designs of a request and the parameters they change.

    Attributes:
        names: The varied parameters.
        designs: One ``{name: value}`` per design.
        base: The base parameters.
    """

    names: tuple[str, ...]
    designs: Sequence[Mapping[str, float]]
    base: Params


def read_sweep_plan(request: SweepRequest) -> SweepPlan:
    """The designs (grid or sample) and the base parameters of ``request``.

    Raises:
        InputError: No range, or a malformed one.
        ParameterError: Bad base parameters or overrides.
    """
    if not request.vary:
        raise InputError("--vary", None, "give at least one NAME=START:STOP:COUNT")
    sample = request.samples is not None
    ranges = [VaryRange.parse(v, need_count=not sample) for v in request.vary]
    seed = request.settings.seed
    designs = design_samples(ranges, request.samples, seed) if sample else design_grid(ranges)
    overrides = parse_overrides(request.overrides)
    base = load_params(request.params_file, overrides)
    return SweepPlan(tuple(r.name for r in ranges), designs, base)


def sweep_job(request: SweepRequest, plan: SweepPlan) -> SweepJob:
    """The job of a plan: its files and its engine. A sweep long enough for a local
    cluster runs in this process (``workers=0``) when Dask is not installed.

    Raises:
        InputError: ``no_plots`` with ``plots``.
    """
    workers = request.workers
    if (
        request.scheduler is None
        and workers is None
        and estimated_seconds(request.settings, len(plan.designs)) >= LOCAL_CLUSTER_MIN_SECONDS
        and not dask_available()
    ):
        workers = 0
    if request.no_plots and request.plots is not None:
        raise InputError("--no-plots", request.plots, "and --plots exclude each other: give one")
    output = Path(request.output)
    default = output.with_name(output.stem + "_plots")
    plots = None if request.no_plots else Path(request.plots or default)
    return SweepJob(
        designs=plan.designs,
        names=list(plan.names),
        base=plan.base,
        settings=request.settings,
        output=output,
        plots=plots,
        resume=request.resume,
        overwrite=request.overwrite,
        workers=workers,
        scheduler=request.scheduler,
        timeout=request.timeout,
        progress=request.progress,
    )
