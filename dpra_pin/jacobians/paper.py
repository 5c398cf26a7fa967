"""The paper's full Jacobian ``J = A B J_c^-1`` built from motor vectors (Eq. 19-28):
steps 5-7 of Table 1.

* ``iJ_c`` (the blocks of ``B``): legs 1-3, the 3x3 map from (theta1, theta2, theta3)
  rates to the linear velocity of the Platform-1 point ``P_i`` (Eq. 24a); legs 4-5, the
  6x2 map from (theta4, theta5) rates to the twist of Platform-2 relative to Base-2 at
  ``P_i`` (Eq. 24b; relative, because legs 4-5 run between Base-2 and Platform-2).
* ``iJ_i``: legs 1-3, the 3x3 map from the leg joint rates ``(u1, u2, L)`` to the
  velocity of the leg tip; legs 4-5, the 6x6 map from six leg joint rates to the twist
  of Platform-2 relative to Base-2 at ``P_i`` (Eq. 23). The leg 4-5 chain from Base-2
  to Platform-2 is: spherical joint at ``B_i`` modelled as three orthogonal revolutes
  through its centre (axes ``x'``, ``y'`` of the leg frame and the leg axis ``n``),
  the prismatic joint, then the offset universal joint (``u2`` then ``u1``). The columns
  are ordered ``(s_x, s_y, L, s_n, u2, u1)`` so that the prismatic joint is the third,
  as the paper's ``theta_i3``. ``L``, ``u1``, ``u2`` rates have the URDF signs (the
  joints of ``q``); the three sphere rates are internal.
* ``iS_3`` = the prismatic row of ``iJ_i^-1`` (Eq. 26), ``A`` (6x22) and ``B`` (22x6)
  (Eq. 27), ``J = A B J_c^-1`` (Eq. 28).

Cross-checks used by the tests: ``iS_3`` of legs 1-3 equals the unit vector of the
prismatic axis, and ``iS_3`` of legs 4-5 is the unit force along the prismatic axis
through the spherical centre ``B_i`` (the screw reciprocal to the five passive joints).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..kinematics.geometry import constants
from ..kinematics.linalg import inverse3
from ..kinematics.xp import SCALAR
from ..params import Params
from ..validation import DEFAULT_THRESHOLD, legs_list, require_conditioned, theta_list
from .central import central_inverse
from .common import condition_1
from .geometry import JacobianGeometry, cross, sub

__all__ = [
    "LEG_NAMES",
    "PaperJacobian",
    "iJc_first",
    "iJc_second",
    "matrix_A",
    "matrix_B",
    "paper_jacobian",
]


# flat positions of the non-zeros of B (22x6) and A (6x22), in the order filled below
_B_IDX = np.array(
    [6 * (3 * i + r) + c for i in range(3) for c in range(3) for r in range(3)]
    + [6 * (9 + 6 * k + r) + 3 + c for k in range(2) for c in range(2) for r in range(6)]
    + [6 * 21 + 5]
)
_A_IDX = np.array(
    [22 * i + 3 * i + j for i in range(3) for j in range(3)]
    + [22 * (3 + k) + 9 + 6 * k + j for k in range(2) for j in range(6)]
    + [22 * 5 + 21]
)
#: Names of the inverted matrices in a :class:`~dpra_pin.errors.SingularityError`.
LEG_NAMES = ("J_c", "1J_1", "2J_2", "3J_3", "4J_4", "5J_5")


@dataclass(frozen=True, eq=False)
class PaperJacobian:
    """The paper's Jacobian and its pieces (Eq. 19-28); twists linear first, world axes.

    Attributes:
        J_c: (6, 6) tool twist ``(v_O6, w)`` for unit rates of theta1..theta6 (Eq. 21).
        J_c_inv: (6, 6) its inverse.
        B: (22, 6) Eq. 27: rows 0-8 the linear velocities of P1, P2, P3 for unit
            (theta1, theta2, theta3) (the ``iJ_c`` 3x3 blocks); rows 9-14 and 15-20 the
            twists of Platform-2 relative to Base-2 at P4, P5 for unit (theta4, theta5)
            (the ``iJ_c`` 6x2 blocks); row 21 theta6.
        A: (6, 22) Eq. 27: the rows ``iS_3`` (3 entries for legs 1-3, 6 for legs 4-5)
            and a 1 for theta6.
        J: (6, 6) ``A B J_c^-1``: tool twist -> ``da/dt`` (Eq. 28).
        leg_jacobians: ``iJ_i``: three (3, 3) then two (6, 6) arrays (Eq. 23); the
            columns of legs 4-5 are ``(s_x, s_y, L, s_n, u2, u1)``.
        leg_jacobians_inv: Their inverses (Eq. 25); ``iS_3`` is row 2 of each.
    """

    J_c: np.ndarray
    J_c_inv: np.ndarray
    B: np.ndarray
    A: np.ndarray
    J: np.ndarray
    leg_jacobians: tuple[np.ndarray, ...]
    leg_jacobians_inv: tuple[np.ndarray, ...]

    @property
    def iJ_c(self) -> tuple[np.ndarray, ...]:
        """The blocks of ``B``: three (3, 3) then two (6, 2) (Eq. 24)."""
        B = self.B
        return (B[0:3, 0:3], B[3:6, 0:3], B[6:9, 0:3], B[9:15, 3:5], B[15:21, 3:5])

    @property
    def S3(self) -> tuple[np.ndarray, ...]:
        """The rows ``iS_3``, i = 1..5 ((3,) for legs 1-3, (6,) for legs 4-5)."""
        return tuple(inv[2] for inv in self.leg_jacobians_inv)

    @cached_property
    def AB(self) -> np.ndarray:
        """(6, 6) ``A B``: rates of theta1..theta6 -> ``da/dt``."""
        return self.A @ self.B

    @property
    def mechanism_1(self) -> np.ndarray:
        """(3, 3) rates of (theta1, theta2, theta3) -> rates of (L1, L2, L3)."""
        return self.AB[:3, :3]

    @property
    def mechanism_2(self) -> np.ndarray:
        """(2, 2) rates of (theta4, theta5) -> rates of (L4, L5)."""
        return self.AB[3:5, 3:5]


def iJc_first(g: JacobianGeometry) -> list:
    """``iJ_c``, i = 1..3, as column triples: linear velocity of P_i (Eq. 24a)."""
    out = []
    for P in g.P123:
        out.append(((0.0, -P[2], P[1]), cross(g.a2, sub(P, g.A1)), g.a3))
    return out


def iJc_second(g: JacobianGeometry) -> list:
    """``iJ_c``, i = 4, 5, as (v, w) column pairs: twist of Platform-2 relative to Base-2
    at P_i for unit theta4, theta5 (Eq. 24b)."""
    out = []
    for P in g.P45:
        out.append(
            (
                (*cross(g.a2, sub(P, g.O4)), *g.a2),
                (*cross(g.a5, sub(P, g.O5)), *g.a5),
            )
        )
    return out


def leg_columns_first(g: JacobianGeometry) -> list:
    """``iJ_i``, i = 1..3: velocity of the leg tip for unit (u1, u2, L) (Eq. 23a)."""
    out = []
    for B, A, ey, n, tip in zip(g.k.B123, g.A123, g.ey123, g.n123, g.tip123, strict=True):
        r = sub(tip, B)
        out.append(((0.0, -r[2], r[1]), cross(ey, sub(tip, A)), n))
    return out


def leg_columns_second(g: JacobianGeometry) -> list:
    """``iJ_i``, i = 4, 5 (6x6, Eq. 23b): twist of Platform-2 relative to Base-2 at P_i
    for unit rates of (s_x, s_y, L, s_n, u2, u1).

    The sphere at the tip (centre B_i) is three revolutes about ``x'``, ``y'``, ``n``;
    ``L``, ``u2``, ``u1`` have the URDF signs: a longer leg pushes P_i away from B_i, and
    a positive ``u1`` / ``u2`` rate (leg relative to platform) turns the platform by the
    opposite rate relative to the leg.
    """
    out = []
    for P, A, ex, ey, n, tip in zip(g.P45, g.A45, g.ex45, g.ey45, g.n45, g.tip45, strict=True):
        d = sub(P, tip)
        m = cross(ey, sub(P, A))
        a5 = g.a5
        out.append(
            (
                (*cross(ex, d), *ex),
                (*cross(ey, d), *ey),
                (-n[0], -n[1], -n[2], 0.0, 0.0, 0.0),
                (*cross(n, d), *n),
                (-m[0], -m[1], -m[2], -ey[0], -ey[1], -ey[2]),
                (0.0, 0.0, 0.0, -a5[0], -a5[1], -a5[2]),
            )
        )
    return out


def _matrix_A(g: JacobianGeometry, threshold: float) -> tuple:
    """``A`` (6x22) with the leg Jacobians ``iJ_i`` and their inverses (Eq. 23, 25, 26)."""
    # legs 1-3: 3x3 leg Jacobians, inverted in closed form (adjugate); iS_3 = third row
    legs1 = leg_columns_first(g)
    inv1 = []
    for i, (c0, c1, c2) in enumerate(legs1):
        m = inverse3(SCALAR, (c0[0], c1[0], c2[0], c0[1], c1[1], c2[1], c0[2], c1[2], c2[2]))
        rows = (m[0:3], m[3:6], m[6:9])
        require_conditioned(LEG_NAMES[1 + i], condition_1((c0, c1, c2), rows), threshold)
        inv1.append(rows)
    # legs 4-5: 6x6 leg Jacobians, one batched inversion
    flat = []
    for cols in leg_columns_second(g):
        for col in cols:
            flat.extend(col)
    stack = np.array(flat).reshape(2, 6, 6).transpose(0, 2, 1)
    try:
        inv = np.linalg.inv(stack)
    except np.linalg.LinAlgError:
        inv = np.full((2, 6, 6), np.nan)
    for i in range(2):
        c = condition_1(stack[i].T.tolist(), inv[i].tolist())
        require_conditioned(LEG_NAMES[4 + i], c, threshold)
    A = np.zeros(132)
    A[_A_IDX[:9]] = [*inv1[0][2], *inv1[1][2], *inv1[2][2]]
    A[_A_IDX[9:21]] = inv[:, 2].ravel()
    A[131] = 1.0
    l1 = np.array(legs1).transpose(0, 2, 1)
    l1_inv = np.array(inv1)
    legs_J = (l1[0], l1[1], l1[2], stack[0], stack[1])
    legs_inv = (l1_inv[0], l1_inv[1], l1_inv[2], inv[0], inv[1])
    return A.reshape(6, 22), legs_J, legs_inv


def _matrix_B(g: JacobianGeometry) -> np.ndarray:
    """``B`` (22x6): the ``iJ_c`` blocks (Eq. 24, 27)."""
    vals = []
    for cols in iJc_first(g):
        for col in cols:
            vals.extend(col)
    for cols in iJc_second(g):
        for col in cols:
            vals.extend(col)
    vals.append(1.0)
    B = np.zeros(132)
    B[_B_IDX] = vals
    return B.reshape(22, 6)


def matrix_A(
    params: Params, theta: object, legs: object, *, threshold: float = DEFAULT_THRESHOLD
) -> np.ndarray:
    """``A`` (6x22) of Eq. 27: step 5 of Table 1.

    Builds the leg Jacobians ``iJ_i`` (Eq. 23: three 3x3, two 6x6), inverts them (the
    3x3 ones by their adjugate, the 6x6 ones by one batched ``numpy.linalg.inv``) and
    places their prismatic rows ``iS_3`` (Eq. 25-26) on the block diagonal, with a 1 for
    theta6.

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6, shape (6,).
        legs: Leg joints ``(u1, u2, L)`` per leg, shape (5, 3) (a closed configuration
            with ``theta``; not checked).
        threshold: Largest accepted 1-norm condition number of each leg Jacobian.

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: A leg Jacobian is singular or too ill-conditioned.
    """
    k = constants(params)
    g = JacobianGeometry(k, theta_list(theta), legs_list(legs))
    return _matrix_A(g, threshold)[0]


def matrix_B(params: Params, theta: object) -> np.ndarray:
    """``B`` (22x6) of Eq. 27: step 6 of Table 1.

    Rows 0-8: the 3x3 ``iJ_c`` of legs 1-3 (linear velocity of ``P_i`` for unit
    theta1..theta3, Eq. 24a); rows 9-20: the 6x2 ``iJ_c`` of legs 4-5 (twist of Platform-2
    relative to Base-2 at ``P_i`` for unit theta4, theta5, Eq. 24b); row 21: theta6.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return _matrix_B(JacobianGeometry(k, theta_list(theta), None))


def paper_jacobian(
    params: Params, theta: object, legs: object, *, threshold: float = DEFAULT_THRESHOLD
) -> PaperJacobian:
    """The paper's full Jacobian ``J = A B J_c^-1`` built from motor vectors (Eq. 19-28).

    The steps of Table 1: ``J_c`` and ``J_c^-1`` (:func:`central_jacobian_inverse`,
    closed form), ``A`` (:func:`matrix_A`: the leg Jacobians, the 3x3 ones inverted by
    their adjugate, the two 6x6 ones by one batched ``numpy.linalg.inv``), ``B``
    (:func:`matrix_B`), and the product ``(A B) J_c^-1``. The pieces share one evaluation
    of the geometry; nothing else is inverted. For the control loop
    :func:`velocity_jacobian` gives the same ``J`` without the intermediate matrices.

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6 (rad, rad, m, rad, rad, rad), shape (6,).
        legs: Leg joints ``(u1, u2, L)`` per leg, shape (5, 3). Together with ``theta``
            this must be a closed configuration (e.g. from the direct kinematics); that
            is not checked, for speed.
        threshold: Largest accepted 1-norm condition number of ``J_c`` and of each leg
            Jacobian (the matrices inverted here).

    Returns:
        The :class:`PaperJacobian`.

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: ``J_c`` or a leg Jacobian is singular or too ill-conditioned.
    """
    k = constants(params)
    t = theta_list(theta)
    g = JacobianGeometry(k, t, legs_list(legs))
    _, cols, rows = central_inverse(k, t, threshold)  # step 4
    A, legs_J, legs_inv = _matrix_A(g, threshold)  # step 5
    B = _matrix_B(g)  # step 6
    J_c_inv = np.array(rows)
    J = (A @ B) @ J_c_inv  # step 7
    return PaperJacobian(np.array(cols).T, J_c_inv, B, A, J, legs_J, legs_inv)
