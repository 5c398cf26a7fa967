"""Validation of the arrays the kinematics functions accept, with errors that name them."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError, OutOfStrokeError
from ..params import ACTUATOR_NAMES

__all__ = ["as_matrix", "as_vector", "raise_out_of_stroke", "stroke_violations"]


def as_vector(value: object, n: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (n,).

    Raises:
        InputError: Not ``n`` finite numbers (``what`` names the input).
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(what, value, f"must be a sequence of {n} numbers") from None
    if arr.shape != (n,):
        raise InputError(what, value, f"must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def as_matrix(value: object, ncols: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (N, ncols).

    Raises:
        InputError: Not an (N, ncols) array of finite numbers.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(what, value, f"must be an (N, {ncols}) array of numbers") from None
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(what, value, f"must have shape (N, {ncols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def stroke_violations(
    low: Sequence[float], high: Sequence[float], a: Sequence[float]
) -> list[tuple[str, float, float, float]]:
    """One ``(name, value, low, high)`` per actuator of ``a`` outside ``[low, high]``."""
    return [
        (ACTUATOR_NAMES[j], float(a[j]), float(low[j]), float(high[j]))
        for j in range(6)
        if not low[j] <= a[j] <= high[j]
    ]


def raise_out_of_stroke(low: Sequence[float], high: Sequence[float], a: Sequence[float]) -> None:
    """Raise the error for an actuator vector (six floats) found outside its strokes.

    Raises:
        InputError: A non-finite value.
        OutOfStrokeError: Some actuator out of stroke (each one is listed).
    """
    if not math.isfinite(a[0] + a[1] + a[2] + a[3] + a[4] + a[5]):
        raise InputError("a", a, "must be finite")
    raise OutOfStrokeError(stroke_violations(low, high, a))
