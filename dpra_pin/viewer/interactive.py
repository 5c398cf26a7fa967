"""The state of ``dpra view --interactive``: the robot set by its actuators or its tool pose.

An :class:`InteractiveSession` holds one closed-loop configuration of the DPRA and the
meshcat scene that draws it (a :class:`~dpra_pin.viewer.scene.DpraViewer` on a
:class:`~dpra_pin.viewer.recorder.SceneRecorder`, so the browser replays the scene from
the HTTP server of :mod:`.webapp`). It moves in two ways:

* :meth:`InteractiveSession.set_actuators`: the paper's direct kinematics
  (:func:`~dpra_pin.kinematics.direct_kinematics`, section 3, Eq. 18, from its own
  initial value every time, so the state is a function of the actuators alone);
* :meth:`InteractiveSession.set_pose`: the closed-form inverse kinematics
  (:func:`~dpra_pin.kinematics.inverse_kinematics`) of a position and roll-pitch-yaw.

Either way the five legs follow in closed form (:func:`~dpra_pin.kinematics.leg_joints`),
and the :class:`ViewerState` gives the tool pose, the central joints, the Newton
iterations, the joint limits (:mod:`dpra_pin.limits`), the clearance between links
(:func:`dpra_pin.collision.clearance`; links in collision are drawn red), the 2-norm
condition number of the paper's Jacobian ``J`` (Eq. 28,
:func:`~dpra_pin.jacobians.velocity_jacobian`) and the drive use under the paper's load
case (:func:`dpra_pin.mechanics.statics.static_forces` with
:data:`dpra_pin.paper.LOAD_CASE`).

A request that is refused (bad input, an actuator out of stroke, a pose out of reach or
reached only beyond a passive joint limit, actuators that no configuration realises)
raises and leaves the state as it was. Actuators whose direct kinematics lands beyond a
passive joint limit (another assembly mode) are shown, with ``within_limits`` false.
"""

from __future__ import annotations

import math
import threading
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import meshcat
import numpy as np
import pinocchio as pin

from ..errors import InputError, NumericalError, SingularityError, UnreachablePoseError
from ..jacobians import velocity_jacobian
from ..kinematics import (
    direct_kinematics,
    inverse_kinematics,
    kin_center,
    leg_joints,
    pose_from_xyzrpy,
)
from ..kinematics.limits import LimitReport, check_limits
from ..mechanics.statics import static_forces
from ..model.collision import Clearance
from ..model.home import home_actuators
from ..model.robot import DpraModel, check_model, load
from ..paper import LOAD_CASE
from ..params import ACTUATOR_NAMES
from ..validation import as_vector, check_actuators, check_bool
from .recorder import SceneRecorder, SceneUpdate
from .scene import DpraViewer

__all__ = [
    "ACTUATORS_KEYS",
    "POSE_KEYS",
    "POSE_NAMES",
    "SOLVER_DK",
    "SOLVER_IK",
    "InteractiveSession",
    "ViewerState",
    "check_keys",
]

#: The keys of a ``POST /actuators`` and a ``POST /pose`` body.
ACTUATORS_KEYS: tuple[str, ...] = ("actuators",)
POSE_KEYS: tuple[str, ...] = ("position", "rpy")
#: Names of the tool-pose fields of the page: position of O6 (m), roll-pitch-yaw (rad).
POSE_NAMES: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw")
#: :attr:`ViewerState.solver` of a state set by the actuators / by the tool pose.
SOLVER_DK = "direct kinematics"
SOLVER_IK = "inverse kinematics"
_METRE_LIMITS = ("theta3",)  # with the strokes (*_prismatic), the margins in m


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class ViewerState:
    """One configuration of the interactive viewer and what the panel reads out.

    Attributes:
        version: Counts the changes of the session (0 for the first state).
        actuators: ``(L1..L5, theta6)`` (m, rad), shape (6,).
        pose: The tool frame {6} in {0} (``pin.SE3``, Eq. 1).
        central_joints: ``theta1..theta6`` (rad, rad, m, rad, rad, rad), shape (6,).
        solver: :data:`SOLVER_DK` or :data:`SOLVER_IK`.
        iterations: Newton iterations of the two mechanisms (``None`` for the
            closed-form inverse kinematics).
        limits: The joint limits of the configuration.
        clearance: The distances between links; its colliding pairs are drawn red.
        condition_number: 2-norm condition number of the paper's ``J`` (``inf``:
            singular).
        drive_use: (6,) ``|tau_a|`` over each drive's limit under the paper's load case,
            or ``None`` at a singular configuration.
    """

    version: int
    actuators: np.ndarray
    pose: pin.SE3
    central_joints: np.ndarray
    solver: str
    iterations: tuple[int, int] | None
    limits: LimitReport
    clearance: Clearance
    condition_number: float
    drive_use: np.ndarray | None

    @property
    def rpy(self) -> np.ndarray:
        """Roll-pitch-yaw of the tool, ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (rad)."""
        return np.asarray(pin.rpy.matrixToRpy(self.pose.rotation), dtype=float)

    @property
    def within_limits(self) -> bool:
        return self.limits.within_limits

    @property
    def closest_limit(self) -> tuple[str, float]:
        """The limit with the smallest margin and that margin (rad, or m for theta3 and
        the strokes; negative beyond it)."""
        return min(self.limits.margins.items(), key=lambda kv: kv[1])

    def as_json(self) -> dict:
        """The state as strict JSON (SI units; ``null`` for what is not finite).

        The keys ``actuators``, ``position``, ``rotation``, ``rpy``, ``within_limits``,
        ``min_distance_m``, ``closest_pair`` and ``condition_number`` are the API's
        (docs/viewer.md); the others detail the readout.
        """
        name, margin = self.closest_limit
        unit = "m" if name in _METRE_LIMITS or name.endswith("_prismatic") else "rad"
        c = self.clearance
        use = self.drive_use
        return {
            "version": self.version,
            "actuators": self.actuators.tolist(),
            "position": np.asarray(self.pose.translation).tolist(),
            "rotation": np.asarray(self.pose.rotation).tolist(),
            "rpy": self.rpy.tolist(),
            "within_limits": self.within_limits,
            "min_distance_m": c.min_distance,
            "closest_pair": list(c.closest_pair),
            "condition_number": _finite_or_none(self.condition_number),
            "central_joints": self.central_joints.tolist(),
            "solver": self.solver,
            "iterations": None if self.iterations is None else list(self.iterations),
            "limit_violations": list(self.limits.violations),
            "closest_limit": {"joint": name, "margin": margin, "unit": unit},
            "colliding_pairs": [list(p) for p in c.colliding_pairs],
            "drive_use": None if use is None else use.tolist(),
        }


def check_keys(body: object, keys: Sequence[str], what: str = "body") -> Mapping[str, object]:
    """``body`` as a JSON object with exactly ``keys``.

    Raises:
        InputError: Not an object, or a key missing or unknown (each one named).
    """
    if not isinstance(body, Mapping):
        raise InputError(what, body, "must be a JSON object {" + ", ".join(map(repr, keys)) + "}")
    missing = [k for k in keys if k not in body]
    extra = sorted(str(k) for k in body if k not in keys)
    if missing or extra:
        parts = [f"missing {', '.join(map(repr, missing))}"] if missing else []
        parts += [f"unknown {', '.join(map(repr, extra))}"] if extra else []
        expected = ", ".join(map(repr, keys))
        raise InputError(what, sorted(map(str, body)), f"{'; '.join(parts)} (expected {expected})")
    return body


class InteractiveSession:
    """The robot of the interactive viewer, its scene and its readout (thread-safe).

    Args:
        dm: The model (default: :func:`dpra_pin.model.load`).
        actuators: The first configuration's actuators (default: home).
        frames: Draw the axes of ``base_1``, ``platform_1``, ``platform_2``, ``tool``.
        anchors: Draw the loop-closure anchors.

    Raises:
        InputError, OutOfStrokeError, NoAssemblyError: Bad first actuators.
    """

    def __init__(
        self,
        dm: DpraModel | None = None,
        actuators: Sequence[float] | None = None,
        *,
        frames: bool = True,
        anchors: bool = True,
    ) -> None:
        self.dm = check_model(dm if dm is not None else load())
        self.params = self.dm.params
        self.recorder = SceneRecorder()
        self._lock = threading.Lock()
        self._data, self._cdatas = self.dm.create_data()
        a = home_actuators(dm=self.dm) if actuators is None else actuators
        fields, q = self._from_actuators(a, 0)
        self.viewer = DpraViewer(
            self.dm,
            meshcat.Visualizer(window=self.recorder),
            None,
            frames=check_bool(frames, "frames"),
            anchors=check_bool(anchors, "anchors"),
        )
        self._state = self._show(fields, q)

    @property
    def state(self) -> ViewerState:
        """The current state."""
        with self._lock:
            return self._state

    def scene_since(self, count: int = 0) -> SceneUpdate:
        """The scene's commands recorded after ``count`` (see :class:`SceneRecorder`)."""
        with self._lock:  # never half of a move
            return self.recorder.since(count)

    def set_actuators(self, actuators: object) -> ViewerState:
        """Move to ``actuators`` ``(L1..L5, theta6)`` (m, rad) by the direct kinematics.

        Raises:
            InputError: Not six finite numbers.
            OutOfStrokeError: An actuator out of its stroke.
            NoAssemblyError: No configuration has these leg lengths.
        """
        with self._lock:
            fields, q = self._from_actuators(actuators, self._state.version + 1)
            self._state = self._show(fields, q)
            return self._state

    def set_pose(self, position: object, rpy: object) -> ViewerState:
        """Move the tool to ``position`` (m) and roll-pitch-yaw ``rpy`` (rad) by the
        inverse kinematics.

        Raises:
            InputError: Not three finite numbers each, an angle beyond 1000 rad.
            UnreachablePoseError: Out of reach, or reached only beyond a passive joint
                limit (the limits are named).
            OutOfStrokeError: An actuator would leave its stroke.
        """
        p = as_vector(position, 3, "position")
        r = as_vector(rpy, 3, "rpy")
        pose = pose_from_xyzrpy(*p.tolist(), *r.tolist())
        ik = inverse_kinematics(self.params, pose, check_strokes=True)
        with self._lock:
            fields, q = self._fields_at(
                ik.actuators, ik.central_joints, SOLVER_IK, None, self._state.version + 1
            )
            limits = fields["limits"]
            if not limits.within_limits:
                bad = ", ".join(limits.violations)
                raise UnreachablePoseError(f"beyond the joint limits of {bad}", bad)
            self._state = self._show(fields, q)
            return self._state

    def apply(self, path: str, body: object) -> ViewerState:
        """A ``POST`` of the JSON API: ``/actuators`` or ``/pose`` with its parsed body.

        Raises:
            InputError: An unknown path, a body without exactly the keys of the path.
            DpraError: As :meth:`set_actuators` and :meth:`set_pose` (an
                :class:`~dpra_pin.errors.OutOfStrokeError`, ...).
        """
        if path == "/actuators":
            return self.set_actuators(check_keys(body, ACTUATORS_KEYS)["actuators"])
        if path == "/pose":
            b = check_keys(body, POSE_KEYS)
            return self.set_pose(b["position"], b["rpy"])
        raise InputError("path", path, "must be /actuators or /pose")

    def config(self) -> dict:
        """What the page needs to build its panel (``GET /config``), SI units."""
        return {
            "actuator_names": list(ACTUATOR_NAMES),
            "stroke_low": self.params.stroke_low.tolist(),
            "stroke_high": self.params.stroke_high.tolist(),
            "pose_names": list(POSE_NAMES),
            "load_case": {
                "force_N": list(LOAD_CASE.force_vector),
                "moment_Nm": list(LOAD_CASE.moment_vector),
                "payload_kg": LOAD_CASE.payload,
            },
        }

    # -- internals (called with the lock held, or before the session is shared) ----------

    def _from_actuators(self, actuators: object, version: int) -> tuple[dict, np.ndarray]:
        a = check_actuators(self.params, actuators)
        dk = direct_kinematics(self.params, a)
        return self._fields_at(dk.actuators, dk.central_joints, SOLVER_DK, dk.iterations, version)

    def _fields_at(
        self,
        actuators: np.ndarray,
        theta: np.ndarray,
        solver: str,
        iterations: tuple[int, int] | None,
        version: int,
    ) -> tuple[dict, np.ndarray]:
        """The fields of the state at central joints ``theta`` (all but the clearance,
        which the scene computes as it draws) and the full configuration."""
        legs = leg_joints(self.params, theta)
        q = self.dm.configuration(theta, legs)
        try:
            cond = float(np.linalg.cond(velocity_jacobian(self.params, theta)))
        except SingularityError:
            cond = math.inf
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # near a singularity: the readout says so
                use = static_forces(
                    self.dm,
                    q,
                    force=LOAD_CASE.force_vector,
                    moment=LOAD_CASE.moment_vector,
                    payload=LOAD_CASE.payload,
                    data=self._data,
                    cdatas=self._cdatas,
                ).drive_use
        except (SingularityError, NumericalError):
            use = None
        fields = {
            "version": version,
            "actuators": np.array(actuators, dtype=float),
            "pose": kin_center(self.params, theta).tool,
            "central_joints": np.array(theta, dtype=float),
            "solver": solver,
            "iterations": None if iterations is None else tuple(iterations),
            "limits": check_limits(self.params, theta, legs),
            "condition_number": cond,
            "drive_use": use,
        }
        return fields, q

    def _show(self, fields: dict, q: np.ndarray) -> ViewerState:
        """Draw ``q`` (links in collision red): the state with its clearance."""
        self.viewer.display(q)
        return ViewerState(**fields, clearance=self.viewer.collisions)
