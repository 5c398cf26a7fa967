"""A sweep with its files, as ``dpra sweep`` runs it (and a script can): the table written
row by row as the results arrive (so an interrupted sweep keeps its rows and
``resume`` evaluates only the rest), the final CSV (and Parquet) table in design order,
the plots, and the analysis of the results (the Pareto front, the main effects, where
the base design stands).

Output paths are checked before any design is evaluated, and the Dask engine is
started before any file is written (a scheduler that does not answer writes nothing).
A table that holds rows is never replaced unasked: ``resume`` keeps them, ``overwrite``
replaces them, and without either the job is refused. Two jobs on one table are refused
too (:mod:`.lock`).
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..files import check_distinct_outputs, check_output_dir, check_output_file
from ..params import Params
from .analysis import dominating, main_effects, pareto_designs, pareto_objectives
from .cluster import DEFAULT_TIMEOUT, dask_client
from .evaluation import DesignResult, SweepSettings, config_fingerprint
from .lock import table_lock
from .plots import plot_sweep
from .run import choose_workers, run_sweep
from .table import (
    TableWriter,
    count_rows,
    parquet_available,
    result_row,
    resumed_results,
    table_columns,
    write_csv,
    write_parquet,
)

__all__ = ["SweepJob", "SweepOutcome", "run_job"]


@dataclass(frozen=True)
class SweepJob:
    """What to sweep and where to write it.

    Attributes:
        designs: One ``{name: value}`` per design, all varying ``names``.
        names: The varied parameters.
        base: The parameters the designs change.
        settings: How each design is evaluated.
        output: The table (CSV; a Parquet twin beside it with pyarrow).
        plots: The plots' folder, or ``None`` for none.
        resume: Keep the designs already in ``output`` (computed with the same
            settings) and evaluate the others.
        overwrite: Replace a table that holds rows (without ``resume`` or ``overwrite``
            such a table is refused, so that no result is lost unasked).
        workers: Local Dask workers (0: in this process; ``None``: all cores if the
            sweep is long enough to pay for a local cluster, else in this process:
            :func:`~dpra_pin.sweep.run.choose_workers`).
        scheduler: A Dask scheduler's address (overrides ``workers``).
        timeout: Seconds to wait for the scheduler and its first worker.
        progress: A progress bar on stderr.
    """

    designs: Sequence[Mapping[str, float]]
    names: Sequence[str]
    base: Params
    settings: SweepSettings
    output: Path
    plots: Path | None = None
    resume: bool = False
    overwrite: bool = False
    workers: int | None = 0
    scheduler: str | None = None
    timeout: float = DEFAULT_TIMEOUT
    progress: bool = False


@dataclass(frozen=True, eq=False)
class SweepOutcome:
    """The results of a :class:`SweepJob`, its files and its analysis.

    Attributes:
        results: Every design's result (resumed ones included), in design order.
        resumed: How many came from the table.
        files: The files written (table, Parquet, plots).
        seconds: Wall time of the job.
        objectives: The Pareto objectives ``(metric, maximize)``.
        front: Whether each result is on the Pareto front, (n,).
        effects: ``{metric: {parameter: effect}}`` (:func:`.analysis.main_effects`).
        base_index: Position in ``results`` of the base design, if it was swept.
        dominated_by: Positions of the results that dominate the base design.
    """

    results: tuple[DesignResult, ...]
    resumed: int
    files: tuple[Path, ...]
    seconds: float
    objectives: tuple[tuple[str, bool], ...]
    front: np.ndarray
    effects: dict
    base_index: int | None
    dominated_by: tuple[int, ...] = field(default=())

    @property
    def failed(self) -> tuple[DesignResult, ...]:
        """The results of the designs that failed."""
        return tuple(r for r in self.results if not r.ok)


def _base_index(results: Sequence[DesignResult], base: Params) -> int | None:
    b = base.as_dict()
    for i, r in enumerate(results):
        if all(math.isclose(v, b[n], rel_tol=1e-9, abs_tol=1e-12) for n, v in r.values.items()):
            return i
    return None


def run_job(job: SweepJob) -> SweepOutcome:
    """Run the sweep of ``job``: table, plots, analysis.

    Raises:
        InputError: An output path that cannot be written, two outputs on one file, a
            table with rows and neither ``resume`` nor ``overwrite``, a ``resume`` table
            of other settings, or a table another job is writing.
        SchedulerError: The Dask scheduler did not answer, or lost every worker.
    """
    t0 = time.perf_counter()
    if job.resume and job.overwrite:
        raise InputError("--overwrite", True, "and --resume exclude each other: give one")
    names = list(job.names)
    config = config_fingerprint(job.base, names, job.settings)
    columns = table_columns(names)
    output = check_output_file(job.output, "--output")
    parquet = output.with_suffix(".parquet")
    if job.plots is not None:  # bad paths fail now, not after the sweep
        check_output_dir(job.plots, "--plots")
    check_distinct_outputs(
        [("--output", output), ("the Parquet table", parquet), ("--plots", job.plots)]
    )
    with table_lock(output):
        if not (job.resume or job.overwrite):
            _refuse_to_replace(output)
        done = resumed_results(output, job.designs, names, config) if job.resume else {}
        return _run_locked(job, names, config, columns, output, parquet, done, t0)


def _refuse_to_replace(output: Path) -> None:
    """Refuse a table that holds rows, or a file that is not a table."""
    rows = count_rows(output)
    if rows is None:
        raise InputError(
            "--output",
            str(output),
            "exists and is not a sweep table: give another --output (or --overwrite to "
            "replace the file)",
        )
    if rows:
        raise InputError(
            "--output",
            str(output),
            f"holds the rows of {rows} designs: --resume keeps them (and evaluates only "
            "the rest), --overwrite replaces them; or give another --output",
        )


def _run_locked(job, names, config, columns, output, parquet, done, t0) -> SweepOutcome:
    """:func:`run_job` once its table is locked and the resumed rows read."""
    with contextlib.ExitStack() as stack:
        client = None  # the engine first: a scheduler that does not answer writes no file
        workers = None
        if job.scheduler is None:  # by default in this process unless a cluster pays
            todo = sum(i not in done for i in range(len(job.designs)))
            workers = choose_workers(job.workers, job.settings, todo)
        if job.scheduler is not None or workers != 0:
            client = stack.enter_context(dask_client(workers, job.scheduler, job.timeout))
        writer = stack.enter_context(TableWriter(output, columns, append=job.resume))
        new = run_sweep(
            job.designs,
            job.base,
            job.settings,
            workers=0,
            client=client,
            skip=done,
            on_result=lambda r: writer.append(result_row(r, job.settings, config)),
            progress=job.progress,
            timeout=job.timeout,
        )
    results = sorted([*done.values(), *new], key=lambda r: r.index)
    rows = [result_row(r, job.settings, config) for r in results]
    files = [write_csv(output, columns, rows)]
    if parquet_available():
        files.append(write_parquet(parquet, columns, rows))
    if job.plots is not None:
        files += plot_sweep(results, job.plots, base=job.base)
    objectives = pareto_objectives(results)
    ib = _base_index(results, job.base)
    return SweepOutcome(
        results=tuple(results),
        resumed=len(done),
        files=tuple(files),
        seconds=time.perf_counter() - t0,
        objectives=tuple(objectives),
        front=pareto_designs(results, objectives),
        effects=main_effects(results, names),
        base_index=ib,
        dominated_by=tuple(dominating(results, ib, objectives)) if ib is not None else (),
    )
