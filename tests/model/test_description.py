import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from dpra_pin.model.description import load_closures, urdf_string, write_urdf
from dpra_pin.params import load_params

JOINTS = [f"theta{k}" for k in range(1, 7)] + [
    f"leg{i}_{j}" for i in range(1, 6) for j in ("u1", "u2", "prismatic")
]
FRAMES = (
    ["base_1", "platform_1", "base_2", "platform_2", "tool"]
    + [f"leg{i}_tip" for i in range(1, 6)]
    + [f"platform_1_anchor_{i}" for i in (1, 2, 3)]
    + [f"base_2_anchor_{i}" for i in (4, 5)]
)


@pytest.fixture(scope="module")
def urdf_file(tmp_path_factory):
    return write_urdf(tmp_path_factory.mktemp("urdf") / "dpra.urdf")


def test_yourdfpy_parses_and_validates(urdf_file, params):
    robot = yourdfpy.URDF.load(str(urdf_file))
    assert robot.validate()
    assert robot.base_link == "base_1"
    assert sorted(robot.actuated_joint_names) == sorted(JOINTS)
    for name in FRAMES:
        assert name in robot.link_map, name
    for i in range(1, 6):
        j = robot.joint_map[f"leg{i}_prismatic"]
        lo, hi = (params.L13_min, params.L13_max) if i <= 3 else (params.L45_min, params.L45_max)
        assert (j.limit.lower, j.limit.upper) == (lo, hi)
        assert j.type == "prismatic"
    assert robot.joint_map["theta3"].type == "prismatic"
    assert robot.joint_map["theta6"].limit.lower == params.theta6_min


def test_pinocchio_parses(urdf_file):
    model = pin.buildModelFromUrdf(str(urdf_file))
    assert (model.nq, model.nv, model.njoints) == (21, 21, 22)
    assert sorted(model.names[1:]) == sorted(JOINTS)
    for name in FRAMES:
        assert model.existFrame(name), name
    assert model.frames[model.getFrameId("leg1_tip")].parentJoint == model.getJointId(
        "leg1_prismatic"
    )


def test_anchor_frames_sit_where_geometry_md_says(urdf_file, params):
    robot = yourdfpy.URDF.load(str(urdf_file))
    for i, phi in zip((1, 2, 3), (120, 240, 0), strict=True):
        xyz = robot.joint_map[f"platform_1_anchor_{i}_joint"].origin[:3, 3]
        c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))
        np.testing.assert_allclose(xyz, [0.08 * c, 0.08 * s, 0], atol=1e-15)
        xyz = robot.joint_map[f"leg{i}_u1"].origin[:3, 3]
        np.testing.assert_allclose(xyz, [0.25 * c, 0.25 * s, 0], atol=1e-15)
    for i, sign in ((4, 1), (5, -1)):
        xyz = robot.joint_map[f"base_2_anchor_{i}_joint"].origin[:3, 3]
        z1 = math.radians(20)
        np.testing.assert_allclose(xyz, [0.08 * math.cos(z1), sign * 0.08 * math.sin(z1), 0])


def test_closures_sidecar_names_existing_frames(dm):
    spec = load_closures()
    assert len(spec.closures) == 5
    for c in spec.closures:
        assert dm.model.existFrame(c.frame1) and dm.model.existFrame(c.frame2)
        assert c.type == "3D"
    assert spec.actuated_joints[-1] == "theta6"


def test_override_changes_the_urdf():
    default = urdf_string()
    changed = urdf_string(load_params(overrides={"cp": 0.03}))
    assert default != changed
    root = ET.fromstring(changed)
    u2 = next(j for j in root.iter("joint") if j.get("name") == "leg4_u2")
    assert u2.find("origin").get("xyz") == "0 0 -0.03"
