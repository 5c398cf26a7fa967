"""A meshcat view of the DPRA in its closed-loop configuration, with headless screenshots.

:func:`show` starts a private meshcat server bound to ``127.0.0.1`` on ports the system
chooses (never the fixed 6000/7000 of meshcat), loads the visual model through
Pinocchio's :class:`~pinocchio.visualize.MeshcatVisualizer` and displays a configuration
that closes all five loops. Scene paths (under meshcat's ``/meshcat`` root):

* ``dpra/visuals/<geometry>``: the URDF visuals (Pinocchio's naming);
* ``dpra/frames/<name>``: axes of ``base_1``, ``platform_1``, ``platform_2``, ``tool``;
* ``dpra/anchors/<name>``: small spheres at ``platform_1_anchor_{1,2,3}`` and
  ``base_2_anchor_{4,5}``, the points the leg tips must meet;
* ``ground``: a 3 m floor grid at z = 0 (meshcat's own grid and axes are hidden).

The default camera looks at the middle of the ~1.9 m tall robot
(:meth:`DpraViewer.set_camera`).

:meth:`DpraViewer.static_html` returns a self-contained HTML file (meshcat inlines its
JavaScript, no network needed) and :meth:`DpraViewer.screenshot` renders one in headless
Chromium.
"""

from __future__ import annotations

import contextlib
import os
import weakref
from collections.abc import Callable, Sequence
from pathlib import Path

import meshcat
import meshcat.animation
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from pinocchio.visualize import MeshcatVisualizer

from ..errors import InputError, OutOfStrokeError
from ..model.closed_loop import ClosedLoopSolution, closure_distances, solve_closed_loop
from ..model.collision import Clearance, clearance, make_geometry_data
from ..model.home import home_configuration
from ..model.robot import DpraModel, check_model, load
from ..validation import (
    as_vector,
    check_actuators,
    check_bool,
    check_int,
    check_real,
    real_array,
)
from .animation import (
    DEFAULT_FPS,
    MAX_DT,
    MAX_FPS,
    MAX_FRAMES,
    MIN_DT,
    MIN_FPS,
    compute_keyframes,
)
from .screenshot import screenshot_html
from .server import MeshcatServer, connect, start_server, stop_process

__all__ = [
    "ANCHOR_NAMES",
    "COLLISION_COLOR",
    "DEFAULT_CAMERA_POSITION",
    "DEFAULT_CAMERA_TARGET",
    "FRAME_NAMES",
    "GROUND_PATH",
    "ROOT",
    "DpraViewer",
    "show",
]

#: Root node of the robot in the meshcat scene.
ROOT = "dpra"
#: Frames drawn as axes, under ``dpra/frames/<name>``.
FRAME_NAMES: tuple[str, ...] = ("base_1", "platform_1", "platform_2", "tool")
#: Loop-closure anchors drawn as spheres, under ``dpra/anchors/<name>``.
ANCHOR_NAMES: tuple[str, ...] = (
    "platform_1_anchor_1",
    "platform_1_anchor_2",
    "platform_1_anchor_3",
    "base_2_anchor_4",
    "base_2_anchor_5",
)
#: Default camera: the point looked at and the camera position, world frame (z up), m.
DEFAULT_CAMERA_TARGET: tuple[float, float, float] = (0.0, 0.0, 0.95)
DEFAULT_CAMERA_POSITION: tuple[float, float, float] = (1.3, 0.9, 1.35)

_ANCHOR_RADIUS = 0.03
_ANCHOR_COLOR = 0xFFD400  # yellow: no robot material has this hue
#: RGBA of the links in collision.
COLLISION_COLOR = (1.0, 0.0, 0.0, 1.0)
_AXIS_LENGTH = 0.2
#: The floor grid (z = 0, 3 m x 3 m, 0.25 m spacing).
GROUND_PATH = "ground"


def _floor_grid(half: float = 1.5, step: float = 0.25) -> mg.PointsGeometry:
    ticks = np.arange(-half, half + 0.5 * step, step)
    segments = []
    for v in ticks:
        segments += [[v, -half, 0.0], [v, half, 0.0], [-half, v, 0.0], [half, v, 0.0]]
    return mg.PointsGeometry(np.array(segments, dtype=np.float32).T)


# --- the viewer -----------------------------------------------------------------------------


class DpraViewer:
    """The DPRA in a meshcat scene. Build one with :func:`show`.

    Attributes:
        dm: The model.
        viz: Pinocchio's meshcat visualizer (``viz.viewer`` is the meshcat client).
        viewer: The meshcat :class:`meshcat.Visualizer`.
        url: The live viewer page.
        frames: Whether frame axes are drawn.
        anchors: Whether anchor spheres are drawn.
        collisions: The :class:`~dpra_pin.model.collision.Clearance` of the displayed
            configuration; the links of its colliding pairs are drawn red.
    """

    def __init__(
        self,
        dm: DpraModel,
        viewer: meshcat.Visualizer,
        server: MeshcatServer | None,
        *,
        frames: bool = True,
        anchors: bool = True,
    ) -> None:
        self.dm = dm
        self.viewer = viewer
        self.url: str = viewer.url()
        self.frames = frames
        self.anchors = anchors
        self._server = server
        self._finalizer = weakref.finalize(self, stop_process, server.process) if server else None
        self._q = np.zeros(dm.model.nq)
        self._frame_ids = [dm.frame_id(n) for n in FRAME_NAMES]
        self._anchor_ids = [dm.frame_id(n) for n in ANCHOR_NAMES]
        self._data = dm.model.createData()
        self._visual_data = pin.GeometryData(dm.visual_model)
        self._collision_data = make_geometry_data(dm)
        self._red: frozenset[str] = frozenset()
        self.collisions: Clearance | None = None

        self.viz = MeshcatVisualizer(dm.model, dm.collision_model, dm.visual_model)
        self.viz.initViewer(viewer=viewer, open=False)
        self.viz.loadViewerModel(rootNodeName=ROOT)
        self.viz.displayFrames(frames, frame_ids=self._frame_ids, axis_length=_AXIS_LENGTH)
        material = mg.MeshPhongMaterial(color=_ANCHOR_COLOR)
        for name in ANCHOR_NAMES:
            viewer[f"{ROOT}/anchors/{name}"].set_object(mg.Sphere(_ANCHOR_RADIUS), material)
        viewer[f"{ROOT}/anchors"].set_property("visible", anchors)
        viewer["/Background"].set_property("visible", False)  # white page behind
        # meshcat's own grid does not render near the camera in headless Chromium
        # (SwiftShader): draw a floor grid of our own, and hide the world axes (base_1's
        # axes are the same frame).
        viewer[GROUND_PATH].set_object(
            mg.LineSegments(_floor_grid(), mg.LineBasicMaterial(color=0x9A9A9A))
        )
        viewer["/Grid"].set_property("visible", False)
        viewer["/Axes"].set_property("visible", False)
        self.set_camera()

    # -- state --------------------------------------------------------------------------

    @property
    def q(self) -> np.ndarray:
        """The displayed configuration (a copy)."""
        return self._q.copy()

    @property
    def server(self) -> MeshcatServer | None:
        """The meshcat server started by :func:`show`, if any."""
        return self._server

    @property
    def actuators(self) -> np.ndarray:
        """The actuators of the displayed configuration."""
        return self.dm.actuators(self._q)

    # -- display ------------------------------------------------------------------------

    def display(self, q: Sequence[float]) -> None:
        """Display configuration ``q`` (21,) as given (it should close the loops)."""
        q = self.dm.as_configuration(q)
        self.viz.display(q)
        for path, T in self._anchor_transforms(q).items():
            self.viewer[path].set_transform(T)
        self._q = q.copy()
        self._show_collisions(q)

    def _show_collisions(self, q: np.ndarray) -> None:
        """Colour the visuals of every link in collision red (:attr:`collisions`)."""
        c = clearance(self.dm, q, data=self._data, geometry_data=self._collision_data)
        red = c.colliding_links
        for obj in self.dm.visual_model.geometryObjects:
            link = self.dm.model.frames[obj.parentFrame].name
            if (link in red) != (link in self._red):
                color = COLLISION_COLOR if link in red else np.asarray(obj.meshColor)
                self.viewer[f"{ROOT}/visuals/{obj.name}"].set_property("color", list(color))
        self._red = red
        self.collisions = c

    def display_actuators(
        self, actuators: Sequence[float], q0: np.ndarray | None = None
    ) -> ClosedLoopSolution:
        """Close the loops for ``actuators`` (warm-started from the displayed ``q``) and
        display the result.

        Raises:
            InputError, OutOfStrokeError: Bad actuators.
            ConvergenceError: The loops do not close.
        """
        sol = solve_closed_loop(self.dm, actuators, q0 if q0 is not None else self._q)
        self.display(sol.q)
        return sol

    def animate(
        self,
        actuator_trajectory: np.ndarray,
        dt: float,
        *,
        fps: float | None = DEFAULT_FPS,
        play: bool = True,
        repetitions: int = 1,
        progress: Callable[[float], None] | None = None,
    ) -> np.ndarray:
        """Record a meshcat animation of an actuator trajectory.

        Each row is closed with :func:`solve_closed_loop`, warm-started from the previous
        one, and checked (strokes, convergence); the animation moves every visual, frame
        axis and anchor. The first row is also displayed, so the static scene (and
        :meth:`static_html`) starts there.

        A browser draws at most about 60 frames per second, so only every ``step``-th
        row is recorded as a keyframe, ``step = max(1, round(1 / (fps * dt)))``, and the
        clip runs at ``1 / (step * dt)`` keyframes per second (three.js interpolates in
        between): row ``k`` still plays at ``k * dt`` s. The last row is always the last
        keyframe: when ``N - 1`` is not a multiple of ``step`` it is added after the
        last multiple, and the clip's last interval is then shorter than the others by
        less than one step (``(N - 1) mod step`` rows, ``((N - 1) mod step) * dt`` s),
        so the clip lasts ``(N - 1) * dt`` s (:func:`~.animation.compute_keyframes`).

        Args:
            actuator_trajectory: (N, 6) actuator vectors, m and rad.
            dt: Time between rows, s, in ``[MIN_DT, MAX_DT]``.
            fps: Keyframes to record per second, Hz, in ``[MIN_FPS, MAX_FPS]``: the
                clip's rate is ``1 / (step * dt)``, ``step`` being the whole number of
                rows nearest to ``1 / (fps * dt)`` (at least 1, so a trajectory coarser
                than ``fps`` is recorded whole); ``None``: every row.
            play: Start playing when a page loads.
            repetitions: How many times the clip plays.
            progress: Called with the fraction of the rows closed and recorded.

        Returns:
            The closed configurations of all N rows, recorded or not, (N, 21).

        Raises:
            InputError: Bad shape, ``dt`` outside ``[MIN_DT, MAX_DT]`` s or ``fps``
                outside ``[MIN_FPS, MAX_FPS]`` Hz.
            OutOfStrokeError: Some row outside the strokes (the row is named).
            ConvergenceError: A row whose loops do not close.
        """
        A = real_array(actuator_trajectory, "actuator trajectory", "an (N, 6) array")
        if A.ndim != 2 or A.shape[1] != 6 or not 1 <= A.shape[0] <= MAX_FRAMES:
            raise InputError(
                "actuator trajectory", A.shape, f"expected shape (N, 6), 1 <= N <= {MAX_FRAMES}"
            )
        dt = check_real(dt, "dt", MIN_DT, MAX_DT, unit="s")
        if fps is not None:
            fps = check_real(fps, "fps", MIN_FPS, MAX_FPS, unit="Hz")
        play = check_bool(play, "play")
        repetitions = check_int(repetitions, "repetitions", 1, 1_000_000)
        data, cdatas = self.dm.create_data()
        qs = np.empty((A.shape[0], self.dm.model.nq))
        q = self._q if np.any(self._q) else None
        for k, a in enumerate(A):
            try:
                check_actuators(self.dm.params, a)
            except OutOfStrokeError as exc:
                raise OutOfStrokeError(
                    [(f"{n} (row {k})", *rest) for n, *rest in exc.violations]
                ) from None
            q = solve_closed_loop(self.dm, a, q, data=data, cdatas=cdatas).q
            qs[k] = q
            if progress is not None and k % 16 == 0:
                progress(0.8 * k / len(A))
        keys = compute_keyframes(len(qs), dt, fps)
        anim = meshcat.animation.Animation(default_framerate=keys.framerate)
        for row, key in zip(keys.rows, keys.frames, strict=True):
            with anim.at_frame(self.viewer, key) as frame:
                for path, T in self._transforms(qs[row]).items():
                    frame[path].set_transform(T)
        if progress is not None:
            progress(0.9)
        self.display(qs[0])
        self.viewer.set_animation(anim, play=play, repetitions=repetitions)
        return qs

    def _anchor_transforms(self, q: np.ndarray) -> dict[str, np.ndarray]:
        pin.framesForwardKinematics(self.dm.model, self._data, q)
        return {
            f"{ROOT}/anchors/{name}": self._data.oMf[fid].homogeneous
            for name, fid in zip(ANCHOR_NAMES, self._anchor_ids, strict=True)
        }

    def _transforms(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World transforms of every animated node at ``q`` (scene path -> 4x4)."""
        from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

        out = self._anchor_transforms(q)  # also runs framesForwardKinematics
        for name, fid in zip(FRAME_NAMES, self._frame_ids, strict=True):
            out[f"{ROOT}/frames/{name}"] = self._data.oMf[fid].homogeneous
        vm = self.dm.visual_model
        pin.updateGeometryPlacements(self.dm.model, self._data, vm, self._visual_data)
        for gid, obj in enumerate(vm.geometryObjects):
            T = applyScalingOnHomegeneousTransform(
                self._visual_data.oMg[gid].homogeneous, obj.meshScale
            )
            out[f"{ROOT}/visuals/{obj.name}"] = T
        return out

    def set_camera(
        self,
        target: Sequence[float] = DEFAULT_CAMERA_TARGET,
        position: Sequence[float] = DEFAULT_CAMERA_POSITION,
    ) -> None:
        """Point the default camera from ``position`` at ``target`` (robot frame, z up, m).

        meshcat's orbit controls always turn about the origin of the three.js scene, so
        the scene (the robot under ``/meshcat``, the grid and the axes) is shifted by
        ``-target``: the mouse then orbits about ``target``. Objects added under
        ``/meshcat`` keep robot coordinates.
        """
        target = as_vector(target, 3, "target")
        offset = as_vector(position, 3, "position") - target
        if not (np.max(np.abs(target)) <= 100.0 and 0.0 < np.linalg.norm(offset) <= 100.0):
            raise InputError(
                "position", position, "camera and target within 100 m, at different places"
            )
        shift = np.eye(4)
        shift[:3, 3] = -target
        for node in ("/meshcat", "/Grid", "/Axes"):
            self.viewer[node].set_transform(shift)
        self.viewer["/Cameras/default"].set_transform(np.eye(4))
        # The camera node is rotated to three.js' y-up: world (x, y, z) is local (x, z, -y).
        local = [float(offset[0]), float(offset[2]), float(-offset[1])]
        self.viewer["/Cameras/default/rotated/<object>"].set_property("position", local)

    # -- output -------------------------------------------------------------------------

    def static_html(self) -> str:
        """A self-contained HTML page of the current scene (and animation, if any)."""
        return self.viewer.static_html()

    def screenshot(
        self,
        path: str | os.PathLike,
        html: str | None = None,
        size: tuple[int, int] = (1024, 768),
        *,
        timeout: float = 60.0,
        virtual_time_ms: int = 5000,
    ) -> Path:
        """Render the scene (or ``html``) in headless Chromium and write a PNG.

        Args:
            path: The PNG file to write.
            html: A page to render instead of :meth:`static_html`.
            size: Window size in pixels (width, height).
            timeout: Seconds before Chromium is killed.
            virtual_time_ms: Chromium's ``--virtual-time-budget``.

        Returns:
            The path of the PNG.

        Raises:
            BrowserNotFoundError: No Chromium.
            ViewerError: Chromium failed, timed out or wrote no PNG.
        """
        return screenshot_html(
            html if html is not None else self.static_html(),
            path,
            size,
            timeout=timeout,
            virtual_time_ms=virtual_time_ms,
        )

    def close(self) -> None:
        """Disconnect and stop the meshcat server started by :func:`show` (idempotent)."""
        with contextlib.suppress(Exception):
            self.viewer.window.zmq_socket.close(linger=0)
        if self._finalizer is not None:
            self._finalizer()

    def __enter__(self) -> DpraViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"DpraViewer(url={self.url!r}, actuators={np.round(self.actuators, 6).tolist()})"


def show(
    dm: DpraModel | None = None,
    q: Sequence[float] | None = None,
    *,
    actuators: Sequence[float] | None = None,
    frames: bool = True,
    anchors: bool = True,
    viewer: meshcat.Visualizer | None = None,
    zmq_url: str | None = None,
) -> DpraViewer:
    """Display the DPRA in meshcat, in a closed-loop configuration.

    Args:
        dm: The model (``None``: :func:`dpra_pin.model.robot.load` with default parameters).
        q: A configuration (21,) to display as is; excludes ``actuators``.
        actuators: ``(L1, .., L5, theta6)`` (m, rad): the loops are closed for them.
            With neither ``q`` nor ``actuators``, the home configuration.
        frames: Draw the axes of ``base_1``, ``platform_1``, ``platform_2``, ``tool``.
        anchors: Draw the loop-closure anchors.
        viewer: An existing meshcat client to draw into (no server is started).
        zmq_url: Connect to a running meshcat server instead of starting one.

    Returns:
        The :class:`DpraViewer`; call :meth:`DpraViewer.close` (or use ``with``).

    Raises:
        InputError, OutOfStrokeError, ConvergenceError: Bad ``q`` or ``actuators``.
        ViewerError: The meshcat server did not start.
    """
    if q is not None and actuators is not None:
        raise InputError("q, actuators", (q, actuators), "give one of them, not both")
    dm = check_model(dm if dm is not None else load())
    frames = check_bool(frames, "frames")
    anchors = check_bool(anchors, "anchors")
    if q is not None:
        q = dm.as_configuration(q)
        gap = float(closure_distances(dm, q).max())
        if gap > 1e-6:
            raise InputError(
                "q", q, f"does not close the loops (a leg tip is {gap:.3g} m from its anchor)"
            )
    elif actuators is not None:
        q = solve_closed_loop(dm, actuators).q
    else:
        q = home_configuration(dm).q
    server = None
    if viewer is None:
        if zmq_url is None:
            server = start_server()
            zmq_url = server.zmq_url
        try:
            viewer = connect(zmq_url)
        except Exception:
            if server is not None:
                server.stop()
            raise
    try:
        dv = DpraViewer(dm, viewer, server, frames=frames, anchors=anchors)
        dv.display(q)
    except BaseException:
        if server is not None:
            server.stop()
        raise
    return dv
