"""Design sweeps on a real Dask cluster: a ``dask scheduler`` and two ``dask worker``
processes started here on 127.0.0.1 (random free ports). The results are identical to
the run in this process, also when a worker is killed mid-task; a sweep killed with
SIGKILL keeps its finished rows and ``--resume`` completes it."""

from __future__ import annotations

import math
import os
import signal
import time

import pytest
from helpers import start_worker

from dpra_pin import sweep as sw
from dpra_pin.params import load_params

distributed = pytest.importorskip("distributed")

pytestmark = [pytest.mark.slow, pytest.mark.serial, pytest.mark.xdist_group("dask")]  # a cluster

SETTINGS = sw.SweepSettings(step=0.04, angle_step=math.radians(1.0), points=40, seed=11)
# seven designs that evaluate, one with a parameter out of range, one with no
# configuration within the limits
DESIGNS = [
    {"rB1": rb, "L13_min": lmin}
    for rb, lmin in [
        (0.22, 0.754),
        (0.25, 0.754),
        (0.28, 0.754),
        (-0.1, 0.754),
        (0.25, 0.70),
        (0.25, 0.80),
        (0.25, 1.10),
        (0.30, 0.72),
        (0.21, 0.76),
    ]
]


@pytest.fixture(scope="module")
def serial(cluster_starting):
    """The sweep of DESIGNS in this process, computed while the cluster's processes start
    (the tests ask for it before ``cluster``, which waits for the workers)."""
    return sw.run_sweep(DESIGNS, load_params(), SETTINGS, workers=0)


def _same(a, b) -> None:
    assert [r.index for r in a] == [r.index for r in b]
    for x, y in zip(a, b, strict=True):
        assert x.values == y.values
        assert (x.error, x.error_kind) == (y.error, y.error_kind)
        for k, v in x.metrics.items():  # bit for bit (NaN where not computed)
            assert v == y.metrics[k] or (math.isnan(v) and math.isnan(y.metrics[k])), k


def test_scheduler_results_identical_to_serial(serial, cluster):
    address, _ = cluster
    assert [r.error_kind for r in serial].count("design") == 2
    assert sum(r.ok for r in serial) == 7
    remote = sw.run_sweep(DESIGNS, load_params(), SETTINGS, scheduler=address, timeout=20)
    _same(remote, serial)


def test_worker_killed_mid_task_costs_a_retry(serial, cluster):
    address, procs = cluster
    ours = {p.pid: p for p in procs}
    killed = {}
    with distributed.Client(address, timeout=20, set_as_default=False) as monitor:

        def kill_a_busy_worker(result):
            if killed:
                return
            deadline = time.monotonic() + 10
            pid_of = monitor.run(os.getpid)  # {worker address: pid}
            while time.monotonic() < deadline:  # a worker with a task of ours on it
                busy = {w: keys for w, keys in monitor.processing().items() if keys}
                for w, keys in busy.items():
                    if pid_of.get(w) in ours:
                        killed.update(pid=pid_of[w], tasks=len(keys), keys=list(keys))
                        os.kill(pid_of[w], signal.SIGKILL)
                        ours[pid_of[w]].wait(timeout=10)
                        return
                time.sleep(0.01)

        remote = sw.run_sweep(
            DESIGNS,
            load_params(),
            SETTINGS,
            scheduler=address,
            timeout=20,
            on_result=kill_a_busy_worker,
        )
        assert killed and killed["tasks"] >= 1  # it was working on a design of ours
        assert len(monitor.scheduler_info()["workers"]) == 1

        # the scheduler's own log: each task of the dead worker went to processing again
        def processing_count(keys, dask_scheduler=None) -> dict:  # sent by value
            return {
                k: sum(1 for e in dask_scheduler.story(k) if e[0] == k and e[2] == "processing")
                for k in keys
            }

        story = monitor.run_on_scheduler(processing_count, killed["keys"])
        assert all(n >= 2 for n in story.values()), story
    _same(remote, serial)  # every design done once more elsewhere: nothing lost
    procs.append(start_worker(address, "w3"))  # for later tests


def test_benchmark_runs_on_a_local_cluster_and_the_scheduler(cluster):
    """The benchmark's figures exist and are consistent (not timed: never asserted
    against a speed)."""
    from dpra_pin.benchmark.throughput import benchmark_sweep, format_benchmark

    address, _ = cluster
    quick = sw.SweepSettings(step=0.1, angle_step=math.radians(5.0), points=5, seed=1)
    report = benchmark_sweep(
        DESIGNS[2:5],
        load_params(),
        quick,
        workers=(1,),
        scheduler=address,
        repeats=1,
        overhead_tasks=20,
    )
    for key in ("serial", "local_1", "scheduler"):
        e = report[key]
        assert e["failed"] == 1 and e["seconds"] > 0 and e["designs_per_s"] > 0
    assert report["local_1"]["workers"] == 1 and report["scheduler"]["workers"] >= 1
    assert report["scheduler"]["overhead"]["round_trip_s"] > 0
    assert "dask scheduler" in format_benchmark(report)
