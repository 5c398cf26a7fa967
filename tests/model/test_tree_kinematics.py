"""The batch forward kinematics' plan: the joints that share a rotation (a prismatic
joint turns as its parent) have the same world rotation in Pinocchio, and the frames of
random configurations are Pinocchio's (revolute and prismatic joints, every axis)."""

import numpy as np
import pinocchio as pin

from dpra_pin.model.tree_kinematics import TreeKinematics


def test_rotation_sources_share_pinocchio_rotations(dm, rng):
    kin = TreeKinematics(dm.model)
    source = kin.rotation_sources()
    m = dm.model
    assert len(source) == m.njoints and len(set(source)) < m.njoints
    data = m.createData()
    for _ in range(5):
        q = rng.uniform(-0.5, 0.5, m.nq)
        pin.forwardKinematics(m, data, q)
        for j, s in enumerate(source):
            np.testing.assert_array_equal(data.oMi[j].rotation, data.oMi[s].rotation)


def test_frames_match_pinocchio_at_random_configurations(dm, rng):
    kin = TreeKinematics(dm.model)
    m = dm.model
    q = rng.uniform(-1.0, 1.0, (30, m.nq))
    Rs, ps = kin.frames(q)
    data = m.createData()
    for n in range(q.shape[0]):
        pin.forwardKinematics(m, data, q[n])
        for j in range(m.njoints):
            np.testing.assert_allclose(Rs[j][n], data.oMi[j].rotation, atol=1e-13)
            np.testing.assert_allclose(ps[j][n], data.oMi[j].translation, atol=1e-13)
