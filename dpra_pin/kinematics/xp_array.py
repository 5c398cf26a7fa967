"""The function namespace of numpy arrays (see :mod:`.xp`): numpy's ufuncs, elementwise."""

from __future__ import annotations

import numpy as np
from numpy import arccos as acos
from numpy import arcsin as asin
from numpy import arctan2 as atan2
from numpy import clip, cos, hypot, isfinite, maximum, minimum, sin, sqrt, where

__all__ = [
    "absmax",
    "acos",
    "asin",
    "atan2",
    "clip",
    "cos",
    "hypot",
    "isfinite",
    "maximum",
    "minimum",
    "reciprocal",
    "sin",
    "sqrt",
    "where",
]


def reciprocal(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """``1 / x`` where ``ok``, NaN elsewhere."""
    return np.where(ok, 1.0, np.nan) / np.where(ok, x, 1.0)


def absmax(values) -> np.ndarray:
    """The elementwise largest absolute value of a sequence of arrays."""
    out = np.abs(values[0])
    for v in values[1:]:
        np.maximum(out, np.abs(v), out=out)
    return out
