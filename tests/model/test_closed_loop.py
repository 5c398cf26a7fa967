import numpy as np
import pinocchio as pin
import pytest
from reference import central_chain, home_theta3, leg_joint_angles, random_feasible_theta

from dpra_pin.errors import ConvergenceError, InputError, OutOfStrokeError
from dpra_pin.model.closed_loop import (
    closure_distances,
    closure_residual,
    constraint_jacobian,
    solve_closed_loop,
)
from dpra_pin.validation import check_actuators


def _q_from_theta(dm, params, th):
    return dm.configuration(th, leg_joint_angles(params, th))


def test_home_configuration_closes_and_matches_geometry_md(dm, params):
    th = np.array([0, 0, home_theta3(params), 0, 0, 0.0])
    q = _q_from_theta(dm, params, th)
    assert closure_distances(dm, q).max() < 1e-12
    a = dm.actuators(q)
    assert th[2] == pytest.approx(0.925763, abs=5e-7)
    np.testing.assert_allclose(a[:5], [0.941, 0.941, 0.941242, 0.714898, 0.714898], atol=5e-7)
    # docs/geometry.md: O6_z = 1775.763 mm for h2 = 0; Base-2 lifts the tool by h2
    tool_z = central_chain(params, th)["tool"][1][2]
    assert tool_z == pytest.approx(1.775763 + params.h2, abs=5e-7)
    sol = solve_closed_loop(dm, a)
    assert sol.residual <= 1e-12
    np.testing.assert_allclose(sol.q, q, atol=1e-10)


def test_solve_recovers_known_configurations(dm, params, rng):
    data, cdatas = dm.create_data()
    thetas = random_feasible_theta(params, rng, 200)
    for th in thetas:
        q_true = _q_from_theta(dm, params, th)
        sol = solve_closed_loop(dm, dm.actuators(q_true), data=data, cdatas=cdatas)
        assert sol.residual <= 1e-12
        assert closure_distances(dm, sol.q).max() <= 1e-12
        np.testing.assert_allclose(sol.q, q_true, atol=1e-9)
        assert sol.iterations <= 10


def test_warm_start_takes_fewer_iterations(dm, params, rng):
    th = random_feasible_theta(params, rng, 1)[0]
    q_true = _q_from_theta(dm, params, th)
    cold = solve_closed_loop(dm, dm.actuators(q_true))
    q0 = q_true + 1e-4 * rng.standard_normal(21)
    warm = solve_closed_loop(dm, dm.actuators(q_true), q0)
    assert warm.iterations < cold.iterations
    np.testing.assert_allclose(warm.q, q_true, atol=1e-10)


def test_constraint_jacobian_matches_finite_differences(dm, params, rng):
    data, cdatas = dm.create_data()
    q = _q_from_theta(dm, params, random_feasible_theta(params, rng, 1)[0])
    q += 0.05 * rng.standard_normal(21)  # off the closed loop: residual non-zero
    r, K = constraint_jacobian(dm, data, cdatas, q)
    np.testing.assert_allclose(r, closure_residual(dm, data, cdatas, q))
    h = 1e-6
    fd = np.empty_like(K)
    for k in range(21):
        e = np.zeros(21)
        e[k] = h
        fd[:, k] = (
            closure_residual(dm, data, cdatas, q + e) - closure_residual(dm, data, cdatas, q - e)
        ) / (2 * h)
    np.testing.assert_allclose(K, fd, atol=1e-8)


def test_residual_is_the_tip_anchor_gap(dm, params, rng):
    data, cdatas = dm.create_data()
    q = _q_from_theta(dm, params, random_feasible_theta(params, rng, 1)[0])
    q[dm.leg_idx[0, 2]] += 0.01  # lengthen leg 1 by 1 cm, the rest unchanged
    r = closure_residual(dm, data, cdatas, q)
    assert np.linalg.norm(r[:3]) == pytest.approx(0.01, rel=1e-9)
    assert np.abs(r[3:]).max() < 1e-12
    pin.framesForwardKinematics(dm.model, data, q)
    assert closure_distances(dm, q)[0] == pytest.approx(0.01, rel=1e-9)


@pytest.mark.parametrize(
    ("a", "error", "words"),
    [
        ([0.9, 0.9, 0.9, 0.7, 0.7], InputError, "shape (5,)"),
        ([0.9, 0.9, np.nan, 0.7, 0.7, 0], InputError, "non-finite value for L3"),
        ([0.9, 0.9, 1.2, 0.7, 0.7, 0], OutOfStrokeError, "L3 = 1.2 is 0.072 above"),
        ([0.9, 0.9, 0.9, 0.6, 0.7, 0], OutOfStrokeError, "L4 = 0.6 is 0.03 below"),
        ("abc", InputError, "must be 6 numbers"),
    ],
)
def test_bad_actuators(dm, a, error, words):
    with pytest.raises(error) as info:
        solve_closed_loop(dm, a)
    assert words in str(info.value)


def test_out_of_stroke_lists_every_actuator(params):
    with pytest.raises(OutOfStrokeError) as info:
        check_actuators(params, [0.5, 0.9, 0.9, 0.9, 0.7, 4.0])
    names = [v[0] for v in info.value.violations]
    assert names == ["L1", "L4", "theta6"]


def test_no_convergence_is_reported(dm):
    with pytest.raises(ConvergenceError) as info:
        solve_closed_loop(dm, [0.9, 0.9, 0.9, 0.7, 0.7, 0], max_iter=1)
    assert info.value.iterations == 1 and info.value.residual > 1e-12
