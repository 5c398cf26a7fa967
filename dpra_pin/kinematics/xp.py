"""The two function namespaces the kinematics formulas are written over.

Every formula of :mod:`dpra_pin.kinematics` is written once, as a function whose first
argument ``xp`` supplies the elementary functions: :data:`SCALAR` for Python floats (the
per-cycle control path, where a numpy call would cost more than the arithmetic) and
:data:`ARRAY` (numpy) for arrays of N samples. Both offer the same names: ``sin``,
``cos``, ``sqrt``, ``atan2``, ``asin``, ``hypot``, ``clip``, ``maximum``, ``where`` and
``isfinite``; the arithmetic operators and the builtin ``abs`` serve both.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

__all__ = ["ARRAY", "SCALAR"]


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def _where(condition: bool, a: float, b: float) -> float:
    return a if condition else b


#: Elementary functions of Python floats (the ``math`` module's, plus ``clip``,
#: ``maximum`` and ``where`` with numpy's meaning).
SCALAR = SimpleNamespace(
    sin=math.sin,
    cos=math.cos,
    sqrt=math.sqrt,
    atan2=math.atan2,
    asin=math.asin,
    hypot=math.hypot,
    isfinite=math.isfinite,
    clip=_clip,
    maximum=max,
    where=_where,
)

#: numpy, whose ufuncs carry the same names (numpy >= 2 has ``atan2`` and ``asin``).
ARRAY = np
