"""Closed-loop rigid-body dynamics of the DPRA with Pinocchio: inverse and forward.

**Model.** The open tree of :mod:`dpra_pin.model.robot` (21 one-dof joints, ``nq = nv = 21``)
with two additions, in a copy of the Pinocchio model (the kinematic model is untouched):

* the **rotor inertia** of each motor, reflected to its actuated joint as Pinocchio's
  ``armature``: ``J_rotor n^2`` with ``n`` the gear ratio of :func:`gear_ratios`
  (``2 pi / lead`` rad per m for the ball screws, ``worm_ratio`` for the roll), so
  about 237 kg per leg and 1.2 kg m^2 for the roll with the default parameters;
* an optional **payload**, a point mass at the tool point O6 (it weighs and it has
  inertia; the statics of :mod:`dpra_pin.mechanics.statics` count only its weight).

The loops are the five closures of ``closures.yaml``: each leg tip ``leg{i}_tip`` must
coincide with its anchor. ``K`` (15 x 21) stacks the world-axes velocity of each tip
relative to its anchor, ``getFrameJacobian(.., LOCAL_WORLD_ALIGNED)[:3]`` of the tip minus
that of the anchor, so the loops stay closed when ``K dq = 0``.

**Closed-loop motion** for actuators ``a(t)`` (paper: ``(L1..L5, theta6)``):

* ``q``: Pinocchio's Newton on the passive joints (:func:`dpra_pin.solve_closed_loop`);
* ``dq = G da`` with ``G[actuated] = I``, ``G[passive] = -K_p^-1 K_a``;
* ``ddq = G dda + h``: differentiating ``K dq = 0`` once more gives
  ``K ddq = -dK dq = -c(q, dq)``, where ``c`` is the **classical acceleration** of each
  tip relative to its anchor at ``ddq = 0`` (``getFrameClassicalAcceleration``), hence
  ``h[actuated] = 0``, ``h[passive] = -K_p^-1 c``.

For a tool trajectory the same relations are inverted through the closed-loop Jacobian
``J_closed = J_tool G``: ``da = J_closed^-1 V`` and
``dda = J_closed^-1 (A - J_tool h - a_tool(q, dq, 0))`` for the tool twist ``V`` and its
classical acceleration ``A`` (world axes, O6, linear first).

**Inverse dynamics** (21 equations, 21 unknowns, the statics' system with the motion
added)::

    S^T tau_a + K^T lambda = M(q) ddq + C(q, dq) dq + g(q) - J_tool^T w

with the right-hand side from Pinocchio's ``rnea`` (rotor inertia and payload included),
``w = (f, m)`` the wrench applied by the environment on the tool at O6 (world axes, as
in :func:`dpra_pin.static_forces`) and ``lambda_i`` the force of the anchor on leg tip
``i`` (world axes, N). Equivalently ``tau_a = G^T (rnea - J_tool^T w)``.

**Motor torques.** ``tau_a`` includes the force that accelerates the rotors,
``armature * dda``. The rest, ``tau_a - armature * dda``, is the load the ball screw (or
the worm) carries, turned into motor torque by :func:`dpra_pin.mechanics.statics.motor_torques`
(lead, worm ratio, efficiencies: the driving case, as in the statics); the rotor's own
inertia torque ``J_rotor n dda`` is added on the motor side, without losses.

**Forward dynamics.** ``pin.constraintDynamics`` with the legacy
``RigidConstraintModel`` (``CONTACT_3D``, ``LOCAL``) for each closure, with Baumgarte
terms (:func:`forward_dynamics`); :func:`dpra_pin.mechanics.integration.simulate_dynamics`
integrates it in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..errors import InputError, SingularityError
from ..kinematics import inverse_kinematics, leg_joints
from ..model.closed_loop import solve_closed_loop
from ..model.robot import DpraModel, check_model
from ..params import Params
from ..validation import (
    DEFAULT_THRESHOLD,
    MAX_FORCE,
    MAX_MOMENT,
    MAX_PAYLOAD,
    as_bounded_vector,
    check_actuators,
    check_bool,
    check_instance,
    check_int,
    check_real,
    real_array,
    require_finite,
)
from .statics import motor_torques

__all__ = [
    "DEFAULT_BAUMGARTE",
    "MAX_ACCELERATION",
    "MAX_RATE",
    "ClosedLoopDynamics",
    "ClosedLoopState",
    "DynamicsJacobians",
    "DynamicsWorkspace",
    "ForwardStep",
    "InverseDynamicsResult",
    "closed_loop_dynamics",
    "closed_loop_state",
    "dynamics_jacobians",
    "dynamics_workspace",
    "forward_dynamics",
    "gear_ratios",
    "inverse_dynamics",
    "mechanical_energy",
    "reflected_inertias",
    "tool_state",
]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

#: Baumgarte gains ``(Kp [1/s^2], Kd [1/s])`` of the closures in forward dynamics: the
#: closure error obeys ``e'' + Kd e' + Kp e = 0`` (critically damped at 10 rad/s). Stiffer
#: gains react to the O(dt^2) gaps of RK4's intermediate stages and cost accuracy
#: (1e4, 2e2: 2e-8 m of actuator error after 0.5 s at dt = 2 ms, against 6e-13 m here).
DEFAULT_BAUMGARTE = (1.0e2, 2.0e1)
#: Bounds of the motion inputs: actuator rates and joint velocities (m/s, rad/s), and
#: accelerations (m/s^2, rad/s^2), each component.
MAX_RATE = 1e3
MAX_ACCELERATION = 1e6


# ------------------------------------------------------------------------------------
# drives
# ------------------------------------------------------------------------------------


def gear_ratios(params: Params) -> np.ndarray:
    """Motor angle per unit of actuator coordinate (6,), lossless.

    ``2 pi / screw_lead`` (rad per m) for the five ball screws, ``worm_ratio`` (rad per
    rad) for the roll. (``params.drive_ratios`` is this times the efficiency.)
    """
    return np.array([2.0 * math.pi / params.screw_lead] * 5 + [params.worm_ratio])


def reflected_inertias(params: Params) -> np.ndarray:
    """Rotor inertia of each motor reflected to its actuated joint (6,): ``J_r n^2``.

    kg for the five legs (the rotor and screw seen as a mass on the prismatic joint),
    kg m^2 for the roll.
    """
    n = gear_ratios(params)
    rotor = np.array([params.leg_motor_rotor_inertia] * 5 + [params.roll_motor_rotor_inertia])
    return rotor * n**2


# ------------------------------------------------------------------------------------
# model and workspace
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ClosedLoopDynamics:
    """The dynamic model: the DPRA's open tree with rotors and payload, and its loops.

    Build it with :func:`closed_loop_dynamics`.

    Attributes:
        dm: The kinematic model (its ``model`` is not modified).
        model: Copy of ``dm.model`` with ``armature`` on the actuated joints and the
            payload on the tool's joint.
        payload: Point mass at O6, kg.
        armature: (6,) reflected rotor inertias on ``a`` (zeros without rotors).
        closure_frames: ``(tip, anchor)`` frame ids, in the order of the closures.
        rigid_constraints: The legacy 3D ``RigidConstraintModel`` of each closure
            (``LOCAL``), with Baumgarte gains, for ``pin.constraintDynamics``.
        baumgarte: ``(Kp, Kd)`` of those constraints.
    """

    dm: DpraModel
    model: pin.Model
    payload: float
    armature: np.ndarray
    closure_frames: tuple[tuple[int, int], ...]
    rigid_constraints: pin.StdVec_RigidConstraintModel
    baumgarte: tuple[float, float]

    @property
    def params(self) -> Params:
        """The design parameters."""
        return self.dm.params

    def create_workspace(self) -> DynamicsWorkspace:
        """A fresh :class:`DynamicsWorkspace` (Pinocchio datas to reuse)."""
        kin_data, kin_cdatas = self.dm.create_data()
        cdatas = pin.StdVec_RigidConstraintData()
        for cm in self.rigid_constraints:
            cdatas.append(cm.createData())
        data = self.model.createData()
        pin.initConstraintDynamics(self.model, data, self.rigid_constraints, cdatas)
        return DynamicsWorkspace(data, kin_data, kin_cdatas, cdatas)


@dataclass(eq=False)
class DynamicsWorkspace:
    """Mutable Pinocchio datas for one thread of dynamics computations.

    Attributes:
        data: ``pin.Data`` of :attr:`ClosedLoopDynamics.model`.
        kin_data, kin_cdatas: Data and point-anchor datas of the kinematic model (for
            the closed-loop Newton).
        rigid_datas: Datas of the legacy constraints (forward dynamics).
        q_warm: Last closed configuration, the next Newton's warm start.
    """

    data: pin.Data
    kin_data: pin.Data
    kin_cdatas: list
    rigid_datas: pin.StdVec_RigidConstraintData
    q_warm: np.ndarray | None = field(default=None, repr=False)


def closed_loop_dynamics(
    dm: DpraModel,
    *,
    payload: float = 0.0,
    rotor_inertia: bool = True,
    baumgarte: tuple[float, float] = DEFAULT_BAUMGARTE,
) -> ClosedLoopDynamics:
    """The dynamic model of the closed-loop DPRA.

    Args:
        dm: The kinematic model from :func:`dpra_pin.load`.
        payload: Point mass at O6 (kg, >= 0).
        rotor_inertia: Add the motors' reflected rotor inertia (:func:`reflected_inertias`).
        baumgarte: ``(Kp, Kd)`` of the closures in forward dynamics (1/s^2, 1/s, >= 0).

    Raises:
        InputError: A negative or non-finite payload or gain.
    """
    check_model(dm)
    mp = check_real(payload, "payload", 0.0, MAX_PAYLOAD, unit="kg")
    rotor_inertia = check_bool(rotor_inertia, "rotor_inertia")
    gains = real_array(baumgarte, "baumgarte", "2 numbers (Kp, Kd)")
    if gains.shape != (2,):
        raise InputError("baumgarte", baumgarte, "must be 2 numbers (Kp, Kd)")
    kp, kd = (check_real(float(v), n, 0.0, 1e8) for n, v in zip(("Kp", "Kd"), gains, strict=True))
    model = pin.Model(dm.model)
    arm = reflected_inertias(dm.params) if rotor_inertia else np.zeros(6)
    armature = np.zeros(model.nv)
    armature[dm.actuated_idx] = arm
    model.armature = armature
    tool = model.frames[dm.tool_frame]
    if mp > 0.0:
        point = pin.Inertia(mp, tool.placement.translation, np.zeros((3, 3)))
        model.inertias[tool.parentJoint] = model.inertias[tool.parentJoint] + point
    pairs = tuple((dm.frame_id(c.frame1), dm.frame_id(c.frame2)) for c in dm.closures.closures)
    rigid = pin.StdVec_RigidConstraintModel()
    for i1, i2 in pairs:
        f1, f2 = model.frames[i1], model.frames[i2]
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D,
            model,
            f1.parentJoint,
            f1.placement,
            f2.parentJoint,
            f2.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.setBaumgarteCorrectorParameters(pin.BaumgarteCorrectorParameters(kp, kd))
        rigid.append(cm)
    return ClosedLoopDynamics(dm, model, mp, arm, pairs, rigid, (kp, kd))


def _wrench(force: object, moment: object) -> np.ndarray:
    return np.concatenate(
        (
            as_bounded_vector(force, 3, "force", "N", MAX_FORCE),
            as_bounded_vector(moment, 3, "moment", "N m", MAX_MOMENT),
        )
    )


def dynamics_workspace(dyn: object, ws: object = None) -> DynamicsWorkspace:
    """Check the dynamic model and return the workspace ``ws`` (a new one for ``None``).

    Raises:
        InputTypeError: ``dyn`` is not a :class:`ClosedLoopDynamics` or ``ws`` not a
            :class:`DynamicsWorkspace`.
    """
    check_instance(dyn, ClosedLoopDynamics, "dyn", "a ClosedLoopDynamics (closed_loop_dynamics)")
    if ws is None:
        return dyn.create_workspace()
    check_instance(ws, DynamicsWorkspace, "ws", "a DynamicsWorkspace (create_workspace)")
    return ws


# ------------------------------------------------------------------------------------
# closed-loop kinematics to second order
# ------------------------------------------------------------------------------------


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
    K_p_inv = _inverse("K_p", K[:, pas], threshold)
    G = np.zeros((model.nv, 6))
    G[act] = np.eye(6)
    G[pas] = -K_p_inv @ K[:, act]
    err = math.nan
    if gaps:
        d = [data.oMf[i1].translation - data.oMf[i2].translation for i1, i2 in dyn.closure_frames]
        err = float(np.sqrt(np.square(d).sum(axis=1)).max())
    return DynamicsJacobians(K, K_p_inv, G, J_tool, err)


def _inverse(name: str, A: np.ndarray, threshold: float) -> np.ndarray:
    """``A^-1``, refused when ``A``'s 1-norm condition number exceeds ``threshold``."""
    try:
        inv = np.linalg.inv(A)
    except np.linalg.LinAlgError:
        raise SingularityError(name, math.inf, threshold) from None
    cond = np.abs(A).sum(axis=0).max() * np.abs(inv).sum(axis=0).max()
    if not cond <= threshold:
        raise SingularityError(name, float(cond), threshold)
    return inv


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


def _state(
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
    """The state at a closed ``q`` from actuator rates or from a tool twist/acceleration;
    the closure error is measured unless given."""
    jac = dynamics_jacobians(dyn, ws.data, q, threshold, gaps=closure_error is None)
    G, J_tool = jac.G, jac.J_tool
    tool_pose = pin.SE3(ws.data.oMf[dyn.dm.tool_frame])
    if da is None or dda is None:
        J_inv = _inverse("J_closed", J_tool @ G, threshold)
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
    warm = q0 if q0 is not None else ws.q_warm
    sol = solve_closed_loop(dyn.dm, a, warm, data=ws.kin_data, cdatas=ws.kin_cdatas)
    return _state(dyn, ws, sol.q, da=da, dda=dda, threshold=threshold, closure_error=sol.residual)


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
    theta = inverse_kinematics(dyn.params, pose).central_joints
    q = dyn.dm.configuration(theta, leg_joints(dyn.params, theta))
    return _state(dyn, ws, q, twist=twist, accel=acc, threshold=threshold)


# ------------------------------------------------------------------------------------
# inverse dynamics
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class InverseDynamicsResult:
    """Actuator loads that produce a closed-loop motion.

    Attributes:
        tau_a: (6,) generalized forces of the actuated joints (N for legs 1-5, N m for
            the roll; positive extends the leg): the ``tau`` of
            ``S^T tau + K^T lambda = rnea - J_tool^T w``, the rotors' inertia included.
        rotor_forces: (6,) the part of ``tau_a`` that accelerates the rotors,
            ``armature * dda``.
        drive_loads: (6,) ``tau_a - rotor_forces``: the load carried by each ball screw
            (N) and by the worm (N m).
        motor_torques: (6,) motor torques, N m: ``motor_torques(drive_loads)`` (lead,
            ratio, efficiency) plus the rotor inertia torque ``J_r n dda``.
        closure_forces: (5, 3) force of each anchor on its leg tip, world axes, N.
        wrench: (6,) the environment's wrench on the tool at O6.
        joint_torques: (21,) ``rnea(q, dq, ddq)`` of the open tree.
    """

    tau_a: np.ndarray
    rotor_forces: np.ndarray
    drive_loads: np.ndarray
    motor_torques: np.ndarray
    closure_forces: np.ndarray
    wrench: np.ndarray
    joint_torques: np.ndarray

    @property
    def actuator_forces(self) -> np.ndarray:
        """(5,) leg forces, N (``tau_a[:5]``)."""
        return self.tau_a[:5]

    @property
    def roll_torque(self) -> float:
        """Roll joint torque about +z5, N m (``tau_a[5]``)."""
        return float(self.tau_a[5])


def inverse_dynamics(
    dyn: ClosedLoopDynamics,
    state: ClosedLoopState,
    *,
    force: object = (0.0, 0.0, 0.0),
    moment: object = (0.0, 0.0, 0.0),
    ws: DynamicsWorkspace | None = None,
) -> InverseDynamicsResult:
    """Actuator forces, roll torque and motor torques for a closed-loop motion.

    Solves ``S^T tau_a + K^T lambda = rnea(q, dq, ddq) - J_tool^T w``.

    Args:
        dyn: The dynamic model (its payload is part of the robot).
        state: From :func:`closed_loop_state` or :func:`tool_state`.
        force: ``f`` (N) applied by the environment on the tool at O6, world axes.
        moment: ``m`` (N m), the same.
        ws: Workspace to reuse.

    Raises:
        InputError: A malformed force or moment.
    """
    ws = dynamics_workspace(dyn, ws)
    check_instance(state, ClosedLoopState, "state", "a ClosedLoopState (closed_loop_state)")
    w = _wrench(force, moment)
    model, dm = dyn.model, dyn.dm
    tau = np.array(pin.rnea(model, ws.data, state.q, state.dq, state.ddq))
    A = np.zeros((model.nv, model.nv))
    A[dm.actuated_idx, np.arange(6)] = 1.0
    A[:, 6:] = state.K.T
    try:
        x = np.linalg.solve(A, tau - state.J_tool.T @ w)
    except np.linalg.LinAlgError:
        raise SingularityError("[S^T K^T]", math.inf, DEFAULT_THRESHOLD) from None
    require_finite(x, "inverse dynamics", "the motion is too fast or near a singularity")
    tau_a = x[:6].copy()
    rotor = dyn.armature * state.dda
    loads = tau_a - rotor
    motors = motor_torques(dm.params, loads) + rotor / gear_ratios(dm.params)
    return InverseDynamicsResult(
        tau_a=tau_a,
        rotor_forces=rotor,
        drive_loads=loads,
        motor_torques=motors,
        closure_forces=x[6:].reshape(-1, 3),
        wrench=w,
        joint_torques=tau,
    )


def mechanical_energy(
    dyn: ClosedLoopDynamics, q: np.ndarray, dq: np.ndarray, ws: DynamicsWorkspace | None = None
) -> tuple[float, float]:
    """Kinetic (rotors included) and potential energy (J) of the robot and payload.

    Pinocchio's ``computeKineticEnergy`` (``dq^T M dq / 2``, armature included) and
    ``computePotentialEnergy`` (``-sum m_i g . c_i``, zero at the height of O0).
    """
    ws = dynamics_workspace(dyn, ws)
    q = dyn.dm.as_configuration(q)
    dq = as_bounded_vector(dq, dyn.model.nv, "dq", "m/s, rad/s", MAX_RATE)
    kinetic = pin.computeKineticEnergy(dyn.model, ws.data, q, dq)
    potential = pin.computePotentialEnergy(dyn.model, ws.data, q)
    return float(kinetic), float(potential)


# ------------------------------------------------------------------------------------
# forward dynamics
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ForwardStep:
    """The constrained acceleration for given actuator loads.

    Attributes:
        ddq: (21,) joint accelerations (closure drift corrected by the Baumgarte terms).
        closure_forces: (15,) Pinocchio's contact forces ``lambda_c`` (each in the local
            frame of its leg tip).
        iterations: Proximal iterations used.
    """

    ddq: np.ndarray
    closure_forces: np.ndarray
    iterations: int


def forward_dynamics(
    dyn: ClosedLoopDynamics,
    q: np.ndarray,
    dq: np.ndarray,
    tau_a: object,
    *,
    force: object = (0.0, 0.0, 0.0),
    moment: object = (0.0, 0.0, 0.0),
    ws: DynamicsWorkspace | None = None,
    accuracy: float = 1e-12,
    max_iter: int = 50,
) -> ForwardStep:
    """Joint accelerations of the closed loop for actuator loads ``tau_a``.

    ``pin.constraintDynamics`` with the five 3D closures and their Baumgarte terms; the
    passive joints carry no torque, the tool wrench enters as ``J_tool^T w``.

    Args:
        dyn: The dynamic model.
        q, dq: Joint positions and velocities (21,).
        tau_a: (6,) actuator forces (N) and roll torque (N m), rotor inertia included.
        force, moment: Wrench of the environment on the tool at O6, world axes.
        ws: Workspace to reuse.
        accuracy, max_iter: Settings of Pinocchio's proximal solver.
    """
    ws = dynamics_workspace(dyn, ws)
    model, dm, data = dyn.model, dyn.dm, ws.data
    q = dm.as_configuration(q)
    dq = as_bounded_vector(dq, model.nv, "dq", "m/s, rad/s", MAX_RATE)
    tau_a = as_bounded_vector(tau_a, 6, "tau_a", "N, N m", MAX_FORCE)
    w = _wrench(force, moment)
    accuracy = check_real(accuracy, "accuracy", 0.0, 1e-3, low_open=True)
    max_iter = check_int(max_iter, "max_iter", 1, 10_000)
    tau = np.zeros(model.nv)
    tau[dm.actuated_idx] = tau_a
    if np.any(w):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        tau += pin.getFrameJacobian(model, data, dm.tool_frame, _LWA).T @ w
    settings = pin.ProximalSettings(accuracy, 1e-12, max_iter)
    ddq = pin.constraintDynamics(
        model, data, q, dq, tau, dyn.rigid_constraints, ws.rigid_datas, settings
    )
    require_finite(ddq, "forward dynamics", "the loads or the velocities are too large")
    return ForwardStep(np.array(ddq), np.array(data.lambda_c), int(settings.iter))
