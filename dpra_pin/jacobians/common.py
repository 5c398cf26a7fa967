"""What every Jacobian of :mod:`dpra_pin.jacobians` shares: the twist order, the input
checks, and the condition numbers that decide when a matrix counts as singular.

Two condition numbers, each computed in one place:

* :func:`condition_1`, the 1-norm one, ``||M||_1 ||M^-1||_1``, from a matrix and the
  inverse that is computed anyway; it guards every inversion of the paper's method
  (``J_c`` and the leg Jacobians) against the ``threshold`` of the public functions,
  at the price of a few additions.
* :func:`condition_2`, the 2-norm one (singular values), for the reported
  :class:`~dpra_pin.jacobians.conditioning.ConditionNumbers` and Pinocchio's matrices.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, SingularityError
from ..validation import MAX_ANGLE, check_real, real_array

__all__ = [
    "DEFAULT_THRESHOLD",
    "as_legs",
    "as_theta",
    "check_threshold",
    "condition_1",
    "condition_2",
    "legs_list",
    "require_conditioned",
    "theta_list",
    "to_motor_order",
]

#: Largest condition number accepted before a matrix counts as singular.
DEFAULT_THRESHOLD = 1e8

_SWAP = np.r_[3:6, 0:3]
_isfinite = math.isfinite


def to_motor_order(x: np.ndarray) -> np.ndarray:
    """Reorder a twist ``(v, w)`` (or the rows of a 6xN matrix) to the paper's ``[w; v]``.

    The permutation is its own inverse, so it also converts back.
    """
    x = np.asarray(x)
    if x.shape[0] != 6:
        raise InputError("twist", x, f"expected 6 rows, got shape {x.shape}")
    return x[_SWAP]


def as_theta(theta: object) -> np.ndarray:
    """The central joints ``theta1..theta6`` as a float array (6,).

    Raises:
        InputError: Not 6 finite numbers.
    """
    if type(theta) is not np.ndarray or theta.dtype != np.float64:
        theta = real_array(theta, "theta", "6 numbers (theta1..theta6)")
    if theta.shape != (6,):
        raise InputError("theta", theta, f"expected shape (6,), got {theta.shape}")
    if not np.all(np.abs(theta) <= MAX_ANGLE):
        raise InputError("theta", theta, f"must be finite, each within +-{MAX_ANGLE:g} (rad, m)")
    return theta


def as_legs(legs: object) -> np.ndarray:
    """The leg joints ``(u1, u2, L)`` per leg as a float array (5, 3).

    Raises:
        InputError: Not a (5, 3) array of finite numbers.
    """
    if type(legs) is not np.ndarray or legs.dtype != np.float64:
        legs = real_array(legs, "legs", "a (5, 3) array of (u1, u2, L)")
    if legs.shape != (5, 3):
        raise InputError("legs", legs, f"expected shape (5, 3) of (u1, u2, L), got {legs.shape}")
    if not np.all(np.abs(legs) <= MAX_ANGLE):
        raise InputError("legs", legs, f"must be finite, each within +-{MAX_ANGLE:g} (rad, m)")
    return legs


def theta_list(theta: object) -> list:
    """:func:`as_theta` as a list of floats (fast for a float array, the usual input)."""
    if type(theta) is np.ndarray and theta.dtype == np.float64 and theta.shape == (6,):
        t = theta.tolist()
        if _isfinite(t[0] + t[1] + t[2] + t[3] + t[4] + t[5]) and (
            -MAX_ANGLE <= min(t) and max(t) <= MAX_ANGLE
        ):
            return t
    return as_theta(theta).tolist()


def legs_list(legs: object) -> list:
    """:func:`as_legs` as a list of five ``[u1, u2, L]``."""
    if type(legs) is np.ndarray and legs.dtype == np.float64 and legs.shape == (5, 3):
        lg = legs.tolist()
        if _isfinite(sum(lg[0]) + sum(lg[1]) + sum(lg[2]) + sum(lg[3]) + sum(lg[4])) and all(
            -MAX_ANGLE <= min(r) and max(r) <= MAX_ANGLE for r in lg
        ):
            return lg
    return as_legs(legs).tolist()


def condition_1(columns, inverse_rows) -> float:
    """``||M||_1 ||M^-1||_1`` from the columns of ``M`` and the rows of ``M^-1``; ``inf``
    if not finite.

    The 1-norm of a matrix is its largest column sum of absolute values. Written out for
    6x6 (the largest matrices here, and ``J_c`` is checked in every control cycle);
    smaller matrices are padded with zeros, which changes neither norm.

    Args:
        columns: The ``n <= 6`` columns of ``M``, each ``n`` numbers.
        inverse_rows: The ``n`` rows of ``M^-1``.
    """
    if len(columns) < 6:
        pad = (0.0,) * (6 - len(columns))
        columns = [(*c, *pad) for c in columns]
        inverse_rows = [(*r, *pad) for r in inverse_rows] + [(0.0,) * 6] * len(pad)
    norm = 0.0
    for a, b, c, d, e, f in columns:
        s = abs(a) + abs(b) + abs(c) + abs(d) + abs(e) + abs(f)
        if s > norm:
            norm = s
    r0, r1, r2, r3, r4, r5 = inverse_rows
    norm_inv = 0.0
    for j in range(6):
        s = abs(r0[j]) + abs(r1[j]) + abs(r2[j]) + abs(r3[j]) + abs(r4[j]) + abs(r5[j])
        if s > norm_inv:
            norm_inv = s
    c = norm * norm_inv
    return c if _isfinite(c) else math.inf


def condition_2(M: np.ndarray) -> float:
    """2-norm condition number (ratio of the extreme singular values), ``inf`` for a
    singular or non-finite matrix."""
    if not np.all(np.isfinite(M)):
        return math.inf
    s = np.linalg.svd(M, compute_uv=False)
    return math.inf if s[-1] <= 0.0 else float(s[0] / s[-1])


def check_threshold(threshold: object) -> float:
    """A condition-number threshold: a real number >= 1 (``inf``: nothing is singular
    but an exactly singular matrix).

    Raises:
        InputError: Anything else (an :class:`InputTypeError` for a non-number).
    """
    if isinstance(threshold, float) and threshold == math.inf:
        return threshold
    return check_real(threshold, "threshold", 1.0)


def require_conditioned(name: str, condition: float, threshold: float) -> None:
    """Raise :class:`SingularityError` for ``name`` unless ``condition <= threshold``
    (NaN counts as singular); a ``threshold`` that is not a number >= 1 is an
    :class:`InputError` instead (checked only then, so the guard costs one comparison)."""
    try:
        ok = condition <= threshold
    except TypeError:
        ok = False
    if not ok:
        threshold = check_threshold(threshold)
        c = condition if _isfinite(condition) else math.inf
        raise SingularityError(name, c, threshold)
