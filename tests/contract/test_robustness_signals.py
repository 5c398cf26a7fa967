"""SIGINT and SIGTERM (issue 25): whenever one arrives, the ``dpra`` executable ends with
one line and 130 or 143, never a traceback, never a swallowed interrupt, and leaves no
temporary file, worker process or browser behind. Each case runs the real executable
(its console script, whose first instruction installs the handlers) with a private
``TMPDIR``, so that what it leaves there is seen."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

pytestmark = [pytest.mark.slow, pytest.mark.serial]

DPRA = Path(sys.executable).with_name("dpra")
STATUS = {signal.SIGINT: (130, "interrupted"), signal.SIGTERM: (143, "terminated")}


def _start(argv, tmp_path, **kwargs) -> subprocess.Popen:
    env = {**os.environ, "TMPDIR": str(tmp_path / "tmp")}
    (tmp_path / "tmp").mkdir(exist_ok=True)
    return subprocess.Popen(
        [str(DPRA), *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        env=env,
        **kwargs,
    )


def _ended(proc: subprocess.Popen, signum: int, command: str) -> None:
    """The run ended as a signal must end it: one line, its status."""
    err = proc.communicate(timeout=120)[1]
    status, word = STATUS[signum]
    assert proc.returncode == status, (proc.returncode, err)
    assert err == f"dpra {command}: {word}\n", err


def _descendants_gone(pids: list[int]) -> bool:
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        if not [p for p in pids if psutil.pid_exists(p) and _alive(p)]:
            return True
        time.sleep(0.2)
    return False


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("delay", [0.3, 0.6, 0.9, 1.2, 2.0])
def test_a_signal_at_any_time_is_one_line(signum, delay, tmp_path):
    """During the imports (the first second: no traceback, no swallowed interrupt, which
    an imported library once caused) and during the work: the same one line."""
    proc = _start(["simulate", "--period", "2e-5", "--csv", "traj.csv"], tmp_path)
    time.sleep(delay)
    assert proc.poll() is None  # the simulation takes about 30 s
    proc.send_signal(signum)
    _ended(proc, signum, "simulate")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tmp"]  # no CSV, no temporary
    assert list((tmp_path / "tmp").iterdir()) == []


@pytest.mark.parametrize("delay", [0.4, 0.7, 1.0, 1.3])
def test_sigterm_removes_the_temporary_files(delay, tmp_path):
    """xacro reads the parameters from a temporary dpra_XXXX/params.yaml: a SIGTERM while
    it exists removes it (it was left behind before)."""
    proc = _start(["urdf", "--set", "cp=0.021", "-o", "out.urdf"], tmp_path)
    time.sleep(delay)
    proc.send_signal(signal.SIGTERM)
    err = proc.communicate(timeout=120)[1]
    assert proc.returncode in (0, 143), err
    if proc.returncode == 143:
        assert err == "dpra urdf: terminated\n"
        assert not (tmp_path / "out.urdf").exists()
    assert list((tmp_path / "tmp").iterdir()) == []
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_ctrl_c_stops_the_viewer_with_130(tmp_path):
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    proc = subprocess.Popen(
        [str(DPRA), "view"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    assert proc.stdout.readline().startswith("http://127.0.0.1:")  # serving
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130, err
    assert err.splitlines()[-1] == "dpra view: interrupted"
    assert "Traceback" not in err


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("delay", [1.5, 2.2, 3.0])
def test_a_signal_while_the_local_cluster_starts(signum, delay, tmp_path):
    """The cluster starts on a thread of its own and is closed once up: one line, no
    Dask traceback, no worker process left, no dask-scratch-space, no hang at exit."""
    pytest.importorskip("distributed")
    argv = ["sweep", "--vary", "cp=0.01:0.03:16", "--workers", "2", "--no-plots", "-o", "s.csv"]
    proc = _start([*argv, "--points", "20", "--no-interference"], tmp_path)
    children: list[int] = []
    deadline = time.monotonic() + delay
    while time.monotonic() < deadline:  # the worker processes, as they come
        try:
            children = sorted(
                {*children, *(c.pid for c in psutil.Process(proc.pid).children(True))}
            )
        except psutil.NoSuchProcess:
            break
        time.sleep(0.05)
    if proc.poll() is not None:
        pytest.skip("the sweep ended before the signal")
    proc.send_signal(signum)
    _ended(proc, signum, "sweep")
    assert _descendants_gone(children)
    assert list((tmp_path / "tmp").iterdir()) == []  # no dpra-dask-*, no dask-scratch-space


@pytest.mark.browser
def test_the_browser_dies_with_the_command(tmp_path):
    """``kill -9`` of a ``dpra view --screenshot``: its Chromium (in a session of its own,
    which a terminal's Ctrl-C does not reach) is killed by the kernel too."""
    from dpra_pin.viewer import find_chromium

    try:
        find_chromium()
    except Exception:
        pytest.skip("no Chromium")
    proc = _start(["view", "--screenshot", "x.png"], tmp_path)
    browsers: list[int] = []
    deadline = time.monotonic() + 60
    while not browsers and time.monotonic() < deadline:
        time.sleep(0.1)
        try:
            kids = psutil.Process(proc.pid).children(True)
        except psutil.NoSuchProcess:
            break
        browsers = [k.pid for k in kids if "dpra-chromium-" in " ".join(_cmdline(k))]
    if not browsers:  # say why: the command's status and its last words
        alive = proc.poll() is None
        proc.kill()
        err = proc.communicate(timeout=30)[1]
        pytest.fail(
            f"Chromium did not start (command alive: {alive}, status "
            f"{proc.returncode}); stderr: {err[-2000:]!r}"
        )
    time.sleep(0.5)
    everything = sorted({*browsers, *(_group(browsers[0]))})
    proc.kill()
    proc.communicate(timeout=30)
    assert _descendants_gone(everything)


def _cmdline(p: psutil.Process) -> list[str]:
    try:
        return p.cmdline()
    except psutil.Error:
        return []


def _group(pid: int) -> list[int]:
    """The processes of the process group of ``pid`` (Chromium's helpers)."""
    try:
        pgid = os.getpgid(pid)
    except ProcessLookupError:
        return []
    out = []
    for p in psutil.process_iter(["pid"]):
        try:
            if os.getpgid(p.pid) == pgid:
                out.append(p.pid)
        except (ProcessLookupError, PermissionError):
            continue
    return out
