"""Kinematic calibration (docs/calibration.md) with synthetic data: a robot with random
deviations (1 mm on the anchors, 2 mm on the leg offsets), its poses from the paper's
direct kinematics with noise (10 um, 20 urad), 60 measurements; the identification
Jacobian against finite differences; identifiability by the reference chain; the plan;
the CLI end to end and every bad input."""

import contextlib
import csv
import io
import json
import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reference import leg_vectors, random_deviations, readings

from dpra_pin.calibration import (
    Measurements,
    calibrate,
    deviation_jacobian,
    plan_measurements,
    predict,
    read_measurements,
)
from dpra_pin.calibration.model import pose_errors, rotation_error_jacobian
from dpra_pin.cli import main
from dpra_pin.collision import BatchCollision
from dpra_pin.errors import ConvergenceError, MeasurementError
from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.limits import within_limits
from dpra_pin.model import load
from dpra_pin.params import DEVIATION_NAMES, load_params
from dpra_pin.sampling import sample_actuators

NOISE_P, NOISE_R = 1e-5, 2e-5
COLUMNS = ["L1", "L2", "L3", "L4", "L5", "theta6", "x", "y", "z", "roll", "pitch", "yaw"]


@pytest.fixture(scope="module")
def truth():
    return load_params(overrides=random_deviations(np.random.default_rng(2024), 1e-3, 2e-3))


@pytest.fixture(scope="module")
def data(truth):
    """80 configurations: measured poses (noisy) of the first 60, exact ones of all."""
    rng = np.random.default_rng(60)
    A = sample_actuators(truth, 80, rng)
    exact = predict(truth, A)
    P = exact.positions + rng.normal(0.0, NOISE_P, size=(80, 3))
    R = np.array([pin.exp3(rng.normal(0.0, NOISE_R, size=3)) @ M for M in exact.rotations])
    return A, exact, P, R


@pytest.fixture(scope="module")
def full(truth, data):
    A, _, P, R = data
    return calibrate(load_params(), Measurements(A[:60], P[:60], R[:60]))


@pytest.fixture(scope="module")
def position_only(truth, data):
    A, _, P, _ = data
    return calibrate(load_params(), Measurements(A[:60], P[:60]))


# --- the identification Jacobian ----------------------------------------------------------


def test_identification_jacobian_matches_finite_differences(truth, data):
    A, exact, _, R = data
    A = A[:15]
    pred = predict(truth, A)
    twist = deviation_jacobian(truth, pred.central_joints)
    dlog = rotation_error_jacobian(pred, R[:15], twist)
    h = 1e-7
    for j, name in enumerate(DEVIATION_NAMES):
        value = getattr(truth, name)
        plus = predict(truth.replace(**{name: value + h}), A)
        minus = predict(truth.replace(**{name: value - h}), A)
        v = (plus.positions - minus.positions) / (2 * h)
        w = np.array(
            [pin.log3(a @ b.T) for a, b in zip(plus.rotations, minus.rotations, strict=True)]
        ) / (2 * h)
        np.testing.assert_allclose(twist[:, :3, j], v, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(twist[:, 3:, j], w, atol=1e-7, err_msg=name)
        fd = (
            pose_errors(plus, exact.positions[:15], R[:15])[1]
            - pose_errors(minus, exact.positions[:15], R[:15])[1]
        ) / (2 * h)
        np.testing.assert_allclose(dlog[:, :, j], fd, atol=1e-7, err_msg=name)


def test_leg3_platform_dy_is_invisible_at_the_drawing():
    """At the drawing leg 3's vector, seen in {1} = Rx(theta1), has no y component (its
    anchors lie on the x axes), so moving its platform anchor along y changes its length
    to second order only: the one direction no data can see there."""
    drawing = load_params()
    A = sample_actuators(drawing, 5, np.random.default_rng(3))
    theta = predict(drawing, A).central_joints
    for th in theta:
        d = leg_vectors(drawing, th)[2]
        c, s = math.cos(th[0]), math.sin(th[0])
        assert abs(c * d[1] + s * d[2]) < 1e-15  # (Rx(t1)^T d)_y
    base = predict(drawing, A).positions
    for name, order in (("leg3_platform_dy", 2), ("leg3_platform_dx", 1)):
        shift = [
            np.abs(predict(drawing.replace(**{name: h}), A).positions - base).max()
            for h in (1e-4, 2e-4)
        ]
        assert shift[1] / shift[0] == pytest.approx(2.0**order, rel=0.02), (name, shift)
    twist = deviation_jacobian(drawing, theta)
    assert np.abs(twist[:, :, DEVIATION_NAMES.index("leg3_platform_dy")]).max() < 1e-12


# --- synthetic calibrations ------------------------------------------------------------------


def _check(res, truth, data, rotations: bool):
    A, exact, _, _ = data
    assert res.identifiability.unidentifiable == ("leg3_platform_dy",)
    assert res.identifiability.rank == 34 and len(res.identified) == 34
    assert res.identifiability.combinations == ("leg3_platform_dy",)
    z = [(v - getattr(truth, n)) / res.standard_deviations[n] for n, v in res.identified.items()]
    assert np.abs(z).max() < 4.0  # within a few standard deviations of the truth
    assert 0.5 < np.sqrt(np.mean(np.square(z))) < 1.6  # and the sigmas are honest
    assert res.rms_before > 5e-3 and res.rms_after < 3 * math.sqrt(3) * NOISE_P
    # held-out poses predicted within 3x the noise
    held = predict(res.params, A[60:])
    assert np.abs(held.positions - exact.positions[60:]).max() < 3 * NOISE_P
    if rotations:
        dr = [pin.log3(a @ b.T) for a, b in zip(held.rotations, exact.rotations[60:], strict=True)]
        assert np.abs(dr).max() < 3 * NOISE_R
    for name in DEVIATION_NAMES:  # unidentified ones keep their starting value
        expected = res.identified.get(name, 0.0)
        assert getattr(res.params, name) == expected


def test_full_pose_calibration(full, truth, data):
    _check(full, truth, data, rotations=True)
    assert full.rotation_rms_after < 3 * math.sqrt(3) * NOISE_R < full.rotation_rms_before
    print(
        f"full pose: rms {full.rms_before:.3g} -> {full.rms_after:.3g} m, max "
        f"{full.max_before:.3g} -> {full.max_after:.3g} m, cond "
        f"{full.identifiability.condition_number:.3g}, {full.seconds:.2f} s"
    )


def test_position_only_calibration(position_only, full, truth, data):
    _check(position_only, truth, data, rotations=False)
    assert position_only.rotation_rms_after is None
    # positions alone see the same directions, less well
    assert position_only.identifiability.condition_number > full.identifiability.condition_number
    print(
        f"position only: rms {position_only.rms_before:.3g} -> {position_only.rms_after:.3g} "
        f"m, cond {position_only.identifiability.condition_number:.3g}"
    )


def test_starting_values_are_the_first_guess(truth, data, full):
    A, _, P, R = data
    res = calibrate(full.params, Measurements(A[:60], P[:60], R[:60]))
    assert res.rms_before == pytest.approx(full.rms_after, rel=1e-6)
    assert res.identifiability.unidentifiable == ("leg3_platform_dy",)
    for name, value in res.identified.items():
        assert abs(value - full.identified[name]) < 0.1 * full.standard_deviations[name]


def test_too_few_measurements_and_no_convergence(data):
    A, _, P, R = data
    drawing = load_params()
    with pytest.raises(MeasurementError, match="at least 6"):
        calibrate(drawing, Measurements(A[:5], P[:5], R[:5]))
    with pytest.raises(MeasurementError, match="at least 12"):
        calibrate(drawing, Measurements(A[:11], P[:11]))
    with pytest.raises(ConvergenceError, match="did not converge"):
        calibrate(drawing, Measurements(A[:60], P[:60], R[:60]), max_evaluations=2)


# --- measurement planning -------------------------------------------------------------------


def test_plan_is_feasible_and_better_conditioned_than_random():
    drawing = load_params()
    plan = plan_measurements(drawing, 30, np.random.default_rng(4), pool=400)
    assert plan.actuators.shape == (30, 6) and plan.identifiable == 34
    assert plan.condition_number < np.median(plan.random_condition_numbers)
    legs = leg_joints_batch(drawing, plan.central_joints)
    assert within_limits(drawing, plan.central_joints, legs).all()
    np.testing.assert_allclose(
        plan.actuators[:, :5], [readings(drawing, th) for th in plan.central_joints], atol=1e-13
    )
    dm = load(drawing)
    assert BatchCollision(dm).collision_free(dm.configuration(plan.central_joints, legs)).all()
    position = plan_measurements(drawing, 30, np.random.default_rng(4), pool=400, full_pose=False)
    assert position.condition_number > plan.condition_number


# --- the CLI -----------------------------------------------------------------------------


def _write(path, header, rows):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def _rows(data, n=60, orientation=True):
    A, _, P, R = data
    rows = []
    for k in range(n):
        row = [*A[k], *P[k]]
        if orientation:
            row += list(pin.rpy.matrixToRpy(R[k]))
        rows.append([repr(float(v)) for v in row])
    return rows


def test_cli_calibrates_and_dk_reproduces_the_measured_poses(tmp_path, data, capsys):
    A, _, P, R = data
    src = _write(tmp_path / "m.csv", COLUMNS, _rows(data))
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
    src = _write(tmp_path / "p.csv", COLUMNS[:9], _rows(data, orientation=False))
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


BAD = {
    "missing column": (COLUMNS[:8], "missing column(s) z"),
    "unknown column": ([*COLUMNS, "w"], "unknown column(s) 'w'"),
    "repeated column": ([*COLUMNS[:9], "x"], "column 'x' appears twice"),
    "half an orientation": ([*COLUMNS[:9], "roll"], "roll, pitch and yaw come together"),
}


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
    rows = _rows(data)
    extra: list[str] = []
    words = ""
    if case in BAD:
        header, words = BAD[case]
        _write(src, header, [r[: len(header)] + ["0"] * (len(header) - 12) for r in rows])
    elif case == "nan":
        rows[3][7] = "nan"
        _write(src, COLUMNS, rows)
        words = "row 4, column y: not finite"
    elif case == "text":
        rows[0][0] = "abc"
        _write(src, COLUMNS, rows)
        words = "row 1, column L1: not a number"
    elif case == "out of stroke":
        rows[9][2] = "1.5"
        _write(src, COLUMNS, rows)
        words = "row 10, L3 = 1.5 is 0.372 above its stroke [0.754, 1.128]"
    elif case == "no assembly":
        rows[4][:6] = ["0.754", "0.754", "1.128", "0.7", "0.7", "0.0"]
        _write(src, COLUMNS, rows)
        words = "row 5: these parameters have no assembly for the readings"
    elif case == "few":
        _write(src, COLUMNS, rows[:5])
        words = "5 measurements give 30 equations for the 35 unknown deviations"
    elif case == "empty":
        src.write_text("")
        words = "is empty"
    elif case == "none":
        src = tmp_path / "absent.csv"
        words = "cannot read"
    elif case == "short row":
        rows[2] = rows[2][:-1]
        _write(src, COLUMNS, rows)
        words = "row 3 has 11 values"
    elif case == "no convergence":
        _write(src, COLUMNS, rows)
        extra = ["--max-evaluations", "2"]
        words = "did not converge"
    elif case == "both":
        _write(src, COLUMNS, rows)
        extra = ["--plan", "10"]
        words = "either MEASUREMENTS.csv or --plan N"
    elif case == "neither":
        src = None
        words = "either MEASUREMENTS.csv or --plan N"
    elif case == "position-only":
        _write(src, COLUMNS, rows)
        extra = ["--position-only"]
        words = "--position-only"
    argv = ["calibrate", *([str(src)] if src else []), "-o", str(out), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("dpra calibrate: error: ") and words in err
    assert not out.exists()


def test_read_measurements_skips_comments_and_reads_rpy(tmp_path, data, truth):
    A, _, _, R = data
    src = tmp_path / "m.csv"
    _write(src, COLUMNS, _rows(data, 20))
    src.write_text("# a comment\n" + src.read_text())
    m = read_measurements(src, truth)
    assert m.count == 20 and m.full_pose
    np.testing.assert_allclose(m.rotations, R[:20], atol=1e-15)
    np.testing.assert_array_equal(m.actuators, A[:20])


# --- fuzzing the command line --------------------------------------------------------------

CELLS = ["nan", "inf", "-inf", "x", "", "1e308", "0.754", "1.128", "0.7539999", "-0"]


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
    rows = [r[: len(header)] + ["0"] * (len(header) - len(r)) for r in _rows(data, 14)]
    rows = rows[: draw.draw(st.integers(0, 14))]
    for _ in range(draw.draw(st.sampled_from([0, 0, 0, 1, 2]))):
        if rows and header:
            r, c = (
                draw.draw(st.integers(0, len(rows) - 1)),
                draw.draw(st.integers(0, len(header) - 1)),
            )
            rows[r][c] = draw.draw(st.sampled_from(CELLS))
    src = _write(root / "m.csv", header, rows) if header else root / "m.csv"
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


def _reject(name):
    raise AssertionError(f"{name} in JSON")
