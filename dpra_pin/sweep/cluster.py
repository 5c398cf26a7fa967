"""Dask clients for design sweeps: a local cluster of worker processes, or an existing
scheduler reached within a timeout.

Dask ``distributed`` is the optional extra ``dpra_pin[dask]``; every function here
imports it when called, so the rest of the library works without it.

Every wait is bounded by ``timeout`` and every failure of Dask becomes one
:class:`~dpra_pin.errors.SchedulerError` (or an :class:`~dpra_pin.errors.InputError`
for an address of a kind this module does not speak): a scheduler that does not answer,
answers garbage or HTTP, accepts and says nothing, or has no worker. Dask's own log lines
are silenced while it runs (:func:`quiet_dask`), and a local cluster's scratch folders
(``dask-scratch-space``) live in a temporary folder removed with the cluster.
"""

from __future__ import annotations

import contextlib
import logging
import math
import multiprocessing
import os
import shutil
import tempfile
import time
from collections.abc import Iterator

from ..errors import InputError, SchedulerError

__all__ = [
    "DEFAULT_TIMEOUT",
    "SCHEMES",
    "check_workers",
    "dask_available",
    "dask_client",
    "quiet_dask",
    "require_distributed",
    "worker_heartbeats",
]

#: Seconds to wait for a scheduler (and for its first worker).
DEFAULT_TIMEOUT = 10.0
_MAX_WORKERS = 512
#: The address schemes a scheduler may be reached by (``host:port`` alone is ``tcp``):
#: ``tls``/``wss`` need certificates this module does not configure, ``inproc`` is a
#: scheduler in this process, ``ucx`` needs UCX.
SCHEMES = ("tcp", "ws")
#: Seconds an interrupted command waits for a local cluster to finish starting (so that it
#: can close it).
_START_LIMIT = 60.0
#: Loggers silenced while Dask runs (their warnings and tracebacks would bury the one line).
_NOISY = ("distributed", "tornado", "asyncio", "bokeh")


def dask_available() -> bool:
    """Whether Dask ``distributed`` (the extra ``dpra_pin[dask]``) is importable."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def require_distributed():
    """The ``distributed`` module, or an :class:`InputError` saying how to install it."""
    try:
        import distributed
    except ImportError:
        raise InputError(
            "workers",
            None,
            "parallel sweeps need Dask distributed: pip install 'dpra_pin[dask]' "
            "(or run in this process with workers=0, --workers 0)",
        ) from None
    return distributed


def _check_timeout(timeout: object) -> float:
    try:
        t = float(timeout)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError("timeout", timeout, "must be a number of seconds") from None
    if not (math.isfinite(t) and t > 0.0):
        raise InputError("timeout", t, "must be a finite number of seconds > 0")
    return t


def check_workers(workers: object) -> int:
    """Validate a number of local workers; ``None`` is all cores, 0 this process."""
    if hasattr(workers, "__index__") and not isinstance(workers, bool):
        workers = workers.__index__()  # numpy integers
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
        raise InputError("workers", workers, "must be an integer >= 0 (0: in this process)")
    if workers > _MAX_WORKERS:
        raise InputError("workers", workers, f"must be at most {_MAX_WORKERS}")
    return int(workers)


@contextlib.contextmanager
def quiet_dask() -> Iterator[None]:
    """Silence Dask's loggers (and those of its tornado and asyncio loops) in the block;
    the failures that matter reach the caller as exceptions."""
    known = list(logging.Logger.manager.loggerDict)  # Dask sets levels on its children too
    names = [n for n in known if any(n == m or n.startswith(m + ".") for m in _NOISY)]
    loggers = [logging.getLogger(name) for name in {*_NOISY, *names}]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def _check_address(address: str) -> None:
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, loc = parse_address(address)
    except ValueError as exc:
        raise InputError(
            "scheduler", address, f"{exc}; expected an address such as tcp://host:8786"
        ) from None
    if scheme not in SCHEMES:
        raise InputError(
            "scheduler",
            address,
            f"{scheme}:// is not supported here (tcp:// or ws://, e.g. tcp://host:8786; "
            "tls:// and wss:// need certificates: connect a distributed.Client yourself "
            "and pass it to run_sweep)",
        )
    try:
        parse_host_port(loc)
    except ValueError as exc:
        raise InputError(
            "scheduler", address, f"{exc}; expected an address such as tcp://host:8786"
        ) from None


def _failure(exc: BaseException) -> str:
    """One line naming a Dask failure: its type and its first line."""
    if isinstance(exc, MemoryError):  # a length field read from an HTTP reply or garbage
        return "it announced a message too large to be Dask's"
    text = " ".join(str(exc).split())[:160]
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _probe(address: str, timeout: float) -> None:
    """Connect to the scheduler and shake hands within ``timeout`` s, or raise.

    ``distributed.Client`` waits without a time limit for the handshake of a server that
    accepts the connection but does not answer; this bounds it, and names a server that
    answers something else than Dask (HTTP, garbage, a short frame). Run on a thread of
    its own, so it works when the caller has an event loop running (a notebook).
    """
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.comm import connect

    async def shake() -> None:
        comm = await connect(address, timeout=timeout)
        await comm.close()

    with ThreadPoolExecutor(1) as pool, quiet_dask():
        try:
            pool.submit(asyncio.run, asyncio.wait_for(shake(), timeout)).result()
        except TimeoutError:
            raise SchedulerError(address, timeout, "does not answer") from None
        except OSError as exc:
            raise SchedulerError(address, timeout, f"does not answer ({_failure(exc)})") from None
        except Exception as exc:  # garbage, HTTP, a frame too large (MemoryError)
            raise SchedulerError(
                address, timeout, f"answers, but not as a Dask scheduler ({_failure(exc)})"
            ) from None


def worker_heartbeats(client, timeout: float) -> dict[str, float]:
    """Each worker of the scheduler of ``client`` and the scheduler's time of its last
    heartbeat (s, the scheduler's clock), asked within ``timeout`` s. A worker killed
    without a goodbye (``kill -9``, a lost machine) can stay listed until the scheduler's
    time-to-live runs out (minutes); its heartbeat time stops advancing at once.

    Raises:
        SchedulerError: The scheduler does not answer.
    """
    address = str(getattr(client.scheduler, "address", "?"))
    try:
        with quiet_dask():
            info = client.sync(client.scheduler.identity, n_workers=-1, callback_timeout=timeout)
        return {str(a): float(w.get("last_seen", math.nan)) for a, w in info["workers"].items()}
    except Exception as exc:  # a lost connection, a timeout, a closed client, a reply of
        # another shape
        raise SchedulerError(address, timeout, f"stopped answering ({_failure(exc)})") from None


@contextlib.contextmanager
def dask_client(
    workers: int | None = None,
    scheduler: str | None = None,
    timeout: float = DEFAULT_TIMEOUT,
) -> Iterator[object]:
    """A :class:`distributed.Client` on the scheduler at ``scheduler``, or on a new local
    cluster of ``workers`` single-threaded worker processes (default all cores).

    The local cluster listens on 127.0.0.1 only (random ports) and is closed on exit; a remote
    client is closed, its cluster left running.

    Raises:
        InputError: ``distributed`` not installed, or a bad ``workers``/``timeout``.
        SchedulerError: The scheduler did not answer within ``timeout`` seconds, or had
            no worker by then.
    """
    distributed = require_distributed()
    timeout = _check_timeout(timeout)
    if scheduler is not None:
        address = str(scheduler).strip()
        if not address:
            raise InputError("scheduler", scheduler, "must be an address, e.g. tcp://host:8786")
        _check_address(address)
        _probe(address, timeout)
        with quiet_dask():  # also while the sweep runs: a scheduler lost mid-sweep is logged
            try:
                client = distributed.Client(address, timeout=timeout, set_as_default=False)
            except Exception as exc:  # every Dask failure: one line
                raise SchedulerError(
                    address, timeout, f"does not answer ({_failure(exc)})"
                ) from None
            try:
                try:
                    client.wait_for_workers(1, timeout=timeout)
                except Exception as exc:
                    raise SchedulerError(
                        address, timeout, f"no worker joined ({_failure(exc)})"
                    ) from None
                yield client
            finally:
                _close(client, timeout)
        return
    n = check_workers(workers)
    if n < 1:
        raise InputError("workers", n, "a local cluster needs at least 1 worker")
    import dask

    # Dask's nannies start workers with MALLOC_TRIM_THRESHOLD_=65536, which makes glibc
    # hand every freed numpy temporary back to the kernel: 4x the page faults and ~30 %
    # more wall time a design here. Not for our workers (also when a nanny restarts one).
    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    scratch = tempfile.mkdtemp(prefix="dpra-dask-")  # the workers' dask-scratch-space
    others = {p.pid for p in multiprocessing.active_children()}
    try:
        with (
            dask.config.set(
                {"distributed.nanny.pre-spawn-environ": env, "temporary-directory": scratch}
            ),
            quiet_dask(),
        ):
            cluster = _start_local_cluster(distributed, n, scratch, timeout)
            try:
                try:
                    client = distributed.Client(cluster, set_as_default=False)
                except Exception as exc:
                    raise SchedulerError(
                        "local cluster", timeout, f"did not start ({_failure(exc)})"
                    ) from None
                try:
                    yield client
                finally:
                    _close(client, timeout)
            finally:
                _close(cluster, timeout)
    finally:
        _reap(others, timeout)  # no worker process left to write into the scratch space
        shutil.rmtree(scratch, ignore_errors=True)


def _reap(others: set[int], timeout: float) -> None:
    """Wait (at most ``timeout`` s) for the worker processes of a closed local cluster to
    end, then kill those left; the processes in ``others`` (not the cluster's) are left
    alone."""
    deadline = time.monotonic() + timeout
    while True:
        alive = [p for p in multiprocessing.active_children() if p.pid not in others]
        if not alive:
            return
        if time.monotonic() > deadline:
            for p in alive:
                p.kill()
                p.join(1.0)
            return
        time.sleep(0.05)


def _start_local_cluster(distributed, n: int, scratch: str, timeout: float):
    """A :class:`distributed.LocalCluster` built on a thread of its own: an interrupt
    (SIGINT, SIGTERM) reaches the waiting main thread, never Dask halfway through starting
    its processes, and the cluster is then closed once built (no worker process is left,
    no exit handler waits for one)."""
    import threading

    box: dict[str, object] = {}
    built = threading.Event()  # not Thread.join: an interrupted join can mark it stopped

    def build() -> None:
        try:
            box["cluster"] = distributed.LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address="127.0.0.1:0",  # its HTTP server starts anyway: not 8787
                silence_logs=logging.CRITICAL,
                local_directory=scratch,
            )
        except Exception as exc:
            box["error"] = exc
        finally:
            built.set()

    threading.Thread(target=build, name="dpra-local-cluster", daemon=True).start()
    try:
        while not built.wait(0.05):
            pass
    except BaseException:
        built.wait(_START_LIMIT)
        if "cluster" in box:
            _close(box["cluster"], timeout)
        raise
    if "error" in box:
        raise SchedulerError("local cluster", timeout, f"did not start ({_failure(box['error'])})")
    return box["cluster"]


def _close(thing, timeout: float) -> None:
    """Close a client or a cluster within about ``timeout`` s, quietly (what it fails to
    close, a dead scheduler's connection, is left to Dask's exit handlers)."""
    with quiet_dask(), contextlib.suppress(Exception):
        thing.close(timeout=timeout)
