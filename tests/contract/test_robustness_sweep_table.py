"""The sweep's table and the Dask engine's refusals (issue 25): a cut row is recomputed
wherever it was cut, no message leads to deleting rows, a table with rows is replaced
only when asked, two sweeps on one table are refused; schedulers that answer garbage,
HTTP, a short frame or nothing and addresses of other schemes end in one line, in bounded
time. Nothing here kills a process: these run with the parallel part of ``make test``
(the killed workers and schedulers are in test_robustness_dask.py)."""

from __future__ import annotations

import http.server
import os
import socket
import struct
import threading
import time
from pathlib import Path

import pytest
from helpers import SWEEP_FAST, run_cli, table_rows

from dpra_pin.cli import main
from dpra_pin.sweep.lock import table_lock

SWEEP = ["sweep", "--vary", "cp=0.01:0.03:3", "--no-plots", *SWEEP_FAST]


@pytest.fixture(scope="module")
def full(tmp_path_factory) -> Path:
    """The table of the three designs, computed in one go."""
    path = tmp_path_factory.mktemp("full") / "full.csv"
    assert main([*SWEEP, "--workers", "0", "-o", str(path)]) == 0
    return path


# --- the table: cut rows, no deleting advice, no unasked overwrite, the lock ----------------


def _cut_last(text: str, where: str) -> str:
    body, last = text[:-1].rsplit("\n", 1)
    cut = {
        "config": len(last) - 5,  # inside its last field: once refused the whole table
        "after a comma": last.rfind(",") + 1,
        "first field": 0,
        "line end": len(last),
    }[where]
    return body + "\n" + last[:cut]


@pytest.mark.parametrize("where", ["config", "after a comma", "first field", "line end"])
def test_a_cut_last_row_is_recomputed(where, full, tmp_path, capsys):
    out = tmp_path / "s.csv"
    out.write_text(_cut_last(full.read_text(), where))
    status, text, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out), "--resume"])
    assert status == 0, err
    assert text.startswith("3 designs (2 from the table")  # the cut row is dropped

    assert table_rows(out) == table_rows(full)


def test_a_cut_row_ended_by_an_older_writer_is_recomputed(full, tmp_path, capsys):
    """Older writers ended a cut line before appending: the row then has a cut config."""
    lines = full.read_text().splitlines(keepends=True)
    out = tmp_path / "s.csv"
    out.write_text(lines[0] + lines[1][:-6] + "\n" + lines[2])
    status, _, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out), "--resume"])
    assert status == 0, err
    assert table_rows(out) == table_rows(full)


def test_an_over_long_field_and_non_utf8_tables(full, tmp_path, capsys):
    lines = full.read_text().splitlines(keepends=True)
    out = tmp_path / "s.csv"
    out.write_text(lines[0] + lines[1] + "2," + "9" * 200_000 + "\n" + lines[3])
    status, text, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out), "--resume"])
    assert status == 0 and text.startswith("3 designs (2 from the table"), err
    assert table_rows(out) == table_rows(full)
    out.write_bytes(full.read_bytes() + b"\xff\xfe\n")
    status, _, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out), "--resume"])
    assert status == 2 and err.count("\n") == 1 and "UTF-8" in err


def test_no_message_leads_to_deleting_rows(full, tmp_path, capsys):
    out = tmp_path / "s.csv"
    out.write_bytes(full.read_bytes())
    other = [w if w != "0.25" else "0.2" for w in SWEEP]  # another --step
    status, _, err = run_cli(capsys, [*other, "--workers", "0", "-o", str(out), "--resume"])
    assert status == 2 and "other settings" in err and "another --output" in err
    assert "drop --resume" not in err
    status, _, err = run_cli(capsys, [*other, "--workers", "0", "-o", str(out)])  # the old advice
    assert status == 2 and "holds the rows of 3 designs" in err and "--resume" in err
    assert out.read_bytes() == full.read_bytes()  # every row kept
    status, _, err = run_cli(capsys, [*other, "--workers", "0", "-o", str(out), "--overwrite"])
    assert status == 0 and table_rows(out) != table_rows(full)


def test_what_is_not_a_table_is_not_replaced(tmp_path, capsys):
    out = tmp_path / "notes.csv"
    out.write_text("my notes\n")
    status, _, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out)])
    assert status == 2 and "not a sweep table" in err and out.read_text() == "my notes\n"
    header = tmp_path / "empty.csv"
    header.write_text("design,cp\n")  # a header and no row: nothing to lose
    assert run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(header)])[0] == 0


def test_two_sweeps_on_one_table_are_refused(tmp_path, capsys):
    out = tmp_path / "s.csv"
    with table_lock(out):  # another sweep holds the table
        status, _, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out)])
        assert status == 2 and "another sweep" in err and str(os.getpid()) in err
    assert [p.name for p in tmp_path.iterdir()] == []  # its lock file removed with it
    assert run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(out)])[0] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.parquet"]


def test_a_parquet_output_would_be_its_own_twin(tmp_path, capsys):
    status, _, err = run_cli(capsys, [*SWEEP, "--workers", "0", "-o", str(tmp_path / "s.parquet")])
    assert status == 2 and "Parquet" in err


# --- schedulers that are not schedulers --------------------------------------------------


def _server(reply) -> tuple[str, socket.socket]:
    """A TCP server on 127.0.0.1 whose connections get ``reply(conn)``."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)

    def serve() -> None:
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            threading.Thread(target=reply, args=(conn,), daemon=True).start()

    threading.Thread(target=serve, daemon=True).start()
    return f"127.0.0.1:{srv.getsockname()[1]}", srv


def _garbage(conn):
    conn.sendall(b"\xff" * 64 + b"not dask\n" * 8)
    time.sleep(5)


def _short_frame(conn):
    conn.sendall(struct.pack("<Q", 1000) + b"abc")  # announces 1000 bytes, sends 3
    time.sleep(10)


def _silent(conn):
    time.sleep(10)


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


@pytest.fixture(scope="module")
def http_address():
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _QuietHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"127.0.0.1:{server.server_address[1]}"
    server.shutdown()


@pytest.mark.parametrize(
    ("kind", "words"),
    [
        ("garbage", ("not as a Dask scheduler",)),
        ("short", ("does not answer",)),
        ("silent", ("does not answer",)),
        ("http", ("not as a Dask scheduler", "does not answer")),  # it answers 400, closes
        ("ws-http", ("not as a Dask scheduler",)),
    ],
)
def test_a_server_that_is_not_a_scheduler_is_one_line(kind, words, http_address, tmp, capsys):
    pytest.importorskip("distributed")
    reply = {"garbage": _garbage, "short": _short_frame, "silent": _silent}.get(kind)
    srv = None
    if reply is not None:
        where, srv = _server(reply)
        address = f"tcp://{where}"
    else:
        address = ("ws://" if kind == "ws-http" else "tcp://") + http_address
    t0 = time.monotonic()
    try:
        argv = [*SWEEP, "--scheduler", address, "--timeout", "2", "-o", str(tmp / "x.csv")]
        status, _, err = run_cli(capsys, argv)
    finally:
        if srv is not None:
            srv.close()
    assert time.monotonic() - t0 < 30
    assert status == 2 and err.count("\n") == 1, err
    assert any(w in err for w in words) and "out of memory" not in err, err
    assert not (tmp / "x.csv").exists()


@pytest.fixture
def tmp(tmp_path):
    return tmp_path


@pytest.mark.parametrize("scheme", ["udp", "inproc", "ucx", "tls", "wss"])
def test_other_schemes_are_refused(scheme, tmp_path, capsys):
    pytest.importorskip("distributed")
    argv = [*SWEEP, "--scheduler", f"{scheme}://127.0.0.1:1", "-o", str(tmp_path / "x.csv")]
    status, _, err = run_cli(capsys, argv)
    assert status == 2 and err.count("\n") == 1 and f"{scheme}://" in err and "tcp://" in err
