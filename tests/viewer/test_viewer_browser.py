"""``dpra view --interactive`` in a real headless Chromium, driven by Playwright.

The page is used as a person would: a slider moved with the keyboard, a pose typed into
the fields and submitted with Enter, two tabs open at once. What it shows is compared
with the paper's direct and inverse kinematics computed here, and with screenshots.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv
from matplotlib.image import imread

from dpra_pin.errors import BrowserNotFoundError
from dpra_pin.kinematics import direct_kinematics, inverse_kinematics, pose_from_xyzrpy
from dpra_pin.model.home import home_actuators
from dpra_pin.params import ACTUATOR_NAMES
from dpra_pin.viewer import CHROMIUM_FLAGS, InteractiveServer, InteractiveSession, find_chromium

pytestmark = [pytest.mark.browser, pytest.mark.slow]

POSE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")
#: As in test_viewer_api.py: away from home, and another assembly mode with collisions.
OTHER = [0.95, 0.9, 1.0, 0.7, 0.74, 0.3]
COLLIDING = [0.754, 0.754, 1.1236, 0.7, 0.7, 0.0]
#: Sets every slider as a drag would, then fires one input event (what a drag sends).
SET_SLIDERS = """(values) => {
  const names = ["L1", "L2", "L3", "L4", "L5", "theta6"];
  names.forEach((n, i) => (document.querySelector(`input[name="${n}"]`).value = String(values[i])));
  document.querySelector('input[name="L1"]').dispatchEvent(new Event("input", {bubbles: true}));
}"""


@pytest.fixture(scope="module")
def sync_api():
    """playwright's sync API, imported here: the worker that does not run this module
    does not import it at collection."""
    return pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="module")
def browser(sync_api):
    try:
        exe = find_chromium()
    except BrowserNotFoundError as exc:
        pytest.skip(str(exc))
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=exe, args=[f for f in CHROMIUM_FLAGS if f != "--headless"]
        )
        yield b
        b.close()


@pytest.fixture
def server(dm):
    with InteractiveServer(InteractiveSession(dm)) as srv:
        yield srv


@pytest.fixture
def open_page(browser, server):
    pages, errors = [], []

    def open_one():
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.on("pageerror", errors.append)
        page.goto(server.url)
        page.wait_for_function("window.dpra && window.dpra.ready", timeout=60_000)
        pages.append(page)
        return page

    yield open_one
    for page in pages:
        page.close()
    assert not errors, errors


def state(server) -> dict:
    with urllib.request.urlopen(server.url + "state", timeout=30) as r:
        return json.loads(r.read())


def drawn(page, version: int) -> None:
    """Wait until the page has drawn the scene of state ``version``."""
    page.wait_for_function(f"window.dpra.drawnVersion >= {version}", timeout=60_000)


def sliders(page) -> np.ndarray:
    return np.array(
        [float(page.locator(f'input[name="{n}"]').input_value()) for n in ACTUATOR_NAMES]
    )


def png(data: bytes) -> np.ndarray:
    return imread(io.BytesIO(data))[..., :3].astype(float)


def test_a_slider_moves_the_robot_by_the_direct_kinematics(open_page, server, params):
    page = open_page()
    for k, name in enumerate(ACTUATOR_NAMES):
        slider = page.locator(f'input[name="{name}"]')
        assert float(slider.get_attribute("min")) == params.stroke_low[k]
        assert float(slider.get_attribute("max")) == params.stroke_high[k]
    np.testing.assert_allclose(sliders(page), home_actuators(params), atol=1e-12)
    before = sliders(page)
    page.locator('input[name="L1"]').focus()
    page.keyboard.press("ArrowRight")
    drawn(page, 1)
    after = sliders(page)
    assert after[0] > before[0] and np.array_equal(after[1:], before[1:])
    s = state(server)
    assert s["version"] == 1
    np.testing.assert_array_equal(s["actuators"], after)
    dk = direct_kinematics(params, after)
    np.testing.assert_allclose(s["position"], dk.pose.translation, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["rotation"], dk.pose.rotation, rtol=0, atol=1e-12)
    assert page.locator('output[for="L1"]').text_content() == f"{1e3 * after[0]:.1f} mm"
    z_mm = f"{1e3 * dk.pose.translation[2]:.2f} mm"
    assert page.locator("#r-position").text_content().endswith(z_mm)
    assert (
        page.locator("#r-iterations")
        .text_content()
        .startswith(f"{dk.iterations[0]} + {dk.iterations[1]}")
    )
    (sample,) = page.evaluate("window.dpra.latencies")
    assert sample["input"] <= sample["answered"] <= sample["drawn"] and sample["version"] == 1


def test_a_typed_pose_moves_the_sliders_to_the_inverse_kinematics(open_page, server, params):
    page = open_page()
    pose = (0.05, 0.02, 1.7, 0.1, 0.2, 0.3)
    for name, value in zip(POSE_NAMES, pose, strict=True):
        page.fill(f'input[name="{name}"]', repr(value))
    page.press('input[name="yaw"]', "Enter")
    drawn(page, 1)
    ik = inverse_kinematics(params, pose_from_xyzrpy(*pose))
    np.testing.assert_allclose(sliders(page), ik.actuators, rtol=0, atol=1e-12)
    s = state(server)
    np.testing.assert_allclose(s["position"], pose[:3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["rpy"], pose[3:], rtol=0, atol=1e-12)
    assert page.locator("#r-iterations").text_content().startswith("none")
    assert page.locator("#error").text_content() == ""


def test_refused_requests_leave_the_sliders_and_say_why(open_page, server, params):
    page = open_page()
    home = sliders(page)
    for z, why in ((2.4, "out of stroke: L1"), (0.3, "unreachable pose")):
        page.fill('input[name="z"]', str(z))
        page.press('input[name="z"]', "Enter")
        page.wait_for_function(
            f"document.getElementById('error').textContent.includes({json.dumps(why)})"
        )
        np.testing.assert_array_equal(sliders(page), home)
        assert state(server)["version"] == 0
    # the API from the page: refused, nothing moves
    answer = page.evaluate(
        """async () => { const r = await fetch("/actuators", {method: "POST",
           headers: {"Content-Type": "application/json"},
           body: JSON.stringify({actuators: [2, 0.9, 0.9, 0.7, 0.7, 0]})});
           return [r.status, await r.json()]; }"""
    )
    assert answer[0] == 422 and answer[1]["error"].startswith("out of stroke: L1")
    assert state(server)["version"] == 0
    # a slider cannot leave its stroke: the browser stops it at the end
    page.evaluate(SET_SLIDERS, [2.0, *home[1:]])
    drawn(page, 1)
    assert state(server)["actuators"][0] == params.stroke_high[0]


def test_a_screenshot_after_a_move_differs_where_the_robot_is(open_page, server):
    page = open_page()
    scene = page.locator("#scene")
    before = png(scene.screenshot())
    page.evaluate(SET_SLIDERS, OTHER)
    drawn(page, 1)
    after = png(scene.screenshot())
    # the same view with the robot hidden: the floor grid alone
    page.evaluate(
        """() => { window.dpra.viewer.set_property(["meshcat", "dpra"], "visible", false);
           window.dpra.viewer.set_dirty(); }"""
    )
    page.wait_for_timeout(300)
    empty = png(scene.screenshot())
    robot = (np.abs(before - empty).max(axis=2) > 0.05) | (np.abs(after - empty).max(axis=2) > 0.05)
    changed = np.abs(after - before).max(axis=2) > 0.1
    assert changed.sum() > 2000, changed.sum()
    assert (changed & ~robot).sum() <= 0.01 * changed.sum()  # only where the robot is


def red_pixels(img: np.ndarray) -> int:
    hsv = rgb_to_hsv(np.clip(img, 0, 1))
    hue = hsv[..., 0] * 360
    return int(
        np.count_nonzero(((hue < 8) | (hue > 352)) & (hsv[..., 1] > 0.7) & (hsv[..., 2] > 0.4))
    )


def test_colliding_links_turn_red_and_the_page_says_so(open_page, server):
    page = open_page()
    scene = page.locator("#scene")
    home_red = red_pixels(png(scene.screenshot()))
    assert page.locator("#warning").text_content() == ""
    page.evaluate(SET_SLIDERS, COLLIDING)
    drawn(page, 1)
    s = state(server)
    assert s["colliding_pairs"] and not s["within_limits"]
    assert red_pixels(png(scene.screenshot())) > home_red + 5000
    warning = page.locator("#warning").text_content()
    assert "Links in collision" in warning and "Beyond the joint limits" in warning
    assert page.locator("#r-limits").get_attribute("class") == "bad"


def test_several_tabs_stay_in_sync(open_page, server, params):
    first, second = open_page(), open_page()
    first.locator('input[name="L2"]').focus()
    first.keyboard.press("ArrowLeft")
    drawn(first, 1)
    drawn(second, 1)  # by polling /state
    np.testing.assert_array_equal(sliders(second), sliders(first))
    assert (
        second.locator("#r-position").text_content() == first.locator("#r-position").text_content()
    )
    # a script's move shows in both
    req = urllib.request.Request(
        server.url + "actuators",
        data=json.dumps({"actuators": OTHER}).encode(),
        headers={"Content-Type": "application/json"},
    )
    urllib.request.urlopen(req, timeout=30).close()
    for page in (first, second):
        drawn(page, 2)
        np.testing.assert_array_equal(sliders(page), OTHER)
    dk = direct_kinematics(params, np.array(OTHER))
    expected = ", ".join(f"{1e3 * v:.2f}" for v in dk.pose.translation) + " mm"
    assert second.locator("#r-position").text_content() == expected.replace("-0.00", "0.00")


def test_the_latency_script_runs(sync_api):
    script = Path(__file__).resolve().parents[2] / "scripts" / "viewer_latency.py"
    proc = subprocess.run(
        [sys.executable, str(script), "--moves", "3", "--size", "640", "480", "--json"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert result["moves"] == 3 and len(result["latency_ms"]) == 3
    for total, request, draw in zip(
        result["latency_ms"], result["request_ms"], result["scene_and_draw_ms"], strict=True
    ):
        assert request > 0 and draw > 0 and total == pytest.approx(request + draw)
    assert all(cpu > 0 for cpu in result["server_cpu_ms"])
