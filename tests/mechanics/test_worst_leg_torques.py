"""The loads stage of a design sweep: the worst leg motor torque at many points
(:func:`dpra_pin.mechanics.statics.compute_worst_leg_motor_torques`)."""

import numpy as np

from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.mechanics.drives import motor_torques
from dpra_pin.mechanics.statics import compute_worst_leg_motor_torques, static_forces
from dpra_pin.workspace.sampling import sample_central_joints


def test_worst_torques_against_the_statics_in_the_worst_directions(dm, params):
    """Each leg's worst force and moment, applied through the public statics: the largest
    motor torque over the legs is the stage's value."""
    theta = sample_central_joints(params, 4, np.random.default_rng(5))
    qs = dm.assemble(theta, leg_joints_batch(params, theta))
    data, cdatas = dm.create_data()
    got = compute_worst_leg_motor_torques(dm, data, cdatas, qs, 200.0, 40.0, 20.0)
    for q, value in zip(qs, got, strict=True):
        s0 = static_forces(dm, q, payload=20.0)
        per_leg = []
        for i in range(5):
            col, sgn = s0.J_closed[:, i], -np.sign(s0.tau_a[i])
            f = sgn * 200.0 * col[:3] / np.linalg.norm(col[:3])
            m = sgn * 40.0 * col[3:] / np.linalg.norm(col[3:])
            s = static_forces(dm, q, force=f, moment=m, payload=20.0)
            per_leg.append(abs(motor_torques(params, s.tau_a)[i]))
        assert value == np.float64(value) and abs(value - max(per_leg)) <= 1e-9 * max(per_leg)
