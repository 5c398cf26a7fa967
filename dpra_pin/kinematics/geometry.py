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
  the leg length ``L(d)`` (Eq. 12), :func:`leg_terms` with the two universal-joint
  angles and :func:`leg_joint_terms` with the readings (``L(d)`` minus the offsets).

The constants ``k`` of every formula are :class:`~.constants.KinematicConstants`
(re-exported here).

Frames, axes and signs are those of docs/geometry.md: {0} the world (Base-1), {3}
Platform-1, {2} Base-2 (rigid with Platform-1), {5} Platform-2, {6} the tool. Lengths
in m, angles in rad. The anchors ``B_i``, ``p_i``, ``b_i`` are those of
:class:`~dpra_pin.params.Params`: the drawing's, in the ``z = 0`` planes of their frames,
plus the calibration deviations (docs/calibration.md), so they are general points; the
legs' lengths are the actuator readings plus the offsets ``leg{i}_offset``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..params import Params
from ..validation import as_matrix, as_vector
from .constants import KinematicConstants, constants
from .xp import ARRAY, SCALAR

__all__ = [
    "CentralFrames",
    "KinematicConstants",
    "actuators_from_central",
    "central_frames_batch",
    "chain_points",
    "constants",
    "first_leg_joint_terms",
    "first_leg_lengths",
    "first_leg_vectors",
    "frames",
    "kin_center",
    "leg_joint_terms",
    "leg_joints",
    "leg_joints_batch",
    "leg_length",
    "leg_lengths",
    "leg_lengths_batch",
    "leg_readings",
    "leg_terms",
    "leg_vectors",
    "leg_vectors_batch",
    "rotation",
    "second_leg_joint_terms",
    "second_leg_vectors",
    "tool_pose",
]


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
    ``v = cp ez + Ry(t2) (t3 ez + p_i) = (a s2 + c2 p_x, p_y, cp + a c2 - s2 p_x)``,
    ``a = t3 + p_z``, the anchor ``P_i`` in {1}.
    Legs 4-5, in {5} from ``P_i`` to ``B_i`` (Eq. 16): ``d = Rx(t5)^T u - p_i`` with
    ``u = Ry(t4)^T (b_i - l2 ez) - cp ez = (c4 b_x + s4 l, b_y, s4 b_x - c4 l - cp)``,
    ``l = l2 - b_z``, in the frame {4} = {2} Ry(t4) at O5.
    """
    return first_leg_vectors(xp, k, t1, t2, t3) + second_leg_vectors(xp, k, t4, t5)


def first_leg_vectors(xp, k: KinematicConstants, t1, t2, t3) -> list[tuple]:
    """The leg vectors of legs 1-3 of :func:`leg_vectors` (they depend on ``t1..t3``)."""
    s1, c1, s2, c2 = xp.sin(t1), xp.cos(t1), xp.sin(t2), xp.cos(t2)
    cp = k.cp
    out = []
    for px, py, pz, Bx, By, Bz in k.legs_first:
        a = t3 + pz
        vz = cp + a * c2 - s2 * px
        out.append((a * s2 + c2 * px - Bx, c1 * py - s1 * vz - By, s1 * py + c1 * vz - Bz))
    return out


def second_leg_vectors(xp, k: KinematicConstants, t4, t5) -> list[tuple]:
    """The leg vectors of legs 4-5 of :func:`leg_vectors` (they depend on ``t4, t5``)."""
    s4, c4, s5, c5 = xp.sin(t4), xp.cos(t4), xp.sin(t5), xp.cos(t5)
    cp, l2 = k.cp, k.l2
    out = []
    for bx, by, bz, px, py, pz in k.legs_second:
        length = l2 - bz
        uz = s4 * bx - c4 * length - cp
        out.append((c4 * bx + s4 * length - px, c5 * by + s5 * uz - py, c5 * uz - s5 * by - pz))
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


def leg_joint_terms(xp, k: KinematicConstants, t1, t2, t3, t4, t5) -> list[tuple]:
    """``(u1, u2, L, e)`` of the five legs at the central joints, with ``L`` the actuator
    reading: the prismatic joint's value, the geometric length of :func:`leg_terms` minus
    the leg's offset (``leg{i}_offset``, docs/calibration.md)."""
    return leg_readings(xp, k, leg_vectors(xp, k, t1, t2, t3, t4, t5))


def first_leg_joint_terms(xp, k: KinematicConstants, t1, t2, t3) -> list[tuple]:
    """:func:`leg_joint_terms` of legs 1-3 alone (they depend on ``t1..t3`` only)."""
    return leg_readings(xp, k, first_leg_vectors(xp, k, t1, t2, t3))


def second_leg_joint_terms(xp, k: KinematicConstants, t4, t5) -> list[tuple]:
    """:func:`leg_joint_terms` of legs 4-5 alone (they depend on ``t4, t5`` only)."""
    return leg_readings(xp, k, second_leg_vectors(xp, k, t4, t5), 3)


def leg_readings(xp, k: KinematicConstants, d: Sequence, first_leg: int = 0) -> list[tuple]:
    """``(u1, u2, L, e)`` of :func:`leg_terms` with ``L`` the reading (minus the leg's
    offset) for the leg vectors ``d`` of the legs ``first_leg``, ``first_leg + 1``, ..."""
    out = []
    for i, di in enumerate(d, first_leg):
        u1, u2, L, e = leg_terms(xp, k.cp, di, i < 3)
        out.append((u1, u2, L - k.offsets[i], e))
    return out


def _legs(xp, k: KinematicConstants, t: Sequence) -> list[tuple]:
    """:func:`leg_joint_terms` of the five legs at the central joints ``t``."""
    return leg_joint_terms(xp, k, t[0], t[1], t[2], t[3], t[4])


def leg_joints(params: Params, theta: Sequence[float] | np.ndarray) -> np.ndarray:
    """Passive leg joints and leg lengths from the central joints (inverse of Eq. 8, 15).

    See :func:`leg_vectors` and :func:`leg_terms`. The lengths are the actuator readings
    (the prismatic joints' values), the geometric lengths minus the offsets.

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
    """Leg lengths ``L1..L5`` from the central joints (docs/geometry.md's ``L(d)``, Eq. 12),
    as the actuators read them: ``L(d)`` minus ``leg{i}_offset``.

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


def first_leg_lengths(k: KinematicConstants, t1, t2, t3) -> list:
    """The readings ``L1..L3`` of :func:`leg_joint_terms` (arrays), without the
    universal-joint angles: ``L(d)`` of :func:`leg_length` minus the offsets."""
    d = first_leg_vectors(ARRAY, k, t1, t2, t3)
    return [leg_length(ARRAY, k.cp, di)[0] - off for di, off in zip(d, k.offsets, strict=False)]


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
