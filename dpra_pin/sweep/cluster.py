"""Dask clients for design sweeps: a local cluster of worker processes, or an existing
scheduler reached within a timeout.

Dask ``distributed`` is the optional extra ``dpra_pin[dask]``; every function here
imports it when called, so the rest of the library works without it.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
from collections.abc import Iterator

from ..errors import InputError, SchedulerError

__all__ = [
    "DEFAULT_TIMEOUT",
    "check_workers",
    "dask_available",
    "dask_client",
    "require_distributed",
]

#: Seconds to wait for a scheduler (and for its first worker).
DEFAULT_TIMEOUT = 10.0
_MAX_WORKERS = 512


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


def _check_address(address: str) -> None:
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, loc = parse_address(address)
        if scheme in ("tcp", "tls"):
            parse_host_port(loc)
    except ValueError as exc:
        raise InputError(
            "scheduler", address, f"{exc}; expected an address such as tcp://host:8786"
        ) from None


def _probe(address: str, timeout: float) -> None:
    """Connect to the scheduler and shake hands within ``timeout`` s, or raise.

    ``distributed.Client`` waits without a time limit for the handshake of a server that
    accepts the connection but does not answer; this bounds it. Run on a thread of its
    own, so it works when the caller has an event loop running (a notebook).
    """
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.comm import connect

    async def shake() -> None:
        comm = await connect(address, timeout=timeout)
        await comm.close()

    with ThreadPoolExecutor(1) as pool:
        try:
            pool.submit(asyncio.run, asyncio.wait_for(shake(), timeout)).result()
        except TimeoutError:
            raise SchedulerError(address, timeout, "does not answer") from None
        except OSError as exc:
            raise SchedulerError(address, timeout, f"does not answer ({exc})") from None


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
        try:
            client = distributed.Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise SchedulerError(address, timeout, f"does not answer ({exc})") from None
        try:
            try:
                client.wait_for_workers(1, timeout=timeout)
            except (OSError, TimeoutError) as exc:
                raise SchedulerError(address, timeout, f"no worker joined ({exc})") from None
            yield client
        finally:
            client.close()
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
    with dask.config.set({"distributed.nanny.pre-spawn-environ": env}):
        cluster = distributed.LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",  # its HTTP server starts anyway: not on 8787
            silence_logs=logging.ERROR,
        )
        try:
            client = distributed.Client(cluster, set_as_default=False)
            try:
                yield client
            finally:
                client.close()
        finally:
            cluster.close()
