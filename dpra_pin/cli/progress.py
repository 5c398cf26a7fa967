"""Progress bars on stderr for the jobs that take more than a second or two.

A thin layer over tqdm. A :class:`ProgressBar` is a callable taking the fraction done
(``0..1``), the form the library's long functions accept as ``progress=``; :meth:`part`
maps a stage of a longer job onto a slice of the bar. The bar shows only after a second,
not at all when stderr is not a terminal (tqdm's convention) or when the caller asks for
silence (the CLI's ``--json``), and it is always ended, on completion and on interrupt
(use it as a context manager).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from contextlib import AbstractContextManager

__all__ = ["ProgressBar"]

_STEPS = 1000  # resolution of the bar


class ProgressBar(AbstractContextManager["ProgressBar"]):
    """A bar for one job, fed with fractions done.

    Args:
        desc: What the job is (shown left of the bar).
        enabled: ``False`` silences it (e.g. ``--json``); with ``True`` it still stays
            silent when stderr is not a terminal.
        delay: Seconds before the bar appears (short jobs show nothing).
    """

    def __init__(self, desc: str, *, enabled: bool = True, delay: float = 1.0) -> None:
        self._bar = None  # a silenced bar does not even import tqdm (start-up time)
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(
                total=_STEPS,
                desc=desc,
                file=sys.stderr,
                disable=None,
                delay=delay,
                leave=False,
                dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}{postfix}",
            )
        self._done = 0

    def __call__(self, fraction: float) -> None:
        """Set the fraction done (``0..1``; values outside are clamped)."""
        n = round(_STEPS * min(max(float(fraction), 0.0), 1.0))
        if n > self._done:
            if self._bar is not None:
                self._bar.update(n - self._done)
            self._done = n

    def part(self, start: float, end: float, label: str | None = None) -> Callable[[float], None]:
        """A callable for one stage that fills ``[start, end]`` of the bar.

        Args:
            start, end: The stage's slice of the whole job (fractions).
            label: Shown after the bar while the stage runs.
        """
        if label is not None and self._bar is not None:
            self._bar.set_postfix_str(label, refresh=False)
        self(start)
        return lambda f: self(start + (end - start) * f)

    def close(self) -> None:
        """End the bar (its line is cleared)."""
        if self._bar is not None:
            self._bar.close()

    def __exit__(self, *exc: object) -> None:
        self.close()
