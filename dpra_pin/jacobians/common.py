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

from ..errors import InputError

__all__ = [
    "condition_1",
    "condition_2",
    "to_motor_order",
]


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
