"""``dpra sweep``: the table, Parquet, plots and JSON, resume, bad input, and the sweep on
a real Dask scheduler, through ``main([...])``."""

from __future__ import annotations

import csv
import json
import math
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import free_port

from dpra_pin import sweep as sw
from dpra_pin.cli import main
from dpra_pin.sweep import run as sweep_run

FAST_ARGS = ["--step", "0.05", "--angle-step", str(math.radians(3.0)), "--points", "12"]
FAST_ARGS += ["--seed", "3", "--workers", "0"]
# the table, plots, JSON and resume do not depend on the interference-free metrics (the
# library's tests check those against coal): each design here costs a few 0.1 s
FAST_ARGS += ["--no-interference"]


def _rows(path):
    with open(path) as f:
        return [{k: v for k, v in row.items() if k != "time_s"} for row in csv.DictReader(f)]


@pytest.mark.slow  # the four plots: 5 s of matplotlib
def test_cli_writes_table_parquet_plots_and_json(tmp_path, capsys):
    out = tmp_path / "s.csv"
    args = ["sweep", "--vary", "rB1=0.22:0.28:2", "--vary", "cp=0.0:0.04:2", "-o", str(out)]
    assert main([*args, *FAST_ARGS]) == 0
    text = capsys.readouterr()
    wrote = [line for line in text.err.splitlines() if line.startswith("wrote ")]
    assert f"wrote {out}" in wrote and len(wrote) == len(text.err.splitlines())  # no bar
    rows = _rows(out)
    assert [r["design"] for r in rows] == ["0", "1", "2", "3"]
    assert [(float(r["rB1"]), float(r["cp"])) for r in rows] == [
        (0.22, 0.0),
        (0.22, 0.04),
        (0.28, 0.0),
        (0.28, 0.04),
    ]
    assert all(r["error"] == "" for r in rows)
    assert float(rows[0]["positional_volume_m3"]) > float(rows[2]["positional_volume_m3"])
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(out.with_suffix(".parquet")).to_pylist()
    assert [t["positional_volume_m3"] for t in table] == [
        float(r["positional_volume_m3"]) for r in rows
    ]
    plots = sorted(p.name for p in (tmp_path / "s_plots").iterdir())
    assert plots == ["effects.png", "metrics_cp.png", "metrics_rB1.png", "pareto.png"]
    assert (tmp_path / "s_plots" / "pareto.png").read_bytes()[:4] == b"\x89PNG"
    assert not [p for p in tmp_path.rglob(".*tmp*")]  # no temporary file left

    more = ["--vary", "L13_min=0.754:1.1:2", "--json", "--no-plots"]
    assert main([*args, *FAST_ARGS, *more]) == 2  # the table's 4 rows are not replaced unasked
    assert "--overwrite" in capsys.readouterr().err and len(_rows(out)) == 4
    assert main([*args, *FAST_ARGS, *more, "--overwrite"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"designs", "seconds"} and len(data["designs"]) == 8
    d0 = data["designs"][0]
    assert {"rB1", "cp", "L13_min", "positional_volume_m3", "jacobian_cond_median"} <= set(d0)
    assert "error" not in d0
    failed = [d for d in data["designs"] if "error" in d]
    assert len(failed) == 4 and all(d["L13_min"] == 1.1 for d in failed)
    assert all("SamplingError" in d["error"] for d in failed)


@pytest.mark.slow
def test_cli_interrupted_and_resumed(tmp_path, monkeypatch, capsys):
    out = tmp_path / "s.csv"
    args = ["sweep", "--vary", "cp=0.0:0.04:5", "-o", str(out), "--no-plots", *FAST_ARGS]
    real = sw.evaluate_design
    calls = []

    def interrupted(*a, **k):
        calls.append(a[0])
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(sweep_run, "evaluate_design", interrupted)
    assert main(args) == 130
    assert "interrupted" in capsys.readouterr().err
    assert len(_rows(out)) == 2  # what finished is kept
    calls.clear()
    monkeypatch.setattr(
        sweep_run, "evaluate_design", lambda *a, **k: calls.append(a[0]) or real(*a, **k)
    )
    assert main([*args, "--resume"]) == 0
    assert calls == [2, 3, 4]  # only the designs not in the table
    resumed = _rows(out)
    monkeypatch.setattr(sweep_run, "evaluate_design", real)
    assert main([*args[:4], str(tmp_path / "fresh.csv"), *args[5:]]) == 0
    assert resumed == _rows(tmp_path / "fresh.csv")
    other = [("0.04" if w == "0.05" else w) for w in args]  # another --step
    assert main([*other, "--resume"]) == 2
    err = capsys.readouterr().err
    assert "other settings" in err and "drop --resume" not in err and "another --output" in err
    assert _rows(out) == resumed  # the table is kept


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--vary", "nope=0:1:2"], "unknown parameter"),
        (["--vary", "cp=0:0.04:0"], "COUNT"),
        (["--vary", "cp=0.04:0:3"], "must not exceed"),
        (["--vary", "cp=0:0.04:3", "--step", "0"], "step"),
        (["--vary", "cp=0:0.04:3", "--samples", "0"], "samples"),
        ([], "--vary"),
        (["--vary", "cp=0:0.04:3", "--timeout", "1", "--scheduler"], "scheduler"),
    ],
)
def test_cli_bad_input(extra, words, tmp_path, capsys):
    if extra and extra[-1] == "--scheduler":
        extra = [*extra, f"tcp://127.0.0.1:{free_port()}"]  # nobody listens there
    assert main(["sweep", "-o", str(tmp_path / "x.csv"), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and err.startswith("dpra sweep: error:")
    assert not (tmp_path / "x.csv").exists()


def test_cli_scheduler_that_accepts_but_never_answers(tmp_path, capsys):
    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen(4)
        address = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
        args = ["sweep", "--vary", "cp=0:0.04:3", "--scheduler", address, "--timeout", "1"]
        assert main([*args, "-o", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err
    assert err == f"dpra sweep: error: scheduler {address!r}: does not answer (waited 1 s)\n"


# --- on a real Dask scheduler -------------------------------------------------------


def _all_rows(path: Path) -> list[dict]:
    with path.open() as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_cli_on_scheduler_and_sigkill_then_resume(cluster_starting, tmp_path, capsys):
    address, _, wait_for_cluster = cluster_starting  # its processes start meanwhile
    out = tmp_path / "s.csv"
    args = ["sweep", "--vary", "rB1=0.21:0.29:9", "-o", str(out), "--no-plots"]
    args += ["--step", "0.02", "--angle-step", str(math.radians(0.5)), "--points", "40"]
    args += ["--no-interference"]
    # killed with SIGKILL (no clean-up at all) after a few rows were written
    proc = subprocess.Popen(
        [str(Path(sys.executable).with_name("dpra")), *args, "--workers", "0"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (not out.exists() or len(_all_rows(out)) < 3):
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=20)
    kept = _all_rows(out)
    assert 3 <= len(kept) < 9  # interrupted, and what finished is there
    # the whole sweep in this process, to compare with (while the cluster starts)
    fresh = tmp_path / "fresh.csv"
    assert main([*args[:4], str(fresh), *args[5:], "--workers", "0"]) == 0
    capsys.readouterr()
    # resumed on the cluster: only the missing designs run there
    wait_for_cluster()
    assert main([*args, "--resume", "--scheduler", address, "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["resumed"] == len(kept) and len(data["designs"]) == 9
    full = _all_rows(out)
    assert [r["design"] for r in full] == [str(i) for i in range(9)]

    def strip(rows):
        return [{k: v for k, v in r.items() if k != "time_s"} for r in rows]

    assert strip(full) == strip(_all_rows(fresh))
