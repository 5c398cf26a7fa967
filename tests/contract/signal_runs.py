"""Runs of the real ``dpra`` executable that a signal ends (the signal tests of
test_robustness_signals.py and test_robustness_cluster_signals.py).

Each run gets a private ``TMPDIR`` (``tmp_path / "tmp"``), so that what it leaves there is
seen, and its stderr goes to an anonymous file, not a pipe: a pipe nobody reads while the
command runs fills up (64 KiB) and stops the command at its next write."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil

#: The console script of this environment (its first instruction installs the handlers).
DPRA = Path(sys.executable).with_name("dpra")
#: The exit status and the word of the one line each signal must end a command with.
STATUS = {signal.SIGINT: (130, "interrupted"), signal.SIGTERM: (143, "terminated")}


class Run:
    """``dpra ARGV`` started in ``cwd`` with ``TMPDIR=cwd/tmp``, its stderr kept."""

    def __init__(self, argv: list[str], cwd: Path) -> None:
        (cwd / "tmp").mkdir(exist_ok=True)
        self._err = tempfile.TemporaryFile(mode="w+", encoding="utf-8")  # noqa: SIM115 (closed by finish)
        self.proc = subprocess.Popen(
            [str(DPRA), *argv],
            stdout=subprocess.DEVNULL,
            stderr=self._err,
            text=True,
            cwd=cwd,
            env={**os.environ, "TMPDIR": str(cwd / "tmp")},
        )

    @property
    def pid(self) -> int:
        return self.proc.pid

    def poll(self) -> int | None:
        return self.proc.poll()

    def send_signal(self, signum: int) -> None:
        self.proc.send_signal(signum)

    def kill(self) -> None:
        self.proc.kill()

    def finish(self, timeout: float = 120.0) -> tuple[int, str]:
        """``(exit status, stderr)`` once the command has ended."""
        status = self.proc.wait(timeout=timeout)
        self._err.seek(0)
        err = self._err.read()
        self._err.close()
        return status, err


def ended_by(run: Run, signum: int, command: str) -> None:
    """The run ended as a signal must end it: one line, its status."""
    status, err = run.finish()
    expected, word = STATUS[signum]
    assert status == expected, (status, err)
    assert err == f"dpra {command}: {word}\n", err


def alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def descendants_gone(pids: list[int]) -> bool:
    """Whether every process of ``pids`` has ended within 10 s."""
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        if not [p for p in pids if psutil.pid_exists(p) and alive(p)]:
            return True
        time.sleep(0.2)
    return False
