import numpy as np
from reference import leg_joint_angles

from dpra_pin.workspace.sampling import sample_actuators, sample_central_joints


def test_samples_are_feasible_and_seeded(params):
    th = sample_central_joints(params, 300, np.random.default_rng(5))
    assert th.shape == (300, 6)
    assert np.all(np.abs(th[:, [0, 1]]) <= params.theta12_limit)
    assert np.all(np.abs(th[:, [3, 4]]) <= params.theta45_limit)
    for t in th[:50]:
        L = leg_joint_angles(params, t)[:, 2]  # independent leg inverse kinematics
        assert np.all((L >= params.stroke_low[:5]) & (L <= params.stroke_high[:5]))
    a = sample_actuators(params, 300, np.random.default_rng(5))
    np.testing.assert_allclose(a[:, 5], th[:, 5])
    np.testing.assert_allclose(a[0, :5], leg_joint_angles(params, th[0])[:, 2], atol=1e-14)
    assert not np.allclose(a, sample_actuators(params, 300, np.random.default_rng(6)))
    # they spread across the strokes
    span = (a.max(axis=0) - a.min(axis=0))[:5] / (params.stroke_high - params.stroke_low)[:5]
    assert np.all(span > 0.8)
