"""The command line of the tests of ``test_viewer.py``: ``main([...])`` and its output."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import OTHER, assert_keyframes_at_rows, recorded_animation, scene_commands

from dpra_pin.cli import main
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.home import home_actuators
from dpra_pin.viewer import demo_trajectory

#: Actuators whose direct kinematics puts Platform-1 below the base (another assembly mode).
COLLIDING = ["0.754", "0.754", "1.1236", "0.7", "0.7", "0"]

pytestmark = pytest.mark.slow


def test_cli_view_writes_html_and_prints_no_dead_url(tmp_path, capsys):
    out = tmp_path / "sub" / "view.html"  # the folder is created
    assert main(["view", "--actuators", *map(str, OTHER), "--html", str(out)]) == 0
    cap = capsys.readouterr()
    assert "http" not in cap.out  # the server is gone when the command returns
    assert cap.err.strip() == f"wrote {out}"
    assert "/meshcat/dpra/anchors/base_2_anchor_5" in {
        c.get("path") for c in scene_commands(out.read_text())
    }


def test_cli_view_pose_and_demo_animation(tmp_path, capsys):
    pytest.importorskip("dpra_pin.kinematics")
    out = tmp_path / "pose.html"
    argv = ["view", "--pose", "0.05", "0.02", "1.7", "0.1", "0.2", "0.3", "--html", str(out)]
    assert main(argv) == 0
    out2 = tmp_path / "demo.html"
    assert main(["view", "--animate", "demo", "--dt", "0.5", "--html", str(out2)]) == 0
    assert any(c["type"] == "set_animation" for c in scene_commands(out2.read_text()))
    capsys.readouterr()


@pytest.mark.parametrize(
    ("fps", "step", "rows"),
    [
        (None, 2, [0, 2, 4, 6, 8, 10, 11]),  # the default 60: round(1 / (60 * 0.01)) = 2
        ("30", 3, [0, 3, 6, 9, 11]),  # the last row 2 rows after the last step
        ("1000", 1, list(range(12))),  # every row
    ],
)
def test_cli_view_animation_keyframes_follow_fps(dm, params, tmp_path, capsys, fps, step, rows):
    dt = 0.01
    traj = demo_trajectory(params, home_actuators(dm=dm), duration=0.11, dt=dt)
    t = dt * np.arange(len(traj))
    csv = tmp_path / "traj.csv"
    np.savetxt(
        csv,
        np.column_stack([t, traj]),
        delimiter=",",
        comments="",
        header="t,L1,L2,L3,L4,L5,theta6",
    )
    out = tmp_path / "traj.html"
    argv = ["view", "--animate", str(csv), "--html", str(out)]
    assert main(argv + (["--fps", fps] if fps else [])) == 0
    assert capsys.readouterr().err.strip().splitlines()[-1] == f"wrote {out}"
    animation = recorded_animation(out.read_text())
    for clip in animation.values():
        assert clip["fps"] == pytest.approx(1.0 / (step * dt), rel=1e-12)
    # each recorded row's loops closed here on their own, from the default first guess
    qs = {r: solve_closed_loop(dm, traj[r]).q for r in rows}
    assert_keyframes_at_rows(animation, dm, qs, rows, dt, atol=1e-8)


@pytest.mark.parametrize("fps", ["0", "0.5", "1001", "-60", "nan", "inf", "x", "1e9"])
def test_cli_view_bad_fps_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, fps):
    out = tmp_path / "view.html"
    assert main(["view", "--animate", "demo", "--fps", fps, "--html", str(out)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("dpra view: error: argument --fps:"), err
    assert fps in err[0] and ("[1, 1000] Hz" in err[0] or "number" in err[0])
    assert captured.out == "" and not out.exists() and list(tmp_path.iterdir()) == []


def test_cli_view_interactive_refuses_fps(capsys):
    assert main(["view", "--interactive", "--fps", "30"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "does not take --fps" in err[0]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--actuators", "2", "0.9", "0.9", "0.7", "0.7", "0"], "out of stroke: L1"),
        (["--animate", "missing.csv"], "cannot read"),
        (["--animate", "bad.csv"], "6 columns"),
        (["--animate", "demo", "--dt", "-1"], "--dt"),
        (["--pose", "0", "0", "5", "0", "0", "0"], ""),
    ],
)
def test_cli_view_bad_input_is_one_line_exit_2(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text("0.9,0.9\n")
    assert main(["view", "--no-wait", *argv]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("dpra view: error:") and message in err[0]
    assert captured.out == ""  # rejected before any server starts


def test_colliding_links_are_drawn_red(dm, tmp_path, capsys):
    out = tmp_path / "view.html"
    argv = ["view", "--actuators", *COLLIDING, "--collisions", "--html", str(out)]
    assert main(argv) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("colliding pairs (drawn red): ") and "central_guide" in lines[0]
    red = {
        c["path"].split("/")[-1]
        for c in scene_commands(out.read_text())
        if c.get("property") == "color" and list(c.get("value")) == [1.0, 0.0, 0.0, 1.0]
    }
    links = {dm.model.frames[o.parentFrame].name: o.name for o in dm.visual_model.geometryObjects}
    assert links["central_guide"] in red and links["base_1"] in red
    assert links["platform_2"] not in red  # not in any colliding pair
