"""Drive the open-tree URDF in another tool from the joint states of a closed configuration.

The paper's direct kinematics closes the loops for six actuator values; the model maps the
21 joint values to the URDF's joint names, which yourdfpy (or RViz, MuJoCo, a plotting
script) takes as they are. The tool pose yourdfpy computes from them is the one of the
direct kinematics.

Usage: python examples/joint_states.py
"""

import tempfile
from pathlib import Path

import numpy as np
import yourdfpy

import dpra_pin

dm = dpra_pin.load()
a = [1.02, 0.88, 0.97, 0.76, 0.67, 0.7]  # L1..L5 (m), theta6 (rad)
dk = dpra_pin.direct_kinematics(dm.params, a)
q = dm.configuration(dk.central_joints, dk.leg_joints)
joints = dm.joint_values(q)
for name, value in joints.items():
    print(f"{name:<16}{value: .9f}")

with tempfile.TemporaryDirectory() as tmp:
    robot = yourdfpy.URDF.load(str(dpra_pin.write_urdf(Path(tmp) / "dpra.urdf")))
robot.update_cfg(joints)
T = robot.get_transform("tool")
print("tool position from yourdfpy (m):", np.round(T[:3, 3], 9))
print("tool position from the DK   (m):", np.round(dk.pose.translation, 9))
print(f"difference: {np.abs(T[:3, 3] - dk.pose.translation).max():.2e} m")
