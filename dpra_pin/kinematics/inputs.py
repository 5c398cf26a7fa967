"""Validation of the arrays the kinematics functions accept, with errors that name them.

Strokes are checked with the slack :data:`~dpra_pin.kinematics.limits.LIMIT_TOLERANCE` (1e-12 m or
rad): a value that far outside its stroke, as an actuator exactly on its stroke end
comes back from a round trip through the kinematics, counts as on the end and is
clipped onto it (:func:`clip_strokes`); anything further out is out of stroke.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError, OutOfStrokeError
from ..params import ACTUATOR_NAMES
from ..validation import real_array
from .limits import LIMIT_TOLERANCE

__all__ = [
    "as_bounded_vector",
    "as_matrix",
    "as_vector",
    "clip_strokes",
    "clip_strokes_array",
    "raise_out_of_stroke",
    "stroke_violations",
]


def as_vector(value: object, n: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (n,).

    Raises:
        InputError: Not ``n`` finite numbers (``what`` names the input).
    """
    arr = real_array(value, what, f"a sequence of {n} numbers")
    if arr.shape != (n,):
        raise InputError(what, value, f"must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def as_bounded_vector(value: object, n: int, what: str, unit: str, bound: float) -> np.ndarray:
    """``value`` as a float array of shape (n,) with every component within ``+-bound``.

    Raises:
        InputError: Not ``n`` finite numbers, or a component beyond ``bound`` (the error
            names ``what`` and ``unit``).
    """
    arr = as_vector(value, n, f"{what} ({unit})")
    if not np.all(np.abs(arr) <= bound):
        raise InputError(what, value, f"each component must be within +-{bound:g} {unit}")
    return arr


def as_matrix(value: object, ncols: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (N, ncols).

    Raises:
        InputError: Not an (N, ncols) array of finite numbers.
    """
    arr = real_array(value, what, f"an (N, {ncols}) array of numbers")
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(what, value, f"must have shape (N, {ncols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def stroke_violations(
    low: Sequence[float], high: Sequence[float], a: Sequence[float], tol: float = LIMIT_TOLERANCE
) -> list[tuple[str, float, float, float]]:
    """One ``(name, value, low, high)`` per actuator of ``a`` outside
    ``[low - tol, high + tol]``."""
    return [
        (ACTUATOR_NAMES[j], float(a[j]), float(low[j]), float(high[j]))
        for j in range(6)
        if not low[j] - tol <= a[j] <= high[j] + tol
    ]


def clip_strokes(low: Sequence[float], high: Sequence[float], a: Sequence[float]) -> list[float]:
    """``a`` (six floats) clipped into ``[low, high]`` (for values within the slack)."""
    return [min(max(float(a[j]), low[j]), high[j]) for j in range(6)]


def clip_strokes_array(low: np.ndarray, high: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Rows ``A`` (..., 6) clipped into the strokes, with a mask (...) of the rows that
    were within ``[low - tol, high + tol]``: ``(clipped, within)``."""
    within = np.all((A >= low - LIMIT_TOLERANCE) & (A <= high + LIMIT_TOLERANCE), axis=-1)
    return np.clip(A, low, high), within


def raise_out_of_stroke(low: Sequence[float], high: Sequence[float], a: Sequence[float]) -> None:
    """Raise the error for an actuator vector (six floats) found outside its strokes.

    Only called when the strict check failed: returns normally when every value is
    within :data:`LIMIT_TOLERANCE` of its stroke (the caller then clips it).

    Raises:
        InputError: A non-finite value.
        OutOfStrokeError: Some actuator out of stroke (each one is listed).
    """
    if not math.isfinite(a[0] + a[1] + a[2] + a[3] + a[4] + a[5]):
        raise InputError("a", a, "must be finite")
    violations = stroke_violations(low, high, a)
    if violations:
        raise OutOfStrokeError(violations)
