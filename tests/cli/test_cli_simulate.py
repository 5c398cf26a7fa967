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


def test_cli_simulate_prints_each_figure_with_its_unit(params, capsys):
    import re

    from dpra_pin.control.velocity_control import simulate

    assert main(["simulate", "--period", "0.005"]) == 0
    text = capsys.readouterr().out
    s = simulate(params, period=0.005).summary()
    name, margin = s["min_limit_margin_joint"], s["min_limit_margin"]
    unit = "m" if name == "theta3" or name.endswith("_prismatic") else "rad"
    assert f"smallest margin {margin:.4g} {unit} (" in text
    # every number on a line is followed by a unit, a % or is a count of cycles/names
    for line in text.splitlines():
        for m in re.finditer(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])", line):
            after = line[m.end() : m.end() + 6]
            if "cycles" in line[m.end() :][:8] or (re.match(r"^\d+$", m.group()) and "L1" in line):
                continue
            assert re.match(r"\s?(m|mm|rad|deg|ms|s|%)\b|\s?%", after), (line, m.group())
