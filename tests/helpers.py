"""Helpers shared by test modules in several folders (``tests/`` is on ``sys.path``)."""

from __future__ import annotations

import base64
import csv
import math
import re
import socket
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import umsgpack

#: Actuators away from home, inside the strokes.
OTHER = np.array([1.02, 0.88, 0.97, 0.76, 0.67, 0.7])
#: The ``dask`` command of this environment.
DASK = Path(sys.executable).with_name("dask")
#: A sweep's coarsest settings, for tests of its table and engine (not of its metrics).
SWEEP_FAST = ["--step", "0.25", "--angle-step", "0.17", "--points", "5", "--no-interference"]
#: One meshcat command embedded in a static HTML page.
COMMAND = re.compile(
    r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]*)"\)\s*'
    r"\.then\(res => res\.arrayBuffer\(\)\)\s*"
    r"\.then\(buffer => viewer\.handle_command_bytearray\(new Uint8Array\(buffer\)\)\);"
)


def scene_commands(html: str) -> list[dict]:
    """The meshcat commands embedded in a static HTML page, decoded."""
    return [umsgpack.unpackb(base64.b64decode(b)) for b in COMMAND.findall(html)]


def recorded_animation(html: str) -> dict[str, dict]:
    """The one animation of a static page, by scene path: the clip's ``fps`` (keyframes
    per second), each key's ``seconds`` (its time over ``fps``), ``positions`` (K, 3) and
    ``quaternions`` (K, 4, x y z w) of the node's transform tracks."""
    (anim,) = [c for c in scene_commands(html) if c["type"] == "set_animation"]
    out = {}
    for entry in anim["animations"]:
        clip = entry["clip"]
        keys = {t["name"]: t["keys"] for t in clip["tracks"]}
        pos, quat = keys[".position"], keys[".quaternion"]
        assert [k["time"] for k in pos] == [k["time"] for k in quat]
        out[entry["path"]] = {
            "fps": clip["fps"],
            "seconds": np.array([k["time"] for k in pos], dtype=float) / clip["fps"],
            "positions": np.array([k["value"] for k in pos], dtype=float),
            "quaternions": np.array([k["value"] for k in quat], dtype=float),
        }
    return out


def world_placements(dm, q) -> dict[str, object]:
    """The world placements (``pin.SE3``) of the viewer's animated nodes at ``q``, by scene
    path, from Pinocchio's forward kinematics: the frame axes, the anchors and the visuals
    (unscaled meshes)."""
    import pinocchio as pin

    from dpra_pin.viewer import ANCHOR_NAMES, FRAME_NAMES, ROOT

    data = dm.model.createData()
    gdata = pin.GeometryData(dm.visual_model)
    pin.framesForwardKinematics(dm.model, data, q)
    pin.updateGeometryPlacements(dm.model, data, dm.visual_model, gdata)
    out = {}
    for group, names in (("frames", FRAME_NAMES), ("anchors", ANCHOR_NAMES)):
        for name in names:
            out[f"/meshcat/{ROOT}/{group}/{name}"] = data.oMf[dm.model.getFrameId(name)]
    for gid, obj in enumerate(dm.visual_model.geometryObjects):
        assert np.allclose(obj.meshScale, 1.0)
        out[f"/meshcat/{ROOT}/visuals/{obj.name}"] = gdata.oMg[gid]
    return out


def assert_keyframes_at_rows(
    animation: dict, dm, qs, rows, dt: float, *, atol: float = 1e-9
) -> None:
    """Every node of ``animation`` (:func:`recorded_animation`) has one key per row of
    ``rows``, at ``row * dt`` s, whose transform is the node's placement at ``qs[row]``
    (:func:`world_placements`, within ``atol``; a quaternion and its opposite are the
    same rotation)."""
    import pinocchio as pin

    expected = [world_placements(dm, qs[r]) for r in rows]
    assert set(animation) == set(expected[0])
    for path, clip in animation.items():
        np.testing.assert_allclose(clip["seconds"], np.asarray(rows) * dt, rtol=1e-12, atol=1e-12)
        for k, M in enumerate(expected):
            placement = M[path]
            np.testing.assert_allclose(clip["positions"][k], placement.translation, atol=atol)
            want = pin.Quaternion(placement.rotation).coeffs()
            got = clip["quaternions"][k]
            assert min(np.linalg.norm(got - want), np.linalg.norm(got + want)) < atol, path


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on (now)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port: int, timeout: float = 60.0) -> None:
    """Return once something accepts TCP connections on 127.0.0.1:``port`` (polled)."""
    import time

    deadline = time.monotonic() + timeout
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
            return
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.05)


def start_scheduler() -> tuple[str, int, subprocess.Popen]:
    """``(address, port, process)`` of a ``dask scheduler`` started on a free port of
    127.0.0.1 (not waited for: :func:`wait_for_port`)."""
    port = free_port()
    proc = subprocess.Popen(
        [str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return f"tcp://127.0.0.1:{port}", port, proc


def start_worker(address: str, name: str) -> subprocess.Popen:
    """A single-threaded Dask worker (no nanny) for the scheduler at ``address``."""
    return subprocess.Popen(
        [
            str(DASK),
            "worker",
            address,
            "--name",
            name,
            "--nthreads",
            "1",
            "--no-nanny",
            "--host",
            "127.0.0.1",
            "--no-dashboard",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def at_once(*calls):
    """The results of the zero-argument ``calls``, run on a thread each: for calls that
    mostly wait on a process of their own (a headless Chromium's screenshot spends most
    of its seconds waiting, not computing). An exception of any call is raised here."""
    with ThreadPoolExecutor(len(calls)) as pool:
        futures = [pool.submit(call) for call in calls]
        return [f.result() for f in futures]


def run_cli(capsys, argv):
    """``main(argv)`` through the CLI, with no traceback on stderr: ``(status, out, err)``."""
    from dpra_pin.cli import main

    status = main(argv)
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    return status, cap.out, cap.err


def table_rows(path: Path) -> list[dict]:
    """The rows of a sweep table without their wall times (the results only)."""
    with path.open() as f:
        return [{k: v for k, v in r.items() if k != "time_s"} for r in csv.DictReader(f)]


def reject_constant(name: str):
    """``json.loads(..., parse_constant=reject_constant)``: NaN and Infinity are errors."""
    raise ValueError(f"non-finite JSON constant {name}")


def first_legs_deviations(rng, size: float = 0.005) -> dict[str, float]:
    """Random calibration deviations of legs 1-3 (anchor offsets on both plates and leg
    length offsets, uniform in +-``size`` m), as ``Params.replace`` keywords."""
    changes = {}
    for i in (1, 2, 3):
        for ax in "xyz":
            changes[f"leg{i}_base_d{ax}"] = float(rng.uniform(-size, size))
            changes[f"leg{i}_platform_d{ax}"] = float(rng.uniform(-size, size))
        changes[f"leg{i}_offset"] = float(rng.uniform(-size, size))
    return changes


def wide_limits(params):
    """The design with the joint limits opened to 89 deg (and room on the central axis):
    the leg cylinders then hit the central guide and Base-1 at the rim of the workspace."""
    a = math.radians(89.0)
    return params.replace(
        theta12_limit=a,
        theta45_limit=a,
        leg_u_limit=a,
        sph13_cone_limit=a,
        sph45_cone_limit=a,
        theta3_min=0.66,
        central_guide_length=0.6,
    )
