"""Forward dynamics of the closed-loop DPRA and its integration in time.

:func:`forward_dynamics` gives the joint accelerations for actuator loads with
``pin.constraintDynamics`` and the legacy ``RigidConstraintModel`` (``CONTACT_3D``,
``LOCAL``) of each closure of :mod:`dpra_pin.mechanics.dynamic_model`, with Baumgarte terms;
:func:`mechanical_energy` the robot's kinetic and potential energy.
:func:`simulate_dynamics` integrates the forward dynamics by RK4 with a fixed step.
After each step the passive joints can be projected back onto the loops (actuators
held, Newton of :func:`dpra_pin.solve_closed_loop`) and the velocity onto ``K dq = 0``;
the drift off the loops before each projection is recorded, so a run shows what the
projection corrects (docs/dynamics.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InputError
from ..model.closed_loop import solve_closed_loop
from ..validation import (
    MAX_FORCE,
    as_bounded_vector,
    as_wrench,
    check_bool,
    check_int,
    check_real,
    require_finite,
)
from .dynamic_model import ClosedLoopDynamics, DynamicsWorkspace, dynamics_workspace
from .motion import MAX_RATE, dynamics_jacobians

__all__ = [
    "MAX_DT",
    "MAX_DURATION",
    "MAX_STEPS",
    "MIN_DT",
    "ForwardDynamicsResult",
    "ForwardStep",
    "TorqueInput",
    "forward_dynamics",
    "mechanical_energy",
    "simulate_dynamics",
]

#: Bounds of the integration: longest duration (s), time-step range (s), most steps.
MAX_DURATION = 1e3
MIN_DT, MAX_DT = 1e-6, 1.0
MAX_STEPS = 100_000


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
    w = as_wrench(force, moment)
    accuracy = check_real(accuracy, "accuracy", 0.0, 1e-3, low_open=True)
    max_iter = check_int(max_iter, "max_iter", 1, 10_000)
    tau = np.zeros(model.nv)
    tau[dm.actuated_idx] = tau_a
    if np.any(w):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        tau += pin.getFrameJacobian(model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED).T @ w
    settings = pin.ProximalSettings(accuracy, 1e-12, max_iter)
    ddq = pin.constraintDynamics(
        model, data, q, dq, tau, dyn.rigid_constraints, ws.rigid_datas, settings
    )
    require_finite(ddq, "forward dynamics", "the loads or the velocities are too large")
    return ForwardStep(np.array(ddq), np.array(data.lambda_c), int(settings.iter))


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


@dataclass(frozen=True, eq=False)
class ForwardDynamicsResult:
    """A trajectory integrated by :func:`simulate_dynamics`.

    Attributes:
        times: (n + 1,) s.
        q, dq, ddq: (n + 1, 21) positions, velocities and accelerations at ``times``
            (after the projection, if any).
        tau_a: (n + 1, 6) actuator loads applied at ``times``.
        closure_drift: (n + 1,) largest tip-to-anchor distance reached by each step
            before its projection (m); 0 at the start.
        velocity_drift: (n + 1,) largest ``|K dq|`` before the projection (m/s).
        dt: Time step, s.
        project: Whether the state was projected onto the loops after each step.
    """

    times: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    tau_a: np.ndarray
    closure_drift: np.ndarray
    velocity_drift: np.ndarray
    dt: float
    project: bool

    @property
    def max_closure_drift(self) -> float:
        """Largest closure drift over the run, m."""
        return float(self.closure_drift.max())

    @property
    def max_velocity_drift(self) -> float:
        """Largest velocity drift over the run, m/s."""
        return float(self.velocity_drift.max())


#: Actuator loads for :func:`simulate_dynamics`: constant (6,) or ``(t, q, dq) -> (6,)``.
TorqueInput = np.ndarray | Callable[[float, np.ndarray, np.ndarray], np.ndarray]


def simulate_dynamics(
    dyn: ClosedLoopDynamics,
    q0: np.ndarray,
    dq0: np.ndarray,
    tau_a: TorqueInput,
    duration: float,
    *,
    dt: float = 1e-3,
    force: object = (0.0, 0.0, 0.0),
    moment: object = (0.0, 0.0, 0.0),
    project: bool = True,
    ws: DynamicsWorkspace | None = None,
) -> ForwardDynamicsResult:
    """Integrate the constrained motion from ``(q0, dq0)`` with RK4.

    Each stage calls :func:`forward_dynamics` (Baumgarte terms hold the loops within the
    step). With ``project``, after each step the passive joints are solved again with
    the actuators held (Newton, :func:`dpra_pin.solve_closed_loop`) and the velocity is
    replaced by ``G da``; the distance the step had drifted off the loops is recorded
    either way.

    Args:
        dyn: The dynamic model.
        q0, dq0: A closed configuration and a velocity with ``K dq0 = 0`` (21,).
        tau_a: Actuator loads (6,), constant, or a function ``(t, q, dq) -> (6,)``.
        duration: Time to integrate, s (> 0).
        dt: Step, s (> 0).
        force, moment: Constant wrench of the environment on the tool at O6.
        project: Project onto the loops after each step.
        ws: Workspace to reuse.

    Raises:
        InputError: Bad arguments.
        OutOfStrokeError: An actuator leaves its stroke (with ``project``).
        ConvergenceError: The projection fails.
    """
    ws = dynamics_workspace(dyn, ws)
    model, dm = dyn.model, dyn.dm
    duration = check_real(duration, "duration", 0.0, MAX_DURATION, low_open=True, unit="s")
    dt = check_real(dt, "dt", MIN_DT, MAX_DT, unit="s")
    if duration / dt > MAX_STEPS:
        raise InputError(
            "dt", dt, f"gives more than {MAX_STEPS} steps over {duration:g} s: use a larger dt"
        )
    project = check_bool(project, "project")
    q = dm.as_configuration(q0, "q0").copy()
    dq = as_bounded_vector(dq0, model.nv, "dq0", "m/s, rad/s", MAX_RATE).copy()
    if callable(tau_a):
        tau_fn = tau_a
    else:
        const = as_bounded_vector(tau_a, 6, "tau_a", "N, N m", MAX_FORCE)

        def tau_fn(t: float, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
            return const

    def accel(t: float, q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tau = as_bounded_vector(tau_fn(t, q, dq), 6, "tau_a(t, q, dq)", "N, N m", MAX_FORCE)
        step = forward_dynamics(dyn, q, dq, tau, force=force, moment=moment, ws=ws)
        return step.ddq, tau

    n = math.ceil(duration / dt - 1e-9)
    times = np.arange(n + 1) * dt
    Q, V, A = np.empty((n + 1, model.nq)), np.empty((n + 1, model.nv)), np.empty((n + 1, model.nv))
    T = np.empty((n + 1, 6))
    drift, vdrift = np.zeros(n + 1), np.zeros(n + 1)
    Q[0], V[0] = q, dq
    A[0], T[0] = accel(0.0, q, dq)
    kin_data = ws.kin_data
    for k in range(n):
        t = times[k]
        k1v, k1a = dq, A[k]
        q2, v2 = pin.integrate(model, q, 0.5 * dt * k1v), dq + 0.5 * dt * k1a
        k2a = accel(t + 0.5 * dt, q2, v2)[0]
        q3, v3 = pin.integrate(model, q, 0.5 * dt * v2), dq + 0.5 * dt * k2a
        k3a = accel(t + 0.5 * dt, q3, v3)[0]
        q4, v4 = pin.integrate(model, q, dt * v3), dq + dt * k3a
        k4a = accel(t + dt, q4, v4)[0]
        q = pin.integrate(model, q, dt / 6.0 * (k1v + 2.0 * v2 + 2.0 * v3 + v4))
        dq = dq + dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a)
        jac = dynamics_jacobians(dyn, ws.data, q, math.inf, gaps=True)
        drift[k + 1] = jac.closure_error
        vdrift[k + 1] = _max_norm3(jac.K @ dq)
        if project:
            q = solve_closed_loop(dm, q[dm.actuated_idx], q, data=kin_data, cdatas=ws.kin_cdatas).q
            dq = dynamics_jacobians(dyn, ws.data, q, math.inf).G @ dq[dm.actuated_idx]
        Q[k + 1], V[k + 1] = q, dq
        A[k + 1], T[k + 1] = accel(times[k + 1], q, dq)
    return ForwardDynamicsResult(times, Q, V, A, T, drift, vdrift, float(dt), bool(project))


def _max_norm3(x: np.ndarray) -> float:
    return float(np.sqrt((x.reshape(-1, 3) ** 2).sum(axis=1)).max())
