"""The sweep's Dask engine on real processes (issue 25): workers all killed mid-sweep on
a real scheduler and a scheduler killed mid-sweep each end in one line, in bounded time
(the table and the schedulers that are not schedulers: test_robustness_sweep_table.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import (
    SWEEP_FAST,
    run_cli,
    start_scheduler,
    start_worker,
    table_rows,
    wait_for_port,
)

from dpra_pin.cli import main

pytestmark = pytest.mark.serial  # killed workers and schedulers, timeouts

DPRA = Path(sys.executable).with_name("dpra")
TEN = ["sweep", "--vary", "cp=0.01:0.03:10", "--no-plots", *SWEEP_FAST]


def _sweep_until_rows(argv, out: Path, rows: int, tmp_path: Path) -> subprocess.Popen:
    """The dpra executable running ``argv``, once ``out`` holds ``rows`` rows."""
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    proc = subprocess.Popen(
        [str(DPRA), *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") > rows:
            return proc
        time.sleep(0.05)
    proc.kill()
    raise AssertionError(f"no {rows} rows in time: {proc.communicate()[1]}")


@pytest.mark.slow
def test_workers_killed_mid_sweep_end_it_in_one_line(cluster, tmp_path, capsys):
    """Every worker of a real scheduler killed (kill -9) mid-sweep: the sweep waited
    forever before; now it ends after --timeout s with one line, the rows done kept, and
    --resume on new workers completes the table as a sweep in one go computes it."""
    address, procs = cluster
    out = tmp_path / "s.csv"
    argv = [*TEN, "--scheduler", address, "--timeout", "3", "-o", str(out)]
    proc = _sweep_until_rows(argv, out, 2, tmp_path)
    for p in procs[1:]:
        p.send_signal(signal.SIGKILL)
    t0 = time.monotonic()
    _, err = proc.communicate(timeout=120)
    assert time.monotonic() - t0 < 30
    assert proc.returncode == 2 and err.count("\n") == 1, err
    assert "every worker left mid-sweep" in err and "--resume" in err
    kept = table_rows(out)
    assert 2 <= len(kept) < 10
    workers = [start_worker(address, f"again{i}") for i in (1, 2)]
    try:
        again = [w if w != "3" else "60" for w in argv]  # --timeout 60: the workers start
        status, text, err = run_cli(capsys, [*again, "--resume"])
    finally:
        for w in workers:
            w.terminate()
            w.wait(timeout=30)
    assert status == 0 and text.startswith(f"10 designs ({len(kept)} from the table"), err
    fresh = tmp_path / "fresh.csv"
    assert main([*TEN, "--workers", "0", "-o", str(fresh)]) == 0
    assert table_rows(out) == table_rows(fresh)
    assert list(tmp_path.glob("dask-scratch-space")) == []


@pytest.mark.slow
def test_a_scheduler_killed_mid_sweep_is_one_line_without_dask_logs(tmp_path):
    pytest.importorskip("distributed")
    address, port, scheduler = start_scheduler()
    workers = []
    try:
        wait_for_port(port)  # the scheduler listens
        workers = [start_worker(address, f"w{i}") for i in (1, 2)]
        out = tmp_path / "s.csv"
        argv = [*TEN, "--scheduler", address, "--timeout", "30", "-o", str(out)]
        proc = _sweep_until_rows(argv, out, 2, tmp_path)
        scheduler.send_signal(signal.SIGKILL)
        _, err = proc.communicate(timeout=120)
    finally:
        for p in [*workers, scheduler]:
            if p.poll() is None:
                p.kill()
            p.wait(timeout=30)
    assert proc.returncode == 2, err
    assert err.count("\n") == 1, err  # no Dask log, no traceback
    assert "scheduler" in err and "mid-sweep" in err and "--resume" in err, err
    assert len(table_rows(out)) >= 2
