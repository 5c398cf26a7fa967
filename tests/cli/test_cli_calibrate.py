"""``dpra calibrate``: calibration and planning through ``main([...])``, bad input."""

import json

import numpy as np
import pytest
from calibration_data import (
    COLUMNS,
    NOISE_P,
    NOISE_R,
    measurement_rows,
    synthetic_data,
    synthetic_truth,
    write_csv,
)

from dpra_pin.cli.main import main
from dpra_pin.params import load_params


@pytest.fixture(scope="module")
def truth():
    return synthetic_truth()


@pytest.fixture(scope="module")
def data(truth):
    return synthetic_data(truth)


BAD = {
    "missing column": (COLUMNS[:8], "missing column(s) z"),
    "unknown column": ([*COLUMNS, "w"], "unknown column(s) 'w'"),
    "repeated column": ([*COLUMNS[:9], "x"], "column 'x' appears twice"),
    "half an orientation": ([*COLUMNS[:9], "roll"], "roll, pitch and yaw come together"),
}


@pytest.mark.slow
def test_cli_calibrates_and_dk_reproduces_the_measured_poses(tmp_path, data, capsys):
    A, _, P, R = data
    src = write_csv(tmp_path / "m.csv", COLUMNS, measurement_rows(data))
    out = tmp_path / "cal" / "calibrated.yaml"
    assert main(["calibrate", str(src), "-o", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    assert captured.err.strip() == f"wrote {out}"
    d = json.loads(captured.out)
    required = {"identified", "unidentifiable", "rms_before_m", "rms_after_m", "max_after_m"}
    assert required | {"condition_number", "measurements"} <= set(d)
    assert d["measurements"] == 60 and d["unidentifiable"] == ["leg3_platform_dy"]
    assert len(d["identified"]) == 34 and d["rms_after_m"] < 3e-5 < d["rms_before_m"]
    assert load_params(out).leg1_offset == d["identified"]["leg1_offset"]
    for k in (0, 17, 42):
        assert main(["dk", *(repr(float(v)) for v in A[k]), "--params", str(out), "--json"]) == 0
        pose = json.loads(capsys.readouterr().out)
        np.testing.assert_allclose(pose["position"], P[k], atol=5 * NOISE_P)
        np.testing.assert_allclose(pose["rotation"], R[k], atol=5 * NOISE_R)
    # the table: the same figures, with units
    assert main(["calibrate", str(src), "-o", str(out)]) == 0
    table = capsys.readouterr().out
    assert "leg3_platform_dy" in table and "mm" in table and "condition number" in table
    assert f"{d['rms_before_m'] * 1e3:.4g} mm" in table


@pytest.mark.slow
def test_cli_position_only_and_plan(tmp_path, data, capsys):
    src = write_csv(tmp_path / "p.csv", COLUMNS[:9], measurement_rows(data, orientation=False))
    out = tmp_path / "p.yaml"
    assert main(["calibrate", str(src), "-o", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["unidentifiable"] == ["leg3_platform_dy"] and d["rotation_rms_after_rad"] is None
    plan = tmp_path / "plan" / "poses.csv"
    args = ["calibrate", "--plan", "12", "--pool", "100", "--position-only", "-o", str(plan)]
    assert main([*args, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["configurations"] == 12 and not d["full_pose"]
    lines = [ln for ln in plan.read_text().splitlines() if not ln.startswith("#")]
    assert lines[0] == "L1,L2,L3,L4,L5,theta6" and len(lines) == 13
    assert main(["calibrate", "--plan", "8", "--pool", "50", "-o", str(plan)]) == 0
    assert "condition number" in capsys.readouterr().out


@pytest.mark.parametrize(
    "case",
    [
        *BAD,
        "nan",
        "text",
        "out of stroke",
        pytest.param("no assembly", marks=pytest.mark.slow),
        "few",
        "empty",
        "none",
        "short row",
        pytest.param("no convergence", marks=pytest.mark.slow),
        "both",
        "neither",
        "position-only",
    ],
)
def test_cli_bad_input_is_one_line_and_writes_nothing(case, tmp_path, data, capsys, truth):
    out = tmp_path / "out.yaml"
    src = tmp_path / "m.csv"
    rows = measurement_rows(data)
    extra: list[str] = []
    words = ""
    if case in BAD:
        header, words = BAD[case]
        write_csv(src, header, [r[: len(header)] + ["0"] * (len(header) - 12) for r in rows])
    elif case == "nan":
        rows[3][7] = "nan"
        write_csv(src, COLUMNS, rows)
        words = "row 4, column y: not finite"
    elif case == "text":
        rows[0][0] = "abc"
        write_csv(src, COLUMNS, rows)
        words = "row 1, column L1: not a number"
    elif case == "out of stroke":
        rows[9][2] = "1.5"
        write_csv(src, COLUMNS, rows)
        words = "row 10, L3 = 1.5 is 0.372 above its stroke [0.754, 1.128]"
    elif case == "no assembly":
        rows[4][:6] = ["0.754", "0.754", "1.128", "0.7", "0.7", "0.0"]
        write_csv(src, COLUMNS, rows)
        words = "row 5: these parameters have no assembly for the readings"
    elif case == "few":
        write_csv(src, COLUMNS, rows[:5])
        words = "5 measurements give 30 equations for the 35 unknown deviations"
    elif case == "empty":
        src.write_text("")
        words = "is empty"
    elif case == "none":
        src = tmp_path / "absent.csv"
        words = "cannot read"
    elif case == "short row":
        rows[2] = rows[2][:-1]
        write_csv(src, COLUMNS, rows)
        words = "row 3 has 11 values"
    elif case == "no convergence":
        write_csv(src, COLUMNS, rows)
        extra = ["--max-evaluations", "2"]
        words = "did not converge"
    elif case == "both":
        write_csv(src, COLUMNS, rows)
        extra = ["--plan", "10"]
        words = "either MEASUREMENTS.csv or --plan N"
    elif case == "neither":
        src = None
        words = "either MEASUREMENTS.csv or --plan N"
    elif case == "position-only":
        write_csv(src, COLUMNS, rows)
        extra = ["--position-only"]
        words = "--position-only"
    argv = ["calibrate", *([str(src)] if src else []), "-o", str(out), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("dpra calibrate: error: ") and words in err
    assert not out.exists()
