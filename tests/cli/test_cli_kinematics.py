"""``dpra dk``, ``dpra ik`` and ``dpra check`` through ``main([...])``."""

import json

import numpy as np
import pinocchio as pin
import pytest
from reference import central_chain, leg_joint_angles, leg_vectors, random_feasible_theta

from dpra_pin import checks
from dpra_pin.checks import run_checks
from dpra_pin.cli import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("method", ["paper", "pinocchio"])
def test_dk_json_matches_the_reference_chain(method, params, rng, capsys):
    th = random_feasible_theta(params, rng, 1)[0]
    a = [*leg_joint_angles(params, th)[:, 2], th[5]]
    out = _json(capsys, ["dk", *(repr(float(x)) for x in a), "--method", method, "--json"])
    assert set(out) == {
        "position",
        "rotation",
        "rpy",
        "central_joints",
        "actuators",
        "iterations",
        "residual",
        "method",
        "solver",
        "within_limits",
        "limit_violations",
        "iterations_per_mechanism",
        "joints",
        "units",
    }
    assert out["within_limits"] is True and out["limit_violations"] == []
    # every joint of the open tree, by name: the central ones are the reference chain's
    assert len(out["joints"]) == 21
    np.testing.assert_allclose([out["joints"][f"theta{k}"] for k in range(1, 7)], th, atol=1e-9)
    legs = leg_joint_angles(params, th)
    for i in range(5):
        for j, kind in enumerate(("u1", "u2", "prismatic")):
            assert out["joints"][f"leg{i + 1}_{kind}"] == pytest.approx(legs[i, j], abs=1e-9)
    R, O = central_chain(params, th)["tool"]
    np.testing.assert_allclose(out["position"], O, atol=1e-10)
    np.testing.assert_allclose(out["rotation"], R, atol=1e-10)
    np.testing.assert_allclose(pin.rpy.rpyToMatrix(np.array(out["rpy"])), R, atol=1e-10)
    np.testing.assert_allclose(out["central_joints"], th, atol=1e-9)
    assert out["residual"] < 1e-12 and out["iterations"] > 0
    assert out["method"] == method


@pytest.mark.parametrize("method", ["paper", "pinocchio"])
def test_dk_outside_the_limits_warns(method, capsys):
    # Platform-1 below the base: another assembly mode (theta2 = -96.5 deg)
    # (issue 10's L3 = 1.1236142700649348 lies 4.4e-13 m beyond the fold where leg 3
    # crosses its U-joint axis: whether a solver accepts it depends on the last bit)
    argv = ["dk", "0.754", "0.754", "1.1236", "0.7", "0.7", "0", "--json"]
    assert main([*argv, "--method", method]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["within_limits"] is False and "theta2" in out["limit_violations"]
    assert abs(out["central_joints"][1]) > np.radians(90)
    assert cap.err.count("\n") == 1 and "outside the joint limits" in cap.err


def test_ik_json_matches_the_reference_legs(params, rng, capsys):
    th = random_feasible_theta(params, rng, 1)[0]
    R, O = central_chain(params, th)["tool"]
    rpy = pin.rpy.matrixToRpy(R)
    out = _json(capsys, ["ik", *(repr(float(x)) for x in [*O, *rpy]), "--json"])
    expected = [np.hypot(d[0], np.hypot(d[1], d[2]) - params.cp) for d in leg_vectors(params, th)]
    np.testing.assert_allclose(out["actuators"], [*expected, th[5]], atol=1e-10)
    np.testing.assert_allclose(out["central_joints"], th, atol=1e-10)


def test_dk_human_table(capsys, params):
    assert main(["dk", "0.941", "0.941", "0.941242", "0.714898", "0.714898", "0"]) == 0
    out = capsys.readouterr().out
    # docs/geometry.md: O6_z = 1775.763 mm at home for h2 = 0; Base-2 lifts it by h2
    assert f"{1775.763 + params.h2 * 1e3:.3f}" in out
    assert "theta3" in out and "constant-jacobian" in out


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["dk", "1", "1", "1"], "required: L4, L5, THETA6"),
        (["dk", "0.9", "0.9", "0.9", "0.7", "0.7", "0", "7"], "unrecognized arguments"),
        (["dk", "0.9", "0.9", "nan", "0.7", "0.7", "0"], "L3: 'nan': must be a finite number"),
        (["dk", "0.9", "0.9", "0.9", "0.9", "0.7", "0"], "L4 = 0.9 is 0.1 above its range"),
        (["dk", "0.9", "0.9", "0.9", "0.7", "0.7", "4"], "theta6 = 4"),
        (["dk", "0.754", "0.754", "1.128", "0.7", "0.7", "0"], "no assembly"),
        (["ik", "0", "0", "2.7", "0", "0", "0"], "L1 = "),
        (["ik", "0", "0", "-1", "0", "0", "0"], "unreachable"),
        (["ik", "0", "0", "1.7", "0", "2.5", "0"], "unreachable"),
        (["ik", "0", "0", "inf", "0", "0", "0"], "finite"),
        (["check", "--samples", "0"], "must be an integer in [1, 100000]"),
    ],
)
def test_bad_input_is_one_line_exit_2(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert words in err, err
    assert "Traceback" not in err


@pytest.mark.slow
def test_check_passes_and_reports_json(capsys):
    assert main(["check", "--samples", "40", "--seed", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["passed"] and out["samples"] == 40
    names = [r["name"] for r in out["rows"]]
    assert any("paper DK vs Pinocchio" in n for n in names)
    assert out["stats"]["interior_fallback_rate"] == 0.0
    assert "grid_iterations_max" in out["stats"]


@pytest.mark.slow
def test_check_fails_when_a_tolerance_is_broken(dm, monkeypatch, capsys):
    import dpra_pin.checks as checks

    original = checks._pose_rows

    def broken(dm_, A):
        rows, stats = original(dm_, A)
        return [checks.CheckRow(r.name, r.worst + 1.0, r.tolerance, r.unit) for r in rows], stats

    monkeypatch.setattr(checks, "_pose_rows", broken)
    assert main(["check", "--samples", "5"]) == 1
    assert "FAIL" in capsys.readouterr().out
    assert not run_checks(dm, 5).passed


@pytest.mark.slow
def test_check_flags_ill_conditioned_configurations(capsys):
    # cond(J) of the DPRA is about 14-31 across the workspace (dpra check's stats): a
    # threshold of 10 must flag configurations and fail
    assert main(["check", "--samples", "10", "--cond-threshold", "10", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    row = next(r for r in out["rows"] if r["name"].startswith("configurations with cond"))
    assert row["worst"] > 0 and not row["passed"]
    lo, hi = out["stats"]["cond_J_range"]
    assert 10 < lo <= hi


def test_check_table_rounds_the_statistics_it_lists():
    home = [0.941, 0.9409999999999998, 0.9412420605626052, 0.7, 0.0]
    report = checks.CheckReport(
        (checks.CheckRow("a check", 1e-16, 1e-12, "m"),),
        {"home_actuators": home, "rate": 0.0123456, "pair": ["base_2", "leg3_rod"], "n": 5},
    )
    lines = checks.format_report(report).splitlines()
    # each statistic with its unit, where it has one
    assert "  home_actuators: [0.941, 0.941, 0.9412, 0.7, 0] m (theta6: rad)" in lines
    assert "  rate: 0.01235" in lines
    assert "  pair: [base_2, leg3_rod]" in lines
    assert "  n: 5" in lines
