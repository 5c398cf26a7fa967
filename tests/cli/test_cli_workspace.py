"""The command line of the tests of ``test_workspace.py``: ``main([...])`` and its output."""

import json
import math

import numpy as np
import pytest

from dpra_pin.cli import main


def test_cli_json(capsys):
    argv = ["workspace", "--step", "0.05", "--section-step", "0.01", "--angle-step", "0.03"]
    assert main([*argv, "--json", "--limits"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert captured.err == ""
    for key in ("positional_volume_m3", "section", "height_m", "width_m", "orientational"):
        assert key in out
    assert set(out["section"]) >= {"z", "area_m2"} and out["section"]["z"] == 0.83
    assert set(out["orientational"]) >= {"theta4_range", "theta5_range", "area_rad2"}
    assert set(out["stewart"]) >= {"positional_volume_m3", "layout"}
    assert out["time_s"] > 0 and out["points_per_second"] > 0
    assert "positional_volume_limits_m3" in out
    assert 0.2 < out["positional_volume_m3"] < 0.6
    free = out["positional_volume_interference_free_m3"]
    assert free <= out["positional_volume_limits_m3"] <= out["positional_volume_m3"]
    for key in ("orientational_limits", "orientational_interference_free"):
        assert key in out and key in out["stewart"]
    assert out["stewart"]["positional_volume_interference_free_m3"] > 0


@pytest.mark.parametrize(
    "bad", [["--step", "0"], ["--step", "-1"], ["--step", "1e-7"], ["--z", "nan"]]
)
def test_cli_bad_input_is_one_line_exit_2(capsys, bad):
    assert main(["workspace", *bad, "--json"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("dpra workspace: error:")


def test_cli_o3_reports_conditioning(capsys):
    argv = ["workspace", "--step", "0.05", "--section-step", "0.02", "--angle-step", "0.05"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    c = out["conditioning"]
    assert c["point"] == "o3" and c["rpy_rad"] is None
    # the voxels counted are those of the with-limits volume, at the same step
    assert c["count"] * 0.05**3 == pytest.approx(out["positional_volume_limits_m3"])
    assert c["min"] <= c["percentiles"]["p05"] <= c["median"] <= c["percentiles"]["p95"]
    assert c["percentiles"]["p95"] <= c["max"] and c["min"] >= 1.0
    assert c["section"]["z_m"] == 0.83 and c["section"]["pixels"] > 0


def test_cli_tool_point_json(capsys):
    from dpra_pin import workspace as ws
    from dpra_pin.params import load_params

    argv = ["workspace", "--point", "tool", "--rpy", "0", "-0.3", "0", "--step", "0.05"]
    assert main([*argv, "--section-step", "0.02", "--json", "--limits"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert captured.err == ""
    assert out["point"] == "tool" and out["rpy_rad"] == [0.0, -0.3, 0.0]
    assert out["rpy_deg"][1] == pytest.approx(-17.188733853924695)
    assert np.allclose(out["rotation"], ws.tool_rotation((0.0, -0.3, 0.0)))
    ref = ws.tool_workspace(load_params(), (0.0, -0.3, 0.0), 0.05)
    assert out["volume_m3"] == pytest.approx(ref.strokes_only.volume)
    assert out["volume_limits_m3"] == pytest.approx(ref.with_limits.volume)
    assert out["volume_interference_free_m3"] <= out["volume_limits_m3"] <= out["volume_m3"]
    assert out["conditioning"]["point"] == "tool"
    assert out["conditioning"]["count"] * 0.05**3 == pytest.approx(out["volume_limits_m3"])
    lo, hi = out["extent_lo_limits_m"][2], out["extent_hi_limits_m"][2]
    assert out["section"]["z"] == pytest.approx(round(0.5 * (lo + hi), 3))
    assert 0 < out["section"]["area_limits_m2"] <= out["section"]["area_m2"]


@pytest.mark.slow  # the tool-point plots: 4 s of CPU
def test_cli_tool_point_plots(tmp_path, capsys):
    d = tmp_path / "plots"
    argv = ["workspace", "--point", "tool", "--step", "0.05", "--section-step", "0.02"]
    assert main([*argv, "--plots", str(d)]) == 0
    captured = capsys.readouterr()
    names = sorted(p.name for p in d.iterdir())
    assert {"tool_section.png", "tool_conditioning.png", "tool_workspace_3d.png"} <= set(names)
    assert captured.err.count("wrote ") == len(names)
    assert "condition number of J" in captured.out and "(dimensionless)" in captured.out


@pytest.mark.parametrize(
    "bad",
    [
        ["--rpy", "0", "0", "0"],  # --rpy without --point tool
        ["--point", "tool", "--rpy", "0", "nan", "0"],
        ["--point", "tool", "--rpy", "0", "0"],
        ["--point", "tool", "--rpy", "0", "2000", "0"],
        ["--point", "O6"],
        ["--point", "tool", "--step", "0.001"],
    ],
)
def test_cli_tool_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, bad):
    d = tmp_path / "plots"
    assert main(["workspace", *bad, "--plots", str(d), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and captured.err.startswith("dpra workspace: error:")
    assert captured.out == "" and not d.exists()


@pytest.mark.slow
def test_cli_no_interference_and_steps_that_scale(capsys):
    """--no-interference: the same volumes, null interference-free figures; the section
    and angle steps follow --step unless given."""
    argv = ["workspace", "--step", "0.05", "--json"]
    assert main([*argv, "--no-interference"]) == 0
    skip = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    full = json.loads(capsys.readouterr().out)
    for key in ("positional_volume_m3", "positional_volume_limits_m3", "section", "orientational"):
        assert skip[key] == full[key]
    assert skip["positional_volume_interference_free_m3"] is None
    assert skip["orientational_interference_free"] is None
    assert skip["stewart"]["positional_volume_interference_free_m3"] is None
    assert full["positional_volume_interference_free_m3"] <= full["positional_volume_limits_m3"]
    assert skip["interference"] is False and full["interference"] is True
    assert full["section_step_m"] == pytest.approx(0.05 / 5)
    assert full["angle_step_rad"] == pytest.approx(math.radians(0.25) * 5)
    assert main([*argv, "--section-step", "0.004", "--angle-step", "0.05"]) == 0
    given = json.loads(capsys.readouterr().out)
    assert given["section_step_m"] == 0.004 and given["angle_step_rad"] == 0.05


def test_cli_conditioning_step(capsys):
    """The statistics' voxel edge is --conditioning-step (default the larger of --step and
    2 cm), the section map's pixel a quarter of it; a bad value is one line, exit 2."""
    argv = ["workspace", "--step", "0.05", "--no-interference", "--json"]
    assert main([*argv, "--conditioning-step", "0.08"]) == 0
    c = json.loads(capsys.readouterr().out)["conditioning"]
    assert c["step_m"] == 0.08 and c["section"]["step_m"] == pytest.approx(0.02)
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["conditioning"]["step_m"] == 0.05
    assert main([*argv, "--conditioning-step", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--conditioning-step" in err
