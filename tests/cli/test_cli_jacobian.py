"""The command line of the tests of ``test_jacobians.py``: ``main([...])`` and its output."""

import json

import numpy as np
import pytest
from reference import leg_joint_angles, random_feasible_theta

from dpra_pin.cli import main
from dpra_pin.jacobians import (
    paper_jacobian,
)


def _actuators(params, rng):
    th = random_feasible_theta(params, rng, 1)[0]
    return th, [*leg_joint_angles(params, th)[:, 2], th[5]]


def test_cli_jacobian_json_kinds_agree(dm, params, rng, capsys):
    th, a = _actuators(params, rng)
    outs = {}
    for kind in ("full", "simplified", "pinocchio"):
        assert main(["jacobian", *(repr(float(x)) for x in a), "--kind", kind, "--json"]) == 0
        outs[kind] = json.loads(capsys.readouterr().out)
        assert {"jacobian", "condition_number", "kind"} <= set(outs[kind])
        assert outs[kind]["kind"] == kind
    J = paper_jacobian(params, th, leg_joint_angles(params, th)).J
    np.testing.assert_allclose(outs["full"]["jacobian"], J, atol=1e-9)
    np.testing.assert_allclose(outs["pinocchio"]["jacobian"], J, atol=1e-9)
    assert outs["simplified"]["jacobian"] != outs["full"]["jacobian"]
    assert outs["full"]["condition_number"] == pytest.approx(np.linalg.cond(J), rel=1e-6)


def test_cli_jacobian_table(params, rng, capsys):
    _, a = _actuators(params, rng)
    assert main(["jacobian", *(repr(float(x)) for x in a)]) == 0
    out = capsys.readouterr().out
    assert "dL1" in out and "wz" in out and "condition number" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["jacobian", "0.5", "0.9", "1.0", "0.7", "0.74", "0"],  # out of stroke
        ["jacobian", "0.95", "0.9", "1.0", "0.7", "0.74", "nan"],
        ["jacobian", "0.95", "0.9", "1.0", "0.7", "0.74"],  # too few
        ["jacobian", "0.95", "0.9", "1.0", "0.7", "0.74", "0", "--kind", "bogus"],
        ["jacobian", "0.95", "0.9", "1.0", "0.7", "0.74", "0", "--set", "cp=-1"],
    ],
)
def test_cli_jacobian_errors_are_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err and "Traceback" not in err
