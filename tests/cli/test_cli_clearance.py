"""The command line of the tests of ``test_collision.py``: ``main([...])`` and its output."""

import pytest

from dpra_pin.model.collision import (
    clearance,
)
from dpra_pin.model.home import home_configuration


def test_cli_clearance(dm, capsys):
    from dpra_pin.cli import main

    home = home_configuration(dm).q
    a = dm.actuators(home)
    assert main(["clearance", *(repr(float(x)) for x in a), "--json"]) == 0
    out = __import__("json").loads(capsys.readouterr().out)
    ref = clearance(dm, home)
    assert out["min_distance_m"] == pytest.approx(ref.min_distance, abs=1e-9)
    assert tuple(out["closest_pair"]) in ref.distances
    assert out["colliding_pairs"] == [] and out["within_limits"] is True
    assert set(out["limit_margins"]) >= {"theta1", "leg1_u1", "leg5_spherical"}
    assert all(m > 0 for m in out["limit_margins"].values())
    argv = ["clearance", "0.754", "0.754", "1.1236", "0.7", "0.7", "0", "--json"]
    assert main(argv) == 0
    out = __import__("json").loads(capsys.readouterr().out)
    assert out["within_limits"] is False and out["colliding_pairs"]
    assert out["limit_margins"]["theta2"] < 0
    assert main(["clearance", "0.941", "0.941", "0.941", "0.7", "0.7"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
