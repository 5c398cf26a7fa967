"""The closed-loop DPRA in MuJoCo: write the MJCF, start from the home keyframe, command
new actuator positions, and compare where MuJoCo settles with the paper's direct
kinematics and the statics.

Usage: python examples/mujoco_model.py [OUTPUT_DIR]   (needs the mujoco extra; writes
OUTPUT_DIR/dpra.xml, default out/dpra.xml)
"""

import sys
from pathlib import Path

import mujoco
import numpy as np

import dpra_pin
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.mjcf import mujoco_indices, settle, write_mjcf

dm = dpra_pin.load()
path = write_mjcf((Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")) / "dpra.xml")
print(f"wrote {path}")
model = mujoco.MjModel.from_xml_path(str(path))
data = mujoco.MjData(model)
mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)

# a small move from home: Platform-1 up 2 cm and sideways, the tool rolled
target = data.ctrl.copy() + np.array([0.03, 0.01, 0.02, 0.01, -0.01, 0.3])
data.ctrl[:] = target
t = settle(model, data, max_time=5.0)

names = [dm.model.names[j] for j in range(1, dm.model.njoints)]
iq, _ = mujoco_indices(model, names)
a = data.qpos[iq[dm.actuated_idx]]
dk = dpra_pin.direct_kinematics(dm.params, a)
tool = data.site("tool")
gaps = [
    np.linalg.norm(data.site(c.frame1).xpos - data.site(c.frame2).xpos)
    for c in dm.closures.closures
]
q = dm.configuration(
    dk.central_joints, dpra_pin.kinematics.leg_joints(dm.params, dk.central_joints)
)
held = static_forces(dm, q).tau_a
print(f"settled in {t:.2f} s; largest loop gap {max(gaps):.2e} m")
print(f"servo error (ctrl - position): {np.abs(target - a).max() * 1e3:.3f} mm or mrad")
print(f"tool: MuJoCo {tool.xpos.round(6)} m, paper DK {dk.pose.translation.round(6)} m")
print(f"       difference {np.linalg.norm(tool.xpos - dk.pose.translation):.2e} m")
print(f"held forces: MuJoCo {data.actuator_force.round(2)}")
print(f"             statics {held.round(2)}")
