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
import csv
import io
import math
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import meshcat
import meshcat.animation
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from pinocchio.visualize import MeshcatVisualizer

from .closed_loop import (
    ClosedLoopSolution,
    check_actuators,
    closure_distances,
    solve_closed_loop,
)
from .collision import Clearance, clearance, make_geometry_data
from .errors import BrowserNotFoundError, DpraError, InputError, OutOfStrokeError
from .home import home_configuration
from .model import DpraModel, load
from .params import ACTUATOR_NAMES, Params

__all__ = [
    "ANCHOR_NAMES",
    "CHROMIUM_FLAGS",
    "FRAME_NAMES",
    "GROUND_PATH",
    "ROOT",
    "DpraViewer",
    "MeshcatServer",
    "ViewerError",
    "demo_trajectory",
    "find_chromium",
    "read_actuator_csv",
    "screenshot_html",
    "screenshot_url",
    "show",
    "start_server",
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
#: Executables tried, in order, after the environment variable ``DPRA_CHROMIUM``.
CHROMIUM_NAMES: tuple[str, ...] = ("chromium", "chromium-browser", "google-chrome")
#: Headless Chromium flags (software WebGL, no network chatter); see the Pinocchio notes.
CHROMIUM_FLAGS: tuple[str, ...] = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--hide-scrollbars",
)
#: Default camera: the point looked at and the camera position, world frame (z up), m.
DEFAULT_CAMERA_TARGET: tuple[float, float, float] = (0.0, 0.0, 0.95)
DEFAULT_CAMERA_POSITION: tuple[float, float, float] = (1.55, 1.05, 1.4)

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


class ViewerError(DpraError, RuntimeError):
    """The meshcat server or the headless browser failed.

    Attributes:
        operation: What was attempted (``"meshcat server"``, ``"screenshot"``, ...).
        reason: What went wrong.
    """

    def __init__(self, operation: str, reason: str) -> None:
        self.operation = operation
        self.reason = reason
        super().__init__(f"{operation}: {reason}")


# --- the meshcat server, bound to 127.0.0.1 on free ports -------------------------------


@dataclass(frozen=True, eq=False)
class MeshcatServer:
    """A meshcat server subprocess started by :func:`start_server`.

    Attributes:
        process: The server process.
        zmq_url: Where meshcat clients send commands (``tcp://127.0.0.1:<port>``).
        web_url: The viewer page (``http://127.0.0.1:<port>/static/``).
    """

    process: subprocess.Popen
    zmq_url: str
    web_url: str

    def stop(self, timeout: float = 5.0) -> None:
        """Shut the server down (idempotent)."""
        _stop_process(self.process, timeout)


def _stop_process(proc: subprocess.Popen, timeout: float = 5.0) -> None:
    if proc.poll() is None:
        with contextlib.suppress(OSError):
            proc.stdin.close()  # the server exits when its stdin closes
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout)
    for stream in (proc.stdin, proc.stdout, proc.stderr):
        if stream is not None:
            with contextlib.suppress(OSError):
                stream.close()


def start_server(timeout: float = 30.0) -> MeshcatServer:
    """Start a meshcat server listening on 127.0.0.1 only, on ports the OS chooses.

    meshcat's own launcher binds the web server to every interface and probes fixed
    ports from 6000/7000; this one binds the loopback interface on free ports, and the
    server exits by itself when this process dies (its stdin closes).

    Raises:
        ViewerError: The server did not start within ``timeout`` seconds.
    """
    package_root = str(Path(__file__).resolve().parent.parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
    with tempfile.TemporaryFile() as errors:
        proc = subprocess.Popen(
            [sys.executable, "-u", "-c", "from dpra_pin.viewer import _serve; _serve()"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=errors,
            env=env,
            start_new_session=True,
        )
        urls = _read_urls(proc, timeout)
        if len(urls) < 2:
            _stop_process(proc)
            errors.seek(0)
            tail = errors.read().decode("utf-8", "replace").strip().splitlines()[-3:]
            detail = "; ".join(tail) or f"no URL within {timeout:g} s"
            raise ViewerError("meshcat server", f"did not start ({detail})")
    return MeshcatServer(process=proc, zmq_url=urls["zmq_url"], web_url=urls["web_url"])


def _read_urls(proc: subprocess.Popen, timeout: float) -> dict[str, str]:
    urls: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while len(urls) < 2:
        left = deadline - time.monotonic()
        if left <= 0 or proc.poll() is not None:
            break
        ready, _, _ = select.select([proc.stdout], [], [], left)
        if not ready:
            continue
        line = proc.stdout.readline().decode("utf-8", "replace").strip()
        key, _, value = line.partition("=")
        if key in ("zmq_url", "web_url"):
            urls[key] = value
        elif not line and proc.poll() is not None:
            break
    return urls


def _serve() -> None:  # pragma: no cover - runs in the server subprocess
    """Entry point of the server subprocess started by :func:`start_server`."""
    import threading

    import tornado.httpserver
    import tornado.netutil
    import tornado.web
    import zmq
    from meshcat.servers import zmqserver as zs

    class _LoopbackApp(tornado.web.Application):
        bound_port = 0

        def listen(self, port: int, address: str = "", **kwargs: object):  # type: ignore[override]
            sockets = tornado.netutil.bind_sockets(port, address="127.0.0.1")
            server = tornado.httpserver.HTTPServer(self, **kwargs)
            server.add_sockets(sockets)
            self.bound_port = sockets[0].getsockname()[1]
            return server

    class _LoopbackBridge(zs.ZMQWebSocketBridge):
        def make_app(self):
            return _LoopbackApp(
                [
                    (
                        r"/static/(.*)",
                        zs.StaticFileHandlerNoCache,
                        {"path": zs.VIEWER_ROOT, "default_filename": zs.VIEWER_HTML},
                    ),
                    (r"/", zs.WebSocketHandler, {"bridge": self}),
                ]
            )

        def setup_zmq(self, url):
            sock, stream, _ = super().setup_zmq(url)
            return sock, stream, sock.getsockopt_string(zmq.LAST_ENDPOINT)

    bridge = _LoopbackBridge(zmq_url="tcp://127.0.0.1:*", host="127.0.0.1", port=0)
    bridge.fileserver_port = bridge.app.bound_port
    bridge.web_url = f"http://127.0.0.1:{bridge.fileserver_port}/static/"
    out = sys.stdout
    out.write(f"zmq_url={bridge.zmq_url}\nweb_url={bridge.web_url}\n")
    out.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)

    def _exit_on_eof() -> None:
        sys.stdin.buffer.read()
        os._exit(0)

    threading.Thread(target=_exit_on_eof, daemon=True).start()
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()


def _connect(zmq_url: str) -> meshcat.Visualizer:
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL
        return meshcat.Visualizer(zmq_url=zmq_url)


# --- configurations ------------------------------------------------------------------------


def demo_trajectory(
    params: Params, home: Sequence[float], *, duration: float = 6.0, dt: float = 0.05
) -> np.ndarray:
    """A smooth built-in actuator trajectory (N, 6) starting and ending at ``home``.

    Legs 1-3 rise and tilt the first platform, legs 4-5 tilt the second one and theta6
    rolls the tool; amplitudes stay well inside the strokes.
    """
    home = np.asarray(home, dtype=float)
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    s = np.sin(np.pi * t / duration) ** 2  # 0 -> 1 -> 0, zero slope at both ends
    w = 2.0 * np.pi * t / duration
    traj = np.tile(home, (t.size, 1))
    half13 = 0.5 * (params.L13_max - params.L13_min)
    half45 = 0.5 * (params.L45_max - params.L45_min)
    for k, phase in enumerate((0.0, 2.0 * np.pi / 3.0, 4.0 * np.pi / 3.0)):
        traj[:, k] += half13 * s * (0.25 + 0.2 * np.sin(w + phase))
    traj[:, 3] += 0.5 * half45 * s * np.sin(w)
    traj[:, 4] -= 0.5 * half45 * s * np.sin(w)
    traj[:, 5] += 0.8 * s * np.sin(w)
    return traj


def read_actuator_csv(
    path: str | os.PathLike, params: Params | None = None
) -> tuple[np.ndarray | None, np.ndarray]:
    """Read actuator vectors from a CSV file.

    Columns ``L1, L2, L3, L4, L5, theta6`` (m, rad), optionally preceded by a time
    column ``t`` (s). A header row is optional; with one, columns are taken by name
    (extra columns are ignored), without one the file has 6 or 7 columns.

    Args:
        path: The CSV file.
        params: When given, every row is checked against the strokes.

    Returns:
        ``(t, A)``: the times (N,) or ``None``, and the actuators (N, 6).

    Raises:
        InputError: Unreadable file, bad header, wrong column count, non-numbers.
        OutOfStrokeError: Some row outside the strokes (the row is named).
    """
    what = f"CSV {os.fspath(path)}"
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
    except OSError as exc:
        raise InputError(what, path, f"cannot read: {exc.strerror}") from None
    except (UnicodeDecodeError, csv.Error) as exc:
        raise InputError(what, path, f"not a CSV file: {exc}") from None
    if not rows:
        raise InputError(what, path, "no rows")
    header = [c.strip() for c in rows[0]]
    first_line = 1
    if not all(_is_number(c) for c in header):
        missing = [n for n in ACTUATOR_NAMES if n not in header]
        if missing:
            raise InputError(
                what, header, "header lacks column(s) " + ", ".join(missing) + " (need L1..theta6)"
            )
        cols = [header.index(n) for n in ACTUATOR_NAMES]
        t_col = header.index("t") if "t" in header else None
        rows, first_line = rows[1:], 2
        if not rows:
            raise InputError(what, path, "a header and no data")
    else:
        if len(header) not in (6, 7):
            raise InputError(
                what, header, f"expected 6 columns (L1..theta6) or 7 (t, L1..), got {len(header)}"
            )
        t_col = 0 if len(header) == 7 else None
        cols = list(range(len(header) - 6, len(header)))
    width = len(rows[0]) if first_line == 1 else len(header)
    values = np.empty((len(rows), 7))
    for k, row in enumerate(rows):
        line = first_line + k
        if len(row) != width:
            raise InputError(what, row, f"line {line}: {len(row)} columns, expected {width}")
        try:
            picked = [float(row[c]) for c in ([t_col] if t_col is not None else []) + cols]
        except ValueError:
            raise InputError(what, row, f"line {line}: not a number") from None
        if not all(math.isfinite(v) for v in picked):
            raise InputError(what, row, f"line {line}: non-finite value")
        values[k, 7 - len(picked) :] = picked
    A = values[:, 1:]
    t = values[:, 0].copy() if t_col is not None else None
    if t is not None and t.size > 1 and not np.all(np.diff(t) > 0):
        raise InputError(what, path, "the time column t must increase strictly")
    if params is not None:
        for k, a in enumerate(A):
            try:
                check_actuators(params, a)
            except OutOfStrokeError as exc:
                raise OutOfStrokeError(
                    [(f"{n} (line {first_line + k})", *rest) for n, *rest in exc.violations]
                ) from None
    return t, A


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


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
        collisions: The :class:`~dpra_pin.collision.Clearance` of the displayed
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
        self._finalizer = weakref.finalize(self, _stop_process, server.process) if server else None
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
        q = np.asarray(q, dtype=float)
        if q.shape != (self.dm.model.nq,) or not np.all(np.isfinite(q)):
            raise InputError("q", q, f"expected {self.dm.model.nq} finite numbers")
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
        play: bool = True,
        repetitions: int = 1,
    ) -> np.ndarray:
        """Record a meshcat animation of an actuator trajectory.

        Each row is closed with :func:`solve_closed_loop`, warm-started from the previous
        one; the animation moves every visual, frame axis and anchor. The first row is
        also displayed, so the static scene (and :meth:`static_html`) starts there.

        Args:
            actuator_trajectory: (N, 6) actuator vectors, m and rad.
            dt: Time between rows, s.
            play: Start playing when a page loads.
            repetitions: How many times the clip plays.

        Returns:
            The closed configurations, (N, 21).

        Raises:
            InputError: Bad shape or ``dt``.
            OutOfStrokeError: Some row outside the strokes (the row is named).
            ConvergenceError: A row whose loops do not close.
        """
        A = np.asarray(actuator_trajectory, dtype=float)
        if A.ndim != 2 or A.shape[1] != 6 or A.shape[0] < 1:
            raise InputError("actuator trajectory", A.shape, "expected shape (N, 6), N >= 1")
        if not (math.isfinite(dt) and dt > 0):
            raise InputError("dt", dt, "expected a positive time step in s")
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
        anim = meshcat.animation.Animation(default_framerate=1.0 / dt)
        for k, qk in enumerate(qs):
            with anim.at_frame(self.viewer, k) as frame:
                for path, T in self._transforms(qk).items():
                    frame[path].set_transform(T)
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
        target = np.asarray(target, dtype=float)
        offset = np.asarray(position, dtype=float) - target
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
        dm: The model (``None``: :func:`dpra_pin.model.load` with default parameters).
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
    dm = dm if dm is not None else load()
    if q is not None:
        q = np.asarray(q, dtype=float)
        if q.shape != (dm.model.nq,) or not np.all(np.isfinite(q)):
            raise InputError("q", q, f"expected {dm.model.nq} finite numbers")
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
            viewer = _connect(zmq_url)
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


# --- headless Chromium ----------------------------------------------------------------------


def find_chromium() -> str:
    """The Chromium executable: ``$DPRA_CHROMIUM``, else the first of
    :data:`CHROMIUM_NAMES` on ``PATH``.

    Raises:
        BrowserNotFoundError: None found.
    """
    tried = []
    env = os.environ.get("DPRA_CHROMIUM")
    if env:
        tried.append(f"$DPRA_CHROMIUM={env}")
        found = shutil.which(env)
        if found:
            return found
    for name in CHROMIUM_NAMES:
        tried.append(name)
        found = shutil.which(name)
        if found:
            return found
    raise BrowserNotFoundError(tried)


def screenshot_url(
    url: str,
    path: str | os.PathLike,
    size: tuple[int, int] = (1024, 768),
    *,
    timeout: float = 60.0,
    virtual_time_ms: int = 5000,
    extra_flags: Sequence[str] = (),
) -> Path:
    """Load ``url`` in headless Chromium and write a PNG screenshot.

    A fresh temporary profile is used and removed; Chromium is killed (its whole
    process group) after ``timeout`` seconds.

    Raises:
        BrowserNotFoundError: No Chromium.
        ViewerError: Chromium failed, timed out or wrote no PNG.
    """
    exe = find_chromium()
    out = Path(path).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.suppress(FileNotFoundError):
        out.unlink()
    width, height = (int(v) for v in size)
    with tempfile.TemporaryDirectory(prefix="dpra-chromium-") as profile:
        cmd = [
            exe,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={profile}",
            f"--window-size={width},{height}",
            f"--virtual-time-budget={int(virtual_time_ms)}",
            *extra_flags,
            f"--screenshot={out}",
            url,
        ]
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        try:
            log, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise ViewerError("screenshot", f"Chromium timed out after {timeout:g} s") from None
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)  # helpers left behind, if any
    if not out.is_file() or out.stat().st_size == 0:
        tail = log.decode("utf-8", "replace").strip().splitlines()[-2:]
        raise ViewerError(
            "screenshot",
            f"Chromium (exit {proc.returncode}) wrote no PNG to {out}: " + " | ".join(tail),
        )
    with open(out, "rb") as fh:
        if fh.read(8) != b"\x89PNG\r\n\x1a\n":
            raise ViewerError("screenshot", f"{out} is not a PNG")
    return out


def screenshot_html(
    html: str,
    path: str | os.PathLike,
    size: tuple[int, int] = (1024, 768),
    *,
    timeout: float = 60.0,
    virtual_time_ms: int = 5000,
) -> Path:
    """Render an HTML page (e.g. :meth:`DpraViewer.static_html`) to a PNG.

    Raises:
        BrowserNotFoundError: No Chromium.
        ViewerError: Chromium failed, timed out or wrote no PNG.
    """
    with tempfile.TemporaryDirectory(prefix="dpra-html-") as tmp:
        page = Path(tmp) / "scene.html"
        page.write_text(html, encoding="utf-8")
        return screenshot_url(
            page.as_uri(), path, size, timeout=timeout, virtual_time_ms=virtual_time_ms
        )
