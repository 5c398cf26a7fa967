"""Running a sweep: every design evaluated in this process, or through Dask
``distributed`` (the optional extra ``dpra_pin[dask]``, :mod:`dpra_pin.sweep.cluster`) on a
local cluster of worker processes or on a scheduler. Both run the same code: one task per
design (:func:`~dpra_pin.sweep.evaluation.evaluate_design`), results taken as they
complete. A worker that dies mid-task is replaced by the scheduler, which runs the task
again on another worker (Dask's ``allowed-failures``, 3 by default); only a task that kills
its workers that often becomes an error row. Every wait is bounded: when the scheduler has
had no worker for ``timeout`` seconds (all of them killed mid-sweep), or stops answering,
the sweep ends with a :class:`~dpra_pin.errors.SchedulerError` (the rows done so far are
kept by the caller's ``on_result``; ``--resume`` evaluates the rest).
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import sys
import time
import uuid
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence

from ..errors import InputError, InputTypeError, SchedulerError
from ..params import Params, load_params
from .cluster import (
    DEFAULT_TIMEOUT,
    check_workers,
    dask_available,
    dask_client,
    quiet_dask,
    require_distributed,
    worker_heartbeats,
)
from .designs import MAX_DESIGNS
from .evaluation import (
    DEFAULT_ANGLE_STEP,
    DEFAULT_STEP,
    DesignResult,
    SweepSettings,
    evaluate_design,
    nan_metrics,
)

__all__ = [
    "LOCAL_CLUSTER_MIN_SECONDS",
    "choose_workers",
    "estimated_seconds",
    "run_sweep",
    "settled_result",
]

#: A local Dask cluster is started by default only for a sweep whose estimated time in
#: this process (:func:`estimated_seconds`) is at least this (s): starting one costs
#: about 10 s of CPU (the scheduler, the nannies, each worker's imports and first model)
#: and a few seconds of wall time, which a shorter sweep does not win back.
LOCAL_CLUSTER_MIN_SECONDS = 30.0
#: Rough seconds of one design in this process at the default steps, with and without
#: the interference-free metrics: the positional sweep, the orientational grids and the
#: rest (points, conditioning, loads). A guess to choose the engine, not a promise.
_DESIGN_SECONDS = {True: (1.5, 1.0, 0.4), False: (0.1, 0.1, 0.1)}


def estimated_seconds(settings: SweepSettings, designs: int) -> float:
    """A rough estimate of the time (s) ``designs`` designs take in this process: the
    per-design costs of :data:`_DESIGN_SECONDS` scaled with the voxel count (``step^-3``),
    the pixel count (``angle_step^-2``) and the points."""
    pos, orient, rest = _DESIGN_SECONDS[settings.interference]
    one = (
        pos * (DEFAULT_STEP / settings.step) ** 3
        + orient * (DEFAULT_ANGLE_STEP / settings.angle_step) ** 2
        + rest * settings.points / 200
    )
    return designs * one


def choose_workers(
    workers: int | None, settings: SweepSettings, designs: int, *, cores: int | None = None
) -> int:
    """The local workers a sweep of ``designs`` designs runs on: ``workers`` when given
    (0: in this process); by default (``None``) all cores if Dask is installed, there
    are several cores and the sweep's :func:`estimated_seconds` is at least
    :data:`LOCAL_CLUSTER_MIN_SECONDS`, else 0 (in this process, where a local cluster
    would cost more than it saves).

    Raises:
        InputError: ``workers`` not an integer in [0, 512].
    """
    if workers is not None:
        return check_workers(workers)
    cores = check_workers(None) if cores is None else cores
    if cores < 2 or estimated_seconds(settings, designs) < LOCAL_CLUSTER_MIN_SECONDS:
        return 0
    return cores if dask_available() else 0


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
    text = " ".join(str(exc).split()) or type(exc).__name__  # one line in the table
    return DesignResult(
        index, dict(values), nan_metrics(), math.nan, f"{type(exc).__name__}: {text}", "worker"
    )


#: The states of a Dask future whose ``result()`` returns (or raises) at once.
_SETTLED = ("finished", "error", "cancelled")
#: Seconds between two looks for results while none arrives (and for workers, each
#: second of such a wait).
_POLL = 0.02


def settled_result(future, timeout: float) -> tuple[str, object]:
    """What a Dask future that :class:`distributed.as_completed` handed out holds, without
    waiting for a worker: ``("ok", result)``, ``("error", exception)`` (the task failed,
    or its comms did), or ``("lost", None)``: it is not settled, or it was when looked at
    but its result lived on a worker that left before it was fetched, and it is queued to
    be computed again (``result()`` would then wait for a worker with no bound). The
    fetch is bounded by ``timeout`` s; the waits a timed-out fetch leaves behind end
    unreported (:func:`_quiet_orphan_gathers`).
    """
    if future.status not in _SETTLED:
        return "lost", None
    _quiet_orphan_gathers(future.client)
    try:
        return "ok", future.result(timeout=timeout)
    except (Exception, asyncio.CancelledError) as exc:  # KilledWorker, lost comms, timeout
        if isinstance(exc, TimeoutError) and future.status != "error":
            return "lost", None
        return "error", exc


def _quiet_orphan_gathers(client) -> None:
    """Drop, on the loop of ``client``, the "Task exception was never retrieved" report of
    the waits a timed-out result fetch (:func:`settled_result`) leaves behind: when the
    client closes they end with Dask's internal ``AllExit``, which nobody awaits any more.
    Every other report goes to the handler the loop had (set once per loop)."""
    from distributed.client import AllExit

    loop = getattr(getattr(client, "loop", None), "asyncio_loop", None)
    if loop is None:
        return
    previous = loop.get_exception_handler()
    if getattr(previous, "dpra_orphan_gathers", False):
        return

    def handler(lp, context) -> None:
        if isinstance(context.get("exception"), AllExit):
            return
        if previous is None:
            lp.default_exception_handler(context)
        else:
            previous(lp, context)

    handler.dpra_orphan_gathers = True
    loop.set_exception_handler(handler)


def _dask_results(client, designs, todo, base, settings, timeout) -> Iterator[DesignResult]:
    distributed = require_distributed()
    token = uuid.uuid4().hex[:8]
    futures = {}
    with quiet_dask():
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
        pending = distributed.as_completed(futures, loop=client.loop)
    try:
        watch = _WorkerWatch(client, timeout, len(futures))
        while not pending.is_empty():
            for fut in pending.next_batch(block=False):
                kind, value = settled_result(fut, timeout)
                if kind == "lost":  # queued again (its worker left before its result was
                    pending.add(fut)  # fetched): its result() would wait, unwatched
                    continue
                watch.progress()
                i = futures.pop(fut)
                if kind == "error":  # KilledWorker, lost comms
                    watch.require_scheduler(len(futures) + 1)
                    value = _lost(i, designs[i], value)
                fut.release()
                yield value
            time.sleep(_POLL)
            watch.check(len(futures))
    finally:
        with quiet_dask():
            for fut in futures:
                fut.cancel()


#: A worker whose heartbeat has not advanced for this long (s, at least) counts as gone
#: (Dask's workers beat every 0.5 s on small clusters, every few seconds on large ones).
HEARTBEAT_GRACE = 5.0


class _WorkerWatch:
    """Bounds the wait for results: a scheduler with no live worker for ``timeout``
    seconds, or one that no longer answers, ends the sweep with a
    :class:`SchedulerError`. A worker is live while its heartbeat, as the scheduler
    records it, advances (it may stay listed for minutes after a ``kill -9``)."""

    def __init__(self, client, timeout: float, total: int) -> None:
        self.client = client
        self.timeout = timeout
        self.total = total
        self.last_look = time.monotonic()
        self.idle_since: float | None = None
        self.beats: dict[str, tuple[float, float]] = {}  # worker -> (last_seen, when seen)

    def _live(self, now: float) -> int:
        """How many workers beat within ``max(timeout, HEARTBEAT_GRACE)`` s."""
        beats = worker_heartbeats(self.client, self.timeout)
        for worker, seen in beats.items():
            old = self.beats.get(worker)
            if old is None or old[0] != seen:
                self.beats[worker] = (seen, now)
        grace = max(self.timeout, HEARTBEAT_GRACE)
        return sum(1 for w in beats if now - self.beats[w][1] < grace)

    def progress(self) -> None:
        self.idle_since = None

    def require_scheduler(self, left: int) -> None:
        """After a failed design: raise if the client lost its scheduler (its futures are
        then cancelled, not failed; they are not error rows but designs not evaluated)."""
        if getattr(self.client, "status", "running") != "running":
            raise SchedulerError(
                str(getattr(self.client.scheduler, "address", "?")),
                self.timeout,
                f"the connection to the scheduler was lost mid-sweep: {left} of "
                f"{self.total} designs were not evaluated (the rows done are kept; --resume "
                "evaluates the rest)",
            )

    def check(self, left: int) -> None:
        now = time.monotonic()
        if now - self.last_look < 1.0:
            return
        self.last_look = now
        address = str(getattr(self.client.scheduler, "address", "?"))
        try:
            n = self._live(now)
        except SchedulerError as exc:
            raise SchedulerError(
                address,
                self.timeout,
                f"the scheduler stopped answering mid-sweep ({exc.reason}): {left} of "
                f"{self.total} designs were not evaluated (the rows done are kept; --resume "
                "evaluates the rest)",
            ) from None
        if n:
            self.idle_since = None
            return
        self.idle_since = self.idle_since or now
        if now - self.idle_since >= self.timeout:
            raise SchedulerError(
                address,
                self.timeout,
                f"every worker left mid-sweep: {left} of {self.total} designs were not "
                "evaluated (the rows done are kept; --resume evaluates the rest)",
            )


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
        workers: Local worker processes; ``0``: in this process, one design after the
            other (no Dask needed); default (``None``): all cores for a sweep long enough
            to pay for a local cluster, else in this process (:func:`choose_workers`).
        scheduler: Address of a Dask scheduler (e.g. ``tcp://10.0.0.5:8786``); its
            workers must have ``dpra_pin`` installed. Overrides ``workers``.
        client: An existing :class:`distributed.Client` to use instead (overrides both).
        timeout: Seconds to wait for the scheduler and its first worker, and for a
            worker when every worker has left mid-sweep.
        skip: Indices of designs not to evaluate (already done, ``--resume``).
        on_result: Called with each result as it arrives (in completion order).
        progress: Show a tqdm bar on stderr: designs done, failed, time left.

    Returns:
        The results of the designs evaluated, in index order.

    Raises:
        InputError: Designs with other names than the first's, or bad options.
        SchedulerError: As :func:`dask_client`; or the scheduler had no worker for
            ``timeout`` seconds mid-sweep, or stopped answering.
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
                contextlib.closing(_dask_results(client, designs, todo, base, settings, timeout))
            )
        elif scheduler is None and choose_workers(workers, settings, len(todo)) == 0:
            results = (evaluate_design(i, designs[i], base, settings) for i in todo)
        else:
            n = None if scheduler is not None else choose_workers(workers, settings, len(todo))
            c = stack.enter_context(dask_client(n, scheduler, timeout))
            # closed before the client: cancels what is left while the client is up
            results = stack.enter_context(
                contextlib.closing(_dask_results(c, designs, todo, base, settings, timeout))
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
