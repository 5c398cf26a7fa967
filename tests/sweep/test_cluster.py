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

pytestmark = [pytest.mark.slow, pytest.mark.serial]  # a Dask cluster of processes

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


def test_a_result_lost_with_its_worker_is_not_awaited(caplog):
    """A future seen finished whose worker stops answering before its result is fetched:
    ``result()`` would wait with no bound (a sweep hung there after all its workers were
    killed, 3 times in 13 runs, when a design finished just before the kill);
    :func:`settled_result` says "lost" within its timeout, and still tells results from
    errors (a task's own TimeoutError is an error, not a lost result). The waits the
    timed-out fetch leaves behind end unreported when the client closes (a sweep's
    "Task exception was never retrieved" on stderr, after its one line)."""
    import logging
    import threading

    from distributed.client import AllExit
    from helpers import start_scheduler, wait_for_port

    from dpra_pin.sweep.run import settled_result

    address, port, scheduler = start_scheduler()
    worker = None
    try:
        wait_for_port(port)
        worker = start_worker(address, "doomed")
        with distributed.Client(address, timeout=60, set_as_default=False) as client:
            client.wait_for_workers(1, timeout=60)
            done = client.submit(sum, [1, 2], pure=False)
            failed = client.submit(divmod, 1, 0, pure=False)
            timed_out = client.submit(
                lambda: (_ for _ in ()).throw(TimeoutError("the task's own")), pure=False
            )
            held = client.submit(sum, [3, 4], pure=False)
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and any(
                f.status == "pending" for f in (done, failed, timed_out, held)
            ):
                time.sleep(0.05)
            assert settled_result(done, 5.0) == ("ok", 3)
            kind, exc = settled_result(failed, 5.0)
            assert kind == "error" and isinstance(exc, ZeroDivisionError)
            kind, exc = settled_result(timed_out, 5.0)
            assert kind == "error" and str(exc) == "the task's own"
            assert held.status == "finished"
            # frozen (SIGSTOP): the scheduler does not know yet, the future still reads
            # finished, and fetching its result from the worker gets no answer
            worker.send_signal(signal.SIGSTOP)
            answer: list = []
            fetch = threading.Thread(
                target=lambda: answer.append(settled_result(held, 1.0)), daemon=True
            )
            fetch.start()
            fetch.join(20)  # one bounded fetch, not a wait for the worker
            assert answer == [("lost", None)]
            worker.send_signal(signal.SIGKILL)
            # the waits the timed-out fetch left end with Dask's AllExit when the client
            # closes: their report is dropped, every other report still made
            loop = client.loop.asyncio_loop
            report = loop.get_exception_handler()
            with caplog.at_level(logging.ERROR, logger="asyncio"):
                report(
                    loop, {"message": "Task exception was never retrieved", "exception": AllExit()}
                )
                assert caplog.records == []
                report(loop, {"message": "another failure", "exception": ValueError("kept")})
            assert [r.getMessage() for r in caplog.records] == ["another failure"]
    finally:
        for p in (worker, scheduler):
            if p is not None and p.poll() is None:
                p.kill()
            if p is not None:
                p.wait(timeout=30)
