"""Jacobians of the DPRA: the paper's motor-vector Jacobian, its simplified form, and
Pinocchio's closed-loop Jacobian, with singularity measures.

Conventions (geometry.md, "Velocities"):

* A **twist** is ``(v, w)``, linear first: ``v`` the velocity of a named point, ``w``
  the angular velocity, both in **world axes** ({0}). For the tool this is Pinocchio's
  ``LOCAL_WORLD_ALIGNED`` Jacobian of the ``tool`` frame (point O6).
* The paper writes motor vectors angular first, ``M = [Omega; V]`` (Eq. 19). Every
  matrix here is linear first; :func:`to_motor_order` converts a twist or a matrix
  with twist rows to the paper's order. Apart from that ordering, ``J_c``, ``iJ_c`` and
  ``iJ_i`` are exactly the paper's motor-vector matrices.
* ``J`` (the paper's Jacobian, Eq. 27-28) maps the tool twist to ``da/dt`` with
  ``a = (L1, L2, L3, L4, L5, theta6)``; Pinocchio's ``J_closed`` maps ``da/dt`` to the
  tool twist, so ``J = J_closed^-1``.

The paper's construction (section 4), built piece by piece in :func:`paper_jacobian`:

* ``J_c`` (6x6): tool twist for unit rates of the central joints theta1..theta6 (Eq. 21).
* ``iJ_c``: legs 1-3, the 3x3 map from (theta1, theta2, theta3) rates to the linear
  velocity of the Platform-1 point ``P_i`` (Eq. 24a); legs 4-5, the 6x2 map from
  (theta4, theta5) rates to the twist of Platform-2 relative to Base-2 at ``P_i``
  (Eq. 24b; relative, because legs 4-5 run between Base-2 and Platform-2).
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

The verification of these Jacobians against Pinocchio and finite differences is in
:mod:`dpra_pin.checks`. Cross-checks used by the tests: ``iS_3`` of legs 1-3 equals the
unit vector of the prismatic axis, and ``iS_3`` of legs 4-5 is the unit force along the
prismatic axis through the spherical centre ``B_i`` (the screw reciprocal to the five
passive joints).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin

from ..closed_loop import constraint_jacobian
from ..errors import InputError, SingularityError
from ..kinematics import direct_kinematics
from ..kinematics.geometry import KinematicConstants, constants
from ..model import DpraModel
from ..params import Params

__all__ = [
    "DEFAULT_THRESHOLD",
    "ClosedLoopJacobians",
    "ConditionNumbers",
    "PaperJacobian",
    "SimplifiedJacobian",
    "central_jacobian",
    "central_jacobian_inverse",
    "closed_loop_jacobians",
    "condition_numbers",
    "configuration_from_actuators",
    "matrix_A",
    "matrix_A_s",
    "matrix_B",
    "matrix_B_s",
    "paper_jacobian",
    "simplified_jacobian",
    "to_motor_order",
    "velocity_jacobian",
]

#: Largest condition number accepted before a matrix counts as singular.
DEFAULT_THRESHOLD = 1e8

_EX = np.array([1.0, 0.0, 0.0])
_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0
_EYE3 = np.eye(3)
_SWAP = np.r_[3:6, 0:3]
_sin, _cos, _isfinite = math.sin, math.cos, math.isfinite


def to_motor_order(x: np.ndarray) -> np.ndarray:
    """Reorder a twist ``(v, w)`` (or the rows of a 6xN matrix) to the paper's ``[w; v]``.

    The permutation is its own inverse, so it also converts back.
    """
    x = np.asarray(x)
    if x.shape[0] != 6:
        raise InputError("twist", x, f"expected 6 rows, got shape {x.shape}")
    return x[_SWAP]


# ------------------------------------------------------------------------------------
# input checks
# ------------------------------------------------------------------------------------


def _theta(theta: object) -> np.ndarray:
    if type(theta) is not np.ndarray or theta.dtype != np.float64:
        try:
            theta = np.asarray(theta, dtype=float)
        except (TypeError, ValueError):
            raise InputError("theta", theta, "expected 6 numbers (theta1..theta6)") from None
    if theta.shape != (6,):
        raise InputError("theta", theta, f"expected shape (6,), got {theta.shape}")
    if not _isfinite(float(theta.sum())):
        raise InputError("theta", theta, "must be finite")
    return theta


def _legs(legs: object) -> np.ndarray:
    if type(legs) is not np.ndarray or legs.dtype != np.float64:
        try:
            legs = np.asarray(legs, dtype=float)
        except (TypeError, ValueError):
            raise InputError("legs", legs, "expected a (5, 3) array of (u1, u2, L)") from None
    if legs.shape != (5, 3):
        raise InputError("legs", legs, f"expected shape (5, 3) of (u1, u2, L), got {legs.shape}")
    if not _isfinite(float(legs.sum())):
        raise InputError("legs", legs, "must be finite")
    return legs


def _cond1(M: np.ndarray, Minv: np.ndarray) -> np.ndarray:
    """1-norm condition numbers of (stacked) matrices from their inverses."""
    return np.abs(M).sum(axis=-2).max(axis=-1) * np.abs(Minv).sum(axis=-2).max(axis=-1)


def _raise_if_bad(names: Sequence[str], conds: np.ndarray, threshold: float) -> None:
    for name, c in zip(names, conds.tolist(), strict=True):
        if not c <= threshold:  # also catches NaN
            raise SingularityError(name, c if math.isfinite(c) else math.inf, threshold)


def _cond2(M: np.ndarray) -> float:
    """2-norm condition number, ``inf`` for a singular or non-finite matrix."""
    if not np.all(np.isfinite(M)):
        return math.inf
    s = np.linalg.svd(M, compute_uv=False)
    return math.inf if s[-1] <= 0.0 else float(s[0] / s[-1])


# ------------------------------------------------------------------------------------
# geometry of one configuration (plain floats: this is the per-cycle hot path)
# ------------------------------------------------------------------------------------


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _comb(o, x, y, z, p):
    """``o + p_x x + p_y y + p_z z``: a point given in a frame with axes x, y, z."""
    return (
        o[0] + p[0] * x[0] + p[1] * y[0] + p[2] * z[0],
        o[1] + p[0] * x[1] + p[1] * y[1] + p[2] * z[1],
        o[2] + p[0] * x[2] + p[1] * y[2] + p[2] * z[2],
    )


class _Geometry:
    """Points and axes (world, plain float triples) of the central axis and the legs.

    Central axis (geometry.md): ``R1 = Rx(t1)``, ``R3 = R1 Ry(t2)``,
    ``R4 = R3 Ry(t4) = Rx(t1) Ry(t2 + t4)``, ``R5 = R4 Rx(t5)``; joint axes
    ``a1 = x0`` through O0, ``a2 = y1`` through ``A1 = cp z1``, ``a3 = z3`` (prismatic),
    ``a4 = y3`` through O4, ``a5 = x4`` through O5, ``a6 = z5`` through O5 and O6.
    Legs 1-3: ``B_i -> u1 (x0) -> cp Rx(u1) ez -> u2 (Rx(u1) ey, through A_i) -> L n``
    with ``n = Rx(u1) Ry(u2) ez``. Legs 4-5 (from ``P_i`` on Platform-2):
    ``u1 (x5) -> -cp Rx(u1) ez -> u2 (through A_i) -> L n`` with
    ``n = -R5 Rx(u1) Ry(u2) ez``, towards ``B_i`` on Base-2.
    """

    __slots__ = (
        "A1",
        "A45",
        "A123",
        "B45",
        "O4",
        "O5",
        "O6",
        "P45",
        "P123",
        "a2",
        "a3",
        "a5",
        "a6",
        "ex45",
        "ey45",
        "ey123",
        "k",
        "n45",
        "n123",
        "tip45",
        "tip123",
    )

    def __init__(self, k: KinematicConstants, theta: list, legs: list | None) -> None:
        t1, t2, t3, t4, t5, _ = theta
        cp = k.cp
        c1, s1, c2, s2 = _cos(t1), _sin(t1), _cos(t2), _sin(t2)
        cb, sb, c5, s5 = _cos(t2 + t4), _sin(t2 + t4), _cos(t5), _sin(t5)
        y1 = (0.0, c1, s1)  # = y3 = y4: the theta2 and theta4 axes are parallel
        z1 = (0.0, -s1, c1)
        x3 = (c2, s1 * s2, -c1 * s2)
        z3 = (s2, -s1 * c2, c1 * c2)
        x4 = (cb, s1 * sb, -c1 * sb)
        z4 = (sb, -s1 * cb, c1 * cb)
        y5 = (c5 * y1[0] + s5 * z4[0], c5 * y1[1] + s5 * z4[1], c5 * y1[2] + s5 * z4[2])
        z5 = (-s5 * y1[0] + c5 * z4[0], -s5 * y1[1] + c5 * z4[1], -s5 * y1[2] + c5 * z4[2])
        self.k = k
        self.A1 = A1 = (0.0, cp * z1[1], cp * z1[2])
        O3 = (A1[0] + t3 * z3[0], A1[1] + t3 * z3[1], A1[2] + t3 * z3[2])
        h, l2 = k.h2, k.h2 + k.l2
        O2 = (O3[0] + h * z3[0], O3[1] + h * z3[1], O3[2] + h * z3[2])
        self.O4 = O4 = (O3[0] + l2 * z3[0], O3[1] + l2 * z3[1], O3[2] + l2 * z3[2])
        self.O5 = O5 = (O4[0] + cp * z4[0], O4[1] + cp * z4[1], O4[2] + cp * z4[2])
        d6 = k.d6
        # R6 ez = R5 Rz(t6) ez = R5 ez: O6 does not depend on theta6
        self.O6 = (O5[0] + d6 * z5[0], O5[1] + d6 * z5[1], O5[2] + d6 * z5[2])
        self.a2, self.a3, self.a5, self.a6 = y1, z3, x4, z5
        self.P123 = [_comb(O3, x3, y1, z3, p) for p in k.p123]
        self.B45 = [_comb(O2, x3, y1, z3, b) for b in k.b45]
        self.P45 = [_comb(O5, x4, y5, z5, p) for p in k.p45]
        if legs is None:
            return
        self.ey123, self.n123, self.A123, self.tip123 = [], [], [], []
        for (u1, u2, L), B in zip(legs[:3], k.B123, strict=True):
            cu1, su1, cu2, su2 = _cos(u1), _sin(u1), _cos(u2), _sin(u2)
            n = (su2, -su1 * cu2, cu1 * cu2)
            A = (B[0], B[1] - cp * su1, B[2] + cp * cu1)
            self.ey123.append((0.0, cu1, su1))
            self.n123.append(n)
            self.A123.append(A)
            self.tip123.append((A[0] + L * n[0], A[1] + L * n[1], A[2] + L * n[2]))
        self.ex45, self.ey45, self.n45, self.A45, self.tip45 = [], [], [], [], []
        for (u1, u2, L), P in zip(legs[3:], self.P45, strict=True):
            cu1, su1, cu2, su2 = _cos(u1), _sin(u1), _cos(u2), _sin(u2)
            # R5 Rx(u1) ey, R5 Rx(u1) ez, R5 Rx(u1) Ry(u2) ex, -R5 Rx(u1) Ry(u2) ez
            ey = (cu1 * y5[0] + su1 * z5[0], cu1 * y5[1] + su1 * z5[1], cu1 * y5[2] + su1 * z5[2])
            ez = (cu1 * z5[0] - su1 * y5[0], cu1 * z5[1] - su1 * y5[1], cu1 * z5[2] - su1 * y5[2])
            ex = (cu2 * x4[0] - su2 * ez[0], cu2 * x4[1] - su2 * ez[1], cu2 * x4[2] - su2 * ez[2])
            n = (-su2 * x4[0] - cu2 * ez[0], -su2 * x4[1] - cu2 * ez[1], -su2 * x4[2] - cu2 * ez[2])
            A = (P[0] - cp * ez[0], P[1] - cp * ez[1], P[2] - cp * ez[2])
            self.ex45.append(ex)
            self.ey45.append(ey)
            self.n45.append(n)
            self.A45.append(A)
            self.tip45.append((A[0] + L * n[0], A[1] + L * n[1], A[2] + L * n[2]))


def _iJc_first(g: _Geometry) -> list:
    """``iJ_c``, i = 1..3, as column triples: linear velocity of P_i (Eq. 24a)."""
    out = []
    for P in g.P123:
        out.append(((0.0, -P[2], P[1]), _cross(g.a2, _sub(P, g.A1)), g.a3))
    return out


def _iJc_second(g: _Geometry) -> list:
    """``iJ_c``, i = 4, 5, as (v, w) column pairs: twist of Platform-2 relative to Base-2
    at P_i for unit theta4, theta5 (Eq. 24b)."""
    out = []
    for P in g.P45:
        out.append(
            (
                (*_cross(g.a2, _sub(P, g.O4)), *g.a2),
                (*_cross(g.a5, _sub(P, g.O5)), *g.a5),
            )
        )
    return out


def _inv3(c0, c1, c2):
    """Rows of the inverse of the 3x3 matrix with columns c0, c1, c2, and its det."""
    r0, r1, r2 = _cross(c1, c2), _cross(c2, c0), _cross(c0, c1)
    det = _dot(c0, r0)
    if det == 0.0:
        return None, 0.0
    f = 1.0 / det
    return (
        (r0[0] * f, r0[1] * f, r0[2] * f),
        (r1[0] * f, r1[1] * f, r1[2] * f),
        (r2[0] * f, r2[1] * f, r2[2] * f),
    ), det


def _cond1_3(cols, rows) -> float:
    """1-norm condition number of a 3x3 matrix given by columns and its inverse by rows."""
    a, b, c = cols
    x, y, z = rows
    n = max(
        abs(a[0]) + abs(a[1]) + abs(a[2]),
        abs(b[0]) + abs(b[1]) + abs(b[2]),
        abs(c[0]) + abs(c[1]) + abs(c[2]),
    )
    m = max(
        abs(x[0]) + abs(y[0]) + abs(z[0]),
        abs(x[1]) + abs(y[1]) + abs(z[1]),
        abs(x[2]) + abs(y[2]) + abs(z[2]),
    )
    return n * m


def _leg_columns_first(g: _Geometry) -> list:
    """``iJ_i``, i = 1..3: velocity of the leg tip for unit (u1, u2, L) (Eq. 23a)."""
    out = []
    for B, A, ey, n, tip in zip(g.k.B123, g.A123, g.ey123, g.n123, g.tip123, strict=True):
        r = _sub(tip, B)
        out.append(((0.0, -r[2], r[1]), _cross(ey, _sub(tip, A)), n))
    return out


def _leg_columns_second(g: _Geometry) -> list:
    """``iJ_i``, i = 4, 5 (6x6, Eq. 23b): twist of Platform-2 relative to Base-2 at P_i
    for unit rates of (s_x, s_y, L, s_n, u2, u1).

    The sphere at the tip (centre B_i) is three revolutes about ``x'``, ``y'``, ``n``;
    ``L``, ``u2``, ``u1`` have the URDF signs: a longer leg pushes P_i away from B_i, and
    a positive ``u1`` / ``u2`` rate (leg relative to platform) turns the platform by the
    opposite rate relative to the leg.
    """
    out = []
    for P, A, ex, ey, n, tip in zip(g.P45, g.A45, g.ex45, g.ey45, g.n45, g.tip45, strict=True):
        d = _sub(P, tip)
        m = _cross(ey, _sub(P, A))
        a5 = g.a5
        out.append(
            (
                (*_cross(ex, d), *ex),
                (*_cross(ey, d), *ey),
                (-n[0], -n[1], -n[2], 0.0, 0.0, 0.0),
                (*_cross(n, d), *n),
                (-m[0], -m[1], -m[2], -ey[0], -ey[1], -ey[2]),
                (0.0, 0.0, 0.0, -a5[0], -a5[1], -a5[2]),
            )
        )
    return out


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
_BS_IDX = np.array(
    [6 * (3 * i + r) + c for i in range(3) for c in range(3) for r in range(3)]
    + [6 * (9 + 3 * k + r) + 3 + c for k in range(2) for c in range(2) for r in range(3)]
    + [6 * 15 + 5]
)
_AS_IDX = np.array([16 * i + 3 * i + j for i in range(5) for j in range(3)] + [16 * 5 + 15])
_LEG_NAMES = ("J_c", "1J_1", "2J_2", "3J_3", "4J_4", "5J_5")


# ------------------------------------------------------------------------------------
# the paper's full Jacobian
# ------------------------------------------------------------------------------------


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


def _theta_list(theta: object) -> list:
    if type(theta) is np.ndarray and theta.dtype == np.float64 and theta.shape == (6,):
        t = theta.tolist()
        if _isfinite(t[0] + t[1] + t[2] + t[3] + t[4] + t[5]):
            return t
    return _theta(theta).tolist()


def _legs_list(legs: object) -> list:
    if type(legs) is np.ndarray and legs.dtype == np.float64 and legs.shape == (5, 3):
        lg = legs.tolist()
        if _isfinite(sum(lg[0]) + sum(lg[1]) + sum(lg[2]) + sum(lg[3]) + sum(lg[4])):
            return lg
    return _legs(legs).tolist()


# ------------------------------------------------------------------------------------
# J_c and its inverse in closed form (step 4 of Table 1)
# ------------------------------------------------------------------------------------


def _central(k: KinematicConstants, t: list) -> tuple:
    """Scalars of the central axis in the frame {1} = Rx(t1) of the theta1 joint.

    In {1} the whole chain up to O5 lies in the x-z plane:
    ``O5' = (rho s2 + cp s_b, 0, cp + rho c2 + cp c_b)`` with ``rho = t3 + h2 + l2`` and
    ``b = t2 + t4``; the axes are ``x0``, ``y`` (theta2 and theta4), ``z3 = (s2, 0, c2)``,
    ``x4 = (c_b, 0, -s_b)`` (theta5) and ``z5 = (c5 s_b, -s5, c5 c_b)`` (theta6).
    """
    t1, t2, t3, t4, t5 = t[0], t[1], t[2], t[3], t[4]
    b = t2 + t4
    c2, s2, cb, sb = _cos(t2), _sin(t2), _cos(b), _sin(b)
    rho = t3 + k.rho0
    cp = k.cp
    return (
        _cos(t1),
        _sin(t1),
        c2,
        s2,
        cb,
        sb,
        _cos(t5),
        _sin(t5),
        rho,
        rho * s2 + cp * sb,
        cp + rho * c2 + cp * cb,
    )


def _jc_inverse_rows(k: KinematicConstants, q: tuple) -> tuple | None:
    """The six rows of ``J_c^-1`` (functionals of the twist ``(v_O6, w)``), closed form.

    With primes for {1} components: ``v5 = v - d6 w x z5`` is the velocity of O5, on the
    theta5 and theta6 axes. In {1} the joint twists give

    * ``v5'_y = -O5'_z th1'`` (only theta1 moves O5 out of the x-z plane of {1}),
    * ``w'_x = th1' + c_b th5' + c5 s_b th6'``, ``w'_z = -s_b th5' + c5 c_b th6'``,
      ``w'_y = sigma - s5 th6'`` with ``sigma = th2' + th4'``,
    * ``(v5'_x, v5'_z) = rho (c2, -s2) th2' + (s2, c2) th3' + cp (c_b, -s_b) sigma``,

    a triangular system: ``th1'``, then ``(th5', th6')`` (determinant ``c5``), ``sigma``,
    ``(th2', th3')`` (determinant ``rho``), ``th4' = sigma - th2'``. It is singular only at
    ``O5'_z = 0``, ``c5 = 0`` (theta5 = +-90 deg) or ``rho = 0``; ``None`` there.
    """
    c1, s1, c2, s2, cb, sb, c5, s5, rho, _, wz = q
    if wz == 0.0 or c5 == 0.0 or rho == 0.0:
        return None
    cp, d6 = k.cp, k.d6
    zx, zy, zz = c5 * sb, -s5, c5 * cb
    iw = 1.0 / wz
    f = d6 * iw
    g = zx * f
    # th1' = -v5'_y / O5'_z; entry 0 (v_x) of X1, X5, X6, sigma is zero
    a1, a2, a3, a4, a5 = -c1 * iw, -s1 * iw, -zz * f, -g * s1, g * c1
    # u = w'_x - th1'
    u1, u2, u3, u4, u5 = -a1, -a2, 1.0 - a3, -a4, -a5
    # th5' = c_b u - s_b w'_z, th6' = (s_b u + c_b w'_z) / c5, w'_z = (0, 0, 0, 0, -s1, c1)
    e1, e2, e3, e4, e5 = cb * u1, cb * u2, cb * u3, cb * u4 + sb * s1, cb * u5 - sb * c1
    i5 = 1.0 / c5
    f1, f2, f3 = sb * u1 * i5, sb * u2 * i5, sb * u3 * i5
    f4, f5 = (sb * u4 - cb * s1) * i5, (sb * u5 + cb * c1) * i5
    # sigma = w'_y + s5 th6', w'_y = (0, 0, 0, 0, c1, s1)
    g1, g2, g3, g4, g5 = s5 * f1, s5 * f2, s5 * f3, c1 + s5 * f4, s1 + s5 * f5
    # x = v5'_x - cp c_b sigma, z = v5'_z + cp s_b sigma
    kc, ks, dz = cp * cb, cp * sb, d6 * zx
    h1, h2, h3 = -kc * g1, -kc * g2, -kc * g3
    h4 = -d6 * (zz * c1 + zy * s1) - kc * g4
    h5 = d6 * (zy * c1 - zz * s1) - kc * g5
    m1, m2, m3 = ks * g1 - s1, c1 + ks * g2, ks * g3 - d6 * zy
    m4, m5 = dz * c1 + ks * g4, dz * s1 + ks * g5
    # th2' = (c2 x - s2 z) / rho, th3' = s2 x + c2 z (entry 0: x = 1, z = 0)
    ir = 1.0 / rho
    X2 = (
        c2 * ir,
        (c2 * h1 - s2 * m1) * ir,
        (c2 * h2 - s2 * m2) * ir,
        (c2 * h3 - s2 * m3) * ir,
        (c2 * h4 - s2 * m4) * ir,
        (c2 * h5 - s2 * m5) * ir,
    )
    X3 = (s2, s2 * h1 + c2 * m1, s2 * h2 + c2 * m2, s2 * h3 + c2 * m3, s2 * h4 + c2 * m4)
    X3 = (*X3, s2 * h5 + c2 * m5)
    X4 = (-X2[0], g1 - X2[1], g2 - X2[2], g3 - X2[3], g4 - X2[4], g5 - X2[5])
    return (
        (0.0, a1, a2, a3, a4, a5),
        X2,
        X3,
        X4,
        (0.0, e1, e2, e3, e4, e5),
        (0.0, f1, f2, f3, f4, f5),
    )


def _jc_columns(k: KinematicConstants, q: tuple) -> tuple:
    """The six columns ``(v_O6, w)`` of ``J_c`` (world axes) from the {1} quantities."""
    c1, s1, c2, s2, cb, sb, c5, s5, rho, wx, wz = q
    cp, d6 = k.cp, k.d6
    zx, zy, zz = c5 * sb, -s5, c5 * cb
    Ox, Oy, Oz = wx + d6 * zx, d6 * zy, wz + d6 * zz  # O6 in {1}
    ex = rho * s2 - Ox  # (O4 - O6)_x in {1}
    vx, vy, vz = -d6 * sb * s5, -d6 * c5, -d6 * cb * s5  # x4 x (O6 - O5) in {1}
    return (
        (0.0, -c1 * Oz - s1 * Oy, c1 * Oy - s1 * Oz, 1.0, 0.0, 0.0),
        (Oz - cp, s1 * Ox, -c1 * Ox, 0.0, c1, s1),
        (s2, -s1 * c2, c1 * c2, 0.0, 0.0, 0.0),
        (Oz - cp - rho * c2, -s1 * ex, c1 * ex, 0.0, c1, s1),
        (vx, c1 * vy - s1 * vz, s1 * vy + c1 * vz, cb, s1 * sb, -c1 * sb),
        (0.0, 0.0, 0.0, zx, c1 * zy - s1 * zz, s1 * zy + c1 * zz),
    )


def _cond1_jc(cols: tuple, rows: tuple) -> float:
    """1-norm condition number of ``J_c`` from its columns and the rows of its inverse."""
    n = 0.0
    for a, b, c, d, e, f in cols:
        s = abs(a) + abs(b) + abs(c) + abs(d) + abs(e) + abs(f)
        if s > n:
            n = s
    X1, X2, X3, X4, X5, X6 = rows
    m = abs(X2[0]) + abs(X3[0]) + abs(X4[0])  # X1, X5, X6 do not depend on v_x
    for j in range(1, 6):
        s = abs(X1[j]) + abs(X2[j]) + abs(X3[j]) + abs(X4[j]) + abs(X5[j]) + abs(X6[j])
        if s > m:
            m = s
    return n * m if _isfinite(m) else math.inf


def _central_inverse(k: KinematicConstants, t: list, threshold: float) -> tuple:
    """``(q, columns of J_c, rows of J_c^-1)``; raises SingularityError("J_c")."""
    q = _central(k, t)
    rows = _jc_inverse_rows(k, q)
    cols = _jc_columns(k, q)
    c = math.inf if rows is None else _cond1_jc(cols, rows)
    if not c <= threshold:  # also NaN
        raise SingularityError("J_c", c if _isfinite(c) else math.inf, threshold)
    return q, cols, rows


def central_jacobian(params: Params, theta: object) -> np.ndarray:
    """``J_c`` (6x6): tool twist ``(v_O6, w)`` (world axes) for unit central-joint rates.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return np.array(_jc_columns(k, _central(k, _theta_list(theta)))).T


def central_jacobian_inverse(
    params: Params, theta: object, *, threshold: float = DEFAULT_THRESHOLD
) -> tuple[np.ndarray, np.ndarray]:
    """``(J_c, J_c^-1)``: step 4 of the paper's Table 1 (Eq. 21), in closed form.

    The columns of ``J_c`` are the motor vectors of the six central joints (twists
    ``(v_O6, w)`` in world axes, linear first). ``J_c^-1`` is not computed by a general
    6x6 inversion: the chain is planar in the frame {1} = Rx(theta1) up to O5, and the
    velocity of O5 (on the theta5 and theta6 axes) splits the system into a triangular
    sequence of 1x1 and 2x2 solves (see :func:`_jc_inverse_rows`). Agrees with
    ``numpy.linalg.inv(J_c)`` to rounding (the tests check 1e-12).

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6, shape (6,).
        threshold: Largest accepted 1-norm condition number of ``J_c``.

    Returns:
        ``J_c`` and ``J_c^-1``, both (6, 6).

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
        SingularityError: ``J_c`` is singular (theta5 = +-90 deg, ...) or its condition
            number exceeds ``threshold``.
    """
    k = constants(params)
    _, cols, rows = _central_inverse(k, _theta_list(theta), threshold)
    return np.array(cols).T, np.array(rows)


# ------------------------------------------------------------------------------------
# the paper's full Jacobian: A (step 5), B (step 6), A B J_c^-1 (step 7)
# ------------------------------------------------------------------------------------


def _matrix_A(g: _Geometry, threshold: float) -> tuple:
    """``A`` (6x22) with the leg Jacobians ``iJ_i`` and their inverses (Eq. 23, 25, 26)."""
    # legs 1-3: 3x3 leg Jacobians, inverted in closed form (adjugate); iS_3 = third row
    legs1 = _leg_columns_first(g)
    inv1 = []
    for i, cols in enumerate(legs1):
        rows, _det = _inv3(*cols)
        c = math.inf if rows is None else _cond1_3(cols, rows)
        if not c <= threshold:
            raise SingularityError(_LEG_NAMES[1 + i], c, threshold)
        inv1.append(rows)
    # legs 4-5: 6x6 leg Jacobians, one batched inversion
    flat = []
    for cols in _leg_columns_second(g):
        for col in cols:
            flat.extend(col)
    stack = np.array(flat).reshape(2, 6, 6).transpose(0, 2, 1)
    try:
        inv = np.linalg.inv(stack)
    except np.linalg.LinAlgError:
        conds = np.full(2, math.inf)
    else:
        conds = np.abs(stack).sum(axis=1).max(axis=1) * np.abs(inv).sum(axis=1).max(axis=1)
    _raise_if_bad(_LEG_NAMES[4:], conds, threshold)
    A = np.zeros(132)
    A[_A_IDX[:9]] = [*inv1[0][2], *inv1[1][2], *inv1[2][2]]
    A[_A_IDX[9:21]] = inv[:, 2].ravel()
    A[131] = 1.0
    l1 = np.array(legs1).transpose(0, 2, 1)
    l1_inv = np.array(inv1)
    legs_J = (l1[0], l1[1], l1[2], stack[0], stack[1])
    legs_inv = (l1_inv[0], l1_inv[1], l1_inv[2], inv[0], inv[1])
    return A.reshape(6, 22), legs_J, legs_inv


def _matrix_B(g: _Geometry) -> np.ndarray:
    """``B`` (22x6): the ``iJ_c`` blocks (Eq. 24, 27)."""
    vals = []
    for cols in _iJc_first(g):
        for col in cols:
            vals.extend(col)
    for cols in _iJc_second(g):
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
    g = _Geometry(k, _theta_list(theta), _legs_list(legs))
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
    return _matrix_B(_Geometry(k, _theta_list(theta), None))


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
    t = _theta_list(theta)
    g = _Geometry(k, t, _legs_list(legs))
    _, cols, rows = _central_inverse(k, t, threshold)  # step 4
    A, legs_J, legs_inv = _matrix_A(g, threshold)  # step 5
    B = _matrix_B(g)  # step 6
    J_c_inv = np.array(rows)
    J = (A @ B) @ J_c_inv  # step 7
    return PaperJacobian(np.array(cols).T, J_c_inv, B, A, J, legs_J, legs_inv)


# ------------------------------------------------------------------------------------
# the simplified Jacobian (Eq. 29-30)
# ------------------------------------------------------------------------------------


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


def _directions(g: _Geometry) -> list:
    """The unit leg vectors ``iS_s3`` from ``B_i`` to ``P_i`` (Eq. 29), world axes."""
    dirs = []
    for P, B in zip(g.P123 + g.P45, list(g.k.B123) + g.B45, strict=True):
        d = _sub(P, B)
        f = 1.0 / math.sqrt(_dot(d, d))
        dirs.append((d[0] * f, d[1] * f, d[2] * f))
    return dirs


def _matrix_A_s(dirs: list) -> np.ndarray:
    A_s = np.zeros(96)
    A_s[_AS_IDX] = [x for d in dirs for x in d] + [1.0]
    return A_s.reshape(6, 16)


def _matrix_B_s(g: _Geometry) -> np.ndarray:
    vals = []
    for cols in _iJc_first(g):
        for col in cols:
            vals.extend(col)
    for cols in _iJc_second(g):  # linear parts only: the 3x2 iJ_sc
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
    return _matrix_A_s(_directions(_Geometry(k, _theta_list(theta), None)))


def matrix_B_s(params: Params, theta: object) -> np.ndarray:
    """``B_s`` (16x6): step 6 of the simplified Jacobian (Eq. 30).

    Linear velocities of P1..P3 for unit theta1..theta3, linear velocities of P4, P5
    relative to Base-2 for unit theta4, theta5 (the 3x2 ``iJ_sc``), and theta6.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return _matrix_B_s(_Geometry(k, _theta_list(theta), None))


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
    t = _theta_list(theta)
    if legs is not None:
        _legs_list(legs)
    _, cols, rows = _central_inverse(k, t, threshold)
    g = _Geometry(k, t, None)
    dirs = _directions(g)
    A_s = _matrix_A_s(dirs)
    B_s = _matrix_B_s(g)
    J_c_inv = np.array(rows)
    J = (A_s @ B_s) @ J_c_inv
    return SimplifiedJacobian(np.array(cols).T, A_s, B_s, J, np.array(dirs))


# ------------------------------------------------------------------------------------
# the control-loop path: J = M J_c^-1 in closed form
# ------------------------------------------------------------------------------------

_KINDS = ("full", "simplified")


def velocity_jacobian(
    params: Params,
    theta: object,
    kind: str = "full",
    *,
    threshold: float = DEFAULT_THRESHOLD,
) -> np.ndarray:
    """The paper's ``J`` (``kind="full"``) or ``J_s`` (``"simplified"``), fast (6x6).

    Maps the tool twist ``(v_O6, w)`` (world axes, linear first) to ``da/dt``; equal to
    ``paper_jacobian(...).J`` / ``simplified_jacobian(...).J`` to rounding, but built
    for the control loop: ``J = M J_c^-1`` with ``M = A B`` (6x6, the rates of
    ``a`` per unit central-joint rates) in closed form, ``J_c^-1`` in closed form (see
    :func:`central_jacobian_inverse`), and nothing inverted numerically. Only the central
    joints are needed: the legs follow from them.

    The rows of ``M`` are ``iS_3 . iJ_c`` (Eq. 26, 24) with the closed forms of ``iS_3``
    that the tests verify for :func:`paper_jacobian`:

    * legs 1-3: ``iS_3`` is the unit prismatic axis ``n_i``; with ``d = P_i - B_i``,
      ``r = |(d_y, d_z)|``, ``e = r - cp`` and ``L = |(d_x, e)|``,
      ``n_i = (d_x, e d_y / r, e d_z / r) / L`` (the cos/sin of ``u1`` are ``d_z / r``,
      ``-d_y / r``; no trigonometry). The row is ``n_i . (x0 x P_i, y1 x (P_i - A1), z3)``.
    * legs 4-5: ``iS_3`` is the unit force along the prismatic axis through ``B_i``; its
      power with the unit twist of joint j (axis ``a_j`` through ``O_j``) is the moment
      ``n_i . ((B_i - O_j) x a_j)`` (``n_i`` from the U-joint towards ``B_i``, built from
      ``d = B_i - P_i`` in {5} as for legs 1-3).

    ``kind="simplified"`` uses the unit leg vectors of Eq. 29 instead of ``n_i``
    (``cp`` neglected in ``iS_3``, not in the geometry), as :func:`simplified_jacobian`.

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6 (rad, rad, m, rad, rad, rad), shape (6,).
        kind: ``"full"`` (Eq. 28) or ``"simplified"`` (Eq. 28').
        threshold: Largest accepted 1-norm condition number of ``J_c``.

    Returns:
        ``J``, shape (6, 6): ``da/dt = J (v, w)``.

    Raises:
        InputError: Wrong shapes, non-finite values or an unknown ``kind``.
        SingularityError: ``J_c`` is singular or too ill-conditioned.
    """
    if kind not in _KINDS:
        raise InputError("kind", kind, "must be 'full' or 'simplified'")
    k = constants(params)
    t = _theta_list(theta)
    q, _, X = _central_inverse(k, t, threshold)
    c1, s1, c2, s2, _, _, c5, s5, _, _, _ = q
    X1, X2, X3, X4, X5, X6 = X
    cp, l2, t3 = k.cp, k.l2, t[2]
    full = kind == "full"
    sqrt = math.sqrt
    out: list = []
    add = out.extend
    # legs 1-3, in {1}: P_i' = (vx, p_y, vz), d' = P_i' - Rx(t1)^T B_i
    for px, py, Bx, By in k.legs123:
        vx = t3 * s2 + c2 * px
        vz = cp + t3 * c2 - s2 * px
        dx, dy, dz = vx - Bx, py - c1 * By, vz + s1 * By
        if full:
            r = sqrt(dy * dy + dz * dz)
            e = r - cp
            iL = 1.0 / sqrt(dx * dx + e * e)
            h = e * iL / r
            nx, ny, nz = dx * iL, dy * h, dz * h
        else:
            iL = 1.0 / sqrt(dx * dx + dy * dy + dz * dz)
            nx, ny, nz = dx * iL, dy * iL, dz * iL
        m1 = nz * py - ny * vz  # n . (x0 x P)
        m2 = nx * (vz - cp) - nz * vx  # n . (y1 x (P - A1))
        m3 = nx * s2 + nz * c2  # n . z3
        add(
            (
                m2 * X2[0] + m3 * X3[0],
                m1 * X1[1] + m2 * X2[1] + m3 * X3[1],
                m1 * X1[2] + m2 * X2[2] + m3 * X3[2],
                m1 * X1[3] + m2 * X2[3] + m3 * X3[3],
                m1 * X1[4] + m2 * X2[4] + m3 * X3[4],
                m1 * X1[5] + m2 * X2[5] + m3 * X3[5],
            )
        )
    # legs 4-5, in {2}: u = Ry(t4)^T (b_i - O5), d = Rx(t5)^T u - p_i (in {5})
    t4 = t[3]
    c4, s4 = _cos(t4), _sin(t4)
    for bx, by, px, py in k.legs45:
        ux = c4 * bx + l2 * s4
        uz = s4 * bx - cp - l2 * c4
        if full:
            dx, dy, dz = ux - px, c5 * by + s5 * uz - py, c5 * uz - s5 * by
            r = sqrt(dy * dy + dz * dz)
            e = r - cp
            iL = 1.0 / sqrt(dx * dx + e * e)
            h = e * iL / r
            ny, nz = dy * h, dz * h
            mx, my, mz = dx * iL, c5 * ny - s5 * nz, s5 * ny + c5 * nz  # Rx(t5) n
        else:  # Rx(t5) d = u - Rx(t5) p_i
            mx, my, mz = ux - px, by - c5 * py, uz - s5 * py
            iL = 1.0 / sqrt(mx * mx + my * my + mz * mz)
            mx, my, mz = mx * iL, my * iL, mz * iL
        m4 = mx * (l2 * c4 - s4 * bx) + mz * ux  # n . ((B - O4) x y2)
        m5 = uz * my - by * mz  # n . ((B - O5) x x4)
        add(
            (
                m4 * X4[0],
                m4 * X4[1] + m5 * X5[1],
                m4 * X4[2] + m5 * X5[2],
                m4 * X4[3] + m5 * X5[3],
                m4 * X4[4] + m5 * X5[4],
                m4 * X4[5] + m5 * X5[5],
            )
        )
    add(X6)
    return np.array(out).reshape(6, 6)


# ------------------------------------------------------------------------------------
# Pinocchio
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ClosedLoopJacobians:
    """Pinocchio's closed-loop Jacobians at a configuration ``q``.

    Attributes:
        K: (15, 21) stacked point-anchor constraint Jacobian (``K dq = 0``).
        G: (21, 6) ``dq = G da``: ``G[actuated] = I``, ``G[passive] = -K_p^-1 K_a``.
        J_tool: (6, 21) ``LOCAL_WORLD_ALIGNED`` frame Jacobian of ``tool`` (open tree).
        J_closed: (6, 6) ``J_tool G``: ``da/dt`` -> tool twist ``(v_O6, w)``.
        J_inverse: (6, 6) ``J_closed^-1``: tool twist -> ``da/dt`` (the paper's ``J``).
        residual: Largest loop-closure error at ``q`` (m).
    """

    K: np.ndarray
    G: np.ndarray
    J_tool: np.ndarray
    J_closed: np.ndarray
    J_inverse: np.ndarray
    residual: float


def _q(dm: DpraModel, q: object) -> np.ndarray:
    try:
        arr = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise InputError("q", q, f"expected {dm.model.nq} numbers") from None
    if arr.shape != (dm.model.nq,):
        raise InputError("q", q, f"expected shape ({dm.model.nq},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError("q", q, "must be finite")
    return arr


def closed_loop_jacobians(
    dm: DpraModel,
    q: object,
    data: pin.Data | None = None,
    cdatas: list | None = None,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    closure_tol: float = 1e-6,
) -> ClosedLoopJacobians:
    """Pinocchio's Jacobians of the closed chain at a closed configuration ``q``.

    ``K`` from :func:`dpra_pin.closed_loop.constraint_jacobian`; ``J_tool`` by
    ``computeJointJacobians`` + ``updateFramePlacements`` + ``getFrameJacobian``
    (``LOCAL_WORLD_ALIGNED`` at ``tool``).

    Args:
        dm: The model.
        q: A closed configuration (21,).
        data, cdatas: Workspace from :meth:`DpraModel.create_data`, to reuse.
        threshold: Largest 2-norm condition number of ``K_p`` and of ``J_closed``.
        closure_tol: Largest loop-closure error accepted (m).

    Raises:
        InputError: ``q`` malformed, or it does not close the loops.
        SingularityError: ``K_p`` (a forward-kinematic singularity) or ``J_closed``
            (an inverse-kinematic one) is singular or too ill-conditioned.
    """
    q = _q(dm, q)
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    r, K = constraint_jacobian(dm, data, cdatas, q)
    residual = float(np.sqrt((r.reshape(-1, 3) ** 2).sum(axis=1)).max())
    if not residual <= closure_tol:
        raise InputError("q", q, f"does not close the loops (error {residual:.3g} m)")
    pin.updateFramePlacements(dm.model, data)
    J_tool = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
    K_p = K[:, dm.passive_idx]
    K_a = K[:, dm.actuated_idx]
    c = _cond2(K_p)
    if not c <= threshold:
        raise SingularityError("K_p", c, threshold)
    G = np.zeros((dm.model.nv, 6))
    G[dm.actuated_idx] = np.eye(6)
    G[dm.passive_idx] = -np.linalg.solve(K_p, K_a)
    J_closed = J_tool @ G
    c = _cond2(J_closed)
    if not c <= threshold:
        raise SingularityError("J_closed", c, threshold)
    return ClosedLoopJacobians(K, G, J_tool, J_closed, np.linalg.inv(J_closed), residual)


# ------------------------------------------------------------------------------------
# singularity measures
# ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ConditionNumbers:
    """2-norm condition numbers at one configuration (``inf`` = singular).

    Attributes:
        J: The paper's full Jacobian (twist -> da/dt; mixed units m, rad).
        J_c: The central-axis Jacobian.
        mechanism_1: The 3x3 map theta1..3 rates -> L1..3 rates (first mechanism).
        mechanism_2: The 2x2 map theta4, theta5 rates -> L4, L5 rates (second mechanism).
        K_p: The passive block (15x15) of Pinocchio's constraint Jacobian.
    """

    J: float
    J_c: float
    mechanism_1: float
    mechanism_2: float
    K_p: float

    def as_dict(self) -> dict[str, float]:
        return {
            "J": self.J,
            "J_c": self.J_c,
            "mechanism_1": self.mechanism_1,
            "mechanism_2": self.mechanism_2,
            "K_p": self.K_p,
        }


def condition_numbers(
    dm: DpraModel,
    theta: object,
    legs: object,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    data: pin.Data | None = None,
    cdatas: list | None = None,
) -> ConditionNumbers:
    """Condition numbers of ``J``, ``J_c``, the two mechanisms' maps and ``K_p``.

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: Any of these matrices is singular or its condition number
            exceeds ``threshold`` (the first one found is named).
    """
    th = _theta(theta)
    lg = _legs(legs)
    pj = paper_jacobian(dm.params, th, lg, threshold=threshold)
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    _, K = constraint_jacobian(dm, data, cdatas, dm.configuration(th, lg))
    values = {
        "mechanism_1": _cond2(pj.mechanism_1),
        "mechanism_2": _cond2(pj.mechanism_2),
        "J": _cond2(pj.J),
        "J_c": _cond2(pj.J_c),
        "K_p": _cond2(K[:, dm.passive_idx]),
    }
    for name, c in values.items():
        if not c <= threshold:
            raise SingularityError(name, c, threshold)
    return ConditionNumbers(**values)


# ------------------------------------------------------------------------------------
# configurations and inverse kinematics for the checks
# ------------------------------------------------------------------------------------


def configuration_from_actuators(dm: DpraModel, a: object) -> tuple[np.ndarray, np.ndarray]:
    """Central joints (6,) and leg joints (5, 3) for actuators ``a``, by the paper's
    direct kinematics.

    Raises:
        InputError, OutOfStrokeError, NoAssemblyError: As the direct kinematics.
    """
    res = direct_kinematics(dm.params, a)
    return np.asarray(res.central_joints, dtype=float), np.asarray(res.leg_joints, dtype=float)
