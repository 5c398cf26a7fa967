"""The command line of the tests of ``test_statics.py``: ``main([...])`` and its output."""

import json

import numpy as np
import pytest
from reference import leg_joint_angles, random_feasible_theta

from dpra_pin.cli import main
from dpra_pin.mechanics.statics import static_forces


def test_cli_statics_flags_an_overload(capsys):
    argv = ["statics", "0.941", "0.941", "0.941242", "0.714898", "0.714898", "0"]
    assert main([*argv, "--force", "0", "0", "-20000", "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert set(out["over_limit"]) >= {"L1", "L2", "L3"} and len(out["drive_use"]) == 6
    assert "over the drive limit" in cap.err and cap.err.count("\n") == 1


def test_cli_statics_json(dm, params, rng, capsys):
    th = random_feasible_theta(params, rng, 1)[0]
    legs = leg_joint_angles(params, th)
    a = [*legs[:, 2], th[5]]
    argv = ["statics", *(repr(float(x)) for x in a), "--force", "10", "-20", "300"]
    argv += ["--moment", "1", "2", "60", "--payload", "50", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"actuator_forces", "roll_torque", "motor_torques"} <= set(out)
    res = static_forces(
        dm, dm.configuration(th, legs), force=(10, -20, 300), moment=(1, 2, 60), payload=50
    )
    np.testing.assert_allclose(out["actuator_forces"], res.actuator_forces, rtol=1e-8, atol=1e-6)
    assert out["roll_torque"] == pytest.approx(res.roll_torque, rel=1e-8, abs=1e-8)
    np.testing.assert_allclose(out["motor_torques"], res.motor_torques, rtol=1e-8, atol=1e-8)
    assert main([*argv[:7], "--no-gravity", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["actuator_forces"] == [0.0] * 5 and out["roll_torque"] == 0.0
    assert main([*argv[:7]]) == 0
    assert "motor torque" in capsys.readouterr().out


def test_cli_statics_help_states_the_sign_convention(capsys):
    assert main(["statics", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "PUSHES THE LEG LONGER" in text and "BY THE ENVIRONMENT ON THE TOOL" in text


@pytest.mark.parametrize(
    "argv",
    [
        ["statics", "0.95", "0.9", "1.0", "0.7", "0.74", "0", "--force", "1", "2"],
        ["statics", "0.95", "0.9", "1.0", "0.7", "0.74", "0", "--payload", "-3"],
        ["statics", "0.95", "0.9", "1.0", "0.7", "0.74", "0", "--moment", "0", "inf", "0"],
        ["statics", "0.95", "0.9", "2.0", "0.7", "0.74", "0"],
    ],
)
def test_cli_statics_errors_are_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err and "Traceback" not in err


def test_cli_no_gravity_refuses_a_payload(capsys):
    from dpra_pin.cli import main

    argv = ["statics", "0.95", "0.9", "1.0", "0.7", "0.74", "0.3", "--no-gravity"]
    assert main([*argv, "--payload", "50"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--payload" in err
    assert main([*argv, "--json"]) == 0
