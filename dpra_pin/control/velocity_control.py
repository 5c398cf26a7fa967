"""Velocity-control simulation of the DPRA: the control loop of the paper's Fig. 5.

Each control period the controller reads the actuator positions, runs the paper's direct
kinematics, builds the Jacobian (full, Eq. 28, or simplified, Eq. 28'), maps the desired
tool twist to actuator velocity commands, and the actuators follow them exactly for one
period (ideal velocity tracking). There is no position feedback, as in the paper: the
path deviation measures what the kinematics, the Jacobian and the period do.

The paper's experiment (section 5) is moved into this model's workspace: the tool goes
in a straight line from (-0.6, 0, 1.7) m to (0.6, 0, 1.7) m at constant orientation
R = I, at 200 mm/s with 0.1 s of acceleration and of deceleration.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import InputError, OutOfStrokeError
from ..jacobians import velocity_jacobian
from ..kinematics import (
    central_frames_batch,
    direct_kinematics,
    inverse_kinematics,
    leg_joints_batch,
)
from ..kinematics.joints import CENTRAL_JOINTS, LEG_JOINTS
from ..kinematics.limits import LIMIT_NAMES, compute_limit_margins
from ..paper import PATH, PERIODS
from ..params import ACTUATOR_NAMES, Params
from ..validation import (
    LIMIT_TOLERANCE,
    as_vector,
    check_bool,
    check_instance,
    check_params,
    check_real,
    real_array,
)
from .profiles import (
    check_profile,
    peak_acceleration,
    peak_jerk,
    profile_duration,
    profile_state,
)
from .trajectory import write_trajectory_csv

__all__ = [
    "LinePath",
    "SimulationResult",
    "WorkspaceExitError",
    "deviation_table",
    "simulate",
    "write_csv",
]

#: Range of the control period (s).
MIN_PERIOD, MAX_PERIOD = 1e-6, 0.1
#: Most control cycles one simulation runs (the time and memory grow linearly with it;
#: the time of a cycle: ``dpra bench``, docs/measured.md).
MAX_CYCLES = 1_000_000
#: Ranges of a :class:`LinePath`: coordinates (m), cruise speed (m/s), ramp time (s).
MAX_COORDINATE = 100.0
MIN_SPEED, MAX_SPEED = 1e-4, 10.0
MIN_ACCEL_TIME, MAX_ACCEL_TIME = 1e-4, 100.0


class WorkspaceExitError(OutOfStrokeError):
    """The commanded motion would take an actuator out of its stroke.

    Raised before the step that would leave the stroke is taken.

    Attributes:
        time: Simulation time of the rejected step, s.
        position: Tool position at that time, m.
    """

    def __init__(self, violations, time: float, position: np.ndarray) -> None:
        super().__init__(violations)
        self.time = time
        self.position = np.asarray(position)
        self.args = (
            f"the path leaves the workspace at t = {time:.4f} s, tool at "
            f"({', '.join(f'{x:.4f}' for x in self.position)}) m: {self.args[0]}",
        )


@dataclass(frozen=True)
class LinePath:
    """A straight tool path at constant orientation with a speed profile
    (:mod:`.profiles`: the paper's trapezoid or a jerk-limited s-curve).

    Attributes:
        start: Start point of O6 (m).
        end: End point of O6 (m).
        speed: Cruise speed (m/s).
        accel_time: Duration of the acceleration and of the deceleration ramp (s).
        rotation: Tool orientation, held constant (3x3).
        profile: ``"trapezoid"`` (constant acceleration in the ramps) or ``"s-curve"``
            (constant jerk in each half ramp: continuous acceleration).
    """

    start: tuple[float, float, float] = PATH.start
    end: tuple[float, float, float] = PATH.end
    speed: float = PATH.speed
    accel_time: float = PATH.accel_time
    rotation: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    profile: str = "trapezoid"

    def __post_init__(self) -> None:
        for name in ("start", "end"):
            v = as_vector(getattr(self, name), 3, name)
            if np.max(np.abs(v)) > MAX_COORDINATE:
                raise InputError(
                    name, tuple(v), f"coordinates must be within +-{MAX_COORDINATE:g} m"
                )
            object.__setattr__(self, name, tuple(v.tolist()))
        check_real(self.speed, "speed", MIN_SPEED, MAX_SPEED, unit="m/s")
        check_real(self.accel_time, "accel_time", MIN_ACCEL_TIME, MAX_ACCEL_TIME, unit="s")
        object.__setattr__(self, "speed", float(self.speed))
        object.__setattr__(self, "accel_time", float(self.accel_time))
        object.__setattr__(self, "profile", check_profile(self.profile))
        R = real_array(self.rotation, "rotation", "a 3x3 rotation matrix")
        if (
            R.shape != (3, 3)
            or not np.all(np.isfinite(R))
            or np.max(np.abs(R.T @ R - np.eye(3))) > 1e-9
            or np.linalg.det(R) < 0
        ):
            raise InputError("rotation", self.rotation, "must be a 3x3 rotation matrix")
        object.__setattr__(self, "rotation", tuple(tuple(r) for r in R.tolist()))
        if not self.length > 0:
            raise InputError("end", self.end, "must differ from start")
        if self.speed * self.accel_time > self.length:
            raise InputError(
                "speed",
                self.speed,
                f"too fast for the path: {self.speed:g} m/s x {self.accel_time:g} s of ramps "
                f"is more than its {self.length:.6g} m (no cruise phase left)",
            )

    @property
    def length(self) -> float:
        """Path length (m)."""
        return float(np.linalg.norm(np.subtract(self.end, self.start)))

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from start to end."""
        return np.subtract(self.end, self.start) / self.length

    @property
    def duration(self) -> float:
        """Total time (s): the ramps plus the cruise."""
        return profile_duration(self.length, self.speed, self.accel_time)

    def state(self, t: np.ndarray | float) -> tuple:
        """``(s, v, a, j)`` along the path at ``t``: m, m/s, m/s^2, m/s^3
        (:func:`.profiles.profile_state`)."""
        return profile_state(self.profile, t, self.length, self.speed, self.accel_time)

    def arc_length(self, t: np.ndarray | float) -> np.ndarray:
        """Distance travelled along the path at time ``t`` (m)."""
        return self.state(t)[0]

    def position(self, t: np.ndarray | float) -> np.ndarray:
        """Desired O6 at ``t`` (m), shape (..., 3)."""
        s = self.arc_length(t)
        return np.asarray(self.start) + np.multiply.outer(s, self.direction)

    def sample(self, points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The motion at ``points`` instants evenly spaced over :attr:`duration`:
        ``(times (n,), O6 (n, 3), twists (n, 6), classical accelerations (n, 6))`` in s,
        m, m/s, m/s^2 (``R`` is held: the angular halves are zero)."""
        times = np.linspace(0.0, self.duration, points)
        s, v, a, _ = self.state(times)
        d, zero = self.direction, np.zeros((points, 3))
        twists, accelerations = (np.hstack((np.outer(x, d), zero)) for x in (v, a))
        return times, np.asarray(self.start) + np.multiply.outer(s, d), twists, accelerations

    def speed_at(self, t: np.ndarray | float) -> np.ndarray:
        """Desired speed along the path at ``t`` (m/s)."""
        return self.state(t)[1]

    def acceleration_at(self, t: np.ndarray | float) -> np.ndarray:
        """Desired acceleration along the path at ``t`` (m/s^2)."""
        return self.state(t)[2]

    def summary(self) -> dict:
        """The path's figures, JSON-ready (m, m/s, s, m/s^2, m/s^3)."""
        return {
            "start_m": list(self.start),
            "end_m": list(self.end),
            "speed_mps": self.speed,
            "accel_time_s": self.accel_time,
            "profile": self.profile,
            "duration_s": self.duration,
            "peak_acceleration_mps2": peak_acceleration(self.profile, self.speed, self.accel_time),
            "peak_jerk_mps3": peak_jerk(self.profile, self.speed, self.accel_time),
        }

    def pose(self, t: float) -> pin.SE3:
        """Desired tool pose at ``t``."""
        return pin.SE3(np.array(self.rotation), self.position(t))


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """The trajectory of one simulated run.

    Attributes:
        times: Control instants t_k (s), shape (N+1,).
        actuators: Actuator positions at t_k, shape (N+1, 6).
        positions: Tool point O6 from the direct kinematics at t_k (m), (N+1, 3).
        orientation_errors: Angle between R6 and the desired orientation (rad), (N+1,).
        desired: Desired O6 at t_k (m), (N+1, 3).
        commands: Actuator velocities applied during each period (m/s, rad/s), (N, 6).
        central_joints: ``theta1..theta6`` from the direct kinematics at t_k, (N+1, 6).
        period: Control period (s).
        jacobian: ``"full"`` or ``"simplified"``.
        delay: Whether each command was applied one period late.
        path: The path followed.
    """

    times: np.ndarray
    actuators: np.ndarray
    positions: np.ndarray
    orientation_errors: np.ndarray
    desired: np.ndarray
    commands: np.ndarray
    central_joints: np.ndarray
    period: float
    jacobian: str
    delay: bool
    path: LinePath
    params: Params

    @property
    def cycles(self) -> int:
        """Number of control periods simulated."""
        return len(self.commands)

    @property
    def deviation(self) -> np.ndarray:
        """Distance of O6 from the path's straight line at each t_k (m)."""
        rel = self.positions - np.asarray(self.path.start)
        along = rel @ self.path.direction
        return np.linalg.norm(rel - np.outer(along, self.path.direction), axis=1)

    @property
    def tracking_error(self) -> np.ndarray:
        """Distance of O6 from where the profile wants it at t_k (m)."""
        return np.linalg.norm(self.positions - self.desired, axis=1)

    @property
    def max_deviation_mm(self) -> float:
        """Largest path deviation (mm)."""
        return float(self.deviation.max() * 1e3)

    @property
    def rms_deviation_mm(self) -> float:
        """RMS path deviation over the control instants (mm)."""
        return float(np.sqrt(np.mean(self.deviation**2)) * 1e3)

    @property
    def speed_use(self) -> np.ndarray:
        """(6,) the largest ``|da/dt|`` commanded, over the drives' speed limits."""
        if not len(self.commands):
            return np.zeros(6)
        return np.abs(self.commands).max(axis=0) / self.params.actuator_speed_limits

    @property
    def limit_margins(self) -> np.ndarray:
        """Margins of every joint limit at each t_k, (N+1, 26) (:mod:`.kinematics.limits`)."""
        th = self.central_joints
        return compute_limit_margins(self.params, th, leg_joints_batch(self.params, th))

    def summary(self) -> dict:
        """JSON-ready figures of the run, SI (the units are in ``units``)."""
        margins = self.limit_margins.min(axis=0)
        speed = self.speed_use
        return {
            "max_deviation_m": float(self.deviation.max()),
            "rms_deviation_m": float(np.sqrt(np.mean(self.deviation**2))),
            "max_tracking_error_m": float(self.tracking_error.max()),
            "max_orientation_error_rad": float(self.orientation_errors.max()),
            "period_s": self.period,
            "jacobian": self.jacobian,
            "delay": self.delay,
            "cycles": self.cycles,
            "speed_use": speed.tolist(),
            "over_speed_limit": [n for n, u in zip(ACTUATOR_NAMES, speed, strict=True) if u > 1],
            "within_limits": bool(margins.min() >= -LIMIT_TOLERANCE),
            "min_limit_margin": float(margins.min()),
            "min_limit_margin_joint": LIMIT_NAMES[int(np.argmin(margins))],
            "path": self.path.summary(),
            "units": {
                "max_deviation_m": "m",
                "rms_deviation_m": "m",
                "max_tracking_error_m": "m",
                "max_orientation_error_rad": "rad",
                "period_s": "s",
                "speed_use": "largest commanded |da/dt| / drive speed limit, L1..L5, theta6",
                "min_limit_margin": "rad (m for theta3 and the strokes)",
            },
        }

    def joint_columns(self) -> dict[str, np.ndarray]:
        """The tool pose and every joint at each t_k, as named columns (SI).

        ``x, y, z`` of O6 (m), ``roll, pitch, yaw`` of R6 (rad; Pinocchio's
        ``R = Rz(yaw) Ry(pitch) Rx(roll)``), then the joints of the open tree by their
        URDF names (rad, m for the prismatic joints): what drives the URDF elsewhere.
        The roll joint ``theta6`` is the roll actuator itself: its column is the
        actuators' ``theta6`` (one column per name), so the other 20 joints follow here.
        """
        th = self.central_joints
        legs = leg_joints_batch(self.params, th)
        R6 = central_frames_batch(self.params, th)["R6"]
        rpy = np.array([pin.rpy.matrixToRpy(R) for R in R6])
        cols = dict(zip(("x", "y", "z"), self.positions.T, strict=True))
        cols |= dict(zip(("roll", "pitch", "yaw"), rpy.T, strict=True))
        cols |= {n: th[:, k] for k, n in enumerate(CENTRAL_JOINTS) if n not in ACTUATOR_NAMES}
        for i, names in enumerate(LEG_JOINTS):
            cols |= {name: legs[:, i, j] for j, name in enumerate(names)}
        return cols


def _jacobian_function(kind: str):
    """The control-loop Jacobian: :func:`velocity_jacobian` (equal to the paper's
    ``A B J_c^-1``, Eq. 28, or ``A_s B_s J_c^-1``, Eq. 28', to 1e-12)."""
    if kind not in ("full", "simplified"):
        raise InputError("jacobian", kind, "must be 'full' or 'simplified'")
    return lambda p, dk: velocity_jacobian(p, dk.central_joints, kind)


def simulate(
    params: Params,
    path: LinePath | None = None,
    *,
    jacobian: str = "full",
    period: float = 1e-3,
    delay: bool = False,
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Run the velocity-control loop of Fig. 5 along ``path``.

    Every period ``[t_k, t_k + T]``: direct kinematics of the measured actuators
    (paper method), Jacobian (Eq. 28 or 28'), command ``da/dt = J (v, 0)`` with ``v``
    the mean desired tool velocity over the period (the exact displacement of the
    profile divided by T), and the actuators advance by ``T da/dt``. With ``delay`` the
    command computed from the measurement at ``t_k`` is applied during the next period
    (one period of computation time), the first period standing still.

    Args:
        params: Design parameters.
        path: The tool path; ``None`` is the paper's experiment (:class:`LinePath`).
        jacobian: ``"full"`` or ``"simplified"``.
        period: Control period T (s), in (1e-6, 0.1], and at most :data:`MAX_CYCLES`
            periods along the path.
        delay: Apply each command one period late.
        progress: Called with the fraction of the control cycles run (every 1000).

    Returns:
        The :class:`SimulationResult`.

    Raises:
        InputError: A bad period or Jacobian kind.
        UnreachablePoseError, OutOfStrokeError: The start pose cannot be reached.
        WorkspaceExitError: A step would take an actuator out of its stroke; raised
            before that step.
    """
    check_params(params)
    path = path if path is not None else LinePath()
    check_instance(path, LinePath, "path", "a LinePath")
    period = check_real(period, "period", MIN_PERIOD, MAX_PERIOD, low_open=True, unit="s")
    delay = check_bool(delay, "delay")
    jac = _jacobian_function(jacobian)
    n = math.ceil(path.duration / period - 1e-9)
    if n > MAX_CYCLES:
        raise InputError(
            "period",
            period,
            f"gives {n:.3g} control cycles over the {path.duration:.4g} s path (limit "
            f"{MAX_CYCLES:.3g}): use a period of at least {path.duration / MAX_CYCLES:.3g} s",
        )
    times = np.arange(n + 1) * period
    desired = path.position(times)
    R_d = np.array(path.rotation)
    a = inverse_kinematics(params, path.pose(0.0)).actuators.copy()
    low, high = params.stroke_low, params.stroke_high

    actuators = np.empty((n + 1, 6))
    positions = np.empty((n + 1, 3))
    central = np.empty((n + 1, 6))
    rot_err = np.empty(n + 1)
    commands = np.zeros((n, 6))
    twist = np.zeros(6)
    pending = np.zeros(6)
    for k in range(n + 1):
        dk = direct_kinematics(params, a)
        actuators[k] = a
        positions[k] = dk.pose.translation
        central[k] = dk.central_joints
        rot_err[k] = np.linalg.norm(pin.log3(R_d.T @ dk.pose.rotation))
        if k == n:
            break
        if progress is not None and k % 1000 == 999:
            progress(k / n)
        # the desired velocity for the period in which the command is applied
        j = k + 1 if delay else k
        twist[:3] = (desired[min(j + 1, n)] - desired[j]) / period if j < n else 0.0
        cmd = jac(params, dk) @ twist
        applied = pending if delay else cmd
        pending = cmd
        a_next = a + period * applied
        if not np.all((a_next >= low) & (a_next <= high)):
            out = np.flatnonzero(
                (a_next < low - LIMIT_TOLERANCE) | (a_next > high + LIMIT_TOLERANCE)
            )
            if out.size:
                violations = [(ACTUATOR_NAMES[i], a_next[i], low[i], high[i]) for i in out]
                raise WorkspaceExitError(violations, float(times[k + 1]), positions[k])
            a_next = np.clip(a_next, low, high)  # within LIMIT_TOLERANCE of a stroke end
        commands[k] = applied
        a = a_next
    return SimulationResult(
        times,
        actuators,
        positions,
        rot_err,
        desired,
        commands,
        central,
        period,
        jacobian,
        delay,
        path,
        params,
    )


def write_csv(result: SimulationResult, path: str | Path) -> Path:
    """Write the trajectory as CSV: ``t,L1,L2,L3,L4,L5,theta6`` (s, m, rad), then the
    tool pose and the other 20 joints (:meth:`SimulationResult.joint_columns`; each
    column name once, the roll joint being the actuator ``theta6``).

    ``dpra view --animate FILE`` plays it (:mod:`dpra_pin.control.trajectory`).
    """
    return write_trajectory_csv(result.times, result.actuators, path, result.joint_columns())


def deviation_table(
    params: Params,
    own_periods: dict[str, float] | None = None,
    path: LinePath | None = None,
    *,
    progress: Callable[[float], None] | None = None,
) -> list[dict]:
    """Path deviation for each Jacobian, control period and delay.

    The periods are the paper's cycle times (7.64 ms, 4.3 ms) and, when given,
    this implementation's own measured cycle time per Jacobian (``own_periods``).

    Args:
        params: Design parameters.
        own_periods: This implementation's cycle time per Jacobian kind (s).
        path: The tool path (default :class:`LinePath`).
        progress: Called with the fraction of the control cycles simulated.

    Returns:
        One :meth:`SimulationResult.summary` per run, with a ``period_label``.
    """
    periods = [("paper full (7.64 ms)", PERIODS["full"])]
    periods.append(("paper simplified (4.3 ms)", PERIODS["simplified"]))
    runs = []
    for kind in ("full", "simplified"):
        for label, period in periods + (
            [(f"own {kind} cycle", own_periods[kind])]
            if own_periods and kind in own_periods
            else []
        ):
            runs += [(kind, label, period, delay) for delay in (False, True)]
    weights = np.cumsum([1.0 / period for _, _, period, _ in runs])
    rows = []
    for (kind, label, period, delay), w in zip(runs, weights, strict=True):
        s = simulate(params, path, jacobian=kind, period=period, delay=delay).summary()
        rows.append({"period_label": label, **s})
        if progress is not None:
            progress(w / weights[-1])
    return rows
