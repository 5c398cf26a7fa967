import numpy as np
import pytest
from reference import home_theta3, leg_joint_angles

from dpra_pin.model.closed_loop import closure_distances
from dpra_pin.model.home import home_actuators, home_central_joints, home_configuration


def test_home_theta3_equals_the_bisection_of_the_reference_leg(params):
    assert home_central_joints(params)[2] == pytest.approx(home_theta3(params), abs=1e-12)


def test_home_actuators_are_the_reference_leg_lengths(params):
    theta = home_central_joints(params)
    expected = [*leg_joint_angles(params, theta)[:, 2], 0.0]
    np.testing.assert_allclose(home_actuators(params), expected, atol=1e-14)
    np.testing.assert_allclose(
        home_actuators(params)[:5], [0.941, 0.941, 0.941242, 0.714898, 0.714898], atol=5e-7
    )


def test_home_configuration_closes(dm):
    sol = home_configuration(dm)
    assert sol.residual < 1e-14
    assert closure_distances(dm, sol.q).max() < 1e-14


def test_home_follows_the_strokes(params):
    p = params.replace(L13_min=0.8, L13_max=1.2)
    theta3 = home_central_joints(p)[2]
    assert theta3 == pytest.approx(home_theta3(p, L=1.0), abs=1e-12)
