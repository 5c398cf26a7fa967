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
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = np.divide(1.0, x, out=np.empty(np.shape(x)))
    np.copyto(out, np.nan, where=~ok)
    return out


def absmax(values) -> np.ndarray:
    """The elementwise largest absolute value of a sequence of arrays."""
    out = np.abs(values[0])
    tmp = np.empty_like(out)
    for v in values[1:]:
        np.maximum(out, np.abs(v, out=tmp), out=out)
    return out
