"""Kinematic calibration (docs/calibration.md) with synthetic data: a robot with random
deviations (1 mm on the anchors, 2 mm on the leg offsets), its poses from the paper's
direct kinematics with noise (10 um, 20 urad), 60 measurements; the identification
Jacobian against finite differences; identifiability by the reference chain; the plan;
the CLI end to end and every bad input."""

import math

import numpy as np
import pinocchio as pin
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
from reference import leg_vectors, readings

from dpra_pin.calibration import (
    Measurements,
    calibrate,
    deviation_jacobian,
    plan_measurements,
    predict,
    read_measurements,
)
from dpra_pin.calibration.model import pose_errors, rotation_error_jacobian
from dpra_pin.errors import ConvergenceError, MeasurementError
from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.kinematics.limits import within_limits
from dpra_pin.model.collision import BatchCollision
from dpra_pin.model.robot import load
from dpra_pin.params import DEVIATION_NAMES, load_params
from dpra_pin.workspace.sampling import sample_actuators


@pytest.fixture(scope="module")
def truth():
    return synthetic_truth()


@pytest.fixture(scope="module")
def data(truth):
    return synthetic_data(truth)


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


@pytest.mark.slow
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


@pytest.mark.slow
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


def test_read_measurements_skips_comments_and_reads_rpy(tmp_path, data, truth):
    A, _, _, R = data
    src = tmp_path / "m.csv"
    write_csv(src, COLUMNS, measurement_rows(data, 20))
    src.write_text("# a comment\n" + src.read_text())
    m = read_measurements(src, truth)
    assert m.count == 20 and m.full_pose
    np.testing.assert_allclose(m.rotations, R[:20], atol=1e-15)
    np.testing.assert_array_equal(m.actuators, A[:20])


# --- fuzzing the command line --------------------------------------------------------------
