"""The geometry of the DPRA: the central chain and the legs (docs/geometry.md; paper Eq. 1-3,
6-8, 12, 14-16).

Each formula is written once over a function namespace ``xp`` (:mod:`.xp`: floats or
numpy arrays) and wrapped by the public functions below:

* :func:`rotation` ``Rx(t1) Ry(a) Rx(t5) Rz(t6)``, the one orientation formula of the
  chain (``R3``: ``a = t2``, ``t5 = t6 = 0``; ``R5``: ``a = t2 + t4``, ``t6 = 0``; ``R6``);
* :func:`chain_points` ``O3``, ``O4``, ``O5`` in the frame {1} = Rx(t1) of the first
  joint, where the whole chain up to O5 is planar (Eq. 7, 14);
* :func:`tool_pose` ``(R6, O6)`` (Eq. 1) and :func:`frames` (every frame of the chain);
* :func:`leg_vectors` the five leg vectors ``d_i`` (Eq. 8, 15-16), :func:`leg_length`
  the leg length ``L(d)`` (Eq. 12) and :func:`leg_terms` with the two universal-joint
  angles.

Frames, axes and signs are those of docs/geometry.md: {0} the world (Base-1), {3}
Platform-1, {2} Base-2 (rigid with Platform-1), {5} Platform-2, {6} the tool. Lengths
in m, angles in rad. The anchors ``B_i``, ``p_i``, ``b_i`` of
:class:`~dpra_pin.params.Params` lie in the ``z = 0`` planes of their frames.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import pinocchio as pin

from ..params import Params
from ..validation import as_matrix, as_vector, check_params
from .xp import ARRAY, SCALAR

T = TypeVar("T")

__all__ = [
    "CentralFrames",
    "KinematicConstants",
    "actuators_from_central",
    "central_frames_batch",
    "chain_points",
    "constants",
    "frames",
    "kin_center",
    "leg_joints",
    "leg_joints_batch",
    "leg_length",
    "leg_lengths",
    "leg_lengths_batch",
    "leg_terms",
    "leg_vectors",
    "leg_vectors_batch",
    "per_params_cache",
    "rotation",
    "tool_pose",
]


def per_params_cache(factory: Callable[[Params], T]) -> Callable[[Params], T]:
    """Cache ``factory(params)`` per :class:`Params` object, keyed by identity.

    The kinematics hot paths derive plain-float constants from the parameters once;
    looking them up by ``id`` costs tens of nanoseconds, where hashing the 39 fields of
    a frozen dataclass would cost microseconds. The cached object must keep a reference
    to its ``params`` in an attribute of that name (so a recycled ``id`` is detected).
    The returned function's ``store`` attribute is the ``{id: object}`` dict itself.

    Raises:
        InputError: ``params`` is not a :class:`Params`.
    """
    store: dict[int, T] = {}

    def get(params: Params) -> T:
        k = store.get(id(params))
        if k is not None and k.params is params:
            return k
        check_params(params)
        if len(store) > 64:
            store.clear()
        k = factory(params)
        store[id(params)] = k
        return k

    get.store = store  # for hot paths that inline the lookup
    return get


class KinematicConstants:
    """Plain-float constants of one :class:`Params` (one per instance, see :func:`constants`).

    Attributes:
        params: The parameters they come from.
        cp, h2, l2, d6: As in :class:`Params` (m); ``rho0 = h2 + l2``.
        legs123: ``(p_x, p_y, B_x, B_y)`` of legs 1-3: ``p_i`` in {3}, ``B_i`` in {0}.
        legs45: ``(b_x, b_y, p_x, p_y)`` of legs 4-5: ``b_i`` in {2}, ``p_i`` in {5}.
        B123, p123, b45, p45: The same anchors as 3-tuples (``z = 0``).
        first: ``(cp, p_x, B_x, p_y, B_y, K, G, H, p3_x, B3_x)``, leg 1's anchors (leg 2 is
            its mirror image in the x-z plane, leg 3 lies on the x axis: docs/geometry.md's
            phi = 120, 240, 0 deg) with ``K = p_y^2 + B_y^2``, ``G = 2 p_y B_y``,
            ``H = 2 B_y``: the terms the GC equations of legs 1-3 share.
        second: ``(l2, cp, b_x, b_y, p_x, p_y, K, G, H)``, leg 4's anchors (leg 5 is its mirror
            image, +-zeta1, +-zeta2) with ``K = b_y^2 + p_y^2``, ``G = 2 p_y b_y``,
            ``H = 2 p_y``.
        init1: ``(i11, i12, i21, i22, bb1, bb2, B3x, B3y)``: the inverse of the 2x2 system
            of the simplified first mechanism and its right-hand constants (Eq. 13').
        init2: ``(l2^2 + rP2^2, 2 l2 rP2, cos zeta2, sin zeta2)`` (Eq. 17').
        low, high: Strokes of ``a = (L1..L5, theta6)``.
    """

    __slots__ = (
        "B123",
        "b45",
        "cp",
        "d6",
        "first",
        "h2",
        "high",
        "init1",
        "init2",
        "l2",
        "legs45",
        "legs123",
        "low",
        "p45",
        "p123",
        "params",
        "rho0",
        "second",
    )

    def __init__(self, params: Params) -> None:
        self.params = params
        self.cp, self.h2, self.l2, self.d6 = (
            float(params.cp),
            float(params.h2),
            float(params.l2),
            float(params.d6),
        )
        self.rho0 = self.h2 + self.l2
        B, p = params.base1_anchors.tolist(), params.platform1_anchors.tolist()
        b, q = params.base2_anchors.tolist(), params.platform2_anchors.tolist()
        self.legs123 = tuple((p[i][0], p[i][1], B[i][0], B[i][1]) for i in range(3))
        self.legs45 = tuple((b[k][0], b[k][1], q[k][0], q[k][1]) for k in range(2))
        self.B123, self.p123 = tuple(map(tuple, B)), tuple(map(tuple, p))
        self.b45, self.p45 = tuple(map(tuple, b)), tuple(map(tuple, q))
        # legs 1 and 2 are mirror images up to the rounding of cos/sin(120, 240 deg)
        # (1e-17 m): average the pair
        px, Bx = 0.5 * (p[0][0] + p[1][0]), 0.5 * (B[0][0] + B[1][0])
        py, By = 0.5 * (p[0][1] - p[1][1]), 0.5 * (B[0][1] - B[1][1])
        K, G, H = py * py + By * By, 2.0 * py * By, 2.0 * By
        self.first = (self.cp, px, Bx, py, By, K, G, H, p[2][0], B[2][0])
        bx, by, qx, qy = self.legs45[0]
        self.second = (self.l2, self.cp, bx, by, qx, qy, by * by + qy * qy, 2.0 * qy * by, 2.0 * qy)
        # simplified first mechanism: 2 (B3 - Bi) . (x, y) = Li^2 - L3^2 - |Bi|^2 + |B3|^2
        a11, a12 = 2.0 * (B[2][0] - B[0][0]), 2.0 * (B[2][1] - B[0][1])
        a21, a22 = 2.0 * (B[2][0] - B[1][0]), 2.0 * (B[2][1] - B[1][1])
        det = a11 * a22 - a12 * a21
        bb = [B[i][0] ** 2 + B[i][1] ** 2 for i in range(3)]
        self.init1 = (
            a22 / det,
            -a12 / det,
            -a21 / det,
            a11 / det,
            bb[0] - bb[2],
            bb[1] - bb[2],
            B[2][0],
            B[2][1],
        )
        self.init2 = (
            self.l2**2 + params.rP2**2,
            2.0 * self.l2 * params.rP2,
            float(np.cos(params.zeta2)),
            float(np.sin(params.zeta2)),
        )
        self.low = tuple(params.stroke_low.tolist())
        self.high = tuple(params.stroke_high.tolist())


#: The :class:`KinematicConstants` of a :class:`Params` (cached by identity).
constants = per_params_cache(KinematicConstants)


# ------------------------------------------------------------------------------------
# the central chain (docs/geometry.md steps 1-8)
# ------------------------------------------------------------------------------------


def rotation(xp, s1, c1, sa, ca, s5, c5, s6, c6) -> tuple:
    """``Rx(t1) Ry(a) Rx(t5) Rz(t6)`` (row-major 9-tuple) from the sines and cosines.

    With ``a = t2 + t4`` this is ``R6`` (docs/geometry.md: ``R6 = Rx(t1) Ry(t2 + t4) Rx(t5)
    Rz(t6)``); ``R5`` has ``t6 = 0`` and ``R3 = Rx(t1) Ry(t2)`` has ``a = t2``,
    ``t5 = t6 = 0``.
    """
    sasb, casb = sa * s5, ca * s5
    m00 = ca * c6 + sasb * s6
    m01 = sasb * c6 - ca * s6
    m02 = sa * c5
    m10, m11, m12 = c5 * s6, c5 * c6, -s5
    m20 = casb * s6 - sa * c6
    m21 = sa * s6 + casb * c6
    m22 = ca * c5
    return (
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


def chain_points(k: KinematicConstants, s2, c2, sb, cb, t3) -> tuple:
    """``(x, z)`` of ``O3``, ``O4``, ``O5`` in the frame {1} = Rx(t1) (their y is 0).

    ``O3' = cp ez + t3 Ry(t2) ez`` (Eq. 7), ``O4' = O3' + (h2 + l2) Ry(t2) ez`` and
    ``O5' = O4' + cp Ry(t2 + t4) ez`` (Eq. 14); ``sb, cb`` are the sine and cosine of
    ``t2 + t4``. A point ``(x, 0, z)`` of {1} is ``(x, -s1 z, c1 z)`` in {0}.
    """
    x3, z3 = t3 * s2, k.cp + t3 * c2
    x4, z4 = x3 + k.rho0 * s2, z3 + k.rho0 * c2
    return x3, z3, x4, z4, x4 + k.cp * sb, z4 + k.cp * cb


def tool_pose(xp, k: KinematicConstants, t1, t2, t3, t4, t5, t6) -> tuple:
    """``(R6, O6)``: the tool frame {6} in {0} (Eq. 1), R6 row-major, ``O6 = O5 + d6 z6``."""
    s1, c1, s2, c2 = xp.sin(t1), xp.cos(t1), xp.sin(t2), xp.cos(t2)
    b = t2 + t4
    sb, cb = xp.sin(b), xp.cos(b)
    R = rotation(xp, s1, c1, sb, cb, xp.sin(t5), xp.cos(t5), xp.sin(t6), xp.cos(t6))
    x5, z5 = chain_points(k, s2, c2, sb, cb, t3)[4:]
    d6 = k.d6
    return R, (x5 + d6 * R[2], d6 * R[5] - s1 * z5, d6 * R[8] + c1 * z5)


def frames(xp, k: KinematicConstants, t1, t2, t3, t4, t5, t6) -> dict:
    """Every frame of the central chain in {0}: points (3-tuples) and rotations (9-tuples).

    Keys ``O2, O3, O4, O5, O6`` and ``R3, R5, R6`` (``R2 = R3``), docs/geometry.md steps 1-8.
    """
    s1, c1, s2, c2 = xp.sin(t1), xp.cos(t1), xp.sin(t2), xp.cos(t2)
    b = t2 + t4
    sb, cb, s5, c5 = xp.sin(b), xp.cos(b), xp.sin(t5), xp.cos(t5)
    zero, one = 0.0 * t1, 1.0 + 0.0 * t1
    R6 = rotation(xp, s1, c1, sb, cb, s5, c5, xp.sin(t6), xp.cos(t6))
    x3, z3, x4, z4, x5, z5 = chain_points(k, s2, c2, sb, cb, t3)
    x2, z2 = x3 + k.h2 * s2, z3 + k.h2 * c2
    d6 = k.d6
    return {
        "O2": (x2, -s1 * z2, c1 * z2),
        "O3": (x3, -s1 * z3, c1 * z3),
        "O4": (x4, -s1 * z4, c1 * z4),
        "O5": (x5, -s1 * z5, c1 * z5),
        "O6": (x5 + d6 * R6[2], d6 * R6[5] - s1 * z5, d6 * R6[8] + c1 * z5),
        "R3": rotation(xp, s1, c1, s2, c2, zero, one, zero, one),
        "R5": rotation(xp, s1, c1, sb, cb, s5, c5, zero, one),
        "R6": R6,
    }


@dataclass(frozen=True, eq=False)
class CentralFrames:
    """Frames of the central axis (docs/geometry.md, steps 1-8), all in {0}.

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

    The chain of docs/geometry.md: ``R3 = Rx(t1) Ry(t2)``,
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
    f = frames(SCALAR, constants(params), *as_vector(theta, 6, "theta").tolist())
    return CentralFrames(
        np.zeros(3),
        *(np.array(f[name]) for name in ("O2", "O3", "O4", "O5", "O6")),
        *(np.array(f[name]).reshape(3, 3) for name in ("R3", "R5", "R6")),
    )


def central_frames_batch(params: Params, theta: np.ndarray) -> dict[str, np.ndarray]:
    """Vectorised :func:`kin_center`: ``O2..O6`` (N, 3) and ``R3, R5, R6`` (N, 3, 3).

    Raises:
        InputError: ``theta`` is not an (N, 6) finite array.
    """
    th = as_matrix(theta, 6, "theta")
    f = frames(ARRAY, constants(params), *th.T)
    n = th.shape[0]
    out = {name: np.stack(f[name], axis=1) for name in ("O2", "O3", "O4", "O5", "O6")}
    out.update({name: np.stack(f[name], axis=1).reshape(n, 3, 3) for name in ("R3", "R5", "R6")})
    return out


# ------------------------------------------------------------------------------------
# the legs (Eq. 8, 12, 15, 16)
# ------------------------------------------------------------------------------------


def leg_vectors(xp, k: KinematicConstants, t1, t2, t3, t4, t5) -> list[tuple]:
    """The five leg vectors ``(d_x, d_y, d_z)``, each in its offset U-joint's frame.

    Legs 1-3, in {0} from ``B_i`` to ``P_i`` (Eq. 8): ``d = Rx(t1) v - B_i`` with
    ``v = (t3 s2 + c2 p_x, p_y, cp + t3 c2 - s2 p_x)`` the anchor ``P_i`` in {1}.
    Legs 4-5, in {5} from ``P_i`` to ``B_i`` (Eq. 16): ``d = Rx(t5)^T u - p_i`` with
    ``u = Ry(t4)^T (b_i - O5) = (c4 b_x + l2 s4, b_y, s4 b_x - cp - l2 c4)`` in {2}.
    """
    s1, c1, s2, c2 = xp.sin(t1), xp.cos(t1), xp.sin(t2), xp.cos(t2)
    s4, c4, s5, c5 = xp.sin(t4), xp.cos(t4), xp.sin(t5), xp.cos(t5)
    cp, l2 = k.cp, k.l2
    a, b = t3 * s2, cp + t3 * c2
    out = []
    for px, py, Bx, By in k.legs123:
        vz = b - s2 * px
        out.append((a + c2 * px - Bx, c1 * py - s1 * vz - By, s1 * py + c1 * vz))
    ux, uz = l2 * s4, -cp - l2 * c4
    for bx, by, px, py in k.legs45:
        vz = uz + s4 * bx
        out.append((ux + c4 * bx - px, c5 * by + s5 * vz - py, c5 * vz - s5 * by))
    return out


def leg_length(xp, cp: float, d: tuple) -> tuple:
    """``(L, e)``: the leg length ``L(d) = sqrt(d_x^2 + e^2)`` of a leg vector ``d`` with
    ``e = sqrt(d_y^2 + d_z^2) - cp`` (docs/geometry.md, Eq. 12).

    ``e`` is ``L cos(u2)``: positive while the second U-joint angle is inside (-90, 90)
    deg, the root that makes the kinematics unique.
    """
    e = xp.hypot(d[1], d[2]) - cp
    return xp.hypot(d[0], e), e


def leg_terms(xp, cp: float, d: tuple, first: bool) -> tuple:
    """``(u1, u2, L, e)`` of one leg from its vector ``d`` (docs/geometry.md, Eq. 12).

    ``L`` and ``e`` are those of :func:`leg_length`. Legs 1-3 (``first``):
    ``d = Rx(u1) (cp ez + Ry(u2) L ez)``, ``u1 = atan2(-d_y, d_z)``, ``u2 = atan2(d_x,
    e)``. Legs 4-5: ``d = Rx(u1) (-cp ez + Ry(u2) (-L) ez)``, ``u1 = atan2(d_y, -d_z)``,
    ``u2 = atan2(-d_x, e)``.
    """
    dx, dy, dz = d
    L, e = leg_length(xp, cp, d)
    if first:
        return xp.atan2(-dy, dz), xp.atan2(dx, e), L, e
    return xp.atan2(dy, -dz), xp.atan2(-dx, e), L, e


def _legs(xp, k: KinematicConstants, t: Sequence) -> list[tuple]:
    """:func:`leg_terms` of the five legs at the central joints ``t``."""
    d = leg_vectors(xp, k, t[0], t[1], t[2], t[3], t[4])
    return [leg_terms(xp, k.cp, d[i], i < 3) for i in range(5)]


def leg_joints(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Passive leg joints and leg lengths from the central joints (inverse of Eq. 8, 15).

    See :func:`leg_vectors` and :func:`leg_terms`.

    Args:
        params: Design parameters.
        theta: Central joints ``(t1..t6)``; ``t6`` plays no role.

    Returns:
        Shape (5, 3): one row ``(leg{i}_u1, leg{i}_u2, L_i)`` per leg (rad, rad, m).

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    t = as_vector(theta, 6, "theta").tolist()
    return np.array([leg[:3] for leg in _legs(SCALAR, constants(params), t)])


def leg_joints_batch(params: Params, theta: np.ndarray) -> np.ndarray:
    """Vectorised :func:`leg_joints`: shape (N, 5, 3).

    Raises:
        InputError: ``theta`` is not an (N, 6) finite array.
    """
    th = as_matrix(theta, 6, "theta")
    legs = _legs(ARRAY, constants(params), th.T)
    return np.stack([np.stack(leg[:3], axis=1) for leg in legs], axis=1)


def leg_lengths(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Leg lengths ``L1..L5`` from the central joints (docs/geometry.md's ``L(d)``, Eq. 12).

    Args:
        params: Design parameters.
        theta: Central joints ``(t1..t6)``.

    Returns:
        Shape (5,), m.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    t = as_vector(theta, 6, "theta").tolist()
    return np.array([leg[2] for leg in _legs(SCALAR, constants(params), t)])


def leg_lengths_batch(params: Params, theta: np.ndarray) -> np.ndarray:
    """Vectorised :func:`leg_lengths`: shape (N, 5) (m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    th = as_matrix(theta, 6, "theta")
    return np.stack([leg[2] for leg in _legs(ARRAY, constants(params), th.T)], axis=1)


def leg_vectors_batch(params: Params, theta: np.ndarray) -> np.ndarray:
    """:func:`leg_vectors` of N central-joint vectors: shape (N, 5, 3) (m).

    Raises:
        InputError: ``theta`` is not an (N, 6) finite array.
    """
    th = as_matrix(theta, 6, "theta")
    d = leg_vectors(ARRAY, constants(params), *th.T[:5])
    return np.stack([np.stack(v, axis=1) for v in d], axis=1)


def actuators_from_central(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Actuator coordinates ``a = (L1..L5, theta6)`` from the central joints.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    t = as_vector(theta, 6, "theta").tolist()
    return np.array([*(leg[2] for leg in _legs(SCALAR, constants(params), t)), t[5]])
