"""SIGINT (Ctrl-C) and SIGTERM for the ``dpra`` command: one line and a known exit status,
whenever they arrive.

The ``dpra`` executable (:mod:`dpra_pin.__main__`) installs recording handlers before
it imports anything else, so a signal during the imports is recorded rather than printed
as a traceback; :func:`adopt` takes that record over. While
:func:`dpra_pin.cli.main.main` runs, the first signal raises :class:`KeyboardInterrupt`
(SIGINT) or :class:`Terminated` (SIGTERM) in the main thread:
``finally`` blocks and context managers then remove temporary files and folders, stop
the worker processes and the browser, and release the sweep's lock. A signal within
:data:`GRACE` seconds of the one that raised is recorded only, so the cleaning is not cut
short; a later one raises again (in case a library caught the first and went on).
Whatever happens after a signal (an error it caused, a library that caught the exception
and went on), the command ends with ``dpra COMMAND: interrupted`` and exit status 130,
or ``dpra COMMAND: terminated`` and 143 (128 + the signal's number, as a shell reports
it).
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator

__all__ = [
    "EXIT_STATUS",
    "GRACE",
    "MESSAGES",
    "RESENDS",
    "RESEND_DELAY",
    "Terminated",
    "adopt",
    "handled",
    "received",
]

#: Exit status after each signal: 128 + its number.
EXIT_STATUS: dict[int, int] = {signal.SIGINT: 130, signal.SIGTERM: 143}
#: The word of the one stderr line after each signal.
MESSAGES: dict[int, str] = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated"}
#: Seconds after a signal raised during which the next ones are recorded only (s).
GRACE = 5.0
#: How many times a signal whose exception Python had to drop is sent again.
RESENDS = 3
#: Seconds after which such a signal is sent again (s).
RESEND_DELAY = 0.05


class Terminated(BaseException):
    """Raised in the main thread by SIGTERM while a command runs (a BaseException, like
    :class:`KeyboardInterrupt`, so that no ``except Exception`` swallows it)."""


class _State:
    """What the handlers have seen: the signals received, and whether to raise."""

    def __init__(self) -> None:
        self.signals: list[int] = []
        self.armed = False
        self.process_owned = False
        self.raised_at: float | None = None
        self.resends = 0


_STATE = _State()


def _handler(signum: int, frame: object) -> None:
    _STATE.signals.append(signum)
    now = time.monotonic()
    last = _STATE.raised_at
    if not _STATE.armed or (last is not None and now - last < GRACE):
        return  # before main runs, or while the last one is being cleaned up
    _STATE.raised_at = now
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Terminated


def _install() -> dict[int, object] | None:
    """Install the handlers (main thread only); the previous ones, or ``None``."""
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = {}
    for signum in EXIT_STATUS:
        previous[signum] = signal.getsignal(signum)
        signal.signal(signum, _handler)
    return previous


def adopt(early: list[int]) -> None:
    """Install the handlers for the whole process (the ``dpra`` executable), keeping the
    signals its first handlers recorded (``early``) during the imports."""
    if _install() is not None:
        _STATE.process_owned = True
        _STATE.signals = list(early)


def received() -> int | None:
    """The first signal received since :func:`handled` began, or ``None``."""
    return _STATE.signals[0] if _STATE.signals else None


def _quiet_unraisable(hook):
    """``hook``, except for the exceptions the handlers raise: raised where Python cannot
    propagate them (a garbage-collector callback, a ``__del__``), they would be printed as
    "Exception ignored ..." tracebacks and the work would go on. Instead the signal is
    sent again (at most :data:`RESENDS` times), to raise where the work runs; the command
    ends with its one line whatever happens."""

    def quiet(unraisable) -> None:
        if unraisable.exc_type not in (KeyboardInterrupt, Terminated) or not _STATE.signals:
            hook(unraisable)
            return
        if _STATE.armed and _STATE.resends < RESENDS:
            _STATE.resends += 1
            _STATE.raised_at = None
            resend = threading.Timer(RESEND_DELAY, os.kill, (os.getpid(), _STATE.signals[-1]))
            resend.daemon = True
            resend.start()  # from another thread: sent now, it would raise in this hook

    return quiet


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """While the block runs, the first SIGINT or SIGTERM raises in the main thread.

    A signal received before (by the early handlers) is kept: :func:`received` reports
    it at once. On exit the handlers installed here are replaced by the previous ones
    (a ``main([...])`` called in a test leaves the test runner's handlers as they were);
    those of the ``dpra`` executable stay, recording only, until the process ends.
    """
    early = _STATE.signals if _STATE.process_owned else []
    previous = None if _STATE.process_owned else _install()
    _STATE.signals = list(early)
    _STATE.raised_at = None
    _STATE.resends = 0
    _STATE.armed = previous is not None or _STATE.process_owned
    unraisable = sys.unraisablehook
    sys.unraisablehook = _quiet_unraisable(unraisable)
    try:
        yield
    finally:
        _STATE.armed = False
        sys.unraisablehook = unraisable
        if previous is not None:
            for signum, handler in previous.items():
                signal.signal(signum, handler)
