"""SIGINT and SIGTERM (issue 25): whenever one arrives, the ``dpra`` executable ends with
one line and 130 or 143, never a traceback, never a swallowed interrupt, and leaves no
temporary file or browser behind. Each case runs the real executable (its console
script, whose first instruction installs the handlers) with a private ``TMPDIR``, so that
what it leaves there is seen (signal_runs.py); the signals while a local Dask cluster
starts are in test_robustness_cluster_signals.py."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import psutil
import pytest
from signal_runs import DPRA, Run, descendants_gone, ended_by

pytestmark = [pytest.mark.slow, pytest.mark.serial]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("delay", [0.3, 0.6, 0.9, 1.2, 2.0])
def test_a_signal_at_any_time_is_one_line(signum, delay, tmp_path):
    """During the imports (the first second: no traceback, no swallowed interrupt, which
    an imported library once caused) and during the work: the same one line."""
    run = Run(["simulate", "--period", "2e-5", "--csv", "traj.csv"], tmp_path)
    time.sleep(delay)
    assert run.poll() is None  # the simulation takes about 30 s
    run.send_signal(signum)
    ended_by(run, signum, "simulate")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tmp"]  # no CSV, no temporary
    assert list((tmp_path / "tmp").iterdir()) == []


@pytest.mark.parametrize("delay", [0.4, 0.7, 1.0, 1.3])
def test_sigterm_removes_the_temporary_files(delay, tmp_path):
    """xacro reads the parameters from a temporary dpra_XXXX/params.yaml: a SIGTERM while
    it exists removes it (it was left behind before)."""
    run = Run(["urdf", "--set", "cp=0.021", "-o", "out.urdf"], tmp_path)
    time.sleep(delay)
    run.send_signal(signal.SIGTERM)
    status, err = run.finish()
    assert status in (0, 143), err
    if status == 143:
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


@pytest.mark.browser
def test_the_browser_dies_with_the_command(tmp_path):
    """``kill -9`` of a ``dpra view --screenshot``: its Chromium (in a session of its own,
    which a terminal's Ctrl-C does not reach) is killed by the kernel too."""
    from dpra_pin.viewer import find_chromium

    try:
        find_chromium()
    except Exception:
        pytest.skip("no Chromium")
    run = Run(["view", "--screenshot", "x.png"], tmp_path)
    browsers: list[int] = []
    deadline = time.monotonic() + 60
    while not browsers and run.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
        try:
            kids = psutil.Process(run.pid).children(True)
        except psutil.NoSuchProcess:
            break
        browsers = [k.pid for k in kids if "dpra-chromium-" in " ".join(_cmdline(k))]
    if not browsers:  # say why: the command's status and its last words
        alive = run.poll() is None
        run.kill()
        status, err = run.finish(timeout=30)
        pytest.fail(
            f"Chromium was not seen (command alive: {alive}, status {status}); "
            f"stderr: {err[-2000:]!r}"
        )
    time.sleep(0.5)
    everything = sorted({*browsers, *(_group(browsers[0]))})
    run.kill()
    run.finish(timeout=30)
    assert descendants_gone(everything)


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
