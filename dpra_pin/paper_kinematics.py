"""The paper's own kinematics of the DPRA (Lee and Park 1998, section 3), in pure numpy.

This module implements, faithfully and independently of Pinocchio's loop closures:

* :func:`kin_center` -- the central axis as a 6-joint serial chain (Eq. 1-3, 7, 14);
* :func:`leg_joints`, :func:`leg_lengths` -- the passive leg joints and leg lengths that
  follow from the central joints (the inverse kinematics of each leg, Eq. 8, 12, 15);
* :func:`gc_first`, :func:`gc_second` -- the geometric-constraint (GC) equations of the
  two parallel mechanisms (Eq. 9-13 and 14-17, in the form of geometry.md) with their
  analytic Jacobians;
* :func:`initial_first`, :func:`initial_second` -- the closed-form initial values from the
  simplified DPRA (``cp = rP1 = rB2 = 0``, the paper's Eq. 13' and 17');
* :func:`direct_kinematics` -- Newton's method with the constant Jacobian of Eq. 18, with a
  full Newton / line-search fallback;
* :func:`inverse_kinematics` -- the exact closed-form inverse kinematics;
* vectorised batch versions of all of the above.

Frames, axes and signs are those of ``geometry.md``: ``{0}`` the world (Base-1), ``{3}``
Platform-1, ``{2}`` Base-2 (rigid with Platform-1), ``{5}`` Platform-2, ``{6}`` the tool.
All lengths are in m, all angles in rad; the GC residuals ``cf_i`` are in m^2.

The anchors ``B_i``, ``p_i``, ``b_i`` of :class:`~dpra_pin.params.Params` all lie in the
``z = 0`` plane of their frame (geometry.md); the formulas below use that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import (
    ConvergenceError,
    InputError,
    NoAssemblyError,
    OutOfStrokeError,
    UnreachablePoseError,
)
from .limits import check_limits
from .params import ACTUATOR_NAMES, Params, per_params_cache

__all__ = [
    "DEFAULT_FTOL",
    "DEFAULT_MAX_ITER",
    "DEFAULT_TOL",
    "BatchDirectKinematics",
    "BatchInverseKinematics",
    "CentralFrames",
    "DirectKinematicsResult",
    "InverseKinematicsResult",
    "actuators_from_central",
    "direct_kinematics",
    "direct_kinematics_batch",
    "gc_first",
    "gc_second",
    "initial_first",
    "initial_second",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "kin_center",
    "leg_joints",
    "leg_joints_batch",
    "leg_lengths",
    "leg_lengths_batch",
    "pose_from_xyzrpy",
]

#: Step tolerance of the Newton iterations (inf-norm of the step, m for theta3, rad
#: otherwise). The constant-Jacobian iteration converges linearly with a rate of about
#: 0.01-0.1, so the error left after a step below 1e-13 is ~1e-14 m at the tool.
DEFAULT_TOL = 1e-13
#: Residual tolerance on max |cf_i| (m^2). cf ~ 2 L dL, so 1e-12 m^2 is ~5e-13 m of leg
#: length; the step tolerance is the binding one.
DEFAULT_FTOL = 1e-12
#: Iteration bound of each Newton phase.
DEFAULT_MAX_ITER = 50

#: Names of the solver paths in the results.
METHOD_CONSTANT = "constant-jacobian"
METHOD_FALLBACK = "newton-line-search"
METHOD_WARM = "constant-jacobian (warm)"

_HALF_PI = 0.5 * math.pi
_BLOCK = 16384  # samples per block of the batch solver (one block per thread at a time)
# Threads of the batch solver. 1: numpy releases the GIL inside each ufunc, but the
# calls here are short (~4 us on a block), and the GIL hand-offs between two threads cost
# more than they gain (measured 0.58 vs 0.69 M solves/s on 2 cores).
_WORKERS = 1
_FALLBACK_MIN_ITER = 100  # iteration budget of the line-search fallback, at least
_MAX_STEP = 1.0  # a constant-Jacobian step larger than this (m or rad) is divergence
_sin, _cos, _sqrt, _atan2, _hypot = math.sin, math.cos, math.sqrt, math.atan2, math.hypot
_asin = math.asin
_isfinite = math.isfinite


# ------------------------------------------------------------------------------------
# constants derived from Params (cached per Params instance)
# ------------------------------------------------------------------------------------


class _Consts:
    """Plain-float constants of one :class:`Params`, for the scalar fast path."""

    __slots__ = (
        "B",
        "bb",
        "cp",
        "d6",
        "h2",
        "high",
        "i1",
        "init2",
        "l2",
        "leg45",
        "leg123",
        "low",
        "params",
        "rho0",
        "sym1",
        "sym2",
    )

    def __init__(self, params: Params) -> None:
        self.params = params
        self.cp = float(params.cp)
        self.h2 = float(params.h2)
        self.l2 = float(params.l2)
        self.d6 = float(params.d6)
        self.rho0 = self.h2 + self.l2
        B = params.base1_anchors
        p = params.platform1_anchors
        # legs 1-3: (px, py, Bx, By), the anchors p_i in {3} and B_i in {0} (z = 0)
        self.leg123 = tuple(
            (float(p[i, 0]), float(p[i, 1]), float(B[i, 0]), float(B[i, 1])) for i in range(3)
        )
        b = params.base2_anchors
        q = params.platform2_anchors
        # legs 4-5: (bx, by, px, py), b_i in {2} and p_i in {5} (z = 0)
        self.leg45 = tuple(
            (float(b[k, 0]), float(b[k, 1]), float(q[k, 0]), float(q[k, 1])) for k in range(2)
        )
        # initial value of the first mechanism: 2 (B3 - Bi) . (x, y) = Li^2 - L3^2 - |Bi|^2
        # + |B3|^2 for i = 1, 2: precomputed inverse of the 2x2 matrix.
        a11, a12 = 2.0 * (B[2, 0] - B[0, 0]), 2.0 * (B[2, 1] - B[0, 1])
        a21, a22 = 2.0 * (B[2, 0] - B[1, 0]), 2.0 * (B[2, 1] - B[1, 1])
        det = a11 * a22 - a12 * a21
        self.i1 = (float(a22 / det), float(-a12 / det), float(-a21 / det), float(a11 / det))
        bb = [float(B[i, 0] ** 2 + B[i, 1] ** 2) for i in range(3)]
        self.bb = (bb[0] - bb[2], bb[1] - bb[2])
        self.B = (float(B[2, 0]), float(B[2, 1]))
        # initial value of the second mechanism (Eq. 17'):
        # L^2 = l2^2 + rP2^2 + 2 l2 rP2 (-s4 c(zeta2) +- c4 s5 s(zeta2))
        self.init2 = (
            self.l2**2 + params.rP2**2,
            2.0 * self.l2 * params.rP2,
            math.cos(params.zeta2),
            math.sin(params.zeta2),
        )
        self.low = tuple(float(v) for v in params.stroke_low)
        self.high = tuple(float(v) for v in params.stroke_high)
        self.sym1 = _mirror_first(self.leg123)
        self.sym2 = _mirror_second(self.leg45)


def _mirror_first(leg123: tuple) -> tuple | None:
    """Constants of the hot loop of the first mechanism, exploiting its symmetry.

    geometry.md places legs 1 and 2 at phi = 120 and 240 deg, mirror images in the x-z
    plane, and leg 3 at phi = 0 on the x axis: ``p_2 = (p_1x, -p_1y)``,
    ``B_2 = (B_1x, -B_1y)``, ``p_3y = B_3y = 0`` (exactly, up to the rounding of
    cos/sin of 120 and 240 deg, ~1e-17 m, which is averaged out). Then legs 1 and 2
    share ``v_z`` and ``d_x``, and leg 3 needs no square root (its ``r = |v_z|``): see
    :func:`_const1s`. Returns ``(p_x, B_x, p_y, B_y, K, G, H, p3_x, B3_x)`` (leg 1's) with
    ``K = p_y^2 + B_y^2``, ``G = 2 p_y B_y``, ``H = 2 B_y``, or ``None`` if the anchors
    are not mirrored (then the generic loop :func:`_const1` is used).
    """
    (p1x, p1y, b1x, b1y), (p2x, p2y, b2x, b2y), (p3x, p3y, b3x, b3y) = leg123
    scale = max(abs(v) for leg in leg123 for v in leg)
    eps = 1e-14 * scale
    if not (
        abs(p1x - p2x) <= eps
        and abs(b1x - b2x) <= eps
        and abs(p1y + p2y) <= eps
        and abs(b1y + b2y) <= eps
        and p3y == 0.0
        and b3y == 0.0
    ):
        return None
    px, bx = 0.5 * (p1x + p2x), 0.5 * (b1x + b2x)
    py, by = 0.5 * (p1y - p2y), 0.5 * (b1y - b2y)
    return (px, bx, py, by, py * py + by * by, 2.0 * py * by, 2.0 * by, p3x, b3x)


def _mirror_second(leg45: tuple) -> tuple | None:
    """Constants of the hot loop of the second mechanism: legs 4 and 5 are mirror images
    (``+-zeta1``, ``+-zeta2``, geometry.md), so they share ``u_z`` and ``d_x``
    (:func:`_const2s`). Returns ``(b_x, p_x, b_y, p_y, K, G, H)`` with ``K = b_y^2 + p_y^2``,
    ``G = 2 p_y b_y``, ``H = 2 p_y`` (leg 4's), or ``None`` if not mirrored."""
    (b4x, b4y, p4x, p4y), (b5x, b5y, p5x, p5y) = leg45
    if not (b4x == b5x and p4x == p5x and b4y == -b5y and p4y == -p5y):
        return None
    return (b4x, p4x, b4y, p4y, b4y * b4y + p4y * p4y, 2.0 * p4y * b4y, 2.0 * p4y)


_consts = per_params_cache(_Consts)
_CONSTS = _consts.store


# ------------------------------------------------------------------------------------
# input helpers
# ------------------------------------------------------------------------------------


def _vector(value: object, n: int, what: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(what, value, f"must be a sequence of {n} numbers") from None
    if arr.shape != (n,):
        raise InputError(what, value, f"must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def _matrix(value: object, ncols: int, what: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(what, value, f"must be an (N, {ncols}) array of numbers") from None
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(what, value, f"must have shape (N, {ncols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def _stroke_violations(k: _Consts, a: Sequence[float]) -> list[tuple[str, float, float, float]]:
    return [
        (ACTUATOR_NAMES[j], float(a[j]), k.low[j], k.high[j])
        for j in range(6)
        if not k.low[j] <= a[j] <= k.high[j]
    ]


# ------------------------------------------------------------------------------------
# central axis (Eq. 1-3, 7, 14)
# ------------------------------------------------------------------------------------


def _rx(a: float) -> np.ndarray:
    c, s = _cos(a), _sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = _cos(a), _sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = _cos(a), _sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True, eq=False)
class CentralFrames:
    """Frames of the central axis (geometry.md, steps 1-8), all in {0}.

    Attributes:
        O0: Centre of Base-1, the world origin (m), shape (3,).
        O2: Origin of Base-2, ``O3 + R3 h2 ez`` (m).
        O3: Centre of Platform-1 (m), Eq. 7.
        O4: Centre of the central-post universal joint, ``O2 + R3 l2 ez`` (m).
        O5: Centre of Platform-2 (m), Eq. 14.
        O6: Tool point (m).
        R3: Orientation of Platform-1 (and of Base-2), ``Rx(t1) Ry(t2)``, shape (3, 3).
        R5: Orientation of Platform-2, ``R3 Ry(t4) Rx(t5)``.
        R6: Orientation of the tool frame {6}, ``R5 Rz(t6)``.
    """

    O0: np.ndarray
    O2: np.ndarray
    O3: np.ndarray
    O4: np.ndarray
    O5: np.ndarray
    O6: np.ndarray
    R3: np.ndarray
    R5: np.ndarray
    R6: np.ndarray

    @property
    def tool(self) -> pin.SE3:
        """The tool frame {6} as ``pin.SE3(R6, O6)`` (Eq. 1)."""
        return pin.SE3(self.R6, self.O6)


def kin_center(params: Params, theta: Sequence[float] | np.ndarray) -> CentralFrames:
    """Forward kinematics of the central axis, ``Kin_center`` (Eq. 1-3, 7, 14).

    The chain of geometry.md: ``R3 = Rx(t1) Ry(t2)``,
    ``O3 = Rx(t1) (cp ez + Ry(t2) t3 ez)`` (Eq. 7), ``O2 = O3 + R3 h2 ez``,
    ``O4 = O2 + R3 l2 ez``, ``R5 = R3 Ry(t4) Rx(t5)``, ``O5 = O4 + R3 Ry(t4) cp ez``
    (Eq. 14), ``R6 = R5 Rz(t6)``, ``O6 = O5 + R6 d6 ez``.

    Args:
        params: Design parameters.
        theta: Central joints ``(t1, t2, t3, t4, t5, t6)`` (rad, rad, m, rad, rad, rad).

    Returns:
        The frames of the central axis in {0}.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    t1, t2, t3, t4, t5, t6 = _vector(theta, 6, "theta").tolist()
    ez = np.array([0.0, 0.0, 1.0])
    cp = params.cp
    rx1 = _rx(t1)
    R3 = rx1 @ _ry(t2)
    O3 = rx1 @ (cp * ez + _ry(t2) @ (t3 * ez))
    O2 = O3 + R3 @ (params.h2 * ez)
    O4 = O2 + R3 @ (params.l2 * ez)
    R34 = R3 @ _ry(t4)
    R5 = R34 @ _rx(t5)
    O5 = O4 + R34 @ (cp * ez)
    R6 = R5 @ _rz(t6)
    O6 = O5 + R6 @ (params.d6 * ez)
    return CentralFrames(np.zeros(3), O2, O3, O4, O5, O6, R3, R5, R6)


# ------------------------------------------------------------------------------------
# leg vectors and leg lengths (Eq. 8, 12, 15, 16)
# ------------------------------------------------------------------------------------


def _legs123(k: _Consts, t1: float, t2: float, t3: float):
    """Leg vectors d_i = P_i - B_i in {0}, i = 1..3, with the intermediate v_z terms."""
    s1, c1, s2, c2 = _sin(t1), _cos(t1), _sin(t2), _cos(t2)
    a = t3 * s2
    b = k.cp + t3 * c2
    out = []
    for px, py, bx, by in k.leg123:
        vz = b - s2 * px
        out.append((a + c2 * px - bx, c1 * py - s1 * vz - by, s1 * py + c1 * vz))
    return out


def _legs45(k: _Consts, t4: float, t5: float):
    """Leg vectors d_i = B_i - P_i in {5}, i = 4, 5 (Eq. 16)."""
    s4, c4, s5, c5 = _sin(t4), _cos(t4), _sin(t5), _cos(t5)
    l2, cp = k.l2, k.cp
    out = []
    for bx, by, px, py in k.leg45:
        uz = s4 * bx - cp - l2 * c4
        out.append((c4 * bx + l2 * s4 - px, c5 * by + s5 * uz - py, c5 * uz - s5 * by))
    return out


def leg_joints(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Passive leg joints and leg lengths from the central joints (inverse of Eq. 8, 15).

    Legs 1-3: ``d = P_i - B_i`` in {0} with ``P_i = O3 + R3 p_i``, and
    ``d = Rx(u1) (cp ez + Ry(u2) L ez)``, hence with ``r = sqrt(d_y^2 + d_z^2)``:
    ``u1 = atan2(-d_y, d_z)``, ``u2 = atan2(d_x, r - cp)``, ``L = hypot(d_x, r - cp)``.

    Legs 4-5: ``d = R5^T (O2 + R3 b_i - O5) - p_i`` in {5} (from P_i to B_i, Eq. 16), and
    ``d = Rx(u1) (-cp ez + Ry(u2) (-L) ez)``, hence ``u1 = atan2(d_y, -d_z)``,
    ``u2 = atan2(-d_x, r - cp)``, ``L = hypot(d_x, r - cp)``.

    Args:
        params: Design parameters.
        theta: Central joints ``(t1..t6)``; ``t6`` plays no role.

    Returns:
        Shape (5, 3): one row ``(leg{i}_u1, leg{i}_u2, L_i)`` per leg (rad, rad, m).

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = _consts(params)
    t = _vector(theta, 6, "theta").tolist()
    cp = k.cp
    rows = []
    for dx, dy, dz in _legs123(k, t[0], t[1], t[2]):
        e = _hypot(dy, dz) - cp
        rows.append((_atan2(-dy, dz), _atan2(dx, e), _hypot(dx, e)))
    for dx, dy, dz in _legs45(k, t[3], t[4]):
        e = _hypot(dy, dz) - cp
        rows.append((_atan2(dy, -dz), _atan2(-dx, e), _hypot(dx, e)))
    return np.array(rows)


def _lengths(k: _Consts, t1: float, t2: float, t3: float, t4: float, t5: float) -> list:
    cp = k.cp
    out = []
    for dx, dy, dz in _legs123(k, t1, t2, t3) + _legs45(k, t4, t5):
        out.append(_hypot(dx, _hypot(dy, dz) - cp))
    return out


def leg_lengths(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Leg lengths ``L1..L5`` from the central joints (geometry.md's ``L(d)``, Eq. 12).

    ``L(d) = sqrt(d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2)`` with ``d`` the leg vector of
    :func:`leg_joints`.

    Args:
        params: Design parameters.
        theta: Central joints ``(t1..t6)``.

    Returns:
        Shape (5,), m.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = _consts(params)
    t = _vector(theta, 6, "theta").tolist()
    return np.array(_lengths(k, *t[:5]))


def actuators_from_central(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Actuator coordinates ``a = (L1..L5, theta6)`` from the central joints.

    Args:
        params: Design parameters.
        theta: Central joints ``(t1..t6)``.

    Returns:
        Shape (6,) (m, ..., m, rad).

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = _consts(params)
    t = _vector(theta, 6, "theta").tolist()
    return np.array([*_lengths(k, *t[:5]), t[5]])


# ------------------------------------------------------------------------------------
# GC equations and their analytic Jacobians (Eq. 9-13, 14-17)
# ------------------------------------------------------------------------------------


def _f1(k: _Consts, t1: float, t2: float, t3: float, Lsq: tuple) -> tuple[float, float, float]:
    """cf_1..cf_3 (m^2) at X1 = (t1, t2, t3); Lsq the squared leg lengths."""
    s1, c1, s2, c2 = _sin(t1), _cos(t1), _sin(t2), _cos(t2)
    cp = k.cp
    a = t3 * s2
    b = cp + t3 * c2
    (p1x, p1y, b1x, b1y), (p2x, p2y, b2x, b2y), (p3x, p3y, b3x, b3y) = k.leg123
    vz = b - s2 * p1x
    dx = a + c2 * p1x - b1x
    dy = c1 * p1y - s1 * vz - b1y
    dz = s1 * p1y + c1 * vz
    e = _sqrt(dy * dy + dz * dz) - cp
    f1 = dx * dx + e * e - Lsq[0]
    vz = b - s2 * p2x
    dx = a + c2 * p2x - b2x
    dy = c1 * p2y - s1 * vz - b2y
    dz = s1 * p2y + c1 * vz
    e = _sqrt(dy * dy + dz * dz) - cp
    f2 = dx * dx + e * e - Lsq[1]
    vz = b - s2 * p3x
    dx = a + c2 * p3x - b3x
    dy = c1 * p3y - s1 * vz - b3y
    dz = s1 * p3y + c1 * vz
    e = _sqrt(dy * dy + dz * dz) - cp
    f3 = dx * dx + e * e - Lsq[2]
    return f1, f2, f3


def _fj1(k: _Consts, t1: float, t2: float, t3: float, Lsq: Sequence[float]):
    """cf_1..cf_3 and their Jacobian rows d cf_i / d(t1, t2, t3).

    With ``v = (t3 s2 + c2 p_x, p_y, cp + t3 c2 - s2 p_x)`` (so ``d = Rx(t1) v - B``),
    ``r = |(d_y, d_z)|``, ``e = r - cp`` and ``g = e / r``:

    * ``d cf / d t1 = 2 g d_z B_y``,
    * ``d cf / d t2 = 2 d_x (t3 c2 - s2 p_x) - 2 g (t3 s2 + c2 p_x) (v_z + s1 B_y)``,
    * ``d cf / d t3 = 2 d_x s2 + 2 g c2 (v_z + s1 B_y)``.
    """
    s1, c1, s2, c2 = _sin(t1), _cos(t1), _sin(t2), _cos(t2)
    cp = k.cp
    a = t3 * s2
    b = cp + t3 * c2
    F = []
    J = []
    for (px, py, bx, by), Li2 in zip(k.leg123, Lsq, strict=True):
        vx = a + c2 * px
        vz = b - s2 * px
        dx = vx - bx
        dy = c1 * py - s1 * vz - by
        dz = s1 * py + c1 * vz
        r = _sqrt(dy * dy + dz * dz)
        e = r - cp
        F.append(dx * dx + e * e - Li2)
        g = 2.0 * e / r
        w = vz + s1 * by
        J.append(
            (g * dz * by, 2.0 * dx * (t3 * c2 - s2 * px) - g * vx * w, 2.0 * dx * s2 + g * c2 * w)
        )
    return F, J


def _f2(k: _Consts, t4: float, t5: float, Lsq: tuple) -> tuple[float, float]:
    """cf_4, cf_5 (m^2) at X2 = (t4, t5)."""
    s4, c4, s5, c5 = _sin(t4), _cos(t4), _sin(t5), _cos(t5)
    l2, cp = k.l2, k.cp
    (b4x, b4y, p4x, p4y), (b5x, b5y, p5x, p5y) = k.leg45
    uz = s4 * b4x - cp - l2 * c4
    dx = c4 * b4x + l2 * s4 - p4x
    dy = c5 * b4y + s5 * uz - p4y
    dz = c5 * uz - s5 * b4y
    e = _sqrt(dy * dy + dz * dz) - cp
    f4 = dx * dx + e * e - Lsq[0]
    uz = s4 * b5x - cp - l2 * c4
    dx = c4 * b5x + l2 * s4 - p5x
    dy = c5 * b5y + s5 * uz - p5y
    dz = c5 * uz - s5 * b5y
    e = _sqrt(dy * dy + dz * dz) - cp
    f5 = dx * dx + e * e - Lsq[1]
    return f4, f5


def _fj2(k: _Consts, t4: float, t5: float, Lsq: Sequence[float]):
    """cf_4, cf_5 and their Jacobian rows d cf_i / d(t4, t5).

    With ``u = Ry(t4)^T (b_i - O5)`` in {2} (``u_x = c4 b_x + l2 s4``, ``u_y = b_y``,
    ``u_z = s4 b_x - cp - l2 c4``), ``d = Rx(t5)^T u - p_i``, ``g = (r - cp) / r``:

    * ``d cf / d t4 = 2 d_x (l2 c4 - s4 b_x) + 2 g u_x (u_z - s5 p_y)``,
    * ``d cf / d t5 = -2 g d_z p_y``.
    """
    s4, c4, s5, c5 = _sin(t4), _cos(t4), _sin(t5), _cos(t5)
    l2, cp = k.l2, k.cp
    F = []
    J = []
    for (bx, by, px, py), Li2 in zip(k.leg45, Lsq, strict=True):
        ux = c4 * bx + l2 * s4
        uz = s4 * bx - cp - l2 * c4
        dx = ux - px
        dy = c5 * by + s5 * uz - py
        dz = c5 * uz - s5 * by
        r = _sqrt(dy * dy + dz * dz)
        e = r - cp
        F.append(dx * dx + e * e - Li2)
        g = 2.0 * e / r
        J.append((2.0 * dx * (l2 * c4 - s4 * bx) + g * ux * (uz - s5 * py), -g * dz * py))
    return F, J


def gc_first(
    params: Params, x1: Sequence[float] | np.ndarray, L123: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GC equations of the first parallel mechanism and their Jacobian (Eq. 9-13).

    For ``i = 1, 2, 3`` with ``d = P_i - B_i`` in {0} (``P_i = O3 + R3 p_i``, Eq. 7-8):
    ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - L_i^2`` (Eq. 12-13: ``sb_i = d_x``,
    ``cb_i = sqrt(ss_i^2 + cc_i^2) - cp`` taking the positive root).

    Args:
        params: Design parameters.
        x1: ``X1 = (t1, t2, t3)`` (rad, rad, m).
        L123: Leg lengths ``L1, L2, L3`` (m).

    Returns:
        ``F`` shape (3,) (m^2) and ``J = dF/dX1`` shape (3, 3) (m^2/rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    t = _vector(x1, 3, "x1").tolist()
    L = _vector(L123, 3, "L123").tolist()
    F, J = _fj1(k, *t, [v * v for v in L])
    return np.array(F), np.array(J)


def gc_second(
    params: Params, x2: Sequence[float] | np.ndarray, L45: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GC equations of the second parallel mechanism and their Jacobian (Eq. 14-17).

    Everything is written in {2}, so the equations do not depend on ``t1..t3`` nor on
    ``h2``: ``O5 = l2 ez + Ry(t4) cp ez``, ``R_2^5 = Ry(t4) Rx(t5)`` (Eq. 14) and the leg
    vector in {5} from ``P_i`` to ``B_i`` is ``d = R_2^5^T (b_i - O5) - p_i`` (Eq. 16); then
    ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - L_i^2`` for ``i = 4, 5`` (Eq. 17).

    Args:
        params: Design parameters.
        x2: ``X2 = (t4, t5)`` (rad).
        L45: Leg lengths ``L4, L5`` (m).

    Returns:
        ``F`` shape (2,) (m^2) and ``J = dF/dX2`` shape (2, 2) (m^2/rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    t = _vector(x2, 2, "x2").tolist()
    L = _vector(L45, 2, "L45").tolist()
    F, J = _fj2(k, *t, [v * v for v in L])
    return np.array(F), np.array(J)


# ------------------------------------------------------------------------------------
# initial values from the simplified DPRA (cp = rP1 = rB2 = 0)
# ------------------------------------------------------------------------------------


def _init1(k: _Consts, L1: float, L2: float, L3: float) -> tuple[float, float, float]:
    s1, s2, s3 = L1 * L1, L2 * L2, L3 * L3
    r1 = s1 - s3 - k.bb[0]
    r2 = s2 - s3 - k.bb[1]
    i11, i12, i21, i22 = k.i1
    x = i11 * r1 + i12 * r2
    y = i21 * r1 + i22 * r2
    ex, ey = x - k.B[0], y - k.B[1]
    z2 = s3 - ex * ex - ey * ey
    z = _sqrt(z2) if z2 > 1e-12 else 1e-6  # spheres do not meet above the base
    t3 = _sqrt(x * x + y * y + z * z)
    return _atan2(-y, z), _asin(x / t3), t3


def _init2(k: _Consts, L4: float, L5: float) -> tuple[float, float]:
    c0, c1, cz, sz = k.init2
    A = (L4 * L4 - c0) / c1
    Bv = (L5 * L5 - c0) / c1
    s4 = -(A + Bv) / (2.0 * cz)
    s4 = (s4 if s4 < 1.0 else 1.0) if s4 > -1.0 else -1.0  # min(1, max(-1, s4))
    c4 = _sqrt(1.0 - s4 * s4)
    s5 = (A - Bv) / (2.0 * sz * c4) if c4 > 1e-12 else 0.0
    s5 = (s5 if s5 < 1.0 else 1.0) if s5 > -1.0 else -1.0
    return _asin(s4), _asin(s5)


def initial_first(params: Params, L123: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X1 = (t1, t2, t3)`` from the simplified DPRA (Eq. 13').

    With ``cp = 0`` and ``rP1 = 0`` all three legs meet at ``O3`` and Eq. 7 becomes
    ``O3 = t3 (s2, -s1 c2, c1 c2)``; the GC equations reduce to three spheres
    ``|O3 - B_i| = L_i`` whose centres lie in the plane ``z = 0``. Subtracting sphere 3
    from spheres 1 and 2 removes ``|O3|^2`` and ``z``:

        2 (B_3 - B_i) . (x, y) = L_i^2 - L_3^2 - |B_i|^2 + |B_3|^2,   i = 1, 2,

    a 2x2 linear system in ``(x, y)`` whose inverse depends on the anchors only (it is
    precomputed). Then ``z = +sqrt(L_3^2 - |(x, y) - B_3|^2)`` (the root above the base),
    and from ``O3 = t3 (s2, -s1 c2, c1 c2)`` with ``|t2| < 90 deg``: ``t3 = |O3|``,
    ``t2 = asin(x / t3)``, ``t1 = atan2(-y, z)``. If the spheres do not meet above the
    base, ``z`` is set to 1 micrometre (the Newton iteration then decides).

    Args:
        params: Design parameters (``cp``, ``rP1``, ``rB2`` are ignored here).
        L123: Leg lengths ``L1, L2, L3`` (m).

    Returns:
        ``(t1, t2, t3)``, shape (3,) (rad, rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    L = _vector(L123, 3, "L123").tolist()
    return np.array(_init1(k, *L))


def initial_second(params: Params, L45: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X2 = (t4, t5)`` from the simplified DPRA (Eq. 17').

    With ``cp = 0`` and ``rB2 = 0`` the legs 4-5 end at ``O2`` and, in {5},
    ``d = Rx(t5)^T Ry(t4)^T (-l2 ez) - p_i = (l2 s4 - p_x, -l2 c4 s5 - p_y, -l2 c4 c5)``,
    so with ``p_i = rP2 (c(zeta2), +-s(zeta2), 0)``:

        L_i^2 = |d|^2 = l2^2 + rP2^2 + 2 l2 rP2 (-s4 c(zeta2) +- c4 s5 s(zeta2)),

    ``+`` for leg 4 and ``-`` for leg 5 (checked against :func:`gc_second` with
    ``cp = rB2 = 0`` in the tests). With ``A_i = (L_i^2 - l2^2 - rP2^2) / (2 l2 rP2)`` this
    is linear in ``s4`` and ``c4 s5``: ``s4 = -(A_4 + A_5) / (2 c(zeta2))``,
    ``c4 s5 = (A_4 - A_5) / (2 s(zeta2))``; hence ``t4 = asin(s4)``,
    ``t5 = asin(c4 s5 / c4)`` (``|t4|, |t5| < 90 deg``; the sines are clipped to
    ``[-1, 1]``).

    Args:
        params: Design parameters (``cp``, ``rB2`` are ignored here).
        L45: Leg lengths ``L4, L5`` (m).

    Returns:
        ``(t4, t5)``, shape (2,) (rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    L = _vector(L45, 2, "L45").tolist()
    return np.array(_init2(k, *L))


# ------------------------------------------------------------------------------------
# Newton iterations (Eq. 18)
# ------------------------------------------------------------------------------------


def _inv3(J) -> tuple | None:
    (a, b, c), (d, e, f), (g, h, i) = J
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    det = a * A + b * B + c * C
    scale = max(abs(a), abs(b), abs(c), abs(d), abs(e), abs(f), abs(g), abs(h), abs(i))
    if not (_isfinite(det) and abs(det) > 1e-14 * scale**3):
        return None
    r = 1.0 / det
    return (
        A * r,
        (c * h - b * i) * r,
        (b * f - c * e) * r,
        B * r,
        (a * i - c * g) * r,
        (c * d - a * f) * r,
        C * r,
        (b * g - a * h) * r,
        (a * e - b * d) * r,
    )


def _inv2(J) -> tuple | None:
    (a, b), (c, d) = J
    det = a * d - b * c
    scale = max(abs(a), abs(b), abs(c), abs(d))
    if not (_isfinite(det) and abs(det) > 1e-14 * scale**2):
        return None
    r = 1.0 / det
    return d * r, -b * r, -c * r, a * r


def _const1(k, x, Lsq, tol, ftol, max_iter):
    """Constant-Jacobian Newton (Eq. 18) on the first mechanism; None if it fails.

    The residuals of :func:`_f1` are inlined (this is the hot loop), using
    ``d_y^2 + d_z^2 = p_y^2 + B_y^2 + v_z^2 - 2 B_y (c1 p_y - s1 v_z)``. The iteration
    converges linearly; with ``s_k`` the step sizes it stops once the step taken from a
    point with ``max |F| <= ftol`` satisfies ``s_k <= tol`` or its remaining-error
    estimate ``s_k^2 / (s_(k-1) - s_k) <= tol`` (``s_k rho / (1 - rho)`` with the observed
    rate ``rho = s_k / s_(k-1)``). The reported residual is that ``max |F|`` (the final
    point's is smaller still).
    """
    t1, t2, t3 = x
    _, J0 = _fj1(k, t1, t2, t3, Lsq)
    inv = _inv3(J0)
    if inv is None:
        return None
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = inv
    cp = k.cp
    (p1x, p1y, b1x, b1y), (p2x, p2y, b2x, b2y), (p3x, p3y, b3x, b3y) = k.leg123
    k1, k2, k3 = p1y * p1y + b1y * b1y, p2y * p2y + b2y * b2y, p3y * p3y + b3y * b3y
    g1, g2, g3 = 2.0 * b1y, 2.0 * b2y, 2.0 * b3y
    q1, q2, q3 = Lsq
    sin, cos, sqrt = _sin, _cos, _sqrt
    prev = math.inf
    for it in range(1, max_iter + 1):
        s1, c1, s2, c2 = sin(t1), cos(t1), sin(t2), cos(t2)
        a = t3 * s2
        b = cp + t3 * c2
        vz = b - s2 * p1x
        dx = a + c2 * p1x - b1x
        e = sqrt(k1 + vz * vz - g1 * (c1 * p1y - s1 * vz)) - cp
        f1 = dx * dx + e * e - q1
        vz = b - s2 * p2x
        dx = a + c2 * p2x - b2x
        e = sqrt(k2 + vz * vz - g2 * (c1 * p2y - s1 * vz)) - cp
        f2 = dx * dx + e * e - q2
        vz = b - s2 * p3x
        dx = a + c2 * p3x - b3x
        e = sqrt(k3 + vz * vz - g3 * (c1 * p3y - s1 * vz)) - cp
        f3 = dx * dx + e * e - q3
        d1 = m11 * f1 + m12 * f2 + m13 * f3
        d2 = m21 * f1 + m22 * f2 + m23 * f3
        d3 = m31 * f1 + m32 * f2 + m33 * f3
        t1 -= d1
        t2 -= d2
        t3 -= d3
        last = max(abs(d1), abs(d2), abs(d3))
        if last <= tol or last * last <= tol * (prev - last):
            fm = max(abs(f1), abs(f2), abs(f3))
            if fm <= ftol:
                return (t1, t2, t3), it, fm
        elif not last < _MAX_STEP:  # divergent, or NaN
            return None
        prev = last
    return None


def _const2(k, x, Lsq, tol, ftol, max_iter):
    """Constant-Jacobian Newton (Eq. 18) on the second mechanism; None if it fails.

    Same stopping rule as :func:`_const1`; residuals of :func:`_f2` inlined, with
    ``d_y^2 + d_z^2 = b_y^2 + p_y^2 + u_z^2 - 2 p_y (c5 b_y + s5 u_z)``.
    """
    t4, t5 = x
    _, J0 = _fj2(k, t4, t5, Lsq)
    inv = _inv2(J0)
    if inv is None:
        return None
    m11, m12, m21, m22 = inv
    l2, cp = k.l2, k.cp
    (b4x, b4y, p4x, p4y), (b5x, b5y, p5x, p5y) = k.leg45
    k4, k5 = b4y * b4y + p4y * p4y, b5y * b5y + p5y * p5y
    g4, g5 = 2.0 * p4y, 2.0 * p5y
    q4, q5 = Lsq
    sin, cos, sqrt = _sin, _cos, _sqrt
    prev = math.inf
    for it in range(1, max_iter + 1):
        s4, c4, s5, c5 = sin(t4), cos(t4), sin(t5), cos(t5)
        w = l2 * s4
        h = cp + l2 * c4
        uz = s4 * b4x - h
        dx = c4 * b4x + w - p4x
        e = sqrt(k4 + uz * uz - g4 * (c5 * b4y + s5 * uz)) - cp
        f4 = dx * dx + e * e - q4
        uz = s4 * b5x - h
        dx = c4 * b5x + w - p5x
        e = sqrt(k5 + uz * uz - g5 * (c5 * b5y + s5 * uz)) - cp
        f5 = dx * dx + e * e - q5
        d4 = m11 * f4 + m12 * f5
        d5 = m21 * f4 + m22 * f5
        t4 -= d4
        t5 -= d5
        last = max(abs(d4), abs(d5))
        if last <= tol or last * last <= tol * (prev - last):
            fm = max(abs(f4), abs(f5))
            if fm <= ftol:
                return (t4, t5), it, fm
        elif not last < _MAX_STEP:
            return None
        prev = last
    return None


def _const1s(k, x, Lsq, tol, ftol, max_iter):
    """:func:`_const1` for mirrored anchors (``k.sym1``, see :func:`_mirror_first`).

    The same iteration (Eq. 18 with the Jacobian of :func:`_fj1` at ``x``, same stopping
    rule) with fewer operations per step: with ``u = K + v_z^2 - G c1`` and
    ``w = H s1 v_z``, ``d_y^2 + d_z^2`` is ``u + w`` for leg 1 and ``u - w`` for leg 2
    (shared ``v_z``, ``d_x``), and ``v_z^2`` for leg 3. ``F(x)`` and ``J0`` are evaluated
    together (the first step uses that ``F``), and ``J0`` (whose ``d cf_3 / d t1`` is 0)
    is inverted inline, as :func:`_inv3` does.
    """
    t1, t2, t3 = x
    cp = k.cp
    px, bx, py, by, K, G, H, p3x, b3x = k.sym1
    q1, q2, q3 = Lsq
    sin, cos, sqrt = _sin, _cos, _sqrt
    s1 = sin(t1)
    c1 = cos(t1)
    s2 = sin(t2)
    c2 = cos(t2)
    # F and J0 = dF/dX1 at x (the formulas of _fj1, legs 1 and 2 mirrored)
    a = t3 * s2
    b = cp + t3 * c2
    tc = t3 * c2
    vx = a + c2 * px
    vz = b - s2 * px
    dx = vx - bx
    A2 = 2.0 * dx * (tc - s2 * px)
    A3 = 2.0 * dx * s2
    c1py, s1py, s1by = c1 * py, s1 * py, s1 * by
    dy = c1py - s1 * vz - by
    dz = s1py + c1 * vz
    r = sqrt(dy * dy + dz * dz)
    e = r - cp
    f1 = dx * dx + e * e - q1
    g = 2.0 * e / r
    w = vz + s1by
    j11, j12, j13 = g * dz * by, A2 - g * vx * w, A3 + g * c2 * w
    dy = -c1py - s1 * vz + by
    dz = c1 * vz - s1py
    r = sqrt(dy * dy + dz * dz)
    e = r - cp
    f2 = dx * dx + e * e - q2
    g = 2.0 * e / r
    w = vz - s1by
    j21, j22, j23 = -g * dz * by, A2 - g * vx * w, A3 + g * c2 * w
    vx = a + c2 * p3x
    vz = b - s2 * p3x
    dx = vx - b3x
    r = abs(vz)
    e = r - cp
    f3 = dx * dx + e * e - q3
    g = 2.0 * e / r
    j32, j33 = 2.0 * dx * (tc - s2 * p3x) - g * vx * vz, 2.0 * dx * s2 + g * c2 * vz
    # inverse of J0 (j31 = 0): the adjugate of _inv3
    A = j22 * j33 - j23 * j32
    B = -(j21 * j33)
    C = j21 * j32
    det = j11 * A + j12 * B + j13 * C
    scale = max(abs(j11), abs(j12), abs(j13), abs(j21), abs(j22), abs(j23), abs(j32), abs(j33))
    if not (_isfinite(det) and abs(det) > 1e-14 * scale**3):
        return None
    ri = 1.0 / det
    m11 = A * ri
    m12 = (j13 * j32 - j12 * j33) * ri
    m13 = (j12 * j23 - j13 * j22) * ri
    m21 = B * ri
    m22 = (j11 * j33) * ri
    m23 = (j13 * j21 - j11 * j23) * ri
    m31 = C * ri
    m32 = -(j11 * j32) * ri
    m33 = (j11 * j22 - j12 * j21) * ri
    maxstep = _MAX_STEP
    prev = math.inf
    for it in range(1, max_iter + 1):
        d1 = m11 * f1 + m12 * f2 + m13 * f3
        d2 = m21 * f1 + m22 * f2 + m23 * f3
        d3 = m31 * f1 + m32 * f2 + m33 * f3
        t1 -= d1
        t2 -= d2
        t3 -= d3
        last = d1 if d1 > 0.0 else -d1
        v = d2 if d2 > 0.0 else -d2
        if v > last:
            last = v
        v = d3 if d3 > 0.0 else -d3
        if v > last:
            last = v
        if last <= tol or last * last <= tol * (prev - last):
            fm = max(abs(f1), abs(f2), abs(f3))
            if fm <= ftol and _isfinite(t1 + t2 + t3):
                return (t1, t2, t3), it, fm
        elif not last < maxstep:  # divergent, or NaN
            return None
        prev = last
        s1 = sin(t1)
        c1 = cos(t1)
        s2 = sin(t2)
        c2 = cos(t2)
        a = t3 * s2
        b = cp + t3 * c2
        vz = b - s2 * px
        dx = a + c2 * px - bx
        u = K + vz * vz - G * c1
        w = H * s1 * vz
        dd = dx * dx
        e = sqrt(u + w) - cp
        f1 = dd + e * e - q1
        e = sqrt(u - w) - cp
        f2 = dd + e * e - q2
        vz = b - s2 * p3x
        dx = a + c2 * p3x - b3x
        e = (vz if vz > 0.0 else -vz) - cp
        f3 = dx * dx + e * e - q3
    return None


def _const2s(k, x, Lsq, tol, ftol, max_iter):
    """:func:`_const2` for mirrored legs 4-5 (``k.sym2``, see :func:`_mirror_second`).

    With ``u = K + u_z^2 - G c5`` and ``w = H s5 u_z``, ``d_y^2 + d_z^2`` is ``u - w`` for
    leg 4 and ``u + w`` for leg 5 (shared ``u_z``, ``d_x``); ``F(x)`` and ``J0`` (the
    formulas of :func:`_fj2`) are evaluated together, ``J0`` inverted inline.
    """
    t4, t5 = x
    l2, cp = k.l2, k.cp
    bx, px, by, py, K, G, H = k.sym2
    q4, q5 = Lsq
    sin, cos, sqrt = _sin, _cos, _sqrt
    s4 = sin(t4)
    c4 = cos(t4)
    s5 = sin(t5)
    c5 = cos(t5)
    ux = c4 * bx + l2 * s4
    uz = s4 * bx - (cp + l2 * c4)
    dx = ux - px
    A1 = 2.0 * dx * (l2 * c4 - s4 * bx)
    c5by, s5by, s5py = c5 * by, s5 * by, s5 * py
    c5uz, s5uz = c5 * uz, s5 * uz
    dy = c5by + s5uz - py
    dz = c5uz - s5by
    r = sqrt(dy * dy + dz * dz)
    e = r - cp
    f4 = dx * dx + e * e - q4
    g = 2.0 * e / r
    j11, j12 = A1 + g * ux * (uz - s5py), -g * dz * py
    dy = s5uz - c5by + py
    dz = c5uz + s5by
    r = sqrt(dy * dy + dz * dz)
    e = r - cp
    f5 = dx * dx + e * e - q5
    g = 2.0 * e / r
    j21, j22 = A1 + g * ux * (uz + s5py), g * dz * py
    det = j11 * j22 - j12 * j21
    scale = max(abs(j11), abs(j12), abs(j21), abs(j22))
    if not (_isfinite(det) and abs(det) > 1e-14 * scale**2):
        return None
    ri = 1.0 / det
    m11, m12, m21, m22 = j22 * ri, -j12 * ri, -j21 * ri, j11 * ri
    maxstep = _MAX_STEP
    prev = math.inf
    for it in range(1, max_iter + 1):
        d4 = m11 * f4 + m12 * f5
        d5 = m21 * f4 + m22 * f5
        t4 -= d4
        t5 -= d5
        last = d4 if d4 > 0.0 else -d4
        v = d5 if d5 > 0.0 else -d5
        if v > last:
            last = v
        if last <= tol or last * last <= tol * (prev - last):
            fm = max(abs(f4), abs(f5))
            if fm <= ftol and _isfinite(t4 + t5):
                return (t4, t5), it, fm
        elif not last < maxstep:
            return None
        prev = last
        s4 = sin(t4)
        c4 = cos(t4)
        s5 = sin(t5)
        c5 = cos(t5)
        lc = cp + l2 * c4
        uz = s4 * bx - lc
        dx = c4 * bx + l2 * s4 - px
        u = K + uz * uz - G * c5
        w = H * s5 * uz
        dd = dx * dx
        e = sqrt(u - w) - cp
        f4 = dd + e * e - q4
        e = sqrt(u + w) - cp
        f5 = dd + e * e - q5
    return None


def _line_search(fj, f, inv, x, Lsq, tol, ftol, max_iter):
    """Full Newton with a backtracking (Armijo) line search on 0.5 |F|^2.

    Returns ``(x, iterations, max|F|)`` or ``(None, iterations, max|F|)`` on failure.
    """
    x = list(x)
    n = len(x)
    last = math.inf
    fm = math.inf
    for it in range(max_iter + 1):
        F, J = fj(*x, Lsq)
        fm = max(abs(v) for v in F)
        if not _isfinite(fm):
            return None, it, fm
        if fm <= ftol and last <= tol:
            return tuple(x), it, fm
        if it == max_iter:
            return None, it, fm
        m = inv(J)
        if m is None:
            return None, it, fm
        step = [sum(m[r * n + c] * F[c] for c in range(n)) for r in range(n)]
        merit = sum(v * v for v in F)
        lam = 1.0
        while True:
            trial = [x[r] - lam * step[r] for r in range(n)]
            Ft = f(*trial, Lsq)
            mt = sum(v * v for v in Ft)
            if mt <= (1.0 - 1e-4 * lam) * merit or lam < 1e-10:
                break
            lam *= 0.5
        x = trial
        last = lam * max(abs(v) for v in step)
    return None, max_iter, fm  # pragma: no cover


def _warm_ok1(x) -> bool:
    t1, t2, t3 = x
    return -_HALF_PI < t1 < _HALF_PI and -_HALF_PI < t2 < _HALF_PI and t3 > 0.0


def _solve1(k, L, tol, ftol, max_iter, warm=None):
    """First mechanism: ``(x, iterations, residual, method)``; raises NoAssemblyError.

    ``warm``: a previous ``(t1, t2, t3)`` to start the constant-Jacobian iteration from
    (its Jacobian is then evaluated there); if that fails, or ends outside
    ``|t1|, |t2| < 90 deg``, ``t3 > 0``, the cold start follows.
    """
    Lsq = (L[0] * L[0], L[1] * L[1], L[2] * L[2])
    const = _const1 if k.sym1 is None else _const1s
    if warm is not None:
        res = const(k, warm, Lsq, tol, ftol, max_iter)
        if res is not None and _warm_ok1(res[0]):
            return (*res, METHOD_WARM)
    x0 = _init1(k, L[0], L[1], L[2])
    res = const(k, x0, Lsq, tol, ftol, max_iter)
    if res is not None:
        return (*res, METHOD_CONSTANT)
    x, it, fm = _line_search(
        lambda a, b, c, s: _fj1(k, a, b, c, s),
        lambda a, b, c, s: _f1(k, a, b, c, s),
        _inv3,
        x0,
        Lsq,
        tol,
        ftol,
        max(2 * max_iter, _FALLBACK_MIN_ITER),
    )
    if x is None:
        raise NoAssemblyError("first", L[:3], it, fm, ftol)
    return x, it, fm, METHOD_FALLBACK


def _solve2(k, L, tol, ftol, max_iter, warm=None):
    """Second mechanism: ``(x, iterations, residual, method)``; raises NoAssemblyError.

    ``warm``: a previous ``(t4, t5)``, as in :func:`_solve1` (kept if ``|t4|, |t5| < 90
    deg``).
    """
    Lsq = (L[3] * L[3], L[4] * L[4])
    const = _const2 if k.sym2 is None else _const2s
    if warm is not None:
        res = const(k, warm, Lsq, tol, ftol, max_iter)
        if (
            res is not None
            and -_HALF_PI < res[0][0] < _HALF_PI
            and -_HALF_PI < res[0][1] < _HALF_PI
        ):
            return (*res, METHOD_WARM)
    x0 = _init2(k, L[3], L[4])
    res = const(k, x0, Lsq, tol, ftol, max_iter)
    if res is not None:
        return (*res, METHOD_CONSTANT)
    x, it, fm = _line_search(
        lambda a, b, s: _fj2(k, a, b, s),
        lambda a, b, s: _f2(k, a, b, s),
        _inv2,
        x0,
        Lsq,
        tol,
        ftol,
        max(2 * max_iter, _FALLBACK_MIN_ITER),
    )
    if x is None:
        raise NoAssemblyError("second", L[3:5], it, fm, ftol)
    return x, it, fm, METHOD_FALLBACK


def _tool(k: _Consts, t1, t2, t3, t4, t5, t6):
    """R6 (row-major 9-tuple) and O6 of the tool by the closed form of geometry.md.

    ``R6 = Rx(t1) M`` with ``M = Ry(t2 + t4) Rx(t5) Rz(t6)``, and
    ``O5 = Rx(t1) (rho s2 + cp s_a, 0, cp + rho c2 + cp c_a)`` with
    ``rho = t3 + h2 + l2``, ``a = t2 + t4``; ``O6 = O5 + d6 R6 ez``.
    """
    al = t2 + t4
    sa, ca = _sin(al), _cos(al)
    sb, cb = _sin(t5), _cos(t5)
    sg, cg = _sin(t6), _cos(t6)
    s1, c1 = _sin(t1), _cos(t1)
    s2, c2 = _sin(t2), _cos(t2)
    sasb, casb = sa * sb, ca * sb
    m00 = ca * cg + sasb * sg
    m01 = sasb * cg - ca * sg
    m02 = sa * cb
    m10, m11, m12 = cb * sg, cb * cg, -sb
    m20 = casb * sg - sa * cg
    m21 = sa * sg + casb * cg
    m22 = ca * cb
    R = (
        m00,
        m01,
        m02,
        c1 * m10 - s1 * m20,
        c1 * m11 - s1 * m21,
        c1 * m12 - s1 * m22,
        s1 * m10 + c1 * m20,
        s1 * m11 + c1 * m21,
        s1 * m12 + c1 * m22,
    )
    cp, rho, d6 = k.cp, t3 + k.rho0, k.d6
    wx = rho * s2 + cp * sa
    wz = cp + rho * c2 + cp * ca
    O = (wx + d6 * R[2], -s1 * wz + d6 * R[5], c1 * wz + d6 * R[8])
    return R, O


class DirectKinematicsResult:
    """Result of :func:`direct_kinematics` (read-only).

    Attributes:
        pose: The tool frame {6} in {0} (``pin.SE3``; translation m).
        central_joints: ``(t1..t6)`` (rad, rad, m, rad, rad, rad), shape (6,).
        actuators: The input ``a = (L1..L5, theta6)``, shape (6,).
        iterations: Newton iterations of the first and of the second mechanism.
        residual: ``max |cf_i|`` over the five GC equations at the solution (m^2).
        methods: Solver path of each mechanism: ``"constant-jacobian"`` (Eq. 18 from the
            simplified-DPRA initial value), ``"constant-jacobian (warm)"`` (Eq. 18 from the
            ``initial`` joints) or ``"newton-line-search"`` (the fallback).
        params: The design parameters used (for :attr:`leg_joints`).
        within_limits: Whether the solution respects every joint limit
            (:mod:`dpra_pin.limits`: strokes, central and leg U-joints, spherical cones).
            Outside them the Newton iteration may have landed on another assembly mode.
        limits: The full :class:`~dpra_pin.limits.LimitReport` (margins per joint).

    The arrays and the ``pin.SE3`` are built on first access (the control loop often
    needs only :attr:`central_joints`), then cached; they are the same objects on every
    access, as attributes of a frozen dataclass would be.
    """

    __slots__ = (
        "_O",
        "_R",
        "_a",
        "_actuators",
        "_central",
        "_iterations",
        "_legs",
        "_limits",
        "_methods",
        "_params",
        "_pose",
        "_residual",
        "_t",
    )

    def __init__(
        self,
        pose: pin.SE3,
        central_joints: np.ndarray,
        actuators: np.ndarray,
        iterations: tuple[int, int],
        residual: float,
        methods: tuple[str, str],
        params: Params,
    ) -> None:
        self._R = self._O = self._t = self._a = self._legs = self._limits = None
        self._pose = pose
        self._central = central_joints
        self._actuators = actuators
        self._iterations = iterations
        self._residual = residual
        self._methods = methods
        self._params = params

    @property
    def pose(self) -> pin.SE3:
        p = self._pose
        if p is None:
            p = self._pose = pin.SE3(np.array(self._R).reshape(3, 3), np.array(self._O))
        return p

    @property
    def central_joints(self) -> np.ndarray:
        c = self._central
        if c is None:
            c = self._central = np.array(self._t)
        return c

    @property
    def actuators(self) -> np.ndarray:
        c = self._actuators
        if c is None:
            c = self._actuators = np.array(self._a)
        return c

    @property
    def iterations(self) -> tuple[int, int]:
        return self._iterations

    @property
    def residual(self) -> float:
        return self._residual

    @property
    def methods(self) -> tuple[str, str]:
        return self._methods

    @property
    def params(self) -> Params:
        return self._params

    @property
    def method(self) -> str:
        """The worse of the two solver paths (fallback, then cold, then warm)."""
        m = self._methods
        if METHOD_FALLBACK in m:
            return METHOD_FALLBACK
        return METHOD_CONSTANT if METHOD_CONSTANT in m else METHOD_WARM

    @property
    def leg_joints(self) -> np.ndarray:
        """Passive leg joints ``(u1, u2, L)`` per leg, shape (5, 3) (see :func:`leg_joints`).

        Together with :attr:`central_joints` this is the full 21-joint configuration.
        """
        q = self._legs
        if q is None:
            q = self._legs = leg_joints(self._params, self.central_joints)
        return q

    @property
    def limits(self):
        """The :class:`~dpra_pin.limits.LimitReport` of the solution (built on access)."""
        r = self._limits
        if r is None:
            r = self._limits = check_limits(self._params, self.central_joints, self.leg_joints)
        return r

    @property
    def within_limits(self) -> bool:
        """Whether the solution respects every joint limit (see :attr:`limits`)."""
        return self.limits.within_limits

    def __repr__(self) -> str:
        return (
            f"DirectKinematicsResult(pose={self.pose!r}, central_joints={self.central_joints!r}, "
            f"actuators={self.actuators!r}, iterations={self._iterations!r}, "
            f"residual={self._residual!r}, methods={self._methods!r})"
        )


_new_result = DirectKinematicsResult.__new__


def _initial(initial: object) -> list:
    """``(t1..t5)`` from a 5- or 6-vector of central joints (``t6`` is ignored)."""
    if type(initial) is np.ndarray and initial.dtype == np.float64 and initial.ndim == 1:
        x = initial.tolist()
    else:
        try:
            x = np.asarray(initial, dtype=float).tolist()
        except (TypeError, ValueError):
            raise InputError("initial", initial, "must be 5 or 6 central joints") from None
    if type(x) is not list or len(x) not in (5, 6) or type(x[0]) is list:
        raise InputError("initial", initial, "must have shape (5,) or (6,): theta1..theta5(6)")
    if not _isfinite(x[0] + x[1] + x[2] + x[3] + x[4]):
        raise InputError("initial", initial, "must be finite")
    return x


def direct_kinematics(
    params: Params,
    a: Sequence[float] | np.ndarray,
    *,
    initial: Sequence[float] | np.ndarray | None = None,
    tol: float = DEFAULT_TOL,
    ftol: float = DEFAULT_FTOL,
    max_iter: int = DEFAULT_MAX_ITER,
) -> DirectKinematicsResult:
    """Direct kinematics of the DPRA by the paper's method (section 3, Eq. 18).

    1. Initial values ``X1^0``, ``X2^0`` from the simplified DPRA
       (:func:`initial_first`, :func:`initial_second`).
    2. For each mechanism, the Jacobian of the full GC equations is evaluated once at the
       initial value and inverted once (a hand-written 3x3 / 2x2 inverse), and
       ``X <- X - J0^-1 F(X)`` is repeated until ``max |step| <= tol`` and
       ``max |F| <= ftol`` (Eq. 18 with a constant matrix, as the paper does after Merlet).
    3. If that does not converge within ``max_iter`` iterations (divergence, NaN, a
       singular ``J0``), full Newton with a backtracking line search restarts from the
       initial value (up to ``max(2 max_iter, 100)`` iterations).
    4. ``Kin_center(t1..t6)`` (Eq. 1) gives the tool pose.

    Warm start (tracking in a control loop): with ``initial`` = the previous cycle's
    central joints, step 2 starts from ``X^0 = initial`` instead (the constant Jacobian is
    evaluated there: still Eq. 18, with a better initial value, so fewer iterations). If
    that fails for a mechanism, or ends outside ``|t1|, |t2|, |t4|, |t5| < 90 deg``,
    ``t3 > 0``, that mechanism is solved cold (steps 1-3). The methods then read
    ``"constant-jacobian (warm)"``.

    The hot loops use the mirror symmetry of the anchors (legs 1-2 and 4-5,
    geometry.md) to share terms between legs; the iteration, its Jacobian and its
    stopping rule are unchanged. The ``pose`` and the arrays of the result are built
    lazily.

    Args:
        params: Design parameters.
        a: Actuator coordinates ``(L1, L2, L3, L4, L5, theta6)`` (m, rad), shape (6,).
        initial: Optional warm start: ``(t1..t5)`` or ``(t1..t6)`` (``t6`` is ignored).
        tol: Step tolerance (inf-norm; m for ``t3``, rad otherwise).
        ftol: Residual tolerance on ``max |cf_i|`` (m^2).
        max_iter: Iteration bound of the constant-Jacobian phase.

    Returns:
        The pose, the central joints, iteration counts, residual and solver paths.

    Raises:
        InputError: ``a`` is not 6 finite numbers, or ``initial`` is malformed.
        OutOfStrokeError: An actuator is outside its stroke (each one is listed).
        NoAssemblyError: Even the line-search fallback did not converge (e.g. leg
            lengths that no configuration of the mechanism realises).
    """
    k = _CONSTS.get(id(params))
    if k is None or k.params is not params:
        k = _consts(params)
    if type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (6,):
        av = a.tolist()
    else:
        av = _vector(a, 6, "a").tolist()
    a0, a1, a2, a3, a4, t6 = av
    low, high = k.low, k.high
    if not (
        low[0] <= a0 <= high[0]
        and low[1] <= a1 <= high[1]
        and low[2] <= a2 <= high[2]
        and low[3] <= a3 <= high[3]
        and low[4] <= a4 <= high[4]
        and low[5] <= t6 <= high[5]
    ):
        if not _isfinite(a0 + a1 + a2 + a3 + a4 + t6):
            raise InputError("a", a, "must be finite")
        raise OutOfStrokeError(_stroke_violations(k, av))
    if k.sym1 is not None and k.sym2 is not None:
        # _solve1 / _solve2 inline for mirrored anchors (no result tuples to repack)
        Lsq1 = (a0 * a0, a1 * a1, a2 * a2)
        Lsq2 = (a3 * a3, a4 * a4)
        res1 = res2 = None
        if initial is not None:
            x = _initial(initial)
            res1 = _const1s(k, x[0:3], Lsq1, tol, ftol, max_iter)
            if res1 is not None and not _warm_ok1(res1[0]):
                res1 = None
            res2 = _const2s(k, x[3:5], Lsq2, tol, ftol, max_iter)
            if res2 is not None and not (
                -_HALF_PI < res2[0][0] < _HALF_PI and -_HALF_PI < res2[0][1] < _HALF_PI
            ):
                res2 = None
        m1 = m2 = METHOD_WARM
        if res1 is None:
            m1 = METHOD_CONSTANT
            res1 = _const1s(k, _init1(k, a0, a1, a2), Lsq1, tol, ftol, max_iter)
        if res1 is None:
            x1, it1, r1, m1 = _solve1(k, av, tol, ftol, max_iter)
        else:
            x1, it1, r1 = res1
        if res2 is None:
            m2 = METHOD_CONSTANT
            res2 = _const2s(k, _init2(k, a3, a4), Lsq2, tol, ftol, max_iter)
        if res2 is None:
            x2, it2, r2, m2 = _solve2(k, av, tol, ftol, max_iter)
        else:
            x2, it2, r2 = res2
    else:
        if initial is None:
            w1 = w2 = None
        else:
            x = _initial(initial)
            w1, w2 = x[0:3], x[3:5]
        x1, it1, r1, m1 = _solve1(k, av, tol, ftol, max_iter, w1)
        x2, it2, r2, m2 = _solve2(k, av, tol, ftol, max_iter, w2)
    t = [x1[0], x1[1], x1[2], x2[0], x2[1], t6]
    res = _new_result(DirectKinematicsResult)
    res._R, res._O = _tool(k, t[0], t[1], t[2], t[3], t[4], t6)
    res._t = t
    res._a = av
    res._pose = res._central = res._actuators = res._legs = res._limits = None
    res._iterations = (it1, it2)
    res._residual = r1 if r1 > r2 else r2
    res._methods = (m1, m2)
    res._params = params
    return res


# ------------------------------------------------------------------------------------
# inverse kinematics (closed form)
# ------------------------------------------------------------------------------------


def _pose_parts(pose: object) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(pose, pin.SE3):
        p, R = np.array(pose.translation, dtype=float), np.array(pose.rotation, dtype=float)
    else:
        try:
            p_in, R_in = pose  # type: ignore[misc]
        except (TypeError, ValueError):
            raise InputError(
                "pose", pose, "must be a pin.SE3 or a (position (3,), rotation (3, 3)) pair"
            ) from None
        p = _vector(p_in, 3, "pose position")
        try:
            R = np.asarray(R_in, dtype=float)
        except (TypeError, ValueError):
            raise InputError("pose rotation", R_in, "must be a 3x3 matrix") from None
        if R.shape != (3, 3):
            raise InputError("pose rotation", R_in, f"must have shape (3, 3), got {R.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
        raise InputError("pose", pose, "must be finite")
    if np.max(np.abs(R.T @ R - np.eye(3))) > 1e-9 or np.linalg.det(R) < 0:
        raise InputError("pose rotation", R, "must be a rotation matrix (orthonormal, det +1)")
    return p, R


def pose_from_xyzrpy(x: float, y: float, z: float, roll: float, pitch: float, yaw: float):
    """A tool pose from a position and roll-pitch-yaw angles.

    Args:
        x, y, z: Position of the tool point O6 in {0} (m).
        roll, pitch, yaw: ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (rad), via
            ``pin.rpy.rpyToMatrix``.

    Returns:
        ``pin.SE3``.

    Raises:
        InputError: A non-finite value.
    """
    v = _vector([x, y, z, roll, pitch, yaw], 6, "xyzrpy")
    return pin.SE3(pin.rpy.rpyToMatrix(float(v[3]), float(v[4]), float(v[5])), v[:3].copy())


@dataclass(frozen=True, eq=False)
class InverseKinematicsResult:
    """Result of :func:`inverse_kinematics`.

    Attributes:
        actuators: ``a = (L1..L5, theta6)`` (m, rad), shape (6,).
        central_joints: ``(t1..t6)`` (rad, rad, m, rad, rad, rad), shape (6,).
    """

    actuators: np.ndarray
    central_joints: np.ndarray


def _ik_central(k: _Consts, p: np.ndarray, R: np.ndarray):
    """Central joints from a tool pose; returns (theta, None) or (None, reason, value)."""
    d6, cp = k.d6, k.cp
    R = R.tolist()
    o5x = p[0] - d6 * R[0][2]
    o5y = p[1] - d6 * R[1][2]
    o5z = p[2] - d6 * R[2][2]
    if not o5z > 0.0:
        return None, "O5_z <= 0: theta1 would be beyond +-90 deg", o5z
    t1 = _atan2(-o5y, o5z)
    s1, c1 = _sin(t1), _cos(t1)
    # M = Rx(t1)^T R6 = Ry(alpha) Rx(t5) Rz(t6)
    m02 = R[0][2]
    m10, m11, m12 = (c1 * R[1][j] + s1 * R[2][j] for j in range(3))
    m22 = -s1 * R[1][2] + c1 * R[2][2]
    cb = _hypot(m02, m22)
    if cb < 1e-9:
        return None, "theta5 = +-90 deg (gimbal lock of the central post joint)", -m12
    alpha = _atan2(m02, m22)
    t5 = _atan2(-m12, cb)
    t6 = _atan2(m10, m11)
    n = _hypot(o5y, o5z)
    vx = o5x - cp * _sin(alpha)
    vz = n - cp - cp * _cos(alpha)
    if not vz > 0.0:
        return None, "theta2 would be beyond +-90 deg", _atan2(vx, vz)
    t2 = _atan2(vx, vz)
    t3 = _hypot(vx, vz) - k.rho0
    if not t3 > 0.0:
        return None, "theta3 <= 0 (the tool is too close to the base)", t3
    t4 = math.remainder(alpha - t2, 2.0 * math.pi)
    if not abs(t4) < _HALF_PI:
        return None, "theta4 would be beyond +-90 deg", t4
    return (t1, t2, t3, t4, t5, t6), None, None


def _leg_validity(k: _Consts, t) -> tuple[int, float] | None:
    cp = k.cp
    legs = _legs123(k, t[0], t[1], t[2]) + _legs45(k, t[3], t[4])
    for i, (_, dy, dz) in enumerate(legs):
        e = _hypot(dy, dz) - cp
        if not e > 0.0:
            return i + 1, e
    return None


def inverse_kinematics(
    params: Params, pose: object, *, check_strokes: bool = True
) -> InverseKinematicsResult:
    """Exact closed-form inverse kinematics of the DPRA.

    Derivation (geometry.md): ``O5 = O6 - R6 d6 ez``. By the chain,
    ``O5 = Rx(t1) [cp ez + (t3 + h2 + l2) Ry(t2) ez + cp Ry(t2 + t4) ez]`` and the
    bracket has a zero y component, so ``t1 = atan2(-O5_y, O5_z)`` (this needs
    ``O5_z > 0``, i.e. ``|t1| < 90 deg``). Next
    ``M = Rx(t1)^T R6 = Ry(alpha) Rx(t5) Rz(t6)`` with ``alpha = t2 + t4``, whose third
    column is ``M ez = (c5 s_alpha, -s5, c5 c_alpha)`` and second row is
    ``(c5 s6, c5 c6, -s5)``: with ``c5 > 0``, ``alpha = atan2(M_02, M_22)``,
    ``t5 = atan2(-M_12, hypot(M_02, M_22))`` (= ``asin(-M_12)``) and
    ``t6 = atan2(M_10, M_11)``. Then
    ``v = Rx(t1)^T O5 - cp ez - cp Ry(alpha) ez = rho (s2, 0, c2)`` with
    ``rho = t3 + h2 + l2``: ``t2 = atan2(v_x, v_z)``, ``t3 = |v| - h2 - l2``,
    ``t4 = alpha - t2`` (wrapped to ``(-pi, pi]``). Finally the actuators are the leg
    lengths of :func:`leg_lengths` and ``theta6 = t6``.

    Args:
        params: Design parameters.
        pose: The tool frame {6}: a ``pin.SE3`` or a ``(position (3,), rotation (3, 3))``
            pair (m).
        check_strokes: Raise :class:`OutOfStrokeError` if an actuator is out of stroke.

    Returns:
        Actuators and central joints.

    Raises:
        InputError: A malformed pose or a rotation that is not orthonormal.
        UnreachablePoseError: ``O5_z <= 0``, ``t5 = +-90 deg``, ``|t2|`` or ``|t4|`` at or
            beyond 90 deg, ``t3 <= 0``, or a leg whose second U-joint angle would be
            beyond 90 deg (``sqrt(d_y^2 + d_z^2) <= cp``).
        OutOfStrokeError: With ``check_strokes``, one entry per actuator out of stroke.
    """
    k = _consts(params)
    p, R = _pose_parts(pose)
    t, reason, value = _ik_central(k, p.tolist(), R)
    if t is None:
        raise UnreachablePoseError(reason, value)
    bad = _leg_validity(k, t)
    if bad is not None:
        raise UnreachablePoseError(
            f"leg {bad[0]}: its second U-joint angle would be beyond +-90 deg", bad[1]
        )
    a = [*_lengths(k, *t[:5]), t[5]]
    if check_strokes:
        viol = _stroke_violations(k, a)
        if viol:
            raise OutOfStrokeError(viol)
    return InverseKinematicsResult(np.array(a), np.array(t))


# ------------------------------------------------------------------------------------
# vectorised batch versions
# ------------------------------------------------------------------------------------


def _legs123_batch(k: _Consts, t1, t2, t3):
    s1, c1, s2, c2 = np.sin(t1), np.cos(t1), np.sin(t2), np.cos(t2)
    a = t3 * s2
    b = k.cp + t3 * c2
    out = []
    for px, py, bx, by in k.leg123:
        vz = b - s2 * px
        out.append((a + c2 * px - bx, c1 * py - s1 * vz - by, s1 * py + c1 * vz))
    return out


def _legs45_batch(k: _Consts, t4, t5):
    s4, c4, s5, c5 = np.sin(t4), np.cos(t4), np.sin(t5), np.cos(t5)
    l2, cp = k.l2, k.cp
    out = []
    for bx, by, px, py in k.leg45:
        uz = s4 * bx - cp - l2 * c4
        out.append((c4 * bx + l2 * s4 - px, c5 * by + s5 * uz - py, c5 * uz - s5 * by))
    return out


def _lengths_batch(k: _Consts, t1, t2, t3, t4, t5) -> np.ndarray:
    cp = k.cp
    cols = [
        np.hypot(dx, np.hypot(dy, dz) - cp)
        for dx, dy, dz in _legs123_batch(k, t1, t2, t3) + _legs45_batch(k, t4, t5)
    ]
    return np.stack(cols, axis=1)


def leg_lengths_batch(params: Params, theta: np.ndarray) -> np.ndarray:
    """Vectorised :func:`leg_lengths`.

    Args:
        params: Design parameters.
        theta: Central joints, shape (N, 6).

    Returns:
        Leg lengths, shape (N, 5) (m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    th = _matrix(theta, 6, "theta")
    return _lengths_batch(k, *th[:, :5].T)


def leg_joints_batch(params: Params, theta: np.ndarray) -> np.ndarray:
    """Vectorised :func:`leg_joints`.

    Args:
        params: Design parameters.
        theta: Central joints, shape (N, 6).

    Returns:
        Shape (N, 5, 3): ``(leg{i}_u1, leg{i}_u2, L_i)`` per sample and leg.

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = _consts(params)
    th = _matrix(theta, 6, "theta")
    cp = k.cp
    out = np.empty((th.shape[0], 5, 3))
    legs = _legs123_batch(k, *th[:, :3].T) + _legs45_batch(k, *th[:, 3:5].T)
    for i, (dx, dy, dz) in enumerate(legs):
        e = np.hypot(dy, dz) - cp
        out[:, i, 0] = np.arctan2(-dy, dz) if i < 3 else np.arctan2(dy, -dz)
        out[:, i, 1] = np.arctan2(dx, e) if i < 3 else np.arctan2(-dx, e)
        out[:, i, 2] = np.hypot(dx, e)
    return out


def _f1_batch(k, t1, t2, t3, Lsq, want_j=False):
    s1, c1, s2, c2 = np.sin(t1), np.cos(t1), np.sin(t2), np.cos(t2)
    cp = k.cp
    a = t3 * s2
    b = cp + t3 * c2
    F, J = [], []
    for (px, py, bx, by), Li2 in zip(k.leg123, Lsq, strict=True):
        vx = a + c2 * px
        vz = b - s2 * px
        dx = vx - bx
        if not want_j:  # the formula of the scalar hot loop (_const1)
            e = np.sqrt((py * py + by * by) + vz * vz - (2.0 * by) * (c1 * py - s1 * vz)) - cp
            F.append(dx * dx + e * e - Li2)
            continue
        dy = c1 * py - s1 * vz - by
        dz = s1 * py + c1 * vz
        r = np.sqrt(dy * dy + dz * dz)
        e = r - cp
        F.append(dx * dx + e * e - Li2)
        if want_j:
            g = 2.0 * e / r
            w = vz + s1 * by
            J.append(
                (
                    g * dz * by,
                    2.0 * dx * (t3 * c2 - s2 * px) - g * vx * w,
                    2.0 * dx * s2 + g * c2 * w,
                )
            )
    return F, J


def _f2_batch(k, t4, t5, Lsq, want_j=False):
    s4, c4, s5, c5 = np.sin(t4), np.cos(t4), np.sin(t5), np.cos(t5)
    l2, cp = k.l2, k.cp
    F, J = [], []
    for (bx, by, px, py), Li2 in zip(k.leg45, Lsq, strict=True):
        ux = c4 * bx + l2 * s4
        uz = s4 * bx - (cp + l2 * c4)
        dx = ux - px
        if not want_j:  # the formula of the scalar hot loop (_const2)
            e = np.sqrt((by * by + py * py) + uz * uz - (2.0 * py) * (c5 * by + s5 * uz)) - cp
            F.append(dx * dx + e * e - Li2)
            continue
        dy = c5 * by + s5 * uz - py
        dz = c5 * uz - s5 * by
        r = np.sqrt(dy * dy + dz * dz)
        e = r - cp
        F.append(dx * dx + e * e - Li2)
        if want_j:
            g = 2.0 * e / r
            J.append((2.0 * dx * (l2 * c4 - s4 * bx) + g * ux * (uz - s5 * py), -g * dz * py))
    return F, J


def _init1_batch(k, L1, L2, L3, trig=False):
    s1, s2, s3 = L1 * L1, L2 * L2, L3 * L3
    r1 = s1 - s3 - k.bb[0]
    r2 = s2 - s3 - k.bb[1]
    i11, i12, i21, i22 = k.i1
    x = i11 * r1 + i12 * r2
    y = i21 * r1 + i22 * r2
    ex, ey = x - k.B[0], y - k.B[1]
    z2 = s3 - ex * ex - ey * ey
    z = np.where(z2 > 1e-12, np.sqrt(np.maximum(z2, 1e-12)), 1e-6)
    t3 = np.sqrt(x * x + y * y + z * z)
    if not trig:
        return np.arctan2(-y, z), np.arcsin(x / t3), t3
    # (sin, cos) of t1 = atan2(-y, z) and t2 = asin(x / t3), without np.sin / np.cos
    n = np.sqrt(y * y + z * z)
    s2 = x / t3
    return (np.arctan2(-y, z), np.arcsin(s2), t3), (-y / n, z / n, s2, n / t3)


def _init2_batch(k, L4, L5, trig=False):
    c0, c1, cz, sz = k.init2
    A = (L4 * L4 - c0) / c1
    Bv = (L5 * L5 - c0) / c1
    s4 = np.clip(-(A + Bv) / (2.0 * cz), -1.0, 1.0)
    c4 = np.sqrt(1.0 - s4 * s4)
    ok = c4 > 1e-12
    s5 = np.where(ok, (A - Bv) / (2.0 * sz * np.where(ok, c4, 1.0)), 0.0)
    s5 = np.clip(s5, -1.0, 1.0)
    if not trig:
        return np.arcsin(s4), np.arcsin(s5)
    return (np.arcsin(s4), np.arcsin(s5)), (s4, c4, s5, np.sqrt(1.0 - s5 * s5))


def _inv3_batch(J):
    (a, b, c), (d, e, f), (g, h, i) = J
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    det = a * A + b * B + c * C
    scale = np.max(np.abs(np.stack([a, b, c, d, e, f, g, h, i])), axis=0)
    ok = np.isfinite(det) & (np.abs(det) > 1e-14 * scale**3)
    r = 1.0 / np.where(ok, det, 1.0)
    inv = (
        A * r,
        (c * h - b * i) * r,
        (b * f - c * e) * r,
        B * r,
        (a * i - c * g) * r,
        (c * d - a * f) * r,
        C * r,
        (b * g - a * h) * r,
        (a * e - b * d) * r,
    )
    return inv, ok


def _inv2_batch(J):
    (a, b), (c, d) = J
    det = a * d - b * c
    scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), np.maximum(np.abs(c), np.abs(d)))
    ok = np.isfinite(det) & (np.abs(det) > 1e-14 * scale**2)
    r = 1.0 / np.where(ok, det, 1.0)
    return (d * r, -b * r, -c * r, a * r), ok


def _scale_ok(det, entries, power):
    """``isfinite(det) & (|det| > 1e-14 max|entries|^power)`` (the test of :func:`_inv3`)
    without stacking the entries."""
    scale = np.abs(entries[0])
    for v in entries[1:]:
        np.maximum(scale, np.abs(v), out=scale)
    scale **= power
    scale *= 1e-14
    return np.isfinite(det) & (np.abs(det) > scale)


def _fj1s_batch(k, t1, t2, t3, Lsq, S=None):
    """``F`` and the inverse of ``J0 = dF/dX1`` at ``X1`` for mirrored anchors (``k.sym1``):
    the formulas of :func:`_const1s` on arrays. ``S``: ``(s1, c1, s2, c2)`` if known.
    Returns ``(F, inv, ok)``."""
    px, bx, py, by, _, _, _, p3x, b3x = k.sym1
    cp = k.cp
    q1, q2, q3 = Lsq
    if S is None:
        S = np.sin(t1), np.cos(t1), np.sin(t2), np.cos(t2)
    s1, c1, s2, c2 = S
    a = t3 * s2
    tc = t3 * c2
    b = tc + cp
    vx = a + c2 * px
    vz = b - s2 * px
    dx = vx - bx
    dd = dx * dx
    A2 = 2.0 * dx * (tc - s2 * px)
    A3 = 2.0 * dx * s2
    c1py, s1py, s1by = c1 * py, s1 * py, s1 * by
    s1vz, c1vz = s1 * vz, c1 * vz
    # leg 1
    dy = c1py - s1vz - by
    dz = s1py + c1vz
    r = np.sqrt(dy * dy + dz * dz)
    e = r - cp
    f1 = dd + e * e - q1
    g = 2.0 * e / r
    w = g * (vz + s1by)
    j11, j12, j13 = g * dz * by, A2 - vx * w, A3 + c2 * w
    # leg 2 (mirrored)
    dy = by - c1py - s1vz
    dz = c1vz - s1py
    r = np.sqrt(dy * dy + dz * dz)
    e = r - cp
    f2 = dd + e * e - q2
    g = 2.0 * e / r
    w = g * (vz - s1by)
    j21, j22, j23 = -g * dz * by, A2 - vx * w, A3 + c2 * w
    # leg 3 (on the x axis: r = |v_z|, d cf / d t1 = 0)
    vx = a + c2 * p3x
    vz = b - s2 * p3x
    dx = vx - b3x
    r = np.abs(vz)
    e = r - cp
    f3 = dx * dx + e * e - q3
    w = (2.0 * e / r) * vz
    j32 = 2.0 * dx * (tc - s2 * p3x) - vx * w
    j33 = 2.0 * dx * s2 + c2 * w
    # inverse (j31 = 0)
    A = j22 * j33 - j23 * j32
    B = -(j21 * j33)
    C = j21 * j32
    det = j11 * A + j12 * B + j13 * C
    ok = _scale_ok(det, (j11, j12, j13, j21, j22, j23, j32, j33), 3)
    r = 1.0 / np.where(ok, det, 1.0)
    inv = (
        A * r,
        (j13 * j32 - j12 * j33) * r,
        (j12 * j23 - j13 * j22) * r,
        B * r,
        (j11 * j33) * r,
        (j13 * j21 - j11 * j23) * r,
        C * r,
        (-j11 * j32) * r,
        (j11 * j22 - j12 * j21) * r,
    )
    return [f1, f2, f3], inv, ok


def _fj2s_batch(k, t4, t5, Lsq, S=None):
    """``F`` and the inverse of ``J0 = dF/dX2`` for mirrored legs 4-5 (``k.sym2``): the
    formulas of :func:`_const2s` on arrays (``S``: ``(s4, c4, s5, c5)`` if known).
    Returns ``(F, inv, ok)``."""
    bx, px, by, py, _, _, _ = k.sym2
    l2, cp = k.l2, k.cp
    q4, q5 = Lsq
    if S is None:
        S = np.sin(t4), np.cos(t4), np.sin(t5), np.cos(t5)
    s4, c4, s5, c5 = S
    ux = c4 * bx + l2 * s4
    uz = s4 * bx - (cp + l2 * c4)
    dx = ux - px
    dd = dx * dx
    A1 = 2.0 * dx * (l2 * c4 - s4 * bx)
    c5by, s5by, s5py = c5 * by, s5 * by, s5 * py
    c5uz, s5uz = c5 * uz, s5 * uz
    dy = c5by + s5uz - py
    dz = c5uz - s5by
    r = np.sqrt(dy * dy + dz * dz)
    e = r - cp
    f4 = dd + e * e - q4
    g = 2.0 * e / r
    j11, j12 = A1 + g * ux * (uz - s5py), -g * dz * py
    dy = s5uz - c5by + py
    dz = c5uz + s5by
    r = np.sqrt(dy * dy + dz * dz)
    e = r - cp
    f5 = dd + e * e - q5
    g = 2.0 * e / r
    j21, j22 = A1 + g * ux * (uz + s5py), g * dz * py
    det = j11 * j22 - j12 * j21
    ok = _scale_ok(det, (j11, j12, j21, j22), 2)
    ri = 1.0 / np.where(ok, det, 1.0)
    return [f4, f5], (j22 * ri, -j12 * ri, -j21 * ri, j11 * ri), ok


def _const_batch(k, fbatch, inv_batch, X0, Lsq, tol, ftol, max_iter):
    """Constant-Jacobian Newton on N samples at once (the rule of :func:`_const1`).

    Returns ``(X (n, N), iterations (N,), residual (N,), ok (N,))``. A sample is recorded
    at the iteration where the scalar solver would stop; recorded and divergent samples
    are dropped from the working set once they are a quarter of it (until then they
    keep iterating, harmlessly).
    """
    n = len(X0)
    N = X0[0].shape[0]
    X_out = np.full((n, N), np.nan)
    it_out = np.full(N, -1, dtype=np.int64)
    res_out = np.full(N, np.nan)
    ok_out = np.zeros(N, dtype=bool)
    _, J0 = fbatch(k, *X0, Lsq, want_j=True)
    inv, inv_ok = inv_batch(J0)
    idx = np.nonzero(inv_ok)[0]
    X = [x[idx] for x in X0]
    Ls = [v[idx] for v in Lsq]
    M = [m[idx] for m in inv]
    recorded = np.zeros(idx.size, dtype=bool)
    prev = np.full(idx.size, np.inf)
    for it in range(1, max_iter + 1):
        if idx.size == 0:
            break
        F, _ = fbatch(k, *X, Ls)
        last = None
        fm = None
        for r_ in range(n):
            s = M[r_ * n] * F[0]
            for c_ in range(1, n):
                s += M[r_ * n + c_] * F[c_]
            X[r_] -= s
            np.abs(s, out=s)
            last = s if last is None else np.maximum(last, s, out=last)
            a_ = np.abs(F[r_])
            fm = a_ if fm is None else np.maximum(fm, a_, out=fm)
        with np.errstate(invalid="ignore"):
            small = (last <= tol) | (last * last <= tol * (prev - last))
        conv = small & (fm <= ftol) & ~recorded
        if conv.any():
            sel = idx[conv]
            for r_ in range(n):
                X_out[r_, sel] = X[r_][conv]
            it_out[sel] = it
            res_out[sel] = fm[conv]
            ok_out[sel] = True
            recorded |= conv
        drop = recorded | ~(last < _MAX_STEP)  # also NaN
        ndrop = int(np.count_nonzero(drop))
        if ndrop == idx.size:
            break
        if ndrop * 4 > idx.size:
            keep = ~drop
            idx = idx[keep]
            X = [x[keep] for x in X]
            Ls = [v[keep] for v in Ls]
            M = [m[keep] for m in M]
            recorded = recorded[keep]
            last = last[keep]
        prev = last
    return X_out, it_out, res_out, ok_out


#: Below this step (rad) the batch loops update sin/cos incrementally (see _rotate).
_SMALL_STEP = 1e-2
#: Below this step (rad) the shorter series of :func:`_rotate_tiny` suffices.
_TINY_STEP = 1e-4
#: The batch working set is compressed once more than 1/_COMPRESS of it is recorded.
_COMPRESS = 2


def _rotate_tiny(s, c, d, t1, t2, t3):
    """:func:`_rotate` for ``|d| < 1e-4``: ``cos d = 1 - d^2/2`` (next term
    ``d^4/24 < 5e-18``) and ``sin d = d - d^3/6`` (next term ``d^5/120 < 1e-22``):
    12 flops instead of 18."""
    h = np.multiply(d, d, out=t1)
    sd = np.multiply(h, -1.0 / 6.0, out=t2)
    sd += 1.0
    sd *= d  # sin d
    np.multiply(h, -0.5, out=h)
    h += 1.0  # cos d
    tmp = np.multiply(c, sd, out=t3)
    sd *= s
    s *= h  # s' = s cd - c sd
    s -= tmp
    c *= h  # c' = c cd + s sd
    c += sd


def _rotate(s, c, d, t1, t2, t3):
    """``(sin, cos)(t - d)`` in place from ``(s, c) = (sin, cos)(t)``, for ``|d| < 1e-2``.

    Angle addition with ``cos d = 1 - d^2/2 + d^4/24 - d^6/720`` and
    ``sin d = d - d^3/6 + d^5/120`` (truncation below ``d^8/40320 < 3e-21`` and
    ``d^7/5040 < 2e-18``): 18 flops instead of ``np.sin`` and ``np.cos`` (~5 ns per
    element each here). ``t1..t3`` are scratch.
    """
    d2 = np.multiply(d, d, out=t1)
    cd = np.multiply(d2, 1.0 / 720.0, out=t2)
    np.subtract(1.0 / 24.0, cd, out=cd)
    cd *= d2
    np.subtract(0.5, cd, out=cd)
    cd *= d2
    np.subtract(1.0, cd, out=cd)
    sd = np.multiply(d2, 1.0 / 120.0, out=t3)
    np.subtract(1.0 / 6.0, sd, out=sd)
    sd *= d2
    np.subtract(1.0, sd, out=sd)
    sd *= d
    tmp = np.multiply(c, sd, out=t1)
    sd *= s
    s *= cd  # s' = s cd - c sd
    s -= tmp
    c *= cd  # c' = c cd + s sd
    c += sd


def _resid1_batch(k, S, X, Q, F, T):
    """cf_1..cf_3 into ``F``: the mirrored formulas of :func:`_const1s` (``T`` scratch)."""
    s1, c1, s2, c2 = S
    t3 = X[2]
    q1, q2, q3 = Q
    f1, f2, f3 = F
    a, b, vz, dx, u, w = T[:6]
    px, bx, _, _, K, G, H, p3x, b3x = k.sym1
    cp = k.cp
    mul, sub = np.multiply, np.subtract
    mul(t3, s2, out=a)
    mul(t3, c2, out=b)
    b += cp
    mul(s2, px, out=vz)
    sub(b, vz, out=vz)
    mul(c2, px, out=dx)
    dx += a
    dx -= bx
    mul(vz, vz, out=u)
    u += K
    mul(c1, G, out=w)
    u -= w
    mul(s1, H, out=w)
    w *= vz
    dx *= dx
    np.add(u, w, out=f1)
    np.sqrt(f1, out=f1)
    f1 -= cp
    f1 *= f1
    f1 += dx
    f1 -= q1
    sub(u, w, out=f2)
    np.sqrt(f2, out=f2)
    f2 -= cp
    f2 *= f2
    f2 += dx
    f2 -= q2
    mul(s2, p3x, out=vz)
    sub(b, vz, out=vz)
    np.abs(vz, out=vz)
    vz -= cp
    vz *= vz
    mul(c2, p3x, out=f3)
    f3 += a
    f3 -= b3x
    f3 *= f3
    f3 += vz
    f3 -= q3


def _trig2_batch(k, S, X, T):
    """The rows ``S`` of the second mechanism's loop at ``X = (t4, t5)``:
    ``(Y, Z, s5, c5)`` with ``(Z, Y) = (c4 b_x + l2 s4, s4 b_x - l2 c4)``, the vector
    ``(b_x, -l2)`` rotated by ``t4``. Its update for a step in ``t4`` is the angle-addition
    update of ``(sin, cos)`` (:func:`_rotate` applies as is), and it gives
    ``u_z = Y - cp`` and ``d_x = Z - p_x`` directly (:func:`_resid2_batch`)."""
    bx = k.sym2[0]
    l2 = k.l2
    mul = np.multiply
    s4, c4 = T[0], T[1]
    np.sin(X[0], out=s4)
    np.cos(X[0], out=c4)
    mul(s4, bx, out=S[0])
    S[0] -= mul(c4, l2, out=T[2])
    mul(c4, bx, out=S[1])
    S[1] += mul(s4, l2, out=T[2])
    np.sin(X[1], out=S[2])
    np.cos(X[1], out=S[3])


def _resid2_batch(k, S, X, Q, F, T):
    """cf_4, cf_5 into ``F``: the mirrored formulas of :func:`_const2s` (``T`` scratch),
    from the rows ``S = (Y, Z, s5, c5)`` of :func:`_trig2_batch`."""
    Y, Z, s5, c5 = S
    q4, q5 = Q
    f4, f5 = F
    uz, dx, u, w = T[:4]
    _, px, _, _, K, G, H = k.sym2
    cp = k.cp
    mul, sub = np.multiply, np.subtract
    sub(Y, cp, out=uz)
    sub(Z, px, out=dx)
    mul(uz, uz, out=u)
    u += K
    mul(c5, G, out=w)
    u -= w
    mul(s5, H, out=w)
    w *= uz
    dx *= dx
    sub(u, w, out=f4)
    np.sqrt(f4, out=f4)
    f4 -= cp
    f4 *= f4
    f4 += dx
    f4 -= q4
    np.add(u, w, out=f5)
    np.sqrt(f5, out=f5)
    f5 -= cp
    f5 *= f5
    f5 += dx
    f5 -= q5


def _chord_batch(k, resid, X0, F0, M, ok0, Q, tol, ftol, max_iter, trig=None):
    """Constant-Jacobian Newton (Eq. 18) on N samples at once: the rule of :func:`_const1s`.

    ``X0`` the initial values (the first two entries are angles), ``F0`` the residuals
    there, ``M`` the inverted constant Jacobians (row-major, n*n arrays), ``ok0`` where
    they exist, ``Q`` the squared leg lengths; ``trig(k, S, X, T)`` fills the four rows
    ``S`` that ``resid`` reads from ``X`` (default: sin and cos of the two angles).
    Returns ``(X (n, N), iterations (N,), residual (N,), ok (N,))``.

    The working set is one 2-D array (X, S, M, Q, previous step size, step, F per
    sample) with preallocated scratch rows, so that the loop allocates nothing; the step
    ``M F`` is one ``einsum``. A sample is recorded at the iteration where the scalar
    solver stops; recorded and divergent samples are compressed out (one indexing call,
    of the rows still needed) once they are more than ``1/_COMPRESS`` of the set (until
    then they keep iterating, harmlessly). The step test is skipped while no sample can
    pass it (``min(step)^2 > tol max(previous step)``), the residual test runs only in
    iterations where some step passed the step test, the divergence test only when the
    largest step is not below ``_MAX_STEP``. Once every step of the set is below 1e-2,
    the rows ``S`` (pairs ``(sin, cos)`` or vectors rotated by an angle) are updated from
    the step by angle addition (:func:`_rotate`, below ``_TINY_STEP``
    :func:`_rotate_tiny`) instead of recomputed.
    """
    n = len(X0)
    N = X0[0].shape[0]
    iS = n
    iM = iS + 4
    iQ = iM + n * n
    iP = iQ + n
    iD = iP + 1
    iF = iD + n
    ncopy = iD + 2  # rows that survive a compression: X, S, M, Q, P and the angle steps
    W = np.empty((iF + n, N))
    W[:n] = X0
    W[iM:iQ] = M
    W[iQ:iP] = Q
    W[iF : iF + n] = F0
    W[iP] = np.inf
    T = np.empty((max(6, n + 3), N))
    B = np.empty((3, N), dtype=bool)
    X_out = np.full((n, N), np.nan)
    it_out = np.full(N, -1, dtype=np.int64)
    res_out = np.full(N, np.nan)
    ok_out = np.zeros(N, dtype=bool)
    idx = np.arange(N)
    if not ok0.all():
        idx = idx[ok0]
        W[:, : idx.size] = W[:, ok0]
    na = idx.size
    nrec = 0  # recorded samples in the working set
    B[2, :na] = False  # recorded
    have_trig = False
    lmax = math.inf
    mul, absolute, maximum = np.multiply, np.abs, np.maximum
    for it in range(1, max_iter + 1):
        if na == 0:
            break
        V = W[:, :na]
        Tv = T[:, :na]
        Bv = B[:, :na]
        X = [V[r] for r in range(n)]
        F = V[iF : iF + n]
        D = V[iD : iD + n]
        tmp, last = Tv[0], Tv[1]
        small, conv, rec = Bv[0], Bv[1], Bv[2]
        np.einsum("rcs,cs->rs", V[iM:iQ].reshape(n, n, na), F, out=D)  # D = M F
        V[:n] -= D
        A3 = Tv[3 : 3 + n]
        absolute(D, out=A3)
        maximum(A3[0], A3[1], out=last)
        for r in range(2, n):
            maximum(last, A3[r], out=last)
        prev = V[iP]
        lmin = float(last.min())
        # no sample can pass the step test while min(last)^2 > tol max(prev) (>= tol
        # (prev - last) for every sample) and min(last) > tol: then skip it
        hopeless = lmin > tol and lmin * lmin > tol * lmax
        lmax = float(last.max())
        if not hopeless:
            np.less_equal(last, tol, out=small)
            np.subtract(prev, last, out=prev)  # prev - last (inf - x = inf)
            prev *= tol
            mul(last, last, out=tmp)
            small |= np.less_equal(tmp, prev, out=conv)
        np.copyto(prev, last)  # the step size, for the next estimate
        if not hopeless and small.any():
            fm = Tv[2]
            absolute(F, out=A3)
            maximum(A3[0], A3[1], out=fm)
            for r in range(2, n):
                maximum(fm, A3[r], out=fm)
            np.less_equal(fm, ftol, out=conv)
            conv &= small
            np.greater(conv, rec, out=conv)  # and not yet recorded
            ci = np.flatnonzero(conv)
            if ci.size:
                sel = idx[ci]
                X_out[:, sel] = V[:n, ci]
                it_out[sel] = it
                res_out[sel] = fm[ci]
                ok_out[sel] = True
                rec[ci] = True
                nrec += ci.size
        if it == max_iter:
            break
        bad = not lmax < _MAX_STEP  # some step divergent, or NaN
        if bad or nrec * _COMPRESS > na:
            keep = conv
            if bad:
                np.less(last, _MAX_STEP, out=keep)  # not divergent (also not NaN) ...
                if not hopeless:
                    keep |= small
                np.greater(keep, rec, out=keep)  # ... and not recorded
            else:
                np.logical_not(rec, out=keep)
            nkeep = int(np.count_nonzero(keep))
            if nkeep == 0:
                break
            idx = idx[keep]
            W[:ncopy, :nkeep] = V[:ncopy, keep]
            na = nkeep
            nrec = 0
            V = W[:, :na]
            B[2, :na] = False
            Tv = T[:, :na]
            X = [V[r] for r in range(n)]
            lmax = float(V[iP].max())
        S = [V[iS + j] for j in range(4)]
        if have_trig and lmax < _SMALL_STEP:
            if lmax < _TINY_STEP:
                for j in range(2):
                    _rotate_tiny(S[2 * j], S[2 * j + 1], V[iD + j], Tv[0], Tv[1], Tv[2])
            else:
                for j in range(2):
                    _rotate(S[2 * j], S[2 * j + 1], V[iD + j], Tv[0], Tv[1], Tv[2])
        elif trig is None:
            for j in range(2):
                np.sin(X[j], out=S[2 * j])
                np.cos(X[j], out=S[2 * j + 1])
            have_trig = True
        else:
            trig(k, S, X, Tv)
            have_trig = True
        resid(k, S, X, [V[iQ + r] for r in range(n)], [V[iF + r] for r in range(n)], Tv)
    return X_out, it_out, res_out, ok_out


@dataclass(frozen=True, eq=False)
class BatchDirectKinematics:
    """Result of :func:`direct_kinematics_batch` (N samples).

    Attributes:
        positions: Tool points O6 in {0}, shape (N, 3) (m).
        rotations: Tool orientations R6, shape (N, 3, 3).
        central_joints: ``(t1..t6)`` per sample, shape (N, 6).
        iterations: Newton iterations of the first and second mechanism, shape (N, 2).
        residual: ``max |cf_i|`` per sample (m^2), shape (N,).
        fallback: True where either mechanism needed the line-search fallback, (N,).
        converged: False where even the fallback failed (those rows are NaN), (N,).
    """

    positions: np.ndarray
    rotations: np.ndarray
    central_joints: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    fallback: np.ndarray
    converged: np.ndarray


def direct_kinematics_batch(
    params: Params,
    A: np.ndarray,
    *,
    tol: float = DEFAULT_TOL,
    ftol: float = DEFAULT_FTOL,
    max_iter: int = DEFAULT_MAX_ITER,
    check_strokes: bool = True,
) -> BatchDirectKinematics:
    """Vectorised :func:`direct_kinematics`: the same algorithm on N inputs at once.

    The constant-Jacobian iteration runs on all samples together (a loop over the
    iterations, not over the samples); samples where it fails are finished one by one by
    the scalar line-search fallback. A sample where even that fails is reported with
    ``converged = False`` and NaN rows instead of raising.

    Args:
        params: Design parameters.
        A: Actuator coordinates, shape (N, 6) (m, rad).
        tol: Step tolerance, as in :func:`direct_kinematics`.
        ftol: Residual tolerance (m^2).
        max_iter: Iteration bound of the constant-Jacobian phase.
        check_strokes: Raise :class:`OutOfStrokeError` if any sample is out of stroke.

    Returns:
        Poses, central joints, iterations, residuals and masks.

    Raises:
        InputError: ``A`` is not an (N, 6) finite array.
        OutOfStrokeError: With ``check_strokes``, the violations of the first offending
            sample (its row index is the exception's ``sample`` attribute).
    """
    k = _consts(params)
    A = _matrix(A, 6, "A")
    N = A.shape[0]
    if check_strokes:
        out = (params.stroke_low > A) | (params.stroke_high < A)
        if out.any():
            row = int(np.nonzero(out.any(axis=1))[0][0])
            exc = OutOfStrokeError(_stroke_violations(k, A[row].tolist()))
            exc.sample = row
            raise exc
    X1 = np.empty((3, N))
    X2 = np.empty((2, N))
    it1 = np.empty(N, dtype=np.int64)
    it2 = np.empty(N, dtype=np.int64)
    r1, r2 = np.empty(N), np.empty(N)
    ok1, ok2 = np.empty(N, dtype=bool), np.empty(N, dtype=bool)

    def block(sl: slice) -> None:
        L = [A[sl, j] for j in range(5)]
        Lsq = [v * v for v in L]
        X1_0, S1 = _init1_batch(k, L[0], L[1], L[2], trig=True)
        X2_0, S2 = _init2_batch(k, L[3], L[4], trig=True)
        if k.sym1 is None:
            out1 = _const_batch(k, _f1_batch, _inv3_batch, X1_0, Lsq[:3], tol, ftol, max_iter)
        else:
            F0, inv, ok = _fj1s_batch(k, *X1_0, Lsq[:3], S1)
            out1 = _chord_batch(k, _resid1_batch, X1_0, F0, inv, ok, Lsq[:3], tol, ftol, max_iter)
        if k.sym2 is None:
            out2 = _const_batch(k, _f2_batch, _inv2_batch, X2_0, Lsq[3:], tol, ftol, max_iter)
        else:
            F0, inv, ok = _fj2s_batch(k, *X2_0, Lsq[3:], S2)
            out2 = _chord_batch(
                k, _resid2_batch, X2_0, F0, inv, ok, Lsq[3:], tol, ftol, max_iter, _trig2_batch
            )
        X1[:, sl], it1[sl], r1[sl], ok1[sl] = out1
        X2[:, sl], it2[sl], r2[sl], ok2[sl] = out2

    blocks = [slice(lo, min(N, lo + _BLOCK)) for lo in range(0, N, _BLOCK)]
    workers = min(_WORKERS, len(blocks))
    pool = ThreadPoolExecutor(workers) if workers > 1 else None
    try:
        _map(pool, block, blocks)
        fallback = ~(ok1 & ok2)
        converged = np.ones(N, dtype=bool)
        for i in np.nonzero(fallback)[0].tolist():
            av = A[i].tolist()
            try:
                if not ok1[i]:
                    x, it, fm, _ = _solve1(k, av, tol, ftol, max_iter)
                    X1[:, i] = x
                    it1[i], r1[i] = it, fm
                if not ok2[i]:
                    x, it, fm, _ = _solve2(k, av, tol, ftol, max_iter)
                    X2[:, i] = x
                    it2[i], r2[i] = it, fm
            except ConvergenceError:
                converged[i] = False
                X1[:, i] = np.nan
                X2[:, i] = np.nan
        t1, t2, t3 = X1
        t4, t5 = X2
        t6 = A[:, 5]
        positions = np.empty((N, 3))
        rotations = np.empty((N, 3, 3))

        def tool(sl: slice) -> None:
            _tool_batch(
                k, t1[sl], t2[sl], t3[sl], t4[sl], t5[sl], t6[sl], positions[sl], rotations[sl]
            )

        _map(pool, tool, blocks)
    finally:
        if pool is not None:
            pool.shutdown()
    return BatchDirectKinematics(
        positions,
        rotations,
        np.stack([t1, t2, t3, t4, t5, t6], axis=1),
        np.stack([it1, it2], axis=1),
        np.maximum(r1, r2),
        fallback,
        converged,
    )


def _map(pool, fn, items) -> None:
    """``fn`` over ``items``, in the thread pool if there is one (numpy releases the GIL
    inside its loops, so blocks run in parallel)."""
    if pool is None:
        for x in items:
            fn(x)
    else:
        for _ in pool.map(fn, items):
            pass


def _tool_batch(k, t1, t2, t3, t4, t5, t6, P=None, R=None):
    """Tool points (N, 3) and R6 (N, 3, 3) by the closed form of :func:`_tool`, into
    ``P``, ``R`` if given; the entries are computed as rows of contiguous buffers and
    transposed once at the end."""
    N = t1.shape[0]
    T = np.empty((16, N))
    sa, ca, sb, cb, sg, cg, s1, c1, s2, c2, u, v, w = T[:13]
    al = np.add(t2, t4, out=u)
    np.sin(al, out=sa)
    np.cos(al, out=ca)
    np.sin(t5, out=sb)
    np.cos(t5, out=cb)
    np.sin(t6, out=sg)
    np.cos(t6, out=cg)
    np.sin(t1, out=s1)
    np.cos(t1, out=c1)
    np.sin(t2, out=s2)
    np.cos(t2, out=c2)
    mul = np.multiply
    Rb = np.empty((9, N))
    sasb = mul(sa, sb, out=u)
    casb = mul(ca, sb, out=v)
    # M = Ry(a) Rx(t5) Rz(t6), first row, and R6 = Rx(t1) M
    r = Rb[0]
    mul(ca, cg, out=r)
    r += mul(sasb, sg, out=w)
    r = Rb[1]
    mul(sasb, cg, out=r)
    r -= mul(ca, sg, out=w)
    mul(sa, cb, out=Rb[2])
    # the rest of M (u = sa sb and v = ca sb are dead after m21)
    m20 = mul(casb, sg, out=T[13])
    m20 -= mul(sa, cg, out=w)
    m21 = mul(casb, cg, out=T[14])
    m21 += mul(sa, sg, out=w)
    m22 = mul(ca, cb, out=T[15])
    m10 = mul(cb, sg, out=u)
    m11 = mul(cb, cg, out=v)
    # row 1: c1 m1j - s1 m2j, row 2: s1 m1j + c1 m2j (m12 = -sb)
    for j, (a, b) in enumerate(((m10, m20), (m11, m21))):
        r = Rb[3 + j]
        mul(c1, a, out=r)
        r -= mul(s1, b, out=w)
        r = Rb[6 + j]
        mul(s1, a, out=r)
        r += mul(c1, b, out=w)
    r = Rb[5]
    mul(c1, sb, out=r)
    np.negative(r, out=r)
    r -= mul(s1, m22, out=w)
    r = Rb[8]
    mul(c1, m22, out=r)
    r -= mul(s1, sb, out=w)
    cp, d6 = k.cp, k.d6
    rho = np.add(t3, k.rho0, out=u)
    wx = mul(rho, s2, out=v)
    wx += mul(sa, cp, out=w)
    wz = mul(rho, c2, out=sa)
    wz += cp
    wz += mul(ca, cp, out=w)
    Pb = np.empty((3, N))
    p = Pb[0]
    mul(Rb[2], d6, out=p)
    p += wx
    p = Pb[1]
    mul(Rb[5], d6, out=p)
    p -= mul(s1, wz, out=w)
    p = Pb[2]
    mul(Rb[8], d6, out=p)
    p += mul(c1, wz, out=w)
    if P is None:
        P, R = np.empty((N, 3)), np.empty((N, 3, 3))
    np.copyto(P, Pb.T)
    np.copyto(R.reshape(N, 9), Rb.T)
    return P, R


@dataclass(frozen=True, eq=False)
class BatchInverseKinematics:
    """Result of :func:`inverse_kinematics_batch` (N samples).

    Attributes:
        actuators: ``a`` per sample, shape (N, 6); NaN rows where unreachable.
        central_joints: ``(t1..t6)`` per sample, shape (N, 6); NaN where unreachable.
        reachable: The closed form has a valid solution (the conditions of
            :func:`inverse_kinematics`), shape (N,).
        in_stroke: Reachable and every actuator inside its stroke, shape (N,).
    """

    actuators: np.ndarray
    central_joints: np.ndarray
    reachable: np.ndarray
    in_stroke: np.ndarray


def inverse_kinematics_batch(
    params: Params, positions: np.ndarray, rotations: np.ndarray
) -> BatchInverseKinematics:
    """Vectorised :func:`inverse_kinematics`; no exception per sample, masks instead.

    Args:
        params: Design parameters.
        positions: Tool points O6 in {0}, shape (N, 3) (m).
        rotations: Tool orientations R6, shape (N, 3, 3) (assumed orthonormal).

    Returns:
        Actuators, central joints and the ``reachable`` / ``in_stroke`` masks.

    Raises:
        InputError: Wrong shapes or non-finite values.
    """
    k = _consts(params)
    P = _matrix(positions, 3, "positions")
    try:
        R = np.asarray(rotations, dtype=float)
    except (TypeError, ValueError):
        raise InputError("rotations", rotations, "must be an (N, 3, 3) array") from None
    if R.shape != (P.shape[0], 3, 3):
        raise InputError("rotations", rotations, f"must have shape ({P.shape[0]}, 3, 3)")
    if not np.all(np.isfinite(R)):
        raise InputError("rotations", rotations, "must be finite")
    d6, cp = k.d6, k.cp
    o5x = P[:, 0] - d6 * R[:, 0, 2]
    o5y = P[:, 1] - d6 * R[:, 1, 2]
    o5z = P[:, 2] - d6 * R[:, 2, 2]
    t1 = np.arctan2(-o5y, o5z)
    s1, c1 = np.sin(t1), np.cos(t1)
    m02 = R[:, 0, 2]
    m10 = c1 * R[:, 1, 0] + s1 * R[:, 2, 0]
    m11 = c1 * R[:, 1, 1] + s1 * R[:, 2, 1]
    m12 = c1 * R[:, 1, 2] + s1 * R[:, 2, 2]
    m22 = -s1 * R[:, 1, 2] + c1 * R[:, 2, 2]
    cb = np.hypot(m02, m22)
    alpha = np.arctan2(m02, m22)
    t5 = np.arctan2(-m12, cb)
    t6 = np.arctan2(m10, m11)
    n = np.hypot(o5y, o5z)
    vx = o5x - cp * np.sin(alpha)
    vz = n - cp - cp * np.cos(alpha)
    t2 = np.arctan2(vx, vz)
    t3 = np.hypot(vx, vz) - k.rho0
    t4 = np.remainder(alpha - t2 + math.pi, 2.0 * math.pi) - math.pi
    reach = (o5z > 0.0) & (cb >= 1e-9) & (vz > 0.0) & (t3 > 0.0) & (np.abs(t4) < _HALF_PI)
    legs = _legs123_batch(k, t1, t2, t3) + _legs45_batch(k, t4, t5)
    for _, dy, dz in legs:
        reach &= np.hypot(dy, dz) - cp > 0.0
    theta = np.stack([t1, t2, t3, t4, t5, t6], axis=1)
    act = np.concatenate([_lengths_batch(k, t1, t2, t3, t4, t5), t6[:, None]], axis=1)
    theta[~reach] = np.nan
    act[~reach] = np.nan
    with np.errstate(invalid="ignore"):
        in_stroke = reach & np.all((act >= params.stroke_low) & (act <= params.stroke_high), axis=1)
    return BatchInverseKinematics(act, theta, reach, in_stroke)
