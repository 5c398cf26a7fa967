"""The paper's direct kinematics next to Pinocchio's closed-loop solve.

Usage: python examples/direct_kinematics.py
"""

import numpy as np
import pinocchio as pin

import dpra_pin

dm = dpra_pin.load()
a = np.array([0.95, 0.90, 1.00, 0.70, 0.74, 0.3])  # L1..L5 (m), theta6 (rad)

dk = dpra_pin.direct_kinematics(dm.params, a)  # constant-Jacobian Newton (Eq. 18)
sol = dpra_pin.solve_closed_loop(dm, a)  # Newton on the 15 passive joints
data = dm.model.createData()
pin.framesForwardKinematics(dm.model, data, sol.q)
tool = data.oMf[dm.tool_frame]

print(f"paper:     {dk.pose.translation} m, {sum(dk.iterations)} iterations, {dk.method}")
print(f"pinocchio: {tool.translation} m, {sol.iterations} iterations")
print(f"difference: {np.linalg.norm(dk.pose.translation - tool.translation):.2e} m")
back = dpra_pin.inverse_kinematics(dm.params, dk.pose).actuators
print(f"inverse kinematics gives back a to {np.abs(back - a).max():.2e}")
