"""The closed-loop motion of the DPRA to second order: ``q, dq, ddq`` from actuator
positions, rates and accelerations, or from a tool pose, twist and acceleration.

``K`` (15 x 21) stacks the world-axes velocity of each leg tip relative to its anchor
(the difference of their frame Jacobians), so the loops stay closed when ``K dq = 0``.
For actuators ``a(t)``: ``q`` by Pinocchio's Newton on the passive joints
(:func:`dpra_pin.solve_closed_loop`); ``dq = G da`` (:mod:`dpra_pin.model.loops`);
``ddq = G dda + h``, since ``K ddq = -dK dq = -c(q, dq)`` with ``c`` the **classical
acceleration** of each tip relative to its anchor at ``ddq = 0``, hence
``h[passive] = -K_p^-1 c``. For a tool trajectory, through ``J_closed = J_tool G``:
``da = J_closed^-1 V`` and ``dda = J_closed^-1 (A - J_tool h - a_tool(q, dq, 0))`` for
the tool twist ``V`` and its classical acceleration ``A`` (world axes, O6, linear first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..kinematics import inverse_kinematics, leg_joints
from ..model.closed_loop import compute_closed_loop
from ..model.loops import conditioned_inverse, passive_map
from ..validation import (
    DEFAULT_THRESHOLD,
    as_bounded_vector,
    check_actuators,
    check_threshold,
)
from .dynamic_model import ClosedLoopDynamics, DynamicsWorkspace, dynamics_workspace

__all__ = [
    "MAX_ACCELERATION",
    "MAX_RATE",
    "ClosedLoopState",
    "DynamicsJacobians",
    "closed_loop_state",
    "compute_closed_loop_state",
    "compute_state",
    "compute_tool_state",
    "dynamics_jacobians",
    "tool_state",
]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

#: Bounds of the motion inputs: actuator rates and joint velocities (m/s, rad/s), and
#: accelerations (m/s^2, rad/s^2), each component.
MAX_RATE = 1e3
MAX_ACCELERATION = 1e6


@dataclass(frozen=True, eq=False)
class ClosedLoopState:
    """A closed-loop configuration with its velocity and acceleration.

    Attributes:
        q, dq, ddq: (21,) joint positions, velocities, accelerations (``K dq = 0``,
            ``K ddq + c = 0``).
        a, da, dda: (6,) the actuated entries of ``q, dq, ddq``.
        K: (15, 21) closure Jacobian (world-axes tip velocity relative to its anchor).
        c: (15,) classical acceleration of each tip relative to its anchor at
            ``ddq = 0`` (``dK dq``), m/s^2.
        G: (21, 6) ``dq = G da``.
        J_tool: (6, 21) ``LOCAL_WORLD_ALIGNED`` Jacobian of ``tool`` (O6).
        tool_twist: (6,) ``(v_O6, w)``, world axes.
        tool_acceleration: (6,) classical acceleration of O6 and angular acceleration.
        tool_pose: The tool frame {6} in the world.
        closure_error: Largest tip-to-anchor distance at ``q`` (m).
    """

    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    a: np.ndarray
    da: np.ndarray
    dda: np.ndarray
    K: np.ndarray
    c: np.ndarray
    G: np.ndarray
    J_tool: np.ndarray
    tool_twist: np.ndarray
    tool_acceleration: np.ndarray
    tool_pose: pin.SE3
    closure_error: float

    @property
    def J_closed(self) -> np.ndarray:
        """(6, 6) ``da/dt`` -> tool twist."""
        return self.J_tool @ self.G


@dataclass(frozen=True, eq=False)
class DynamicsJacobians:
    """The first-order relations of the loops at a configuration, from the dynamic
    model's frame Jacobians (:func:`dpra_pin.closed_loop_jacobians` gives the kinematic
    model's, with Pinocchio's constraint Jacobians).

    Attributes:
        K: (15, 21) world-axes velocity of each leg tip relative to its anchor.
        K_p_inv: (15, 15) inverse of ``K``'s passive columns.
        G: (21, 6) joint velocities per actuator rate (``dq = G da``).
        J_tool: (6, 21) tool Jacobian at O6, world axes (linear first).
        closure_error: Largest tip-to-anchor distance (m); NaN unless measured.
    """

    K: np.ndarray
    K_p_inv: np.ndarray
    G: np.ndarray
    J_tool: np.ndarray
    closure_error: float


def dynamics_jacobians(
    dyn: ClosedLoopDynamics,
    data: pin.Data,
    q: np.ndarray,
    threshold: float = math.inf,
    *,
    gaps: bool = False,
) -> DynamicsJacobians:
    """``K``, ``K_p^-1``, ``G``, ``J_tool`` and the closure error at ``q`` (leaves the
    placements of ``q`` in ``data``).

    The singularity test uses the 1-norm condition number of ``K_p`` (from the inverse
    computed anyway; within a factor 15 of the 2-norm one). With ``gaps`` the closure
    error (largest tip-to-anchor distance) is measured too, else it is NaN."""
    model = dyn.model
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    K = np.concatenate(
        [
            pin.getFrameJacobian(model, data, i1, _LWA)[:3]
            - pin.getFrameJacobian(model, data, i2, _LWA)[:3]
            for i1, i2 in dyn.closure_frames
        ]
    )
    J_tool = pin.getFrameJacobian(model, data, dyn.dm.tool_frame, _LWA)
    act, pas = dyn.dm.actuated_idx, dyn.dm.passive_idx
    pm = passive_map(K, act, pas, threshold)
    err = math.nan
    if gaps:
        d = [data.oMf[i1].translation - data.oMf[i2].translation for i1, i2 in dyn.closure_frames]
        err = float(np.sqrt(np.square(d).sum(axis=1)).max())
    return DynamicsJacobians(K, pm.K_p_inv, pm.G, J_tool, err)


def _drifts(
    dyn: ClosedLoopDynamics, data: pin.Data, q: np.ndarray, dq: np.ndarray, jac: DynamicsJacobians
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``c`` (15,), ``h`` (21,) and the tool's classical acceleration at ``ddq = 0``."""
    model = dyn.model
    pin.forwardKinematics(model, data, q, dq, np.zeros(model.nv))
    c = np.concatenate(
        [
            pin.getFrameClassicalAcceleration(model, data, i1, _LWA).linear
            - pin.getFrameClassicalAcceleration(model, data, i2, _LWA).linear
            for i1, i2 in dyn.closure_frames
        ]
    )
    a_tool = pin.getFrameClassicalAcceleration(model, data, dyn.dm.tool_frame, _LWA).vector
    h = np.zeros(model.nv)
    h[dyn.dm.passive_idx] = -jac.K_p_inv @ c
    return c, h, np.array(a_tool)


def compute_state(
    dyn: ClosedLoopDynamics,
    ws: DynamicsWorkspace,
    q: np.ndarray,
    *,
    da: np.ndarray | None = None,
    dda: np.ndarray | None = None,
    twist: np.ndarray | None = None,
    accel: np.ndarray | None = None,
    threshold: float = DEFAULT_THRESHOLD,
    closure_error: float | None = None,
) -> ClosedLoopState:
    """The state at a closed ``q`` from actuator rates or from a tool twist/acceleration
    (checked inputs; the closure error is measured unless given).

    Raises:
        SingularityError: ``K_p`` or (for a tool twist) ``J_closed`` singular.
    """
    jac = dynamics_jacobians(dyn, ws.data, q, threshold, gaps=closure_error is None)
    G, J_tool = jac.G, jac.J_tool
    tool_pose = pin.SE3(ws.data.oMf[dyn.dm.tool_frame])
    if da is None or dda is None:
        J_inv = conditioned_inverse("J_closed", J_tool @ G, threshold)
    if da is None:
        da = J_inv @ twist
    dq = G @ da
    c, h, a_tool = _drifts(dyn, ws.data, q, dq, jac)
    if dda is None:
        dda = J_inv @ (accel - J_tool @ h - a_tool)
    ddq = G @ dda + h
    ws.q_warm = q
    return ClosedLoopState(
        q=q,
        dq=dq,
        ddq=ddq,
        a=q[dyn.dm.actuated_idx].copy(),
        da=np.array(da, dtype=float),
        dda=np.array(dda, dtype=float),
        K=jac.K,
        c=c,
        G=G,
        J_tool=J_tool,
        tool_twist=J_tool @ dq,
        tool_acceleration=J_tool @ ddq + a_tool,
        tool_pose=tool_pose,
        closure_error=jac.closure_error if closure_error is None else closure_error,
    )


def closed_loop_state(
    dyn: ClosedLoopDynamics,
    a: object,
    da: object,
    dda: object,
    *,
    q0: np.ndarray | None = None,
    ws: DynamicsWorkspace | None = None,
    threshold: float = DEFAULT_THRESHOLD,
) -> ClosedLoopState:
    """The closed-loop ``q, dq, ddq`` for actuator positions, rates and accelerations.

    Args:
        dyn: The dynamic model.
        a: Actuators ``(L1..L5, theta6)`` (m, rad), within their strokes.
        da: Their rates (m/s, rad/s).
        dda: Their accelerations (m/s^2, rad/s^2).
        q0: Warm start of the closed-loop Newton (default: the workspace's last ``q``).
        ws: Workspace to reuse.
        threshold: Largest 1-norm condition number of ``K_p``.

    Raises:
        InputError, OutOfStrokeError: Bad actuators or rates.
        ConvergenceError: The loops do not close.
        SingularityError: ``K_p`` singular (a forward-kinematic singularity).
    """
    ws = dynamics_workspace(dyn, ws)
    a = check_actuators(dyn.params, a)
    da = as_bounded_vector(da, 6, "da", "m/s, rad/s", MAX_RATE)
    dda = as_bounded_vector(dda, 6, "dda", "m/s^2, rad/s^2", MAX_ACCELERATION)
    if q0 is not None:
        q0 = dyn.dm.as_configuration(q0, "q0")
    threshold = check_threshold(threshold)
    return compute_closed_loop_state(dyn, ws, a, da, dda, q0, threshold)


def compute_closed_loop_state(
    dyn: ClosedLoopDynamics,
    ws: DynamicsWorkspace,
    a: np.ndarray,
    da: np.ndarray,
    dda: np.ndarray,
    q0: np.ndarray | None = None,
    threshold: float = DEFAULT_THRESHOLD,
) -> ClosedLoopState:
    """:func:`closed_loop_state` for checked inputs (the torques' path).

    Raises:
        ConvergenceError: The loops do not close.
        SingularityError: ``K_p`` singular.
    """
    warm = q0 if q0 is not None else ws.q_warm
    sol = compute_closed_loop(dyn.dm, ws.kin_data, ws.kin_cdatas, a, warm)
    return compute_state(
        dyn, ws, sol.q, da=da, dda=dda, threshold=threshold, closure_error=sol.residual
    )


def tool_state(
    dyn: ClosedLoopDynamics,
    pose: pin.SE3,
    twist: object,
    acceleration: object,
    *,
    ws: DynamicsWorkspace | None = None,
    threshold: float = DEFAULT_THRESHOLD,
) -> ClosedLoopState:
    """The closed-loop state for a tool pose, twist and acceleration (through the IK).

    Args:
        dyn: The dynamic model.
        pose: Tool frame {6} (world).
        twist: ``(v_O6, w)`` (m/s, rad/s), world axes.
        acceleration: Classical acceleration of O6 and angular acceleration
            (m/s^2, rad/s^2), world axes.
        ws: Workspace to reuse.
        threshold: Largest 1-norm condition number of ``K_p`` and ``J_closed``.

    Raises:
        UnreachablePoseError, OutOfStrokeError: The pose cannot be reached.
        SingularityError: A singular configuration.
    """
    ws = dynamics_workspace(dyn, ws)
    twist = as_bounded_vector(twist, 6, "twist", "m/s, rad/s", MAX_RATE)
    acc = as_bounded_vector(acceleration, 6, "acceleration", "m/s^2, rad/s^2", MAX_ACCELERATION)
    threshold = check_threshold(threshold)
    return compute_tool_state(dyn, ws, pose, twist, acc, threshold)


def compute_tool_state(
    dyn: ClosedLoopDynamics,
    ws: DynamicsWorkspace,
    pose: pin.SE3,
    twist: np.ndarray,
    acceleration: np.ndarray,
    threshold: float = DEFAULT_THRESHOLD,
) -> ClosedLoopState:
    """:func:`tool_state` for a checked twist and acceleration (the pose goes through the
    inverse kinematics, which checks it).

    Raises:
        UnreachablePoseError, OutOfStrokeError: The pose cannot be reached.
        SingularityError: A singular configuration.
    """
    theta = inverse_kinematics(dyn.params, pose).central_joints
    q = dyn.dm.assemble(theta, leg_joints(dyn.params, theta))
    return compute_state(dyn, ws, q, twist=twist, accel=acceleration, threshold=threshold)
