"""Helpers shared by scripts/make_docs.py and its groups (scripts/docs_groups.py)."""

from __future__ import annotations

import contextlib
import io
import statistics
import time
from collections.abc import Callable


def timed(fn: Callable[[], object], repeat: int) -> tuple[object, float, float]:
    """``(result of the last run, median CPU s, median wall s)`` over ``repeat`` runs."""
    cpu, wall, out = [], [], None
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        out = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return out, statistics.median(cpu), statistics.median(wall)


def cli(argv: list[str]) -> int:
    """``dpra ARGV`` in this process, its stdout discarded (``wrote`` lines pass)."""
    from dpra_pin.cli import main

    with contextlib.redirect_stdout(io.StringIO()):
        return main(argv)


def table(header: list[str], rows: list[list[object]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(str(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def f4(v: float) -> str:
    return f"{v:.4f}"


def ms(v: float) -> str:
    return f"{v:.3g}"
