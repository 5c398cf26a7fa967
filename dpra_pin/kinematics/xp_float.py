"""The function namespace of Python floats (see :mod:`.xp`): ``math`` plus numpy's
``clip``, ``maximum``, ``minimum``, ``where``, and ``absmax`` and ``reciprocal``, for one
number at a time."""

from __future__ import annotations

from math import acos, asin, atan2, cos, hypot, isfinite, nan, sin, sqrt  # noqa: F401 (the namespace)

from . import xp_array

#: The names of :mod:`.xp_array`, which this namespace must match one for one.
__all__ = list(xp_array.__all__)

maximum = max
minimum = min


def clip(x: float, lo: float, hi: float) -> float:
    """``x`` limited to ``[lo, hi]``."""
    return lo if x < lo else hi if x > hi else x


def where(condition: bool, a: float, b: float) -> float:
    """``a`` if ``condition`` else ``b``."""
    return a if condition else b


def reciprocal(x: float, ok: bool) -> float:
    """``1 / x`` if ``ok``, else NaN."""
    return 1.0 / x if ok else nan


def absmax(values) -> float:
    """The largest absolute value of a sequence of numbers."""
    return max(map(abs, values))
