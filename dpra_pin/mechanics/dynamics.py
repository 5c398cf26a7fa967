"""The closed-loop inverse dynamics of the DPRA: actuator loads and motor torques for a
motion, the statics' system with the motion added (:func:`dpra_pin.model.loops.actuator_loads`)::

    S^T tau_a + K^T lambda = M(q) ddq + C(q, dq) dq + g(q) - J_tool^T w

with the right-hand side from Pinocchio's ``rnea`` on the dynamic model of
:mod:`dpra_pin.mechanics.dynamic_model` (rotors and payload included), the motion's ``K``
and ``J_tool`` from :mod:`dpra_pin.mechanics.motion`, ``w = (f, m)`` the environment's
wrench on the tool at O6 and ``lambda_i`` the force of the anchor on leg tip ``i``
(world axes, N). ``tau_a`` includes ``armature * dda``, the force that accelerates the
rotors; the rest is the load the ball screw (or the worm) carries, turned into motor
torque as in the statics, and the rotor's own inertia torque ``J_rotor n dda`` is added
on the motor side, without losses.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..model.loops import actuator_loads
from ..validation import (
    DEFAULT_THRESHOLD,
    as_wrench,
    check_instance,
    require_finite,
)
from .drives import gear_ratios, motor_torques
from .dynamic_model import ClosedLoopDynamics, DynamicsWorkspace, dynamics_workspace
from .motion import ClosedLoopState

__all__ = [
    "InverseDynamicsResult",
    "compute_inverse_dynamics",
    "inverse_dynamics",
]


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
    return compute_inverse_dynamics(dyn, ws, state, as_wrench(force, moment))


def compute_inverse_dynamics(
    dyn: ClosedLoopDynamics,
    ws: DynamicsWorkspace,
    state: ClosedLoopState,
    wrench: np.ndarray,
    *,
    at_rest: bool = False,
) -> InverseDynamicsResult:
    """:func:`inverse_dynamics` for checked inputs (``wrench`` the (6,) ``(f, m)``).

    With ``at_rest`` the statics at the configuration of ``state``: the same solve with
    ``dq = ddq = 0``, so ``rnea(q, 0, 0) = g(q)`` (the payload's weight included), the
    loads that :func:`dpra_pin.static_forces` gives there.

    Raises:
        SingularityError: ``[S^T K^T]`` singular.
        NumericalError: Loads that are not finite.
    """
    if at_rest:
        zero = np.zeros(dyn.model.nv)
        state = dataclasses.replace(state, dq=zero, ddq=zero, da=zero[:6], dda=zero[:6])
    model, dm = dyn.model, dyn.dm
    tau = np.array(pin.rnea(model, ws.data, state.q, state.dq, state.ddq))
    x = actuator_loads(state.K, state.J_tool, tau, wrench, dm.actuated_idx, DEFAULT_THRESHOLD)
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
        wrench=wrench,
        joint_torques=tau,
    )
