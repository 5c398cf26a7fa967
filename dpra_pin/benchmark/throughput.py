"""Benchmark of design sweeps: designs per second in this process, on 1 and 2 local Dask
workers and through a Dask scheduler, and the overhead per task of the Dask path.

A benchmark, not a test (``dpra sweep --bench``). Every figure is the median of
``repeats`` runs in the same process, so ratios (speed-up over the in-process run) are
measured against a baseline of the same moment on this shared, noisy machine. Workers
are warmed up (imports, a first model) before the timed runs; the cluster's start-up is
reported on its own.
"""

from __future__ import annotations

import math
import os
import statistics
import time
from collections.abc import Mapping, Sequence

from ..params import Params
from ..sweep.cluster import DEFAULT_TIMEOUT, dask_client
from ..sweep.evaluation import SweepSettings, evaluate_design
from ..sweep.run import run_sweep

__all__ = ["benchmark_sweep", "format_benchmark", "noop_task"]

_WARM = SweepSettings(step=0.1, angle_step=math.radians(5.0), points=4)


def noop_task(x: int) -> int:
    """The task that measures the Dask path's own cost: returns its argument."""
    return x


def _median(xs: Sequence[float]) -> float:
    return float(statistics.median(xs))


def _timed_runs(designs, base, settings, repeats, **kwargs) -> dict:
    walls, per = [], []
    failed = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        results = run_sweep(designs, base, settings, **kwargs)
        walls.append(time.perf_counter() - t0)
        per += [r.seconds for r in results if math.isfinite(r.seconds)]
        failed = sum(not r.ok for r in results)
    wall = _median(walls)
    return {
        "seconds": wall,
        "seconds_all": walls,
        "designs_per_s": len(designs) / wall,
        "per_design_s": _median(per) if per else math.nan,
        "failed": failed,
    }


def _task_overhead(client, n_tasks: int) -> dict:
    """Round trip of one no-op task at a time, and the cost per task of many at once."""
    client.submit(noop_task, -1, pure=False).result()  # warm
    lat = []
    for i in range(min(n_tasks, 100)):
        t0 = time.perf_counter()
        client.submit(noop_task, i, pure=False).result()
        lat.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    futures = [client.submit(noop_task, i, pure=False) for i in range(n_tasks)]
    client.gather(futures)
    bulk = (time.perf_counter() - t0) / n_tasks
    return {"round_trip_s": _median(lat), "per_task_bulk_s": bulk, "tasks": n_tasks}


def _on_cluster(client, designs, base, settings, repeats, start_s, n_tasks) -> dict:
    client.run(evaluate_design, 0, {}, base, _WARM)  # imports and a first model, each worker
    out = _timed_runs(designs, base, settings, repeats, client=client)
    out["workers"] = len(client.scheduler_info().get("workers", {}))
    out["start_s"] = start_s
    out["overhead"] = _task_overhead(client, n_tasks)
    return out


def benchmark_sweep(
    designs: Sequence[Mapping[str, float]],
    base: Params,
    settings: SweepSettings,
    *,
    workers: Sequence[int] = (1, 2),
    scheduler: str | None = None,
    timeout: float = DEFAULT_TIMEOUT,
    repeats: int = 3,
    overhead_tasks: int = 500,
) -> dict:
    """Time the sweep of ``designs`` in this process, on local clusters of ``workers``
    processes and (if given) through ``scheduler``.

    Returns:
        A dict: ``serial``, ``local_<n>`` and ``scheduler`` entries with ``seconds``
        (median wall time of a sweep), ``designs_per_s``, ``per_design_s`` (median time
        of one design inside its task), ``speedup`` (over ``serial``) and, for the Dask
        ones, ``start_s`` (cluster start-up) and ``overhead`` (no-op task round trip and
        cost per task in bulk); ``overhead_per_design_s``: the 1-worker Dask sweep's
        time per design less the in-process one's.
    """
    report: dict = {
        "designs": len(designs),
        "settings": settings.as_dict(),
        "cpu_count": os.cpu_count(),
        "repeats": repeats,
    }
    evaluate_design(0, {}, base, _WARM)  # imports, caches
    serial = _timed_runs(designs, base, settings, repeats, workers=0)
    serial["speedup"] = 1.0
    report["serial"] = serial
    for n in workers:
        t0 = time.perf_counter()
        with dask_client(n, timeout=timeout) as client:
            client.wait_for_workers(n, timeout=timeout)
            entry = _on_cluster(
                client, designs, base, settings, repeats, time.perf_counter() - t0, overhead_tasks
            )
        entry["speedup"] = serial["seconds"] / entry["seconds"]
        report[f"local_{n}"] = entry
    if scheduler is not None:
        t0 = time.perf_counter()
        with dask_client(scheduler=scheduler, timeout=timeout) as client:
            entry = _on_cluster(
                client, designs, base, settings, repeats, time.perf_counter() - t0, overhead_tasks
            )
        entry["speedup"] = serial["seconds"] / entry["seconds"]
        entry["address"] = scheduler
        report["scheduler"] = entry
    if "local_1" in report:
        n = max(len(designs), 1)
        report["overhead_per_design_s"] = (report["local_1"]["seconds"] - serial["seconds"]) / n
    return report


def format_benchmark(report: Mapping) -> str:
    """The benchmark as a text table."""
    s = report["settings"]
    lines = [
        f"sweep of {report['designs']} designs, step {s['step'] * 1e3:g} mm, angle step "
        f"{math.degrees(s['angle_step']):g} deg, {s['points']} points; {report['cpu_count']} "
        f"cores; medians of {report['repeats']} runs",
        f"{'engine':22s} {'workers':>7s} {'sweep s':>9s} {'designs/s':>10s} "
        f"{'per design s':>13s} {'speed-up':>9s} {'start s':>8s} {'task rt ms':>11s} "
        f"{'bulk ms/task':>13s}",
    ]
    for key in ("serial", "local_1", "local_2", "scheduler"):
        if key not in report:
            continue
        e = report[key]
        o = e.get("overhead")
        name = {"serial": "in this process", "scheduler": "dask scheduler"}.get(
            key, "dask local cluster"
        )
        lines.append(
            f"{name:22s} {e.get('workers', 0):7d} {e['seconds']:9.2f} {e['designs_per_s']:10.2f} "
            f"{e['per_design_s']:13.3f} {e['speedup']:9.2f} "
            + (
                f"{e['start_s']:8.2f} {1e3 * o['round_trip_s']:11.2f} "
                f"{1e3 * o['per_task_bulk_s']:13.2f}"
                if o
                else ""
            )
        )
    if "overhead_per_design_s" in report:
        lines.append(
            "Dask overhead per design (1 worker less in-process, per design): "
            f"{1e3 * report['overhead_per_design_s']:.1f} ms"
        )
    return "\n".join(lines)
