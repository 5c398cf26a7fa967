"""The exact closed-form inverse kinematics of the DPRA, for one pose or N at once.

Derivation (docs/geometry.md): ``O5 = O6 - R6 d6 ez``. By the chain,
``O5 = Rx(t1) [cp ez + (t3 + h2 + l2) Ry(t2) ez + cp Ry(t2 + t4) ez]`` and the bracket
has a zero y component, so ``t1 = atan2(-O5_y, O5_z)`` (this needs ``O5_z > 0``, i.e.
``|t1| < 90 deg``). Next ``M = Rx(t1)^T R6 = Ry(alpha) Rx(t5) Rz(t6)`` with
``alpha = t2 + t4``, whose third column is ``(c5 s_alpha, -s5, c5 c_alpha)`` and second
row ``(c5 s6, c5 c6, -s5)``: with ``c5 > 0``, ``alpha = atan2(M_02, M_22)``,
``t5 = atan2(-M_12, hypot(M_02, M_22))`` and ``t6 = atan2(M_10, M_11)``. Then
``v = Rx(t1)^T O5 - cp ez - cp Ry(alpha) ez = rho (s2, 0, c2)`` with
``rho = t3 + h2 + l2``: ``t2 = atan2(v_x, v_z)``, ``t3 = |v| - h2 - l2``,
``t4 = alpha - t2`` (wrapped to ``(-pi, pi]``). The actuators are the leg lengths of
:func:`~dpra_pin.kinematics.geometry.leg_joint_terms` (as the actuators read them: the
geometric lengths minus the offsets) and ``theta6 = t6 + 2 pi k``, the value of the roll
inside its stroke ``[theta6_min, theta6_max]`` (:func:`~.limits.roll_in_stroke`; a
stroke wider than one turn holds two, and the result names the other one). Nothing here
depends on the anchors but the leg lengths, so the calibration deviations enter through
them alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import OutOfStrokeError, UnreachablePoseError
from ..params import Params
from ..validation import (
    as_matrix,
    as_pose,
    as_rotations,
    as_vector,
    check_bool,
    clip_strokes,
    clip_strokes_array,
    reduce_angle,
    stroke_violations,
)
from .geometry import KinematicConstants, constants, leg_joint_terms
from .limits import roll_in_stroke
from .xp import ARRAY, SCALAR

__all__ = [
    "BatchInverseKinematics",
    "InverseKinematicsResult",
    "central_from_pose",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "pose_from_xyzrpy",
]

_HALF_PI = 0.5 * math.pi
_TWO_PI = 2.0 * math.pi


def central_from_pose(xp, k: KinematicConstants, p, R) -> tuple:
    """The central joints of a tool pose and the quantities that decide reachability.

    Args:
        xp: Function namespace.
        k: Constants of the parameters.
        p: ``O6`` as ``(x, y, z)``.
        R: ``R6`` row-major (9 entries).

    Returns:
        ``(theta, checks)``: ``theta = (t1..t6)`` and ``checks`` the pairs
        ``(reason, value)`` of :func:`inverse_kinematics`, in order, each with the value
        whose sign (``> 0``) makes the pose reachable (``O5_z``, ``c5 - 1e-9``, ``v_z``,
        ``t3``, ``90 deg - |t4|``; then ``e`` of each leg, see
        :func:`~dpra_pin.kinematics.geometry.leg_terms`), and the leg lengths.
    """
    d6, cp = k.d6, k.cp
    o5x, o5y, o5z = p[0] - d6 * R[2], p[1] - d6 * R[5], p[2] - d6 * R[8]
    t1 = xp.atan2(-o5y, o5z)
    s1, c1 = xp.sin(t1), xp.cos(t1)
    # M = Rx(t1)^T R6
    m02, m10, m11 = R[2], c1 * R[3] + s1 * R[6], c1 * R[4] + s1 * R[7]
    m12, m22 = c1 * R[5] + s1 * R[8], c1 * R[8] - s1 * R[5]
    cb = xp.hypot(m02, m22)
    alpha = xp.atan2(m02, m22)
    t5 = xp.atan2(-m12, cb)
    t6 = xp.atan2(m10, m11)
    vx = o5x - cp * xp.sin(alpha)
    vz = xp.hypot(o5y, o5z) - cp - cp * xp.cos(alpha)
    t2 = xp.atan2(vx, vz)
    t3 = xp.hypot(vx, vz) - k.rho0
    t4 = (alpha - t2 + math.pi) % _TWO_PI - math.pi
    legs = leg_joint_terms(xp, k, t1, t2, t3, t4, t5)
    checks = [
        ("O5_z <= 0: theta1 would be beyond +-90 deg", o5z, o5z),
        ("theta5 = +-90 deg (gimbal lock of the central post joint)", cb - 1e-9, -m12),
        ("theta2 would be beyond +-90 deg", vz, t2),
        ("theta3 <= 0 (the tool is too close to the base)", t3, t3),
        ("theta4 would be beyond +-90 deg", _HALF_PI - abs(t4), t4),
    ]
    for i, leg in enumerate(legs):
        reason = f"leg {i + 1}: its second U-joint angle would be beyond +-90 deg"
        checks.append((reason, leg[3], leg[3]))
    return (t1, t2, t3, t4, t5, t6), checks, [leg[2] for leg in legs]


def pose_from_xyzrpy(x: float, y: float, z: float, roll: float, pitch: float, yaw: float):
    """A tool pose from a position and roll-pitch-yaw angles.

    Args:
        x, y, z: Position of the tool point O6 in {0} (m).
        roll, pitch, yaw: ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (rad), via
            ``pin.rpy.rpyToMatrix``; each is first reduced to ``(-pi, pi]`` and must be
            at most :data:`~dpra_pin.validation.MAX_ANGLE` (1000 rad) in magnitude.

    Returns:
        ``pin.SE3``.

    Raises:
        InputError: A non-finite value, or an angle beyond 1000 rad (a typo: its
            reduction would lose precision).
    """
    v = as_vector([x, y, z], 3, "position")
    rpy = [reduce_angle(a, n) for a, n in ((roll, "roll"), (pitch, "pitch"), (yaw, "yaw"))]
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), v.copy())


@dataclass(frozen=True, eq=False)
class InverseKinematicsResult:
    """Result of :func:`inverse_kinematics`.

    Attributes:
        actuators: ``a = (L1..L5, theta6)`` (m, rad), shape (6,); ``theta6`` is the value
            of the roll inside its stroke.
        central_joints: ``(t1..t6)`` (rad, rad, m, rad, rad, rad), shape (6,).
        other_roll: The second value of the roll inside its stroke (``theta6 +- 2 pi``),
            when the stroke is wider than one turn and holds two; else ``None``.
    """

    actuators: np.ndarray
    central_joints: np.ndarray
    other_roll: float | None = None


def inverse_kinematics(
    params: Params, pose: object, *, check_strokes: bool = True
) -> InverseKinematicsResult:
    """Exact closed-form inverse kinematics of the DPRA (module docstring).

    Args:
        params: Design parameters.
        pose: The tool frame {6}: a ``pin.SE3`` or a ``(position (3,), rotation (3, 3))``
            pair (m).
        check_strokes: Raise :class:`OutOfStrokeError` if an actuator is out of stroke.

    Returns:
        Actuators (the roll's value inside its stroke), central joints, and the other
        value of the roll where the stroke holds two.

    Raises:
        InputError: A malformed pose or a rotation that is not orthonormal.
        UnreachablePoseError: ``O5_z <= 0``, ``t5 = +-90 deg``, ``|t2|`` or ``|t4|`` at or
            beyond 90 deg, ``t3 <= 0``, or a leg whose second U-joint angle would be
            beyond 90 deg (``sqrt(d_y^2 + d_z^2) <= cp``).
        OutOfStrokeError: With ``check_strokes``, one entry per actuator out of stroke.
    """
    k = constants(params)
    if check_strokes is not True and check_strokes is not False:
        check_strokes = check_bool(check_strokes, "check_strokes")
    p, R = as_pose(pose)
    theta, checks, lengths = central_from_pose(SCALAR, k, p.tolist(), R.ravel().tolist())
    for reason, margin, value in checks:
        if not margin > 0.0:
            raise UnreachablePoseError(reason, value)
    roll, other = roll_in_stroke(SCALAR, theta[5], k.low[5], k.high[5])
    theta = (*theta[:5], roll)
    a = [*lengths, roll]
    low, high = k.low, k.high
    if not (
        low[0] <= a[0] <= high[0]
        and low[1] <= a[1] <= high[1]
        and low[2] <= a[2] <= high[2]
        and low[3] <= a[3] <= high[3]
        and low[4] <= a[4] <= high[4]
    ):  # out of stroke, within the slack of a stroke end, or not finite (too far away)
        if not math.isfinite(a[0] + a[1] + a[2] + a[3] + a[4]):
            raise UnreachablePoseError("the position is too far away (the legs overflow)", a)
        if check_strokes:
            viol = stroke_violations(low, high, a)
            if viol:
                raise OutOfStrokeError(viol)
            a = clip_strokes(low, high, a)  # within LIMIT_TOLERANCE of a stroke end
    elif check_strokes and not low[5] <= a[5] <= high[5]:
        viol = stroke_violations(low, high, a)
        if viol:
            raise OutOfStrokeError(viol)
        a = clip_strokes(low, high, a)
    return InverseKinematicsResult(
        np.array(a), np.array(theta), None if math.isnan(other) else float(other)
    )


@dataclass(frozen=True, eq=False)
class BatchInverseKinematics:
    """Result of :func:`inverse_kinematics_batch` (N samples).

    Attributes:
        actuators: ``a`` per sample, shape (N, 6); NaN rows where unreachable.
        central_joints: ``(t1..t6)`` per sample, shape (N, 6); NaN where unreachable.
        reachable: The closed form has a valid solution (the conditions of
            :func:`inverse_kinematics`), shape (N,).
        in_stroke: Reachable and every actuator inside its stroke, shape (N,).
        other_roll: The second value of the roll inside its stroke per sample (a stroke
            wider than one turn), NaN where there is one value only, shape (N,).
    """

    actuators: np.ndarray
    central_joints: np.ndarray
    reachable: np.ndarray
    in_stroke: np.ndarray
    other_roll: np.ndarray


def inverse_kinematics_batch(
    params: Params, positions: np.ndarray, rotations: np.ndarray
) -> BatchInverseKinematics:
    """Vectorised :func:`inverse_kinematics`; no exception per sample, masks instead.

    Args:
        params: Design parameters.
        positions: Tool points O6 in {0}, shape (N, 3) (m).
        rotations: Tool orientations R6, shape (N, 3, 3): rotation matrices
            (orthonormal to ``ROTATION_TOLERANCE``, det +1).

    Returns:
        Actuators (the roll inside its stroke, as :func:`inverse_kinematics`), central
        joints, the ``reachable`` / ``in_stroke`` masks and ``other_roll``. Actuators
        within :data:`~dpra_pin.limits.LIMIT_TOLERANCE` of a stroke end count as in
        stroke and are clipped onto it.

    Raises:
        InputError: Wrong shapes, non-finite values, or a matrix that is not a rotation
            (the first such row is named).
    """
    P = as_matrix(positions, 3, "positions")
    R = as_rotations(rotations, P.shape[0])
    with np.errstate(invalid="ignore", over="ignore"):
        theta, checks, lengths = central_from_pose(
            ARRAY, constants(params), P.T, R.reshape(-1, 9).T
        )
        reach = np.ones(P.shape[0], dtype=bool)
        for _, margin, _ in checks:
            reach &= margin > 0.0
        roll, other = roll_in_stroke(ARRAY, theta[5], params.theta6_min, params.theta6_max)
        th = np.stack([*theta[:5], roll], axis=1)
        act = np.stack([*lengths, roll], axis=1)
        reach &= np.all(np.isfinite(act), axis=1) & np.all(np.isfinite(th), axis=1)
        th[~reach] = np.nan
        act[~reach] = np.nan
        clipped, within = clip_strokes_array(params.stroke_low, params.stroke_high, act)
        in_stroke = reach & within
        act[in_stroke] = clipped[in_stroke]
        other[~reach] = np.nan
    return BatchInverseKinematics(act, th, reach, in_stroke, other)
