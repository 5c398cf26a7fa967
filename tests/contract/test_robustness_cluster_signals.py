"""SIGINT and SIGTERM while ``dpra sweep`` starts its local Dask cluster (issue 25): one
line and 130 or 143, no Dask traceback, no worker process left, no dask-scratch-space, no
hang at exit (the other signal cases: test_robustness_signals.py)."""

from __future__ import annotations

import signal
import time

import psutil
import pytest
from signal_runs import Run, descendants_gone, ended_by

pytestmark = [pytest.mark.slow, pytest.mark.serial]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("delay", [1.5, 2.2, 3.0])
def test_a_signal_while_the_local_cluster_starts(signum, delay, tmp_path):
    """The cluster starts on a thread of its own and is closed once up."""
    pytest.importorskip("distributed")
    argv = ["sweep", "--vary", "cp=0.01:0.03:16", "--workers", "2", "--no-plots", "-o", "s.csv"]
    run = Run([*argv, "--points", "20", "--no-interference"], tmp_path)
    children: list[int] = []
    deadline = time.monotonic() + delay
    while time.monotonic() < deadline:  # the worker processes, as they come
        try:
            children = sorted({*children, *(c.pid for c in psutil.Process(run.pid).children(True))})
        except psutil.NoSuchProcess:
            break
        time.sleep(0.05)
    if run.poll() is not None:
        pytest.skip("the sweep ended before the signal")
    run.send_signal(signum)
    ended_by(run, signum, "sweep")
    assert descendants_gone(children)
    assert list((tmp_path / "tmp").iterdir()) == []  # no dpra-dask-*, no dask-scratch-space
