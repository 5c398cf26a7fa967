"""The command line of the tests of ``test_simulation.py``: ``main([...])`` and its output."""

import json

import pytest

from dpra_pin.cli import main


@pytest.mark.slow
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
        # a vector's unit follows its bracket: "(-0.6 0 1.7) m" is "-0.6 m 0 m 1.7 m"
        line = re.sub(
            r"\(([-\d.e ]+)\) m\b", lambda v: " ".join(f"{x} m" for x in v[1].split()), line
        )
        for m in re.finditer(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])", line):
            after = line[m.end() : m.end() + 6]
            if "cycles" in line[m.end() :][:8] or (re.match(r"^\d+$", m.group()) and "L1" in line):
                continue
            assert re.match(r"\s?(m|mm|rad|deg|ms|s|%)\b|\s?%", after), (line, m.group())


def test_cli_simulate_takes_the_path_of_torques(params, tmp_path, capsys):
    """--start/--end/--speed/--accel-time/--profile: the same run as the library's with
    that LinePath, and the CSV's O6 follows the s-curve's timing."""
    import csv

    import numpy as np

    from dpra_pin.control.velocity_control import LinePath, simulate

    line = LinePath(
        start=(-0.3, 0.05, 1.8),
        end=(0.3, -0.05, 1.75),
        speed=0.25,
        accel_time=0.2,
        profile="s-curve",
    )
    out_csv = tmp_path / "run.csv"
    argv = ["simulate", "--period", "0.004", "--start", "-0.3", "0.05", "1.8"]
    argv += ["--end", "0.3", "-0.05", "1.75", "--speed", "0.25", "--accel-time", "0.2"]
    argv += ["--profile", "s-curve", "--json", "--csv", str(out_csv)]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    lib = simulate(params, line, period=0.004).summary()
    assert out["path"] == lib["path"] and out["path"]["profile"] == "s-curve"
    assert out["cycles"] == lib["cycles"] == int(np.ceil(line.duration / 0.004 - 1e-9))
    assert out["max_deviation_m"] == lib["max_deviation_m"]
    with open(out_csv, newline="") as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["t"]) for r in rows])
    p = np.array([[float(r[n]) for n in "xyz"] for r in rows])
    # O6 along the line as the s-curve says (ideal tracking: to the path deviation)
    np.testing.assert_allclose(p, line.position(t), atol=2 * out["max_tracking_error_m"] + 1e-12)
    assert np.linalg.norm(p[-1] - line.end) <= out["max_tracking_error_m"] + 1e-12


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--profile", "bang"], "invalid choice: 'bang'"),
        (["--start", "0", "0", "1.7", "--end", "0", "0", "1.7"], "must differ from start"),
        (["--speed", "3", "--accel-time", "1"], "too fast for the path"),
        (["--accel-time", "0"], "--accel-time"),
        (["--end", "0.6", "0", "2.6"], "leaves the workspace"),
        (["--start", "1", "2"], "expected 3 arguments"),
    ],
)
def test_cli_simulate_bad_path_is_one_line_and_writes_nothing(argv, words, tmp_path, capsys):
    out_csv, plots = tmp_path / "t.csv", tmp_path / "plots"
    assert main(["simulate", *argv, "--csv", str(out_csv), "--plots", str(plots)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert not out_csv.exists() and not plots.exists()
