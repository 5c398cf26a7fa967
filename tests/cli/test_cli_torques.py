"""The command line of the tests of ``test_dynamics.py``: ``main([...])`` and its output."""

import json

import numpy as np
import pytest

from dpra_pin.cli import main
from dpra_pin.control.velocity_control import LinePath, simulate, write_csv
from dpra_pin.mechanics.torques import torques_along_path, torques_along_trajectory
from dpra_pin.model.home import home_actuators


def test_trajectory_from_the_simulation_csv(dm, tmp_path):
    """The CSV of `dpra simulate` (ideal velocity tracking of the same path): loads close
    to the exact path's, with finite-difference rates."""
    sim = simulate(dm.params, period=0.01)
    csv = write_csv(sim, tmp_path / "traj.csv")
    assert main(["torques", "--csv", str(csv), "--points", "40", "--json"]) == 0
    exact = torques_along_path(dm, LinePath(), points=40)
    from dpra_pin.viewer import read_actuator_csv

    t, A = read_actuator_csv(csv, dm.params)
    prof = torques_along_trajectory(dm, t, A, points=40)
    assert abs(prof.speed - 0.2) < 1e-3
    np.testing.assert_allclose(
        np.abs(prof.static_motor_torques).max(axis=0),
        np.abs(exact.static_motor_torques).max(axis=0),
        rtol=2e-2,
    )
    # rescaled to twice the speed: rates double
    fast = torques_along_trajectory(dm, t, A, points=40, speed=2 * prof.speed)
    np.testing.assert_allclose(fast.rates, 2 * prof.rates, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fast.times, prof.times / 2, rtol=1e-12)


@pytest.mark.slow
def test_cli_torques_json_and_plots(tmp_path, capsys):
    assert main(["torques", "--points", "30", "--json", "--plots", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["speed_mps"] == 0.2 and out["points"] == 30
    for key in ("static", "dynamic"):
        assert len(out[key]["max_actuator_forces_n"]) == 6
        assert len(out[key]["max_motor_torques_nm"]) == 6
        assert all(x >= 0 for x in out[key]["max_motor_torques_nm"])
    png = tmp_path / "torques_0.2mps.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in captured.err
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind
    assert main(["torques", "--points", "30", "--speed", "0.3"]) == 0
    text = capsys.readouterr().out
    assert "0.3 m/s" in text and "theta6" in text and "1.6 N m" in text


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--speed", "0"], "--speed"),
        (["--speed", "-0.1"], "--speed"),
        (["--speed", "2.0", "--accel-time", "0.05"], "faster than the drives"),
        (["--start", "-1.5", "0", "1.7"], "leaves the workspace"),
        (["--end", "0.6", "0", "2.6"], "t ="),
        (["--points", "1"], "points"),
    ],
)
def test_cli_torques_bad_input(argv, needle, capsys):
    assert main(["torques", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_cli_output_paths_are_checked_first(tmp_path, capsys):
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    assert main(["torques", "--plots", str(a_file)]) == 2
    assert main(["mjcf", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "folder" in err


def test_cli_torques_csv_with_time_going_back(tmp_path, capsys):
    a = home_actuators()
    rows = ["t,L1,L2,L3,L4,L5,theta6"]
    for t in (0.0, 0.1, 0.05, 0.2):
        rows.append(",".join(str(x) for x in (t, *a)))
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(rows) + "\n")
    assert main(["torques", "--csv", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "increase" in err


def test_cli_torques_prints_the_ratings_with_their_unit(params, capsys):
    assert main(["torques", "--points", "5"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("L1 ")]
    assert rows and rows[0].rstrip().endswith(f"{params.leg_motor_rated_torque:.3f} N m")


@pytest.mark.slow
def test_cli_torques_s_curve_is_the_library_profile(dm, tmp_path, capsys):
    argv = ["torques", "--points", "40", "--profile", "s-curve", "--accel-time", "0.2", "--json"]
    assert main([*argv, "--plots", str(tmp_path)]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    lib = torques_along_path(dm, LinePath(accel_time=0.2, profile="s-curve"), points=40)
    np.testing.assert_allclose(
        out["dynamic"]["max_motor_torques_nm"],
        np.abs(lib.dynamic_motor_torques).max(axis=0),
        rtol=1e-12,
    )
    assert out["path"]["profile"] == "s-curve" and out["path"]["peak_jerk_mps3"] == 4 * 0.2 / 0.2**2
    png = tmp_path / "torques_0.2mps_s-curve.png"
    assert png.exists() and f"wrote {png}" in cap.err
    assert main(["torques", "--points", "5", "--profile", "s-curve"]) == 0
    assert (
        "s-curve speed profile, 0.1 s ramps: peak acceleration 4 m/s^2" in capsys.readouterr().out
    )


def test_cli_torques_csv_takes_no_path_options(dm, tmp_path, capsys):
    sim = simulate(dm.params, period=0.02)
    csv = write_csv(sim, tmp_path / "traj.csv")
    assert (
        main(["torques", "--csv", str(csv), "--profile", "s-curve", "--plots", str(tmp_path / "p")])
        == 2
    )
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "takes no --profile" in err
    assert not (tmp_path / "p").exists()
