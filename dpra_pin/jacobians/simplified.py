"""The paper's simplified Jacobian ``J_s = A_s B_s J_c^-1`` (Eq. 29-30), which neglects
the offsets ``cp`` in the leg directions: ``iS_s3`` is the unit leg vector from ``B_i`` to
``P_i`` and projects the linear velocity of ``P_i`` (relative to Base-2 for legs 4-5);
no leg Jacobian is inverted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kinematics.geometry import constants
from ..params import Params
from ..validation import DEFAULT_THRESHOLD, legs_list, theta_list
from .central import central_inverse
from .geometry import JacobianGeometry, dot, sub
from .paper import iJc_first, iJc_second

__all__ = ["SimplifiedJacobian", "matrix_A_s", "matrix_B_s", "simplified_jacobian"]

# flat positions of the non-zeros of B_s (16x6) and A_s (6x16)
_BS_IDX = np.array(
    [6 * (3 * i + r) + c for i in range(3) for c in range(3) for r in range(3)]
    + [6 * (9 + 3 * k + r) + 3 + c for k in range(2) for c in range(2) for r in range(3)]
    + [6 * 15 + 5]
)
_AS_IDX = np.array([16 * i + 3 * i + j for i in range(5) for j in range(3)] + [16 * 5 + 15])


@dataclass(frozen=True, eq=False)
class SimplifiedJacobian:
    """The paper's simplified Jacobian ``J_s = A_s B_s J_c^-1`` (Eq. 29-30).

    Attributes:
        J_c: (6, 6) as in :class:`PaperJacobian`.
        A_s: (6, 16): the unit leg vectors ``iS_s3 = (P_i - B_i) / |P_i - B_i|`` (Eq. 29)
            and a 1 for theta6.
        B_s: (16, 6): linear velocities of P1..P3 for unit (theta1..theta3), linear
            velocities of P4, P5 relative to Base-2 for unit (theta4, theta5) (the 3x2
            ``iJ_sc``, Eq. 30), theta6.
        J: (6, 6) ``A_s B_s J_c^-1``: tool twist -> approximate ``da/dt``.
        directions: (5, 3) the unit vectors ``iS_s3``, world axes, from B_i to P_i.
    """

    J_c: np.ndarray
    A_s: np.ndarray
    B_s: np.ndarray
    J: np.ndarray
    directions: np.ndarray


def _directions(g: JacobianGeometry) -> list:
    """The unit leg vectors ``iS_s3`` from ``B_i`` to ``P_i`` (Eq. 29), world axes."""
    dirs = []
    for P, B in zip(g.P123 + g.P45, list(g.k.B123) + g.B45, strict=True):
        d = sub(P, B)
        f = 1.0 / math.sqrt(dot(d, d))
        dirs.append((d[0] * f, d[1] * f, d[2] * f))
    return dirs


def _matrix_A_s(dirs: list) -> np.ndarray:
    A_s = np.zeros(96)
    A_s[_AS_IDX] = [x for d in dirs for x in d] + [1.0]
    return A_s.reshape(6, 16)


def _matrix_B_s(g: JacobianGeometry) -> np.ndarray:
    vals = []
    for cols in iJc_first(g):
        for col in cols:
            vals.extend(col)
    for cols in iJc_second(g):  # linear parts only: the 3x2 iJ_sc
        for col in cols:
            vals.extend(col[:3])
    vals.append(1.0)
    B_s = np.zeros(96)
    B_s[_BS_IDX] = vals
    return B_s.reshape(16, 6)


def matrix_A_s(params: Params, theta: object) -> np.ndarray:
    """``A_s`` (6x16): step 5 of the simplified Jacobian (Eq. 29, 28').

    The unit leg vectors ``iS_s3 = (P_i - B_i) / |P_i - B_i|`` on the block diagonal and a
    1 for theta6; no leg Jacobian is inverted.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return _matrix_A_s(_directions(JacobianGeometry(k, theta_list(theta), None)))


def matrix_B_s(params: Params, theta: object) -> np.ndarray:
    """``B_s`` (16x6): step 6 of the simplified Jacobian (Eq. 30).

    Linear velocities of P1..P3 for unit theta1..theta3, linear velocities of P4, P5
    relative to Base-2 for unit theta4, theta5 (the 3x2 ``iJ_sc``), and theta6.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return _matrix_B_s(JacobianGeometry(k, theta_list(theta), None))


def simplified_jacobian(
    params: Params, theta: object, legs: object = None, *, threshold: float = DEFAULT_THRESHOLD
) -> SimplifiedJacobian:
    """The simplified Jacobian of Eq. 29-30, which neglects the offsets ``cp``.

    ``iS_s3`` projects the linear velocity of ``P_i`` (relative to Base-2 for legs 4-5)
    on the unit leg vector from ``B_i`` to ``P_i``; no leg Jacobian is inverted. ``legs``
    is accepted for symmetry with :func:`paper_jacobian` and validated when given, but
    only the central joints are used (the anchor points follow from them). Composed of
    :func:`central_jacobian_inverse`, :func:`matrix_A_s`, :func:`matrix_B_s` (sharing one
    evaluation of the geometry) and the product ``(A_s B_s) J_c^-1``.

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: ``J_c`` is singular or too ill-conditioned.
    """
    k = constants(params)
    t = theta_list(theta)
    if legs is not None:
        legs_list(legs)
    _, cols, rows = central_inverse(k, t, threshold)
    g = JacobianGeometry(k, t, None)
    dirs = _directions(g)
    A_s = _matrix_A_s(dirs)
    B_s = _matrix_B_s(g)
    J_c_inv = np.array(rows)
    J = (A_s @ B_s) @ J_c_inv
    return SimplifiedJacobian(np.array(cols).T, A_s, B_s, J, np.array(dirs))
