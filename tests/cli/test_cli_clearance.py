"""The command line of the tests of ``test_collision.py``: ``main([...])`` and its output."""

import pytest

from dpra_pin.model.collision import (
    TIE_TOLERANCE,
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


def test_cli_clearance_reports_every_tied_pair(dm, capsys):
    """At home legs 4 and 5 are mirror images, and Base-2 sits as far from leg 3's rod as
    Platform-1 from theirs: the three pairs tie at the minimum (recomputed here from coal's
    distances of every pair), all reported, sorted, in the JSON and the text."""
    from dpra_pin.cli import main

    home = home_configuration(dm).q
    ref = clearance(dm, home)
    low = min(ref.distances.values())
    tied = sorted(p for p, d in ref.distances.items() if abs(d - low) <= TIE_TOLERANCE)
    assert len(tied) >= 2  # the symmetric pair at least
    argv = ["clearance", *(repr(float(x)) for x in dm.actuators(home))]
    assert main([*argv, "--json"]) == 0
    out = __import__("json").loads(capsys.readouterr().out)
    assert [tuple(p) for p in out["closest_pairs"]] == tied
    assert tuple(out["closest_pair"]) == tied[0]
    assert out["tie_tolerance_m"] == TIE_TOLERANCE
    assert main(argv) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert ", ".join(" - ".join(p) for p in tied) in first and "mm" in first
