"""The command line of the tests of ``test_workspace.py``: ``main([...])`` and its output."""

import json
import math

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
