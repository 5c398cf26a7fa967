"""Motor torques along the velocity-control path: statics beside dynamics (paper Fig. 15).

The paper computes, with the Jacobian, the torques of the linear actuators' motors while
the robot grinds along its velocity-control path (force 300 N, moment 60 N m, payload
50 kg) and compares them with measured ones: all below 1.6 N m. A measured torque
includes inertia; so this module gives, at each of a fixed number of points of a
trajectory, both:

* **static**: :func:`dpra_pin.static_forces` (the wrench, the payload's and the links'
  weight) at the point's configuration;
* **dynamic**: :func:`dpra_pin.mechanics.dynamics.inverse_dynamics` of the closed-loop motion
  through the point (the payload's and the rotors' inertia, the speed profile's
  accelerations), same wrench.

The trajectory is the simulation's straight path
(:class:`dpra_pin.control.velocity_control.LinePath`, trapezoidal or jerk-limited
s-curve speed profile, through the closed-form IK: exact positions, twists and
accelerations) or an actuator trajectory
from ``dpra simulate --csv`` (rates and accelerations by finite differences of the
samples, time optionally rescaled to a given peak tool speed). Both are refused when they
leave the workspace (an actuator stroke or a passive joint limit) or ask the drives for
more than their rated speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..control.velocity_control import MAX_SPEED, MIN_SPEED, LinePath, WorkspaceExitError
from ..errors import DriveSpeedError, InputError, OutOfStrokeError, UnreachablePoseError
from ..kinematics.limits import limit_report
from ..model.robot import DpraModel
from ..paper import LOAD_CASE, MAX_MOTOR_TORQUE
from ..params import ACTUATOR_NAMES, Params
from ..validation import (
    as_matrix,
    as_wrench,
    check_instance,
    check_int,
    check_payload,
    check_real,
    check_times,
    check_type,
    clip_strokes_array,
    collect_condition_warnings,
    real_array,
    stroke_violations,
)
from .drives import drive_use
from .dynamic_model import DEFAULT_BAUMGARTE, ClosedLoopDynamics, DynamicsWorkspace, build_dynamics
from .dynamics import compute_inverse_dynamics
from .motion import ClosedLoopState, compute_closed_loop_state, compute_tool_state

__all__ = [
    "DEFAULT_POINTS",
    "MAX_POINTS",
    "MIN_POINTS",
    "TorqueProfile",
    "check_trajectory",
    "compute_torques_along_path",
    "compute_torques_along_trajectory",
    "torques_along_path",
    "torques_along_trajectory",
]

#: Points evaluated along a trajectory by default, whatever its duration.
DEFAULT_POINTS = 300
#: Range of the number of instants evaluated (each one inverse-dynamics step; its time:
#: docs/measured.md, group ``dynamics``).
MIN_POINTS, MAX_POINTS = 3, 100_000


@dataclass(frozen=True, eq=False)
class TorqueProfile:
    """Static and dynamic actuator loads at the points of a trajectory.

    Attributes:
        times: (n,) s.
        positions: (n, 3) tool point O6, m.
        actuators, rates, accelerations: (n, 6) ``a``, ``da``, ``dda`` (m, rad, /s, /s^2).
        static_forces, static_motor_torques: (n, 6) from the statics (N / N m, N m).
        dynamic_forces, dynamic_motor_torques: (n, 6) from the inverse dynamics.
        speed: The path's cruise speed, or the CSV trajectory's peak tool speed, m/s.
        force, moment: The wrench on the tool at O6 (N, N m), world axes.
        payload: Point mass at O6, kg.
        source: ``"path"`` or the CSV file read.
        params: The design parameters (the drives' ratings).
        path: The straight path (its speed profile), or ``None`` for a CSV trajectory.
    """

    times: np.ndarray
    positions: np.ndarray
    actuators: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    static_forces: np.ndarray
    static_motor_torques: np.ndarray
    dynamic_forces: np.ndarray
    dynamic_motor_torques: np.ndarray
    speed: float
    force: tuple[float, float, float]
    moment: tuple[float, float, float]
    payload: float
    source: str
    params: Params
    path: LinePath | None = None

    @property
    def rated_motor_torques(self) -> np.ndarray:
        """(6,) the motors' rated torques (the assumed drives of ``dpra.yaml``), N m."""
        p = self.params
        return np.array([p.leg_motor_rated_torque] * 5 + [p.roll_motor_rated_torque])

    @property
    def points(self) -> int:
        """Number of points evaluated."""
        return len(self.times)

    def summary(self) -> dict:
        """JSON-ready maxima over the trajectory (absolute values, per actuator)."""

        def block(forces: np.ndarray, torques: np.ndarray) -> dict:
            return {
                "max_actuator_forces_n": np.abs(forces).max(axis=0).tolist(),
                "max_motor_torques_nm": np.abs(torques).max(axis=0).tolist(),
                "max_drive_use": drive_use(self.params, forces).max(axis=0).tolist(),
            }

        return {
            "speed_mps": self.speed,
            "points": self.points,
            "duration_s": float(self.times[-1] - self.times[0]),
            "source": self.source,
            "load": {
                "force_n": list(self.force),
                "moment_nm": list(self.moment),
                "payload_kg": self.payload,
            },
            "static": block(self.static_forces, self.static_motor_torques),
            "dynamic": block(self.dynamic_forces, self.dynamic_motor_torques),
            "actuators": list(ACTUATOR_NAMES),
            "units": {
                "max_actuator_forces_n": "N for L1..L5, N m for theta6",
                "max_drive_use": "|load| / drive limit at the rated motor torque",
            },
            "paper_max_motor_torque_nm": MAX_MOTOR_TORQUE,
            "rated_motor_torques_nm": self.rated_motor_torques.tolist(),
            "path": self.path.summary() if self.path is not None else None,
        }


def _check_limits_at(dm: DpraModel, q: np.ndarray, t: float, position: np.ndarray) -> None:
    """Refuse a point beyond a passive joint limit (the strokes are checked by the IK)."""
    report = limit_report(dm.params, q[dm.central_idx], q[dm.leg_idx])
    if not report.within_limits:
        names = ", ".join(report.violations)
        where = ", ".join(f"{x:.4f}" for x in position)
        raise UnreachablePoseError(
            f"the path leaves the workspace at t = {t:.4f} s, tool at ({where}) m: "
            f"beyond the limit of {names}"
        )


def _check_speeds(dm: DpraModel, times: np.ndarray, rates: np.ndarray, speed: float) -> None:
    limits = dm.params.actuator_speed_limits
    ratio = np.abs(rates) / limits
    worst = float(ratio.max())
    if worst <= 1.0 + 1e-9:
        return
    k = int(np.unravel_index(np.argmax(ratio), ratio.shape)[0])
    bad = [
        (ACTUATOR_NAMES[i], float(abs(rates[k, i])), float(limits[i]))
        for i in np.flatnonzero(ratio[k] > 1.0)
    ]
    raise DriveSpeedError(bad, float(times[k]), speed / worst)


def _loads(
    dyn: ClosedLoopDynamics, ws: DynamicsWorkspace, state: ClosedLoopState, wrench: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Static loads (the inverse dynamics at rest) and dynamic ones at a state."""
    s = compute_inverse_dynamics(dyn, ws, state, wrench, at_rest=True)
    d = compute_inverse_dynamics(dyn, ws, state, wrench)
    return s.tau_a, s.motor_torques, d.tau_a, d.motor_torques


def torques_along_path(
    dm: DpraModel,
    path: LinePath | None = None,
    *,
    points: int = DEFAULT_POINTS,
    force: object = LOAD_CASE.force_vector,
    moment: object = LOAD_CASE.moment_vector,
    payload: float = LOAD_CASE.payload,
) -> TorqueProfile:
    """Static and dynamic loads at ``points`` instants of a straight tool path.

    The instants are evenly spaced over the whole motion (ramps included). At each,
    the tool pose, twist and acceleration of the path's speed profile (trapezoid or
    s-curve, :mod:`dpra_pin.control.profiles`: exact values; at a breakpoint of the
    trapezoid, the acceleration of the phase that starts there) go through the
    closed-form IK and :func:`dpra_pin.mechanics.dynamics.tool_state`.

    Args:
        dm: The model.
        path: The path (default: the simulation's, 0.2 m/s).
        points: Number of instants (3 to 100000).
        force, moment: Wrench of the environment on the tool at O6, world axes (N, N m).
        payload: Point mass at O6, kg.

    Raises:
        InputError: Bad arguments.
        WorkspaceExitError, UnreachablePoseError: The path leaves the workspace.
        DriveSpeedError: An actuator would be faster than its drive allows.
    """
    check_type(dm, DpraModel, "dm")
    path = path if path is not None else LinePath()
    check_instance(path, LinePath, "path", "a LinePath")
    n = check_int(points, "points", MIN_POINTS, MAX_POINTS)
    return compute_torques_along_path(dm, path, n, as_wrench(force, moment), check_payload(payload))


def compute_torques_along_path(
    dm: DpraModel, path: LinePath, points: int, wrench: np.ndarray, payload: float
) -> TorqueProfile:
    """:func:`torques_along_path` for checked inputs (``wrench`` the (6,) ``(f, m)``).

    Raises:
        WorkspaceExitError, UnreachablePoseError: The path leaves the workspace.
        DriveSpeedError: An actuator would be faster than its drive allows.
    """
    times, positions, twists, accelerations = path.sample(points)
    dyn = build_dynamics(dm, payload, True, DEFAULT_BAUMGARTE)
    ws = dyn.create_workspace()
    rot = np.array(path.rotation)
    states = []
    for t, x, twist, acc in zip(times, positions, twists, accelerations, strict=True):
        try:
            st = compute_tool_state(dyn, ws, pin.SE3(rot, x), twist, acc)
        except OutOfStrokeError as exc:
            raise WorkspaceExitError(exc.violations, float(t), x) from None
        except UnreachablePoseError as exc:
            where = ", ".join(f"{v:.4f}" for v in x)
            raise UnreachablePoseError(
                f"the path leaves the workspace at t = {t:.4f} s, tool at ({where}) m: "
                f"{exc.reason}",
                exc.value,
            ) from None
        _check_limits_at(dm, st.q, float(t), x)
        states.append(st)
    rates = np.array([st.da for st in states])
    _check_speeds(dm, times, rates, path.speed)
    with collect_condition_warnings("along the path"):
        loads = [_loads(dyn, ws, st, wrench) for st in states]
    return _profile(dm, times, states, loads, path.speed, wrench, payload, "path", path)


def torques_along_trajectory(
    dm: DpraModel,
    times: object,
    actuators: object,
    *,
    points: int = DEFAULT_POINTS,
    speed: float | None = None,
    force: object = LOAD_CASE.force_vector,
    moment: object = LOAD_CASE.moment_vector,
    payload: float = LOAD_CASE.payload,
    source: str = "trajectory",
) -> TorqueProfile:
    """Static and dynamic loads along a sampled actuator trajectory (e.g. a CSV).

    ``points`` samples, evenly spread over the rows, are evaluated; the rates and
    accelerations are second-order finite differences of all the rows
    (:func:`numpy.gradient`). With ``speed``, time is rescaled by one factor so that the
    peak tool speed over the points is ``speed`` (rates scale with it, accelerations with
    its square).

    Args:
        dm: The model.
        times: (N,) strictly increasing, s.
        actuators: (N, 6) ``a`` at those times (m, rad), within their strokes.
        points: Number of samples evaluated (3 to N).
        speed: Peak tool speed to rescale to (m/s, > 0), or ``None``.
        force, moment, payload: The load case.
        source: Label of the trajectory in the result.

    Raises:
        InputError: Bad arguments (time not increasing, too few rows, a bad speed).
        OutOfStrokeError: A row outside the strokes.
        UnreachablePoseError: A row beyond a passive joint limit.
        DriveSpeedError: An actuator would be faster than its drive allows.
    """
    check_type(dm, DpraModel, "dm")
    t, A, n, speed = check_trajectory(dm.params, times, actuators, points, speed)
    wrench, mp = as_wrench(force, moment), check_payload(payload)
    return compute_torques_along_trajectory(dm, t, A, n, speed, wrench, mp, str(source))


def check_trajectory(
    params: Params, times: object, actuators: object, points: int, speed: float | None
) -> tuple[np.ndarray, np.ndarray, int, float | None]:
    """The arguments of :func:`torques_along_trajectory`, checked: ``(times, actuators
    clipped onto the strokes, points, speed)``.

    Raises:
        InputError: Time not increasing, too few rows, a bad number of points or speed.
        OutOfStrokeError: A row outside the strokes.
    """
    t = real_array(times, "times", "an (N,) array of times (s)")
    A = real_array(actuators, "actuators", "an (N, 6) array of actuator values")
    if t.ndim != 1 or A.shape != (t.size, 6):
        raise InputError("trajectory", A.shape, f"expected ({t.size}, 6) actuators for the times")
    if t.size < MIN_POINTS:
        raise InputError("trajectory", t.size, f"needs at least {MIN_POINTS} rows")
    check_times(t)
    n = check_int(points, "points", MIN_POINTS, MAX_POINTS)
    if n > t.size:
        raise InputError("points", n, f"at most the {t.size} rows of the trajectory")
    if speed is not None:
        speed = check_real(speed, "speed", MIN_SPEED, MAX_SPEED, unit="m/s")
    A = as_matrix(A, 6, "actuators")
    clipped, within = clip_strokes_array(params.stroke_low, params.stroke_high, A)
    if not within.all():
        row = A[int(np.flatnonzero(~within)[0])]
        raise OutOfStrokeError(stroke_violations(params.stroke_low, params.stroke_high, row))
    return t, clipped, n, speed


def compute_torques_along_trajectory(
    dm: DpraModel,
    times: np.ndarray,
    actuators: np.ndarray,
    points: int,
    speed: float | None,
    wrench: np.ndarray,
    payload: float,
    source: str,
) -> TorqueProfile:
    """:func:`torques_along_trajectory` for checked inputs.

    Raises:
        InputError: ``speed`` given for a trajectory that does not move the tool.
        UnreachablePoseError: A row beyond a passive joint limit.
        DriveSpeedError: An actuator would be faster than its drive allows.
    """
    t, A = times, actuators
    dA = np.gradient(A, t, axis=0, edge_order=2)
    ddA = np.gradient(dA, t, axis=0, edge_order=2)
    rows = np.unique(np.linspace(0, t.size - 1, points).round().astype(int))
    dyn = build_dynamics(dm, payload, True, DEFAULT_BAUMGARTE)
    ws = dyn.create_workspace()
    states = []
    for k in rows:
        st = compute_closed_loop_state(dyn, ws, A[k], dA[k], ddA[k])
        _check_limits_at(dm, st.q, float(t[k]), st.tool_pose.translation)
        states.append(st)
    peak = max(float(np.linalg.norm(st.tool_twist[:3])) for st in states)
    scale = 1.0
    if speed is not None:
        if not peak > 0:
            raise InputError(
                "speed", speed, "the trajectory does not move the tool: nothing to scale"
            )
        scale = speed / peak
        states = [
            compute_closed_loop_state(dyn, ws, st.a, scale * st.da, scale**2 * st.dda, st.q)
            for st in states
        ]
    sample_t = (t[rows] - t[0]) / scale
    rates = np.array([st.da for st in states])
    _check_speeds(dm, sample_t, rates, peak * scale)
    with collect_condition_warnings("along the trajectory"):
        loads = [_loads(dyn, ws, st, wrench) for st in states]
    return _profile(dm, sample_t, states, loads, peak * scale, wrench, payload, source)


def _profile(dm, times, states, loads, speed, wrench, mp, source, path=None) -> TorqueProfile:
    s_f, s_t, d_f, d_t = (np.array(x) for x in zip(*loads, strict=True))
    return TorqueProfile(
        times=np.asarray(times, dtype=float),
        positions=np.array([st.tool_pose.translation for st in states]),
        actuators=np.array([st.a for st in states]),
        rates=np.array([st.da for st in states]),
        accelerations=np.array([st.dda for st in states]),
        static_forces=s_f,
        static_motor_torques=s_t,
        dynamic_forces=d_f,
        dynamic_motor_torques=d_t,
        speed=float(speed),
        force=tuple(float(x) for x in wrench[:3]),
        moment=tuple(float(x) for x in wrench[3:]),
        payload=float(mp),
        source=source,
        params=dm.params,
        path=path,
    )
