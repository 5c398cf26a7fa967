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

Cross-checks used by the tests: ``iS_3`` of legs 1-3 equals the unit vector of the
prismatic axis, and ``iS_3`` of legs 4-5 is the unit force along the prismatic axis
through the spherical centre ``B_i`` (the screw reciprocal to the five passive joints).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin

from .closed_loop import constraint_jacobian
from .errors import InputError, SingularityError
from .model import DpraModel
from .params import Params

__all__ = [
    "DEFAULT_THRESHOLD",
    "ClosedLoopJacobians",
    "ConditionNumbers",
    "PaperJacobian",
    "SimplifiedJacobian",
    "central_jacobian",
    "check_jacobians",
    "closed_loop_jacobians",
    "condition_numbers",
    "configuration_from_actuators",
    "fd_inverse_jacobian",
    "paper_jacobian",
    "pose_closed_loop",
    "simplified_jacobian",
    "to_motor_order",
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


def _check_params(params: object) -> Params:
    if not isinstance(params, Params):
        raise InputError("params", params, "must be a dpra_pin.params.Params")
    return params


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


class _Consts:
    """Plain-float anchors of one :class:`Params` (cached per instance)."""

    __slots__ = ("B123", "b45", "cp", "d6", "h2", "l2", "p45", "p123", "params")

    def __init__(self, p: Params) -> None:
        self.params = p
        self.cp, self.h2, self.l2, self.d6 = float(p.cp), float(p.h2), float(p.l2), float(p.d6)
        self.B123 = tuple(tuple(r) for r in p.base1_anchors.tolist())
        self.p123 = tuple(tuple(r) for r in p.platform1_anchors.tolist())
        self.b45 = tuple(tuple(r) for r in p.base2_anchors.tolist())
        self.p45 = tuple(tuple(r) for r in p.platform2_anchors.tolist())


_CONSTS: dict[int, _Consts] = {}


def _consts(params: object) -> _Consts:
    k = _CONSTS.get(id(params))
    if k is not None and k.params is params:
        return k
    if not isinstance(params, Params):
        raise InputError("params", params, "must be a dpra_pin.params.Params")
    if len(_CONSTS) > 64:
        _CONSTS.clear()
    k = _Consts(params)
    _CONSTS[id(params)] = k
    return k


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

    def __init__(self, k: _Consts, theta: list, legs: list | None) -> None:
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


def _central_columns(g: _Geometry) -> list:
    """The six motor vectors of ``J_c`` as (v, w) columns (Eq. 20-21)."""
    O6 = g.O6
    return [
        (0.0, -O6[2], O6[1], 1.0, 0.0, 0.0),  # theta1: x0 through O0
        (*_cross(g.a2, _sub(O6, g.A1)), *g.a2),  # theta2
        (*g.a3, 0.0, 0.0, 0.0),  # theta3: prismatic along z3
        (*_cross(g.a2, _sub(O6, g.O4)), *g.a2),  # theta4: y3 (parallel to y1) through O4
        (*_cross(g.a5, _sub(O6, g.O5)), *g.a5),  # theta5
        (0.0, 0.0, 0.0, *g.a6),  # theta6: O6 lies on the roll axis
    ]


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
        if _isfinite(sum(t)):
            return t
    return _theta(theta).tolist()


def _legs_list(legs: object) -> list:
    if type(legs) is np.ndarray and legs.dtype == np.float64 and legs.shape == (5, 3):
        lg = legs.tolist()
        if _isfinite(sum(lg[0]) + sum(lg[1]) + sum(lg[2]) + sum(lg[3]) + sum(lg[4])):
            return lg
    return _legs(legs).tolist()


def central_jacobian(params: Params, theta: object) -> np.ndarray:
    """``J_c`` (6x6): tool twist ``(v_O6, w)`` (world axes) for unit central-joint rates.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    g = _Geometry(_consts(params), _theta_list(theta), None)
    return np.array(_central_columns(g)).T


def paper_jacobian(
    params: Params, theta: object, legs: object, *, threshold: float = DEFAULT_THRESHOLD
) -> PaperJacobian:
    """The paper's full Jacobian ``J = A B J_c^-1`` built from motor vectors (Eq. 19-28).

    ``J_c`` and the 6x6 leg Jacobians of legs 4-5 are inverted together (one batched
    ``numpy.linalg.inv``), the 3x3 leg Jacobians of legs 1-3 in closed form (adjugate);
    nothing else is inverted.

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
    k = _consts(params)
    g = _Geometry(k, _theta_list(theta), _legs_list(legs))
    # legs 1-3: 3x3 leg Jacobians, inverted in closed form; iS_3 = third row
    legs1 = _leg_columns_first(g)
    inv1 = []
    for i, cols in enumerate(legs1):
        rows, _det = _inv3(*cols)
        c = math.inf if rows is None else _cond1_3(cols, rows)
        if not c <= threshold:
            raise SingularityError(_LEG_NAMES[1 + i], c, threshold)
        inv1.append(rows)
    # J_c and the 6x6 leg Jacobians of legs 4-5: one batched inversion
    flat = [x for col in _central_columns(g) for x in col]
    for cols in _leg_columns_second(g):
        for col in cols:
            flat.extend(col)
    stack = np.array(flat).reshape(3, 6, 6).transpose(0, 2, 1)
    try:
        inv = np.linalg.inv(stack)
    except np.linalg.LinAlgError:
        conds = np.full(3, math.inf)
    else:
        conds = np.abs(stack).sum(axis=1).max(axis=1) * np.abs(inv).sum(axis=1).max(axis=1)
    _raise_if_bad(("J_c", "4J_4", "5J_5"), conds, threshold)
    # B (Eq. 27): iJ_c blocks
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
    B = B.reshape(22, 6)
    # A (Eq. 27): the rows iS_3
    A = np.zeros(132)
    A[_A_IDX[:9]] = [*inv1[0][2], *inv1[1][2], *inv1[2][2]]
    A[_A_IDX[9:21]] = inv[1:, 2].ravel()
    A[131] = 1.0
    A = A.reshape(6, 22)
    J_c, J_c_inv = stack[0], inv[0]
    J = (A @ B) @ J_c_inv
    l1 = np.array([x for cols in legs1 for col in cols for x in col]).reshape(3, 3, 3)
    l1 = l1.transpose(0, 2, 1)
    l1_inv = np.array([x for rows in inv1 for row in rows for x in row]).reshape(3, 3, 3)
    return PaperJacobian(
        J_c,
        J_c_inv,
        B,
        A,
        J,
        (l1[0], l1[1], l1[2], stack[1], stack[2]),
        (l1_inv[0], l1_inv[1], l1_inv[2], inv[1], inv[2]),
    )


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


def simplified_jacobian(
    params: Params, theta: object, legs: object = None, *, threshold: float = DEFAULT_THRESHOLD
) -> SimplifiedJacobian:
    """The simplified Jacobian of Eq. 29-30, which neglects the offsets ``cp``.

    ``iS_s3`` projects the linear velocity of ``P_i`` (relative to Base-2 for legs 4-5)
    on the unit leg vector from ``B_i`` to ``P_i``; no leg Jacobian is inverted. ``legs``
    is accepted for symmetry with :func:`paper_jacobian` and validated when given, but
    only the central joints are used (the anchor points follow from them).

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: ``J_c`` is singular or too ill-conditioned.
    """
    k = _consts(params)
    g = _Geometry(k, _theta_list(theta), None)
    if legs is not None:
        _legs_list(legs)
    J_c = np.array(_central_columns(g)).T
    try:
        J_c_inv = np.linalg.inv(J_c)
    except np.linalg.LinAlgError:
        raise SingularityError("J_c", math.inf, threshold) from None
    _raise_if_bad(("J_c",), _cond1(J_c, J_c_inv)[None], threshold)
    dirs = []
    for P, B in zip(g.P123 + g.P45, list(k.B123) + g.B45, strict=True):
        d = _sub(P, B)
        f = 1.0 / math.sqrt(_dot(d, d))
        dirs.append((d[0] * f, d[1] * f, d[2] * f))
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
    B_s = B_s.reshape(16, 6)
    A_s = np.zeros(96)
    A_s[_AS_IDX] = [x for d in dirs for x in d] + [1.0]
    A_s = A_s.reshape(6, 16)
    J = (A_s @ B_s) @ J_c_inv
    return SimplifiedJacobian(J_c, A_s, B_s, J, np.array(dirs))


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


def pose_closed_loop(
    dm: DpraModel,
    pose: pin.SE3,
    q0: np.ndarray,
    *,
    tol: float = 1e-13,
    max_iter: int = 30,
    data: pin.Data | None = None,
    cdatas: list | None = None,
) -> np.ndarray:
    """Closed configuration whose tool frame is ``pose``, by Newton with Pinocchio only.

    Solves the 15 loop closures and the 6 tool-pose equations (position of O6 and
    ``log3(R R_target^T)``, world axes) for all 21 joints, starting from ``q0``
    (a nearby closed configuration). Independent of the paper's kinematics.

    Raises:
        ConvergenceError: No solution within ``max_iter`` Newton steps.
    """
    from .errors import ConvergenceError

    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    q = np.array(q0, dtype=float)
    Rt = pose.rotation
    err = math.inf
    for _ in range(max_iter):
        r, K = constraint_jacobian(dm, data, cdatas, q)
        pin.updateFramePlacements(dm.model, data)
        M = data.oMf[dm.tool_frame]
        e = np.concatenate((r, M.translation - pose.translation, pin.log3(M.rotation @ Rt.T)))
        err = float(np.abs(e).max())
        if err <= tol:
            return q
        Jt = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        q = q - np.linalg.solve(np.vstack((K, Jt)), e)
    raise ConvergenceError("Pinocchio tool-pose Newton", max_iter, err, tol)


def _paper_kinematics():
    """The paper's kinematics module, or ``None`` if it is not available."""
    try:
        from . import paper_kinematics
    except ImportError:  # pragma: no cover - the module is part of the package
        return None
    return paper_kinematics


def configuration_from_actuators(dm: DpraModel, a: object) -> tuple[np.ndarray, np.ndarray]:
    """Central joints (6,) and leg joints (5, 3) for actuators ``a``.

    Uses the paper's direct kinematics (:mod:`dpra_pin.paper_kinematics`) when available,
    otherwise Pinocchio's closed-loop solve.

    Raises:
        InputError, OutOfStrokeError, ConvergenceError: As the direct kinematics.
    """
    pk = _paper_kinematics()
    if pk is not None:
        res = pk.direct_kinematics(dm.params, a)
        theta = np.asarray(res.central_joints, dtype=float)
        return theta, np.asarray(pk.leg_joints(dm.params, theta), dtype=float)
    from .closed_loop import solve_closed_loop

    q = solve_closed_loop(dm, a).q
    return q[dm.central_idx].copy(), q[dm.leg_idx].copy()


def _random_configurations(dm: DpraModel, rng: np.random.Generator, n: int):
    """``n`` feasible configurations (theta, legs): central joints drawn uniformly in a
    box, kept when every leg length is inside its stroke."""
    p = dm.params
    pk = _paper_kinematics()
    lo, hi = p.stroke_low[:5], p.stroke_high[:5]
    out = []
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > 200 * n + 1000:
            raise RuntimeError("could not sample feasible configurations")
        th = rng.uniform([-0.5, -0.5, 0.7, -0.6, -0.6, -3.0], [0.5, 0.5, 1.15, 0.6, 0.6, 3.0])
        if pk is not None:
            legs = np.asarray(pk.leg_joints(p, th), dtype=float)
        else:  # pragma: no cover
            a = rng.uniform(p.stroke_low, p.stroke_high)
            th, legs = configuration_from_actuators(dm, a)
        if np.all((legs[:, 2] > lo) & (legs[:, 2] < hi)):
            out.append((th, legs))
    return out


def _ik_actuators(dm: DpraModel, pose: pin.SE3, q0: np.ndarray, data, cdatas) -> np.ndarray:
    pk = _paper_kinematics()
    if pk is not None:
        return np.asarray(pk.inverse_kinematics(dm.params, pose, check_strokes=False).actuators)
    return pose_closed_loop(dm, pose, q0, data=data, cdatas=cdatas)[dm.actuated_idx]


def fd_inverse_jacobian(
    dm: DpraModel, q: np.ndarray, *, h: float = 1e-6, data=None, cdatas=None
) -> np.ndarray:
    """Central finite differences of the inverse kinematics: twist -> ``da/dt`` (6x6).

    Column j: the tool pose is moved by ``+-h`` along unit twist j (position of O6, and
    rotation ``exp3(h w) R`` in world axes), the actuators are recomputed by an inverse
    kinematics independent of the Jacobians (the paper's closed form, or Pinocchio's
    tool-pose Newton), and differenced.
    """
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    pin.framesForwardKinematics(dm.model, data, q)
    M = data.oMf[dm.tool_frame].copy()
    out = np.empty((6, 6))
    for j in range(6):
        cols = []
        for sgn in (1.0, -1.0):
            xi = np.zeros(6)
            xi[j] = sgn * h
            target = pin.SE3(pin.exp3(xi[3:]) @ M.rotation, M.translation + xi[:3])
            cols.append(_ik_actuators(dm, target, q, data, cdatas))
        d = cols[0] - cols[1]
        d[5] = math.remainder(d[5], 2 * math.pi)
        out[:, j] = d / (2 * h)
    return out


def check_jacobians(dm: DpraModel, n_samples: int, rng: np.random.Generator) -> dict:
    """Worst-case agreement of the Jacobians over random feasible configurations.

    Returns a dict (for ``dpra check``):

    * ``paper_vs_pinocchio``: max relative Frobenius error of the paper's ``J`` against
      Pinocchio's ``J_closed^-1``;
    * ``paper_vs_fd``: max relative error of ``J`` against finite differences of the
      inverse kinematics (on at most 20 of the samples);
    * ``Jc_vs_frame_jacobian``: max abs difference of ``J_c`` and the central-joint
      columns of Pinocchio's open-tree ``tool`` Jacobian;
    * ``simplified_median``, ``simplified_max``: relative error of the actuator rates
      predicted by ``J_s`` for unit twists (``|J_s x - J x| / |J x|``, over the 6 unit
      linear and angular twists; theta6 excluded, as it is exact);
    * ``cond_min``, ``cond_max``: range of the 2-norm condition number of ``J``;
    * ``n_samples``.
    """
    data, cdatas = dm.create_data()
    worst_pin = worst_fd = worst_jc = 0.0
    simp = []
    conds = []
    for s, (th, legs) in enumerate(_random_configurations(dm, rng, n_samples)):
        q = dm.configuration(th, legs)
        pj = paper_jacobian(dm.params, th, legs)
        cl = closed_loop_jacobians(dm, q, data, cdatas)
        worst_pin = max(worst_pin, _rel(pj.J, cl.J_inverse))
        worst_jc = max(worst_jc, float(np.abs(pj.J_c - cl.J_tool[:, dm.central_idx]).max()))
        if s < 20:
            worst_fd = max(
                worst_fd, _rel(pj.J, fd_inverse_jacobian(dm, q, data=data, cdatas=cdatas))
            )
        sj = simplified_jacobian(dm.params, th, legs)
        simp.extend(_simplified_errors(pj.J, sj.J))
        conds.append(_cond2(pj.J))
    return {
        "paper_vs_pinocchio": worst_pin,
        "paper_vs_fd": worst_fd,
        "Jc_vs_frame_jacobian": worst_jc,
        "simplified_median": float(np.median(simp)),
        "simplified_max": float(np.max(simp)),
        "cond_min": float(np.min(conds)),
        "cond_max": float(np.max(conds)),
        "n_samples": n_samples,
    }


def _rel(X: np.ndarray, Y: np.ndarray) -> float:
    return float(np.linalg.norm(X - Y) / np.linalg.norm(Y))


def _simplified_errors(J: np.ndarray, J_s: np.ndarray) -> list[float]:
    """Relative errors ``|J_s e_j - J e_j| / |J e_j|`` of the leg rates (rows 0-4)."""
    num = np.linalg.norm(J_s[:5] - J[:5], axis=0)
    den = np.linalg.norm(J[:5], axis=0)
    return (num / den).tolist()
