"""Checks of arrays: real numbers only (a complex array is refused, never cast), shapes,
finite values, bounded vectors, the tool wrench, joint vectors, poses, rotations and the
times of a trajectory."""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import InputError, InputTypeError
from .bounds import (
    MAX_ANGLE,
    MAX_FORCE,
    MAX_MOMENT,
    MAX_TIME,
    MIN_TIME_STEP,
    ROTATION_TOLERANCE,
)
from .scalars import is_real_scalar

__all__ = [
    "as_bounded_vector",
    "as_legs",
    "as_matrix",
    "as_pose",
    "as_rotations",
    "as_theta",
    "as_vector",
    "as_wrench",
    "check_times",
    "legs_list",
    "real_array",
    "theta_list",
]


def real_array(value: object, what: str, expected: str = "numbers") -> np.ndarray:
    """``value`` as a float64 array (any shape), refusing what is not real numbers.

    Integers are converted; complex numbers, booleans, strings and other objects are
    refused (numpy would cast a complex array with only a warning).

    Raises:
        InputTypeError: Not an array of real numbers (``expected`` says what is wanted).
    """
    if type(value) is np.ndarray and value.dtype == np.float64:
        return value
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):  # ragged lists, ...
        raise InputTypeError(what, value, f"must be {expected}") from None
    kind = arr.dtype.kind
    if kind in "iuf":
        if isinstance(value, (list, tuple)) and _has_bool(value):  # [True, 0.9] is float
            raise InputTypeError(what, value, f"must be {expected} (not booleans)")
        return arr.astype(np.float64, copy=False)
    if kind == "c":
        raise InputTypeError(what, value, f"must be {expected} (real, not complex)")
    if kind == "O":
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", np.exceptions.ComplexWarning)
                return np.asarray(
                    [_real_item(v, what, value, expected) for v in arr.ravel()], dtype=np.float64
                ).reshape(arr.shape)
        except (TypeError, ValueError, OverflowError, np.exceptions.ComplexWarning):
            raise InputTypeError(what, value, f"must be {expected}") from None
    raise InputTypeError(what, value, f"must be {expected}")


def _has_bool(value: list | tuple) -> bool:
    """Whether a (nested) list holds a boolean, which numpy turns into 0 or 1."""
    for v in value:
        if isinstance(v, (bool, np.bool_)) or (isinstance(v, (list, tuple)) and _has_bool(v)):
            return True
    return False


def _real_item(v: object, what: str, value: object, expected: str) -> float:
    if not is_real_scalar(v):
        raise InputTypeError(what, value, f"must be {expected}")
    return float(v)


def as_vector(value: object, n: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (n,); an :class:`InputError` naming ``what``
    unless it is ``n`` finite numbers."""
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
    arr = real_array(value, what, f"a sequence of {n} numbers ({unit})")
    if arr.shape != (n,):
        raise InputError(what, value, f"must be {n} numbers ({unit}), got shape {arr.shape}")
    if not np.all(np.abs(arr) <= bound):
        finite = np.all(np.isfinite(arr))
        reason = "each component must be within" if finite else "must be finite, within"
        raise InputError(what, value, f"{reason} +-{bound:g} {unit}")
    return arr


def as_matrix(value: object, ncols: int, what: str) -> np.ndarray:
    """``value`` as a float array (N, ncols) of finite numbers, else an InputError."""
    arr = real_array(value, what, f"an (N, {ncols}) array of numbers")
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(what, value, f"must have shape (N, {ncols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def as_wrench(force: object, moment: object) -> np.ndarray:
    """A tool wrench ``(f, m)`` (6,): each component within ``+-MAX_FORCE`` N and
    ``+-MAX_MOMENT`` N m.

    Raises:
        InputError: Not 3 finite numbers each, or a component beyond its bound.
    """
    return np.concatenate(
        (
            as_bounded_vector(force, 3, "force", "N", MAX_FORCE),
            as_bounded_vector(moment, 3, "moment", "N m", MAX_MOMENT),
        )
    )


def _as_joints(value: object, shape: tuple[int, ...], what: str, expected: str) -> np.ndarray:
    if type(value) is not np.ndarray or value.dtype != np.float64:
        value = real_array(value, what, expected)
    if value.shape != shape:
        raise InputError(what, value, f"expected shape {shape} of {expected}, got {value.shape}")
    if not np.all(np.abs(value) <= MAX_ANGLE):
        raise InputError(what, value, f"must be finite, each within +-{MAX_ANGLE:g} (rad, m)")
    return value


def as_theta(theta: object) -> np.ndarray:
    """The central joints ``theta1..theta6`` as a float array (6,), each finite and
    within ``+-MAX_ANGLE``.

    Raises:
        InputError: Anything else.
    """
    return _as_joints(theta, (6,), "theta", "6 numbers (theta1..theta6)")


def as_legs(legs: object) -> np.ndarray:
    """The leg joints ``(u1, u2, L)`` per leg as a float array (5, 3).

    Raises:
        InputError: Not a (5, 3) array of finite numbers within ``+-MAX_ANGLE``.
    """
    return _as_joints(legs, (5, 3), "legs", "a (5, 3) array of (u1, u2, L)")


def theta_list(theta: object) -> list:
    """:func:`as_theta` as a list of floats (fast for a float array, the usual input)."""
    if type(theta) is np.ndarray and theta.dtype == np.float64 and theta.shape == (6,):
        t = theta.tolist()
        if math.isfinite(t[0] + t[1] + t[2] + t[3] + t[4] + t[5]) and (
            -MAX_ANGLE <= min(t) and max(t) <= MAX_ANGLE
        ):
            return t
    return as_theta(theta).tolist()


def legs_list(legs: object) -> list:
    """:func:`as_legs` as a list of five ``[u1, u2, L]``."""
    if type(legs) is np.ndarray and legs.dtype == np.float64 and legs.shape == (5, 3):
        lg = legs.tolist()
        if math.isfinite(sum(lg[0]) + sum(lg[1]) + sum(lg[2]) + sum(lg[3]) + sum(lg[4])) and all(
            -MAX_ANGLE <= min(r) and max(r) <= MAX_ANGLE for r in lg
        ):
            return lg
    return as_legs(legs).tolist()


def _check_rotation(R: np.ndarray, what: str) -> None:
    if np.max(np.abs(R.T @ R - np.eye(3))) > ROTATION_TOLERANCE or np.linalg.det(R) < 0:
        raise InputError(what, R, "must be a rotation matrix (orthonormal, det +1)")


def as_pose(pose: object) -> tuple[np.ndarray, np.ndarray]:
    """A tool pose as ``(position (3,), rotation (3, 3))``: a ``pin.SE3`` or a
    ``(position, rotation)`` pair, finite, the rotation orthonormal to
    :data:`ROTATION_TOLERANCE` with det +1.

    Raises:
        InputError: Anything else.
    """
    translation = getattr(pose, "translation", None)
    rotation = getattr(pose, "rotation", None)
    if isinstance(translation, np.ndarray) and isinstance(rotation, np.ndarray):  # pin.SE3
        p, R = np.array(translation, dtype=float), np.array(rotation, dtype=float)
    else:
        try:
            p_in, R_in = pose  # type: ignore[misc]
        except (TypeError, ValueError):
            raise InputError(
                "pose", pose, "must be a pin.SE3 or a (position (3,), rotation (3, 3)) pair"
            ) from None
        p = as_vector(p_in, 3, "pose position")
        R = real_array(R_in, "pose rotation", "a 3x3 matrix")
        if R.shape != (3, 3):
            raise InputError("pose rotation", R_in, f"must have shape (3, 3), got {R.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
        raise InputError("pose", pose, "must be finite")
    _check_rotation(R, "pose rotation")
    return p, R


def as_rotations(rotations: object, n: int) -> np.ndarray:
    """``n`` rotation matrices (n, 3, 3), as :func:`as_pose` checks one.

    Raises:
        InputError: Wrong shape, non-finite values, or a matrix that is not a rotation
            (the first such row is named).
    """
    R = real_array(rotations, "rotations", "an (N, 3, 3) array")
    if R.shape != (n, 3, 3):
        raise InputError("rotations", rotations, f"must have shape ({n}, 3, 3), got {R.shape}")
    if not np.all(np.isfinite(R)):
        raise InputError("rotations", rotations, "must be finite")
    if R.size:
        err = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
        bad = (err > ROTATION_TOLERANCE) | (np.linalg.det(R) < 0)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise InputError(
                "rotations",
                R[row],
                "must be rotation matrices (orthonormal, det +1); row "
                f"{row} is not (max |R^T R - I| = {err[row]:.3g})",
            )
    return R


def check_times(t: np.ndarray, what: str = "times") -> np.ndarray:
    """The times of a trajectory (N,): finite, within ``+-MAX_TIME`` s, increasing by at
    least ``MIN_TIME_STEP`` s from row to row.

    Raises:
        InputError: Anything else (the first bad row is named).
    """
    if not np.all(np.abs(t) <= MAX_TIME):
        row = int(np.flatnonzero(~(np.abs(t) <= MAX_TIME))[0])
        raise InputError(
            what, float(t[row]), f"times[{row}]: each time must be finite, within +-{MAX_TIME:g} s"
        )
    steps = np.diff(t)
    if not np.all(steps >= MIN_TIME_STEP):
        row = int(np.flatnonzero(~(steps >= MIN_TIME_STEP))[0]) + 1
        raise InputError(
            what,
            float(t[row]),
            f"times[{row}]: the times must increase strictly, by at least "
            f"{MIN_TIME_STEP:g} s a row",
        )
    return t
