"""The conditioning stage of a design sweep: cond(J) at many points
(:func:`dpra_pin.jacobians.velocity.compute_velocity_conditions`)."""

import numpy as np

from dpra_pin.jacobians import condition_numbers
from dpra_pin.jacobians.velocity import compute_velocity_conditions
from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.kinematics.geometry import constants
from dpra_pin.workspace.sampling import sample_central_joints


def test_conditions_against_the_pinocchio_jacobians(dm, params):
    theta = sample_central_joints(params, 6, np.random.default_rng(11))
    legs = leg_joints_batch(params, theta)
    got = compute_velocity_conditions(constants(params), theta)
    want = [
        condition_numbers(dm, t, lg, threshold=np.inf).J for t, lg in zip(theta, legs, strict=True)
    ]
    assert got.shape == (6,)
    np.testing.assert_allclose(got, want, rtol=1e-9)
