"""The meshcat viewer: closed-loop display, scene contents, CLI, and real headless renders."""

from __future__ import annotations

import base64
import os
import re
import shutil
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pinocchio as pin
import pytest
import umsgpack
from helpers import (
    COMMAND,
    OTHER,
    assert_keyframes_at_rows,
    at_once,
    recorded_animation,
    scene_commands,
)
from matplotlib.colors import rgb_to_hsv
from matplotlib.image import imread

from dpra_pin import BrowserNotFoundError, InputError, OutOfStrokeError
from dpra_pin.model.closed_loop import closure_distances
from dpra_pin.model.home import home_actuators, home_configuration
from dpra_pin.viewer import (
    ANCHOR_NAMES,
    CHROMIUM_NAMES,
    FRAME_NAMES,
    ROOT,
    demo_trajectory,
    find_chromium,
    read_actuator_csv,
    screenshot_html,
    screenshot_url,
    show,
)

#: Every test here starts a meshcat server (or a browser): the quick subset skips them.
pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("DPRA_CHROMIUM") or next(
    (shutil.which(n) for n in CHROMIUM_NAMES if shutil.which(n)), None
)
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="no Chromium (chromium, chromium-browser, google-chrome) on PATH"
)


def without_robot(html: str) -> str:
    """The same page with every command under ``/meshcat/dpra`` removed (empty scene)."""

    def keep(m: re.Match) -> str:
        cmd = umsgpack.unpackb(base64.b64decode(m.group(1)))
        return "" if cmd.get("path", "").startswith(f"/meshcat/{ROOT}") else m.group(0)

    return COMMAND.sub(keep, html)


@pytest.fixture(scope="module")
def home_view(dm):
    dv = show(dm)
    yield dv
    dv.close()


# --- configurations ------------------------------------------------------------------------


def test_home_is_the_geometry_md_home(dm, params):
    sol = home_configuration(dm)
    theta = sol.q[dm.central_idx]
    np.testing.assert_allclose(theta, [0, 0, 0.925763, 0, 0, 0], atol=1e-6)
    a = home_actuators(dm=dm)
    np.testing.assert_allclose(a, [0.941, 0.941, 0.941242, 0.714898, 0.714898, 0], atol=1e-6)
    assert a[0] == pytest.approx(0.5 * (params.L13_min + params.L13_max), abs=1e-12)
    assert closure_distances(dm, sol.q).max() < 1e-12


def test_displayed_q_closes_every_loop_with_the_requested_actuators(dm, home_view):
    q = home_view.q
    assert closure_distances(dm, q).max() < 1e-10
    np.testing.assert_allclose(home_view.actuators, home_actuators(dm=dm), atol=1e-12)
    with show(dm, actuators=OTHER) as dv:
        assert closure_distances(dm, dv.q).max() < 1e-10
        np.testing.assert_allclose(dv.actuators, OTHER, atol=1e-12)
        sol = dv.display_actuators(OTHER - 0.01)
        assert closure_distances(dm, dv.q).max() < 1e-10
        np.testing.assert_allclose(dv.actuators, OTHER - 0.01, atol=1e-12)
        np.testing.assert_array_equal(sol.q, dv.q)


def test_show_rejects_bad_input(dm):
    with pytest.raises(InputError):
        show(dm, q=np.zeros(dm.model.nq), actuators=OTHER)
    with pytest.raises(OutOfStrokeError, match="L1"):
        show(dm, actuators=[2.0, 0.9, 0.9, 0.7, 0.7, 0.0])
    with pytest.raises(InputError):
        show(dm, actuators=[0.9] * 5)
    with pytest.raises(InputError, match="does not close the loops"):
        show(dm, q=np.zeros(dm.model.nq))  # an open tree, legs flopping


def test_server_listens_on_loopback_free_ports_and_stops(home_view):
    server = home_view.server
    web, zmq = urlparse(server.web_url), urlparse(server.zmq_url)
    assert (web.hostname, zmq.hostname) == ("127.0.0.1", "127.0.0.1")
    assert home_view.url == server.web_url
    with show(home_view.dm) as other:  # a second server at once: no port collision
        assert other.url != home_view.url
        proc = other.server.process
    assert proc.poll() is not None  # closed by the context manager


def test_the_server_process_loads_neither_pinocchio_nor_scipy(home_view):
    # it only relays meshcat's messages: the compiled libraries it maps are meshcat's
    # (numpy, zmq, tornado), not the model's (Pinocchio, coal) nor trimesh's (scipy)
    maps = Path(f"/proc/{home_view.server.process.pid}/maps").read_text()
    libraries = {line.split()[-1] for line in maps.splitlines() if ".so" in line}
    assert any("zmq" in lib for lib in libraries)  # a library it does load is listed
    for name in ("pinocchio", "coal", "scipy/"):
        assert not [lib for lib in libraries if name in lib], name


# --- scene contents -----------------------------------------------------------------------


def test_frames_anchors_and_visuals_are_in_the_scene_where_they_belong(dm, home_view):
    html = home_view.static_html()
    cmds = scene_commands(html)
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    transforms = {c["path"]: c["matrix"] for c in cmds if c["type"] == "set_transform"}
    data = dm.model.createData()
    pin.framesForwardKinematics(dm.model, data, home_view.q)
    for group, names in (("frames", FRAME_NAMES), ("anchors", ANCHOR_NAMES)):
        for name in names:
            path = f"/meshcat/{ROOT}/{group}/{name}"
            assert path in objects, path
            M = np.asarray(transforms[path], dtype=float).reshape(4, 4).T  # column-major
            np.testing.assert_allclose(M, data.oMf[dm.frame_id(name)].homogeneous, atol=1e-6)
    for obj in dm.visual_model.geometryObjects:
        assert f"/meshcat/{ROOT}/visuals/{obj.name}" in objects
        assert f"/meshcat/{ROOT}/visuals/{obj.name}" in transforms
    # self-contained: meshcat's JavaScript is inlined, nothing is fetched from a network
    assert "<script src" not in html and "<link" not in html
    assert "MeshCat.Viewer" in html and len(html) > 500_000


def test_frames_and_anchors_can_be_hidden(dm):
    with show(dm, frames=False, anchors=False) as dv:
        props = {
            c["path"]: c["value"]
            for c in scene_commands(dv.static_html())
            if c["type"] == "set_property" and c["property"] == "visible"
        }
    assert props[f"/meshcat/{ROOT}/frames"] is False
    assert props[f"/meshcat/{ROOT}/anchors"] is False


def test_animation_is_recorded_in_the_static_html(dm, params):
    home = home_actuators(dm=dm)
    traj = demo_trajectory(params, home, duration=1.0, dt=0.25)
    with show(dm) as dv:
        qs = dv.animate(traj, 0.25)
        html = dv.static_html()
        np.testing.assert_allclose(dv.actuators, traj[0], atol=1e-12)
    assert qs.shape == (traj.shape[0], dm.model.nq)
    for a, q in zip(traj, qs, strict=True):
        assert closure_distances(dm, q).max() < 1e-10
        np.testing.assert_allclose(q[dm.actuated_idx], a, atol=1e-12)
    (anim,) = [c for c in scene_commands(html) if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    for path in (
        f"/meshcat/{ROOT}/visuals/platform_2_0",
        f"/meshcat/{ROOT}/frames/tool",
        f"/meshcat/{ROOT}/anchors/base_2_anchor_4",
    ):
        clip = clips[path]
        assert clip["fps"] == pytest.approx(4.0)
        (pos,) = [t for t in clip["tracks"] if t["name"] == ".position"]
        assert [k["time"] for k in pos["keys"]] == list(range(traj.shape[0]))


@pytest.mark.parametrize(
    ("n", "fps", "step", "rows"),
    [
        # 11 intervals: every 3rd row, then the last one, 2 rows after the 9th
        (12, 30.0, 3, [0, 3, 6, 9, 11]),
        (10, 30.0, 3, [0, 3, 6, 9]),  # 9 intervals = 3 steps: no extra keyframe
        (12, 60.0, 2, [0, 2, 4, 6, 8, 10, 11]),  # the default: round(1 / 0.6) = 2
        (12, None, 1, list(range(12))),  # every row
        (12, 1000.0, 1, list(range(12))),  # finer than the trajectory: every row
        (12, 1.0, 100, [0, 11]),  # one step is longer than the clip: first and last
    ],
)
def test_animation_records_the_rows_a_step_apart_and_the_last(dm, params, n, fps, step, rows):
    dt = 0.01
    traj = demo_trajectory(params, home_actuators(dm=dm), duration=0.11, dt=dt)[:n]
    assert traj.shape == (n, 6)
    with show(dm) as dv:
        qs = dv.animate(traj, dt, **({} if fps == 60.0 else {"fps": fps}))
        html = dv.static_html()
    # every row is still closed and returned, recorded or not
    assert qs.shape == (n, dm.model.nq)
    for a, q in zip(traj, qs, strict=True):
        assert closure_distances(dm, q).max() < 1e-10
        np.testing.assert_allclose(q[dm.actuated_idx], a, atol=1e-12)
    animation = recorded_animation(html)
    for clip in animation.values():
        assert clip["fps"] == pytest.approx(1.0 / (step * dt), rel=1e-12)
        assert clip["seconds"][-1] == pytest.approx((n - 1) * dt, rel=1e-12)  # the whole clip
    assert_keyframes_at_rows(animation, dm, qs, rows, dt)


def test_animate_rejects_a_bad_fps_naming_its_range(dm, home_view):
    traj = np.tile(home_view.actuators, (3, 1))
    for bad in (0.0, 0.5, 1000.5, -60.0, float("nan"), float("inf"), "60", True):
        with pytest.raises(InputError, match=r"fps.*\[1, 1000\] Hz") as info:
            home_view.animate(traj, 0.1, fps=bad)
        assert info.value.value is bad


def test_animate_names_the_bad_row(dm, home_view):
    traj = np.tile(home_view.actuators, (3, 1))
    traj[2, 3] = 0.9
    with pytest.raises(OutOfStrokeError, match=r"L4 \(row 2\)"):
        home_view.animate(traj, 0.1)
    with pytest.raises(InputError):
        home_view.animate(traj[:, :5], 0.1)
    with pytest.raises(InputError):
        home_view.animate(traj[:2], 0.0)


def test_demo_trajectory_stays_inside_the_strokes(params, dm):
    traj = demo_trajectory(params, home_actuators(dm=dm))
    assert np.all(traj >= params.stroke_low) and np.all(traj <= params.stroke_high)
    np.testing.assert_allclose(traj[0], traj[-1], atol=1e-12)
    assert np.ptp(traj[:, :5], axis=0).min() > 0.01


# --- CSV and CLI --------------------------------------------------------------------------


def test_read_actuator_csv(tmp_path, params):
    a = [0.941, 0.941, 0.94124, 0.7149, 0.7149, 0.0]
    row = ",".join(map(str, a))
    tail = ",".join(map(str, a[1:]))
    f = tmp_path / "with_t.csv"
    f.write_text(f"t,L1,L2,L3,L4,L5,theta6\n0,{row}\n0.1,{row}\n")
    t, A = read_actuator_csv(f, params)
    np.testing.assert_allclose(t, [0, 0.1])
    np.testing.assert_allclose(A, [a, a])
    f.write_text(f"{row}\n{row}\n{row}\n")
    t, A = read_actuator_csv(f, params)
    assert t is None and A.shape == (3, 6)
    f.write_text(f"theta6,L5,L4,L3,L2,L1,extra\n{','.join(map(str, a[::-1]))},7\n")
    np.testing.assert_allclose(read_actuator_csv(f, params)[1], [a])
    f.write_text("0.9,0.9\n")
    with pytest.raises(InputError, match="6 columns"):
        read_actuator_csv(f, params)
    f.write_text(f"{row}\n{row},1\n")
    with pytest.raises(InputError, match="line 2"):
        read_actuator_csv(f, params)
    f.write_text(f"{row}\nx,{tail}\n")
    with pytest.raises(InputError, match="not a number"):
        read_actuator_csv(f, params)
    f.write_text(f"L1,L2\n{row}\n")
    with pytest.raises(InputError, match="L3"):
        read_actuator_csv(f, params)
    f.write_text(f"{row}\n2,{tail}\n")
    with pytest.raises(OutOfStrokeError, match=r"L1 \(line 2\)"):
        read_actuator_csv(f, params)
    with pytest.raises(InputError, match="cannot read"):
        read_actuator_csv(tmp_path / "missing.csv", params)


def test_find_chromium_raises_when_absent(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv("DPRA_CHROMIUM", str(tmp_path / "no-such-browser"))
    with pytest.raises(BrowserNotFoundError, match="DPRA_CHROMIUM"):
        find_chromium()


# --- real renders in headless Chromium ------------------------------------------------------

#: Hue ranges (degrees) of the URDF materials; shading changes value, not hue.
HUES = {
    "platform_1 blue": (205, 245),  # rgba 0.15 0.35 0.85 -> 223 deg
    "platform_2 orange": (20, 42),  # 0.95 0.55 0.10 -> 32 deg
    "leg green": (105, 150),  # 0.20 0.70 0.25 -> 126 deg
    "leg purple": (260, 295),  # 0.55 0.25 0.75 -> 276 deg
}


def colour_counts(png: Path) -> dict[str, int]:
    """Pixels of each robot material hue (saturated, not dark)."""
    img = imread(png)[..., :3].astype(float)
    hsv = rgb_to_hsv(img)
    hue, sat, val = hsv[..., 0] * 360.0, hsv[..., 1], hsv[..., 2]
    vivid = (sat > 0.4) & (val > 0.2)
    return {
        k: int(np.count_nonzero(vivid & (hue >= lo) & (hue <= hi))) for k, (lo, hi) in HUES.items()
    }


def assert_robot_drawn(png: Path) -> dict[str, int]:
    counts = colour_counts(png)
    for name, n in counts.items():
        assert 200 < n < 200_000, f"{name}: {n} pixels in {png}"
    return counts


@pytest.mark.browser
@needs_chromium
def test_static_html_renders_the_robot_in_headless_chromium(dm, home_view, tmp_path):
    html = home_view.static_html()
    with show(dm, actuators=OTHER) as dv:  # the three renders at once (each mostly waits)
        home_png, empty_png, other_png = at_once(
            lambda: home_view.screenshot(tmp_path / "home.png", html=html),
            lambda: screenshot_html(without_robot(html), tmp_path / "empty.png"),
            lambda: dv.screenshot(tmp_path / "other.png"),
        )
    home_img, empty_img = imread(home_png)[..., :3], imread(empty_png)[..., :3]
    assert home_img.shape == (768, 1024, 3)
    assert_robot_drawn(home_png)
    assert max(colour_counts(empty_png).values()) < 50  # no robot, only grid lines
    changed = np.abs(home_img - empty_img).max(axis=2) > 0.1
    assert changed.mean() > 0.03
    assert_robot_drawn(other_png)
    moved = np.abs(imread(other_png)[..., :3] - home_img).max(axis=2) > 0.1
    assert moved.sum() > 2000


@pytest.mark.browser
@needs_chromium
def test_live_server_page_renders_the_robot(dm, tmp_path):
    with show(dm, actuators=OTHER) as dv:  # the two renders at once (each mostly waits)
        png, static_png = at_once(
            lambda: screenshot_url(dv.url, tmp_path / "live.png"),
            lambda: dv.screenshot(tmp_path / "static.png"),
        )
    counts = assert_robot_drawn(png)
    static = colour_counts(static_png)
    # the page built from websocket messages shows the same scene as the static file
    for name, n in counts.items():
        assert abs(n - static[name]) <= 0.05 * static[name] + 50, name


def test_home_has_no_red(home_view):
    assert home_view.collisions.colliding_pairs == ()
    assert home_view.collisions.min_distance > 0.01
