"""``dpra calibrate``: calibration and planning through ``main([...])``, bad input."""

import contextlib
import io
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
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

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


CELLS = ["nan", "inf", "-inf", "x", "", "1e308", "0.754", "1.128", "0.7539999", "-0"]


def _reject(name):
    raise AssertionError(f"{name} in JSON")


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
        "no assembly",
        "few",
        "empty",
        "none",
        "short row",
        "no convergence",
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


@settings(
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=40,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(draw=st.data())
def test_fuzz_calibrate(draw, data, tmp_path_factory):
    """Whatever the file and the options: exit 0 with the file written, or exit 2 with one
    line and nothing written; never a traceback, strict JSON."""
    root = tmp_path_factory.mktemp("fuzz")
    header = draw.draw(
        st.one_of(
            st.sampled_from([COLUMNS, COLUMNS, COLUMNS[:9]]),
            st.lists(st.sampled_from([*COLUMNS, "w"]), min_size=0, max_size=13),
        )
    )
    rows = [r[: len(header)] + ["0"] * (len(header) - len(r)) for r in measurement_rows(data, 14)]
    rows = rows[: draw.draw(st.integers(0, 14))]
    for _ in range(draw.draw(st.sampled_from([0, 0, 0, 1, 2]))):
        if rows and header:
            r, c = (
                draw.draw(st.integers(0, len(rows) - 1)),
                draw.draw(st.integers(0, len(header) - 1)),
            )
            rows[r][c] = draw.draw(st.sampled_from(CELLS))
    src = write_csv(root / "m.csv", header, rows) if header else root / "m.csv"
    if not header:
        src.write_text("")
    out = root / "out.yaml"
    options = draw.draw(
        st.lists(
            st.sampled_from(
                [
                    ["--json"],
                    ["--json"],
                    ["--sigma-position", "1e-4"],
                    ["--sigma-orientation", "1e-4"],
                    ["--sigma-position", "0"],
                    ["--sigma-orientation", "-1"],
                    ["--max-evaluations", "0"],
                    ["--max-evaluations", "3"],
                    ["--plan", "7", "--pool", "30"],
                    ["--plan", "3"],
                    ["--pool", "5", "--plan", "6"],
                    ["--set", "leg2_offset=0.001"],
                    ["--set", "leg2_offset=0.5"],
                ]
            ),
            max_size=3,
        )
    )
    argv = ["calibrate", str(src), "-o", str(out), *[w for o in options for w in o]]
    if any(o[0] == "--plan" for o in options) and draw.draw(st.booleans()):
        argv.remove(str(src))
    captured = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(captured[0]), contextlib.redirect_stderr(captured[1]):
        status = main(argv)
    err = captured[1].getvalue()
    assert "Traceback" not in err and status in (0, 2), (argv, err)
    if status == 2:
        assert err.count("\n") == 1 and err.startswith("dpra calibrate: error: "), (argv, err)
        assert not out.exists(), argv
    else:
        assert out.exists() and f"wrote {out}" in err, (argv, err)
        if "--json" in argv:
            json.loads(captured[0].getvalue(), parse_constant=_reject)
