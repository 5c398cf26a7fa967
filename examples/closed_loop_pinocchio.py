"""Close the five loops with Pinocchio for given actuator lengths and print the tool pose.

Usage: python examples/closed_loop_pinocchio.py
"""

import pinocchio as pin

import dpra_pin
from dpra_pin.model.closed_loop import closure_distances, solve_closed_loop

dm = dpra_pin.load()
a = [0.95, 0.90, 1.00, 0.70, 0.74, 0.3]  # L1..L5 (m), theta6 (rad)
sol = solve_closed_loop(dm, a)
data = dm.model.createData()
pin.framesForwardKinematics(dm.model, data, sol.q)
tool = data.oMf[dm.tool_frame]
print(f"closed in {sol.iterations} Newton iterations, residual {sol.residual:.2e} m")
print("tip-anchor distances (m):", closure_distances(dm, sol.q))
print("tool position (m):", tool.translation)
print("tool rpy (rad):", pin.rpy.matrixToRpy(tool.rotation))
