"""Pinocchio's model against the chain formulas of docs/geometry.md (tests/reference.py)."""

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from reference import central_chain

from dpra_pin.errors import InputError
from dpra_pin.model.description import write_urdf


def _random_q(dm, rng):
    q = rng.uniform(-0.8, 0.8, dm.model.nq)
    q[dm.central_idx[2]] = rng.uniform(0.6, 1.2)
    q[dm.leg_idx[:, 2]] = rng.uniform(0.6, 1.1, 5)
    q[dm.central_idx[5]] = rng.uniform(-3, 3)
    return q


def test_frame_placements_equal_the_chain_formulas(dm, params, rng):
    data = dm.model.createData()
    for _ in range(50):
        q = _random_q(dm, rng)
        pin.framesForwardKinematics(dm.model, data, q)
        ref = central_chain(params, q[dm.central_idx])
        for name in ("platform_1", "base_2", "platform_2", "tool"):
            R, O = ref[name]
            M = data.oMf[dm.frame_id(name)]
            np.testing.assert_allclose(M.translation, O, atol=1e-12, err_msg=name)
            np.testing.assert_allclose(M.rotation, R, atol=1e-12, err_msg=name)


def test_yourdfpy_forward_kinematics_agrees(dm, params, rng, tmp_path):
    robot = yourdfpy.URDF.load(str(write_urdf(tmp_path / "d.urdf")))
    names = robot.actuated_joint_names
    for _ in range(10):
        q = _random_q(dm, rng)
        cfg = {n: q[int(dm.model.idx_qs[dm.model.getJointId(n)])] for n in names}
        robot.update_cfg(cfg)
        ref = central_chain(params, q[dm.central_idx])
        for name in ("platform_1", "platform_2", "tool"):
            T = robot.get_transform(name, "base_1")
            R, O = ref[name]
            np.testing.assert_allclose(T[:3, 3], O, atol=1e-12)
            np.testing.assert_allclose(T[:3, :3], R, atol=1e-12)


def test_indices(dm):
    names = [dm.model.names[int(np.flatnonzero(dm.model.idx_qs == i)[0])] for i in dm.actuated_idx]
    assert names == [f"leg{i}_prismatic" for i in range(1, 6)] + ["theta6"]
    assert sorted([*dm.actuated_idx, *dm.passive_idx]) == list(range(21))
    assert len(dm.constraint_models) == 5
    assert all(cm.residualSize() == 3 for cm in dm.constraint_models)


def test_inertias_from_parameters(dm, params):
    m = dm.model
    total = sum(m.inertias[j].mass for j in range(1, m.njoints))
    expected = (
        2 * params.mass_central_u
        + params.mass_central_u  # central guide
        + params.mass_platform_1
        + params.mass_base_2
        + params.mass_platform_2
        + params.mass_tool
        + 5 * (params.mass_leg_cross + params.mass_leg_cylinder + params.mass_leg_rod)
    )
    assert total == pytest.approx(expected)


def test_joint_values_pose_the_urdf_in_yourdfpy(dm, tmp_path):
    from dpra_pin import direct_kinematics

    robot = yourdfpy.URDF.load(str(write_urdf(tmp_path / "dpra.urdf")))
    assert set(dm.joint_names) == set(robot.actuated_joint_names)
    dk = direct_kinematics(dm.params, [1.02, 0.88, 0.97, 0.76, 0.67, 0.7])
    q = dm.configuration(dk.central_joints, dk.leg_joints)
    joints = dm.joint_values(q)
    np.testing.assert_array_equal(dm.q_from_joint_values(joints), q)
    robot.update_cfg(joints)
    np.testing.assert_allclose(robot.get_transform("tool")[:3, 3], dk.pose.translation, atol=1e-12)
    for i in range(1, 6):  # the legs reach their anchors: the loops close in yourdfpy too
        anchor = f"platform_1_anchor_{i}" if i <= 3 else f"base_2_anchor_{i}"
        gap = robot.get_transform(f"leg{i}_tip")[:3, 3] - robot.get_transform(anchor)[:3, 3]
        assert np.linalg.norm(gap) < 1e-12


def test_joint_values_reject_bad_input(dm):
    q = np.zeros(dm.model.nq)
    values = dm.joint_values(q)
    with pytest.raises(InputError, match="missing joints: theta1"):
        dm.q_from_joint_values({k: v for k, v in values.items() if k != "theta1"})
    with pytest.raises(InputError, match="unknown joints"):
        dm.q_from_joint_values({**values, "elbow": 0.0})
    with pytest.raises(InputError, match="finite"):
        dm.joint_values([float("nan")] * 21)
