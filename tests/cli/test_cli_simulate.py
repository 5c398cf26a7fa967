"""The command line of the tests of ``test_simulation.py``: ``main([...])`` and its output."""

import json

import pytest

from dpra_pin.cli import main


def test_cli_simulate_json(tmp_path, capsys):
    csv_path = tmp_path / "t.csv"
    argv = ["simulate", "--period", "0.005", "--json", "--csv", str(csv_path)]
    argv += ["--plots", str(tmp_path / "plots")]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("max_deviation_m", "rms_deviation_m", "period_s", "jacobian", "cycles", "units"):
        assert key in out
    assert out["period_s"] == 0.005 and out["cycles"] == 1220
    assert csv_path.exists() and len(out["plots"]) == 2
    assert all(
        (tmp_path / "plots" / p.split("/")[-1]).stat().st_size > 10_000 for p in out["plots"]
    )


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["simulate", "--period", "-1"], "period"),
        (["simulate", "--period", "fast"], "invalid period"),
        (["simulate", "--jacobian", "exact"], "invalid choice"),
    ],
)
def test_cli_simulate_bad_input(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err
