"""The command line of the tests of ``test_viewer.py``: ``main([...])`` and its output."""

from __future__ import annotations

import pytest
from helpers import OTHER, scene_commands

from dpra_pin.cli import main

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
