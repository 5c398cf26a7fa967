"""The signal handlers of :mod:`dpra_pin.cli.signals` in process: a signal whose
exception Python has to drop (raised inside a ``__del__`` or a garbage-collector
callback) is neither printed as "Exception ignored" nor lost."""

from __future__ import annotations

import gc
import os
import signal
import sys
import time

import pytest

from dpra_pin.cli import signals


class _SignalsWhenCollected:
    """An object whose ``__del__`` receives SIGTERM: the handler raises inside it."""

    def __del__(self) -> None:
        os.kill(os.getpid(), signal.SIGTERM)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:  # the handler runs here, and its exception is dropped
            pass


def _drop_one() -> None:
    obj = _SignalsWhenCollected()
    obj.self = obj  # a cycle: only the collector frees it
    del obj
    gc.collect()


def test_a_dropped_terminated_is_sent_again_and_raises_in_the_work(capsys):
    with pytest.raises(signals.Terminated), signals.handled():
        _drop_one()
        end = time.monotonic() + 5.0
        while time.monotonic() < end:  # the work the signal must stop
            pass
    assert signals.received() == signal.SIGTERM
    assert "Exception ignored" not in capsys.readouterr().err


def test_other_dropped_exceptions_still_reach_the_hook(monkeypatch):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", lambda u: seen.append(u.exc_type))

    class Fails:
        def __del__(self) -> None:
            raise ValueError("from __del__")

    with signals.handled():
        obj = Fails()
        del obj
    assert seen == [ValueError]
