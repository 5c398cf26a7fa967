"""``dpra view --interactive`` without a browser: the state, the scene it records, the JSON
API over HTTP (and its refusals), the loopback-only socket and the command line.

Every number of a state is checked against a second computation: Pinocchio's own loop
closure (:func:`solve_closed_loop`) for the pose, the clearance, the drive use and the
drawn transforms, :func:`condition_numbers` (the paper's Jacobian built piece by piece)
for the conditioning, and the paper's direct / inverse kinematics called here.
"""

from __future__ import annotations

import http.client
import json
import os
import re
import select
import signal
import socket
import subprocess
import sys
import threading
import urllib.error
import urllib.request

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

from dpra_pin import InputError, OutOfStrokeError, UnreachablePoseError
from dpra_pin.errors import ViewerError
from dpra_pin.jacobians import condition_numbers
from dpra_pin.kinematics import direct_kinematics, inverse_kinematics, leg_joints, pose_from_xyzrpy
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.collision import clearance
from dpra_pin.model.home import home_actuators
from dpra_pin.model.robot import load
from dpra_pin.paper import LOAD_CASE
from dpra_pin.viewer import COLLISION_COLOR, ROOT, InteractiveServer, InteractiveSession
from dpra_pin.viewer.recorder import SceneRecorder
from dpra_pin.viewer.webapp import MAX_BODY

#: Actuators away from home, inside the strokes (as in test_viewer.py).
OTHER = [0.95, 0.9, 1.0, 0.7, 0.74, 0.3]
#: Actuators whose direct kinematics is another assembly mode: beyond the joint limits,
#: Platform-1 through the base (links in collision).
COLLIDING = [0.754, 0.754, 1.1236, 0.7, 0.7, 0.0]
#: The keys of GET /state that the API promises.
API_KEYS = {
    "actuators",
    "position",
    "rotation",
    "rpy",
    "within_limits",
    "min_distance_m",
    "closest_pair",
    "condition_number",
}


@pytest.fixture(scope="module")
def server(dm):
    with InteractiveServer(InteractiveSession(dm)) as srv:
        yield srv


def request(url: str, body: object = None, *, raw: bytes | None = None, headers=None):
    """``(status, parsed JSON)`` of a GET (no body) or a JSON POST."""
    data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
    hdrs = {"Content-Type": "application/json"} if data is not None else {}
    hdrs.update(headers or {})
    req = urllib.request.Request(url, data=data, headers=hdrs)
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read())


def pinocchio_reference(dm, a):
    """The closed configuration of Pinocchio's own solve, and its tool placement."""
    q = solve_closed_loop(dm, a).q
    data = dm.model.createData()
    pin.framesForwardKinematics(dm.model, data, q)
    return q, data.oMf[dm.frame_id("tool")]


def recorded(session: InteractiveSession) -> dict[tuple[str, str], dict]:
    """The session's scene, decoded: ``(type, path[/property]) -> command``."""
    out = {}
    for packed in session.scene_since(0).commands:
        c = umsgpack.unpackb(packed)
        out[(c["type"], c["path"] + ("/" + c["property"] if "property" in c else ""))] = c
    return out


# --- the state ------------------------------------------------------------------------------


def test_state_after_actuators_matches_pinocchio_and_the_papers_kinematics(dm, params):
    session = InteractiveSession(dm)
    state = session.set_actuators(OTHER)
    s = state.as_json()
    assert API_KEYS <= set(s) and s["version"] == 1
    dk = direct_kinematics(params, np.array(OTHER))
    np.testing.assert_allclose(s["position"], dk.pose.translation, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["rotation"], dk.pose.rotation, rtol=0, atol=1e-12)
    assert s["iterations"] == list(dk.iterations) and s["solver"] == "direct kinematics"
    q_ref, tool = pinocchio_reference(dm, OTHER)
    np.testing.assert_allclose(s["position"], tool.translation, rtol=0, atol=1e-9)
    np.testing.assert_allclose(s["rotation"], tool.rotation, rtol=0, atol=1e-9)
    np.testing.assert_allclose(pin.rpy.rpyToMatrix(*s["rpy"]), tool.rotation, atol=1e-9)
    np.testing.assert_allclose(s["actuators"], OTHER, rtol=0, atol=0)
    np.testing.assert_allclose(s["central_joints"], q_ref[dm.central_idx], atol=1e-9)
    c = clearance(dm, q_ref)
    assert s["min_distance_m"] == pytest.approx(c.min_distance, abs=1e-8)
    assert tuple(s["closest_pair"]) == c.closest_pair
    theta = np.array(s["central_joints"])
    cn = condition_numbers(dm, theta, leg_joints(params, theta))
    assert s["condition_number"] == pytest.approx(cn.J, rel=1e-9)
    ref = static_forces(
        dm,
        q_ref,
        force=LOAD_CASE.force_vector,
        moment=LOAD_CASE.moment_vector,
        payload=LOAD_CASE.payload,
    )
    np.testing.assert_allclose(s["drive_use"], ref.drive_use, rtol=1e-8, atol=1e-12)
    assert s["within_limits"] is True and s["limit_violations"] == []
    worst = min(state.limits.margins, key=state.limits.margins.get)
    assert s["closest_limit"]["joint"] == worst and s["closest_limit"]["margin"] > 0
    json.dumps(s, allow_nan=False)  # strict JSON


def test_state_after_pose_is_the_inverse_kinematics(dm, params):
    session = InteractiveSession(dm)
    position, rpy = [0.05, 0.02, 1.7], [0.1, 0.2, 0.3]
    s = session.set_pose(position, rpy).as_json()
    pose = pose_from_xyzrpy(*position, *rpy)
    ik = inverse_kinematics(params, pose)
    np.testing.assert_allclose(s["actuators"], ik.actuators, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["position"], position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["rpy"], rpy, rtol=0, atol=1e-12)
    _, tool = pinocchio_reference(dm, ik.actuators)  # the robot at those actuators
    np.testing.assert_allclose(s["position"], tool.translation, atol=1e-9)
    assert s["solver"] == "inverse kinematics" and s["iterations"] is None


def test_the_scene_draws_pinocchios_placements_and_colliding_links_red(dm):
    session = InteractiveSession(dm)
    before = session.recorder.count
    session.set_actuators(OTHER)
    update = session.scene_since(before)
    assert 0 < len(update.commands) < len(session.scene_since(0).commands)
    q_ref, _ = pinocchio_reference(dm, OTHER)
    data, gdata = dm.model.createData(), pin.GeometryData(dm.visual_model)
    pin.updateGeometryPlacements(dm.model, data, dm.visual_model, gdata, q_ref)
    scene = recorded(session)
    for gid, obj in enumerate(dm.visual_model.geometryObjects):
        M = np.asarray(scene[("set_transform", f"/meshcat/{ROOT}/visuals/{obj.name}")]["matrix"])
        T = M.reshape(4, 4).T  # column-major
        np.testing.assert_allclose(T[:3, 3], gdata.oMg[gid].translation, atol=1e-9)
    state = session.set_actuators(COLLIDING)
    assert not state.within_limits and state.clearance.colliding_pairs
    scene = recorded(session)
    links = {dm.model.frames[o.parentFrame].name: o.name for o in dm.visual_model.geometryObjects}
    red = {
        path.split("/")[-2]
        for (kind, path), c in scene.items()
        if kind == "set_property" and path.endswith("/color") and c["value"] == [*COLLISION_COLOR]
    }
    colliding = {link for pair in clearance(dm, solve_closed_loop(dm, COLLIDING).q).colliding_pairs
                 for link in pair}  # fmt: skip
    assert {links[k] for k in colliding if k in links} <= red
    assert links["platform_2"] not in red
    session.set_actuators(home_actuators(dm=dm))  # red again off
    scene = recorded(session)
    assert all(
        c["value"] != [*COLLISION_COLOR]
        for (kind, path), c in scene.items()
        if kind == "set_property" and path.endswith("/color")
    )


def test_refused_moves_leave_the_state_and_the_scene_unchanged(dm):
    session = InteractiveSession(dm)
    session.set_actuators(OTHER)
    state, count = session.state, session.recorder.count
    with pytest.raises(OutOfStrokeError, match="L1"):
        session.set_actuators([2.0, *OTHER[1:]])
    with pytest.raises(InputError):
        session.set_actuators([float("nan"), *OTHER[1:]])
    with pytest.raises(UnreachablePoseError):
        session.set_pose([0, 0, 0.3], [0, 0, 0])
    with pytest.raises(OutOfStrokeError):
        session.set_pose([0, 0, 1.0], [0, 0, 0])
    with pytest.raises(InputError, match="rpy"):
        session.set_pose([0, 0, 1.7], [0, 0])
    assert session.state is state and session.recorder.count == count


@pytest.mark.slow
def test_a_pose_beyond_a_passive_joint_limit_is_refused(params):
    tight = load(params.replace(theta12_limit=0.2))
    session = InteractiveSession(tight)
    with pytest.raises(UnreachablePoseError, match="theta1"):
        session.set_pose([0.0, 0.3, 1.7], [0.3, 0.0, 0.0])
    assert session.state.version == 0


def test_recorder_keeps_the_latest_command_per_path_and_drops_deleted_nodes():
    import meshcat
    import meshcat.geometry as mg

    rec = SceneRecorder()
    vis = meshcat.Visualizer(window=rec)
    vis["a/b"].set_object(mg.Box([1, 1, 1]))
    vis["a/b"].set_transform(np.eye(4))
    vis["a/b"].set_property("color", [1, 0, 0, 1])
    vis["c"].set_transform(np.eye(4))
    mark = rec.count
    T = np.eye(4)
    T[0, 3] = 2.0
    vis["a/b"].set_transform(T)
    update = rec.since(mark)
    (only,) = [umsgpack.unpackb(c) for c in update.commands]
    assert only["path"] == "/meshcat/a/b" and only["matrix"][12] == 2.0
    assert len(rec.since(0).commands) == 4  # latest per (type, path, property)
    vis["a"].delete()
    kinds = [(c["type"], c["path"]) for c in map(umsgpack.unpackb, rec.since(0).commands)]
    assert kinds == [("set_transform", "/meshcat/c"), ("delete", "/meshcat/a")]


# --- the JSON API over HTTP -----------------------------------------------------------------


def test_http_state_and_moves(server, dm, params):
    status, s0 = request(server.url + "state")
    assert status == 200 and API_KEYS <= set(s0)
    status, s1 = request(server.url + "actuators", {"actuators": OTHER})
    assert status == 200 and s1["version"] == s0["version"] + 1
    assert request(server.url + "state") == (200, s1)
    dk = direct_kinematics(params, np.array(OTHER))
    np.testing.assert_allclose(s1["position"], dk.pose.translation, rtol=0, atol=1e-12)
    status, s2 = request(server.url + "pose", {"position": [0.05, 0.02, 1.7], "rpy": [0, 0, 0]})
    assert status == 200 and s2["version"] == s1["version"] + 1
    np.testing.assert_allclose(s2["position"], [0.05, 0.02, 1.7], atol=1e-12)
    status, config = request(server.url + "config")
    np.testing.assert_array_equal(config["stroke_low"], params.stroke_low)
    np.testing.assert_array_equal(config["stroke_high"], params.stroke_high)
    assert config["load_case"]["force_N"] == list(LOAD_CASE.force_vector)


GOOD = [0.95, 0.9, 1.0, 0.7, 0.74, 0.3]


@pytest.mark.parametrize(
    ("path", "raw", "status", "message"),
    [
        ("actuators", b"{", 400, "not JSON"),
        ("actuators", b"\xff\xfe", 400, "not JSON"),
        ("actuators", b"[0.9, 0.9, 0.9, 0.7, 0.7, 0]", 400, "JSON object"),
        ("actuators", b'{"actuators": [NaN, 0.9, 0.9, 0.7, 0.7, 0]}', 400, "non-finite"),
        ("actuators", b'{"actuators": [1e999, 0.9, 0.9, 0.7, 0.7, 0]}', 400, "non-finite"),
        ("actuators", b'{"actuators": [Infinity, 0.9, 0.9, 0.7, 0.7, 0]}', 400, "non-finite"),
        ("actuators", b'{"actuators": [0.9, 0.9, 0.9, 0.7, 0.7]}', 400, "shape"),
        ("actuators", b'{"actuators": [[0.9, 0.9, 0.9], [0.7, 0.7, 0]]}', 400, "shape"),
        ("actuators", b'{"actuators": ["0.9", 0.9, 0.9, 0.7, 0.7, 0]}', 400, "6 numbers"),
        ("actuators", b'{"actuators": [true, 0.9, 0.9, 0.7, 0.7, 0]}', 400, "6 numbers"),
        ("actuators", b'{"actuators": null}', 400, "6 numbers"),
        ("actuators", b"{}", 400, "missing 'actuators'"),
        ("actuators", b'{"actuators": [0.9,0.9,0.9,0.7,0.7,0], "x": 1}', 400, "unknown 'x'"),
        ("actuators", b'{"actuators": [2, 0.9, 0.9, 0.7, 0.7, 0]}', 422, "out of stroke: L1"),
        ("actuators", b'{"actuators": [0.9, 0.9, 0.9, 0.7, 0.7, 4]}', 422, "theta6"),
        ("pose", b'{"position": [0, 0, 1.7]}', 400, "missing 'rpy'"),
        ("pose", b'{"position": [0, 0, 1.7], "rpy": [0, 0]}', 400, "rpy"),
        ("pose", b'{"position": [0, 0, NaN], "rpy": [0, 0, 0]}', 400, "finite"),
        ("pose", b'{"position": [0, 0, 1.7], "rpy": [0, 0, 5000]}', 400, "yaw"),
        ("pose", b'{"position": [0, 0, 1.7], "rpy": [0, 0, 0], "z": 1}', 400, "unknown"),
        ("pose", b'{"position": [0, 0, 0.3], "rpy": [0, 0, 0]}', 422, "unreachable pose"),
        ("pose", b'{"position": [0, 0, -0.5], "rpy": [0, 0, 0]}', 422, "unreachable pose"),
        ("pose", b'{"position": [0, 0, 2.4], "rpy": [0, 0, 0]}', 422, "out of stroke"),
    ],
)
def test_http_refusals_leave_the_state_unchanged(server, path, raw, status, message):
    request(server.url + "actuators", {"actuators": GOOD})
    before = request(server.url + "state")
    code, body = request(server.url + path, raw=raw)
    assert code == status and message in body["error"], body
    assert set(body) == {"error", "type"}
    assert request(server.url + "state") == before


def raw_http(server, method: str, path: str, body: bytes = b"", headers=None):
    conn = http.client.HTTPConnection(*server.address, timeout=30)
    try:
        conn.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
        hdrs = {"Host": f"127.0.0.1:{server.port}", **(headers or {})}
        for key, value in hdrs.items():
            conn.putheader(key, value)
        conn.endheaders(body or None)
        r = conn.getresponse()
        return r.status, r.read()
    finally:
        conn.close()


def test_http_protocol_refusals(server):
    before = request(server.url + "state")
    body = json.dumps({"actuators": GOOD}).encode()
    n = str(len(body))
    cases = [
        ("POST", "/actuators", body, {"Content-Type": "text/plain", "Content-Length": n}, 415),
        ("POST", "/actuators", body, {"Content-Type": "application/json"}, 411),
        (
            "POST",
            "/actuators",
            body,
            {"Content-Type": "application/json", "Content-Length": "x"},
            400,
        ),
        (
            "POST",
            "/actuators",
            b"",
            {"Content-Type": "application/json", "Content-Length": str(MAX_BODY + 1)},
            413,
        ),
        ("POST", "/actuators", body, {"Host": "evil.example:80", "Content-Length": n}, 421),
        ("GET", "/state", b"", {"Host": "attacker.example"}, 421),
        ("GET", "/actuators", b"", {}, 405),
        ("POST", "/state", b"", {"Content-Type": "application/json", "Content-Length": "0"}, 405),
        ("GET", "/nothing", b"", {}, 404),
        ("GET", "/../pyproject.toml", b"", {}, 404),
        ("GET", "/scene?since=x", b"", {}, 400),
        ("GET", "/scene?since=-1", b"", {}, 400),
    ]
    for method, path, data, headers, status in cases:
        code, answer = raw_http(server, method, path, data, headers)
        assert code == status, (method, path, headers, answer)
        assert "error" in json.loads(answer)
    assert request(server.url + "state") == before
    code, _ = raw_http(server, "GET", "/state", headers={"Host": f"localhost:{server.port}"})
    assert code == 200


def test_the_page_and_its_scripts_are_served(server):
    with urllib.request.urlopen(server.url, timeout=30) as r:
        page = r.read().decode()
        assert r.headers["Content-Type"].startswith("text/html")
    for name in ("L1", "L2", "L3", "L4", "L5", "theta6"):
        assert re.search(rf'<input type="range" name="{name}"', page)
    for name in ("x", "y", "z", "roll", "pitch", "yaw"):
        assert f'<input type="number" name="{name}"' in page
    for script in ("/meshcat.js", "/interactive.js", "/interactive.css"):
        assert script in page
        with urllib.request.urlopen(server.url + script.lstrip("/"), timeout=30) as r:
            assert r.status == 200 and len(r.read()) > 1000
    status, scene = request(server.url + "scene?since=0")
    assert (
        status == 200 and len(scene["commands"]) > 100 and scene["count"] >= len(scene["commands"])
    )


def test_concurrent_clients_see_one_consistent_robot(server, params):
    moves = [np.array(GOOD) + 0.002 * k for k in range(8)]
    v0 = request(server.url + "state")[1]["version"]
    threads = [
        threading.Thread(target=request, args=(server.url + "actuators", {"actuators": m.tolist()}))
        for m in moves
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    s = request(server.url + "state")[1]
    assert s["version"] == v0 + len(moves)  # every move applied, one at a time
    assert any(np.array_equal(s["actuators"], m) for m in moves)
    dk = direct_kinematics(params, np.array(s["actuators"]))
    np.testing.assert_allclose(s["position"], dk.pose.translation, rtol=0, atol=1e-12)


# --- loopback only ---------------------------------------------------------------------------


def listening_addresses(port: int) -> set[str]:
    """The local addresses of the listening TCP sockets on ``port`` (/proc/net/tcp[6])."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        with open(table) as fh:
            next(fh)
            for line in fh:
                local, state = line.split()[1], line.split()[3]
                addr, hexport = local.split(":")
                if state == "0A" and int(hexport, 16) == port:  # 0A: LISTEN
                    found.add(addr)
    return found


def test_server_listens_on_127_0_0_1_only(server):
    assert server.address == ("127.0.0.1", server.port) and server.port > 0
    assert server.url == f"http://127.0.0.1:{server.port}/"
    if os.path.exists("/proc/net/tcp"):
        assert listening_addresses(server.port) == {"0100007F"}  # 127.0.0.1, little-endian
    # another loopback address reaches a server bound to every interface, not this one
    with pytest.raises(OSError), socket.create_connection(("127.0.0.2", server.port), timeout=5):
        pass
    if socket.has_ipv6:
        with pytest.raises(OSError), socket.create_connection(("::1", server.port), timeout=5):
            pass


def test_a_port_in_use_or_out_of_range_is_refused(server, dm):
    session = InteractiveSession(dm)
    with pytest.raises(ViewerError, match="in use"):
        InteractiveServer(session, server.port)
    with pytest.raises(InputError, match="port"):
        InteractiveServer(session, 70000)
    with pytest.raises(InputError, match="session"):
        InteractiveServer(None)


# --- the command line -------------------------------------------------------------------------


def read_line(proc: subprocess.Popen, timeout: float) -> str:
    ready, _, _ = select.select([proc.stdout], [], [], timeout)
    assert ready, "no output from dpra view --interactive"
    return proc.stdout.readline().decode()


@pytest.mark.slow
def test_cli_serves_prints_the_url_first_and_exits_130_on_sigint(params, tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "dpra_pin", "view", "--interactive", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,  # the installed package, not a source tree in the cwd
    )
    try:
        first = read_line(proc, 120)
        m = re.fullmatch(r"http://127\.0\.0\.1:(\d+)/\n", first)
        assert m, first
        status, state = request(first.strip() + "/state")
        assert status == 200
        np.testing.assert_allclose(state["actuators"], home_actuators(params), atol=1e-12)
        status, moved = request(first.strip() + "/actuators", {"actuators": OTHER})
        assert status == 200 and moved["version"] == 1
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130
    assert err.decode().splitlines() == ["dpra view: interrupted"]
    assert "http" not in out.decode()  # the URL was printed once, first


def test_booleans_in_a_list_of_numbers_are_refused_by_the_library(params):
    from dpra_pin.validation import check_actuators, real_array

    with pytest.raises(InputError, match="booleans"):
        check_actuators(params, [True, 0.9, 0.9, 0.7, 0.7, 0.0])  # JSON true, not 1 m
    with pytest.raises(InputError, match="booleans"):
        real_array([[0.9, 0.9], [np.True_, 0.7]], "x")
    assert real_array([1, 0.5], "x").tolist() == [1.0, 0.5]
