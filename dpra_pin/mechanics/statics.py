"""Statics of the DPRA with Pinocchio: actuator forces and motor torques for a tool
wrench, a payload and the robot's own weight (paper section 5, Fig. 15).

Sign conventions (all SI, world axes):

* The wrench ``w = (f, m)`` is applied **by the environment on the tool** at the tool
  point O6 (e.g. the reaction of the workpiece on a grinding wheel).
* A payload of mass ``m_p`` is a point mass at O6: it adds the wrench
  ``(m_p g, 0)`` with ``g = model.gravity.linear = (0, 0, -9.81)``.
* ``actuator_forces[i]`` is the force the ball screw of leg ``i + 1`` exerts along its
  prismatic joint; **positive pushes the leg longer** (extends it). ``roll_torque`` is
  the torque of the roll joint theta6 about ``+z5``. These are the generalized forces
  of the actuated joints ``q[dm.actuated_idx]`` that hold the mechanism in equilibrium.
* Motor torques: ball screws ``tau = F lead / (2 pi eta_screw)``; roll
  ``tau = tau_roll / (worm_ratio eta_worm)`` (``Params.drive_ratios``). Dividing by the
  efficiency is the driving case (the motor supplies the losses); the sign follows the
  force.
* Drive use: ``|tau_a| / Params.actuator_force_limits``, the load as a fraction of what
  each drive gives at its motor's rated torque; above 1 the drive is overloaded.

Statics is the zero-speed case of the inverse dynamics: the equilibrium of the open tree
with the loop-closure forces (Lagrange multipliers),

    S^T tau_a + K^T lambda = g(q) - J_tool^T w

solved by :func:`dpra_pin.model.loops.actuator_loads` (the same solve as
:func:`dpra_pin.mechanics.dynamics.inverse_dynamics`, whose ``rnea(q, 0, 0)`` is ``g(q)``)
with ``g(q)`` Pinocchio's generalized gravity, ``S`` the selection of the actuated joints,
``K`` the 15x21 constraint Jacobian and ``J_tool`` the ``LOCAL_WORLD_ALIGNED`` Jacobian of
``tool``.

Cross-check by virtual power: along any motion compatible with the loops,
``dq = G da`` and the tool twist is ``J_closed da``; since ``K G = 0``, the equation above
gives ``tau_a = G^T (g - J_tool^T w) = G^T g - J_closed^T w``. Without gravity, the power
balance ``tau_a . da + w . (J_closed da) = 0`` for every ``da`` is this same identity,
``tau_a = -J_closed^T w``, i.e. ``tau_a = -J^-T w`` with the paper's Jacobian ``J``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import SingularityError
from ..jacobians.closed_chain import compute_closed_loop_jacobians
from ..kinematics import inverse_kinematics, leg_joints
from ..model.loops import actuator_loads
from ..model.robot import DpraModel
from ..paper import LOAD_CASE, PATH
from ..params import ACTUATOR_NAMES
from ..validation import (
    DEFAULT_THRESHOLD,
    MAX_FORCE,
    MAX_MOMENT,
    as_bounded_vector,
    as_wrench,
    check_bool,
    check_int,
    check_payload,
    check_real,
    check_threshold,
    check_type,
    collect_condition_warnings,
    real_array,
    require_finite,
    warn_condition,
)
from .drives import drive_use, motor_torques

__all__ = [
    "CLOSURE_TOLERANCE",
    "LoadCaseResult",
    "StaticsResult",
    "compute_static_forces",
    "compute_worst_leg_motor_torques",
    "load_case_along_path",
    "static_forces",
    "worst_case_loads",
]

#: Largest loop-closure error of a configuration given to the statics (m).
CLOSURE_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class StaticsResult:
    """Static actuator loads at one configuration.

    Attributes:
        actuator_forces: (5,) ball-screw forces of legs 1-5, N; positive extends the leg.
        roll_torque: Torque of the roll joint theta6 about +z5, N m.
        motor_torques: (6,) motor torques, N m: five ball-screw motors then the roll motor.
        tau_a: (6,) ``(actuator_forces, roll_torque)``, the actuated generalized forces.
        lambdas: (15,) loop-closure multipliers (``K^T lambda`` are the constraint forces
            in joint space; Pinocchio's point-anchor sign).
        wrench: (6,) total wrench on the tool at O6, world axes: the environment's plus
            the payload's weight.
        gravity_torques: (21,) ``g(q)`` of the open tree (zeros without gravity).
        J_closed: (6, 6) ``da/dt`` -> tool twist, for the cross-check
            ``tau_a = G^T g - J_closed^T w``.
        G: (21, 6) ``dq = G da``.
        drive_use: (6,) ``|tau_a|`` over the drive limits at the rated motor torques.
    """

    actuator_forces: np.ndarray
    roll_torque: float
    motor_torques: np.ndarray
    tau_a: np.ndarray
    lambdas: np.ndarray
    wrench: np.ndarray
    gravity_torques: np.ndarray
    J_closed: np.ndarray
    G: np.ndarray
    drive_use: np.ndarray

    @property
    def over_limit(self) -> tuple[str, ...]:
        """Names of the actuators whose load exceeds their drive limit."""
        return tuple(n for n, u in zip(ACTUATOR_NAMES, self.drive_use, strict=True) if u > 1.0)


def static_forces(
    dm: DpraModel,
    q: object,
    *,
    force: object = (0.0, 0.0, 0.0),
    moment: object = (0.0, 0.0, 0.0),
    payload: float = 0.0,
    gravity: bool = True,
    data: pin.Data | None = None,
    cdatas: list | None = None,
    threshold: float = DEFAULT_THRESHOLD,
) -> StaticsResult:
    """Actuator forces and motor torques holding the DPRA in equilibrium at ``q``.

    Solves ``S^T tau_a + K^T lambda = g(q) - J_tool^T w`` (21 equations, 21 unknowns).

    Args:
        dm: The model.
        q: A closed configuration (21,).
        force: ``f`` (N), applied by the environment on the tool at O6, world axes.
        moment: ``m`` (N m), the same, world axes.
        payload: Point mass at O6 (kg); it always weighs ``payload * g``.
        gravity: Include the weight of the robot's own links (``g(q)`` of the open
            tree). The payload weight is counted either way.
        data, cdatas: Workspace to reuse.
        threshold: Largest condition number of ``K_p`` and ``J_closed``.

    Returns:
        The :class:`StaticsResult`.

    Raises:
        InputError: Malformed ``q``, force, moment or payload (components beyond
            :data:`~dpra_pin.validation.MAX_FORCE`, :data:`~dpra_pin.validation.MAX_MOMENT`,
            a payload beyond :data:`~dpra_pin.validation.MAX_PAYLOAD`); ``q`` not closed.
        SingularityError: A singular configuration.
        NumericalError: Loads that are not finite.

    Warns:
        IllConditionedWarning: ``J_closed`` has a condition number above
            :data:`~dpra_pin.validation.WARN_CONDITION` (1e3): loads near a singularity.
    """
    check_type(dm, DpraModel, "dm")
    wrench = as_wrench(force, moment)
    mp = check_payload(payload)
    gravity = check_bool(gravity, "gravity")
    threshold = check_threshold(threshold)
    qv = dm.as_configuration(q)
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    return compute_static_forces(dm, data, cdatas, qv, wrench, mp, gravity, threshold)


def compute_static_forces(
    dm: DpraModel,
    data: pin.Data,
    cdatas: list,
    q: np.ndarray,
    wrench: np.ndarray,
    payload: float = 0.0,
    gravity: bool = True,
    threshold: float = DEFAULT_THRESHOLD,
) -> StaticsResult:
    """:func:`static_forces` for checked inputs (``wrench`` the (6,) ``(f, m)``): the
    path of the sweep, the torques and the checks.

    Raises:
        InputError: ``q`` does not close the loops.
        SingularityError, NumericalError: As :func:`static_forces`.
    """
    cl = compute_closed_loop_jacobians(dm, data, cdatas, q, threshold, CLOSURE_TOLERANCE)
    model = dm.model
    w = wrench.copy()
    w[:3] += payload * np.asarray(model.gravity.linear, dtype=float)
    g = np.array(pin.computeGeneralizedGravity(model, data, q)) if gravity else np.zeros(model.nv)
    x = actuator_loads(cl.K, cl.J_tool, g, w, dm.actuated_idx, threshold)
    require_finite(x, "static loads", "the configuration is (near) singular")
    warn_condition("J_closed (da -> tool twist)", np.linalg.cond(cl.J_closed))
    tau_a = x[:6]
    return StaticsResult(
        actuator_forces=tau_a[:5].copy(),
        roll_torque=float(tau_a[5]),
        motor_torques=motor_torques(dm.params, tau_a),
        tau_a=tau_a,
        lambdas=x[6:],
        wrench=w,
        gravity_torques=g,
        J_closed=cl.J_closed,
        G=cl.G,
        drive_use=drive_use(dm.params, tau_a),
    )


def worst_case_loads(result: StaticsResult, force: float, moment: float) -> np.ndarray:
    """Largest ``|tau_a|`` (6,) over all directions of a tool force and moment.

    The actuator loads are affine in the wrench at O6, ``tau_a = tau_0 - J_closed^T w``
    (``tau_0`` = ``result.tau_a``, from gravity, payload and any wrench already in
    ``result``), so the largest ``|tau_a_i|`` over ``|f| = force`` and ``|m| = moment``
    is ``|tau_0_i| + force |J_closed[:3, i]| + moment |J_closed[3:, i]|`` (force along
    ``-sign(tau_0_i) J_closed[:3, i]``, moment likewise); each actuator has its own worst
    directions.

    Args:
        result: The loads at one configuration (:func:`static_forces`).
        force, moment: Magnitudes (N, N m), >= 0.

    Returns:
        (6,) N for legs 1-5, N m for the roll joint.
    """
    Jc = result.J_closed
    return (
        np.abs(result.tau_a)
        + force * np.linalg.norm(Jc[:3], axis=0)
        + moment * np.linalg.norm(Jc[3:], axis=0)
    )


def compute_worst_leg_motor_torques(
    dm: DpraModel,
    data: pin.Data,
    cdatas: list,
    qs: np.ndarray,
    force: float,
    moment: float,
    payload: float,
) -> np.ndarray:
    """The largest ball-screw motor torque of legs 1-5 (N m) at each closed
    configuration of ``qs`` (N, nv), with the robot's weight, ``payload`` (kg) at O6 and a
    tool force and moment of magnitudes ``force``, ``moment`` (N, N m) in their worst
    directions (:func:`worst_case_loads`); ``inf`` at a singular configuration.

    Returns:
        (N,) N m (the design sweep's ``motor_torque_*``).
    """
    at_rest = np.zeros(6)
    torques = []
    for q in qs:
        try:
            s = compute_static_forces(dm, data, cdatas, q, at_rest, payload)
        except SingularityError:
            torques.append(math.inf)
            continue
        loads = worst_case_loads(s, force, moment)
        torques.append(float(np.max(motor_torques(dm.params, loads)[:5])))
    return np.array(torques)


# ------------------------------------------------------------------------------------
# the paper's load case along the velocity-control path
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class LoadCaseResult:
    """Actuator loads along a straight tool path (see :func:`load_case_along_path`).

    Attributes:
        positions: (n, 3) tool positions O6, m.
        actuators: (n, 6) actuator coordinates along the path.
        base_forces: (n, 6) ``tau_a`` from gravity and the payload alone (no wrench).
        worst_forces: (n, 6) worst-case ``|tau_a|`` per actuator over all directions of
            the force and the moment (each actuator its own worst directions).
        worst_motor_torques: (n, 6) the motor torques of ``worst_forces``, N m.
        nominal_forces: (n, 6) ``tau_a`` for the nominal grinding wrench: force
            ``+F ez`` (the workpiece below pushes the tool up) and moment ``+M ez``.
        nominal_motor_torques: (n, 6) their motor torques, N m.
        force, moment, payload, gravity: The load case.
        params: The design parameters (for the drive limits).
    """

    positions: np.ndarray
    actuators: np.ndarray
    base_forces: np.ndarray
    worst_forces: np.ndarray
    worst_motor_torques: np.ndarray
    nominal_forces: np.ndarray
    nominal_motor_torques: np.ndarray
    force: float
    moment: float
    payload: float
    gravity: bool
    params: object

    @property
    def max_worst_drive_use(self) -> np.ndarray:
        """(6,) max over the path of the worst-case drive use (load / drive limit)."""
        return drive_use(self.params, self.worst_forces).max(axis=0)

    @property
    def max_nominal_drive_use(self) -> np.ndarray:
        """(6,) max over the path of the nominal drive use (load / drive limit)."""
        return drive_use(self.params, self.nominal_forces).max(axis=0)

    @property
    def max_worst_forces(self) -> np.ndarray:
        """(6,) max over the path of :attr:`worst_forces` (N for legs, N m for roll)."""
        return self.worst_forces.max(axis=0)

    @property
    def max_worst_motor_torques(self) -> np.ndarray:
        """(6,) max over the path of :attr:`worst_motor_torques`, N m."""
        return self.worst_motor_torques.max(axis=0)

    @property
    def max_nominal_motor_torques(self) -> np.ndarray:
        """(6,) max over the path of ``|nominal_motor_torques|``, N m."""
        return np.abs(self.nominal_motor_torques).max(axis=0)


def _path_configuration(dm: DpraModel, pose: pin.SE3) -> np.ndarray:
    """The closed configuration ``q`` at a tool pose, by the closed-form inverse kinematics."""
    theta = inverse_kinematics(dm.params, pose).central_joints
    return dm.assemble(theta, leg_joints(dm.params, theta))


def load_case_along_path(
    dm: DpraModel,
    *,
    start: object = PATH.start,
    end: object = PATH.end,
    rotation: np.ndarray | None = None,
    n_points: int = 25,
    force: float = LOAD_CASE.force,
    moment: float = LOAD_CASE.moment,
    payload: float = LOAD_CASE.payload,
    gravity: bool = True,
) -> LoadCaseResult:
    """The paper's load case (Fig. 15) along a straight tool path.

    The paper gives a grinding force of 300 N and a moment of 60 N m with a 50 kg
    payload (:data:`dpra_pin.paper.LOAD_CASE`), but not their directions. Two cases are
    computed at each point:

    * **worst case** (:func:`worst_case_loads`): the largest ``|tau_a_i|`` over all
      force and moment directions of the given magnitudes,
      ``|tau_0_i| + F |J_closed[:3, i]| + M |J_closed[3:, i]|``, each actuator with its
      own worst directions.
    * **nominal**: the workpiece pushes the tool up, ``f = +F ez``, and the wheel's
      reaction moment is about the tool axis, ``m = +M ez`` (R = I here).

    Args:
        dm: The model.
        start, end: Tool positions O6 at the ends of the path (m).
        rotation: Tool orientation along the path (default identity).
        n_points: Points on the path (>= 2).
        force, moment: Magnitudes (N, N m).
        payload: Point mass at O6 (kg).
        gravity: Include the robot's own link weights.

    Raises:
        InputError: Bad arguments.
        UnreachablePoseError, OutOfStrokeError: A point of the path is not reachable.
    """
    check_type(dm, DpraModel, "dm")
    p0 = as_bounded_vector(start, 3, "start", "m", 100.0)
    p1 = as_bounded_vector(end, 3, "end", "m", 100.0)
    R = np.eye(3) if rotation is None else real_array(rotation, "rotation", "a 3x3 matrix")
    n_points = check_int(n_points, "n_points", 2, 100_000)
    force = check_real(force, "force", 0.0, MAX_FORCE, unit="N")
    moment = check_real(moment, "moment", 0.0, MAX_MOMENT, unit="N m")
    payload = check_payload(payload)
    gravity = check_bool(gravity, "gravity")
    data, cdatas = dm.create_data()
    ez = np.array([0.0, 0.0, 1.0])
    nominal_wrench = np.concatenate((force * ez, moment * ez))
    pos = np.linspace(p0, p1, n_points)
    acts, base, worst, nominal = [], [], [], []
    with collect_condition_warnings("along the path"):
        for x in pos:
            q = _path_configuration(dm, pin.SE3(R, x))
            s0 = compute_static_forces(dm, data, cdatas, q, np.zeros(6), payload, gravity)
            worst.append(worst_case_loads(s0, force, moment))
            sn = compute_static_forces(dm, data, cdatas, q, nominal_wrench, payload, gravity)
            acts.append(q[dm.actuated_idx])
            base.append(s0.tau_a)
            nominal.append(sn.tau_a)
    worst_a = np.array(worst)
    nominal_a = np.array(nominal)
    return LoadCaseResult(
        positions=pos,
        actuators=np.array(acts),
        base_forces=np.array(base),
        worst_forces=worst_a,
        worst_motor_torques=motor_torques(dm.params, worst_a),
        nominal_forces=nominal_a,
        nominal_motor_torques=motor_torques(dm.params, nominal_a),
        force=float(force),
        moment=float(moment),
        payload=float(payload),
        gravity=bool(gravity),
        params=dm.params,
    )
