"""Checks of actuator vectors against their strokes, with the slack
:data:`~dpra_pin.validation.bounds.LIMIT_TOLERANCE`: a value that close outside a stroke is
clipped onto its end, anything further out is an :class:`~dpra_pin.errors.OutOfStrokeError`
naming each actuator."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError, OutOfStrokeError
from ..params import ACTUATOR_NAMES, Params
from .arrays import real_array
from .bounds import LIMIT_TOLERANCE
from .scalars import check_params

__all__ = [
    "check_actuators",
    "clip_strokes",
    "clip_strokes_array",
    "clip_strokes_rows",
    "raise_out_of_stroke",
    "stroke_violations",
]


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


def clip_strokes_rows(
    low: Sequence[float], high: Sequence[float], AT: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`clip_strokes_array` of actuator rows ``AT`` (6, N), one row per actuator
    (contiguous rows: a comparison per row instead of a broadcast over (N, 6)):
    ``(clipped rows (6, N), within (N,))``."""
    within = np.ones(AT.shape[1], dtype=bool)
    out = np.empty_like(AT)
    for j in range(6):
        v = AT[j]
        within &= (v >= low[j] - LIMIT_TOLERANCE) & (v <= high[j] + LIMIT_TOLERANCE)
        np.clip(v, low[j], high[j], out=out[j])
    return out, within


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


def check_actuators(params: Params, a: object) -> np.ndarray:
    """An actuator vector ``a = (L1, .., L5, theta6)`` within its strokes (to
    :data:`LIMIT_TOLERANCE`, clipped onto a stroke end within it).

    Returns:
        ``a`` as a float array of shape (6,) (a new array when a value was clipped).

    Raises:
        InputError: Not six finite numbers.
        OutOfStrokeError: Some actuator outside its stroke (each one named).
    """
    check_params(params)
    expected = "6 numbers (L1..L5 in m, theta6 in rad)"
    arr = real_array(a, "actuators", expected)
    if arr.shape != (6,):
        raise InputError("actuators", a, f"expected {expected}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = [n for n, v in zip(ACTUATOR_NAMES, arr, strict=True) if not np.isfinite(v)]
        raise InputError("actuators", a, "non-finite value for " + ", ".join(bad))
    low, high = params.stroke_low, params.stroke_high
    if np.all((arr >= low) & (arr <= high)):
        return arr
    out = np.flatnonzero((arr < low - LIMIT_TOLERANCE) | (arr > high + LIMIT_TOLERANCE))
    if out.size:
        raise OutOfStrokeError([(ACTUATOR_NAMES[k], arr[k], low[k], high[k]) for k in out])
    return np.clip(arr, low, high)
