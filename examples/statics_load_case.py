"""The paper's load case (section 5, Fig. 15): grinding force 300 N, moment 60 N m and a
50 kg payload, along the straight velocity-control path of the tool from
(-0.6, 0, 1.7) m to (0.6, 0, 1.7) m with R = I.

The paper does not give the directions of the force and moment; two cases are printed:
the worst case over all directions (each actuator its own) and a nominal grinding wrench
(workpiece pushing the tool up, +z, and the wheel's reaction moment about the tool axis).
The paper reports computed and measured motor torques below 1.6 N m.

Usage: python examples/statics_load_case.py
"""

import numpy as np

import dpra_pin
from dpra_pin.mechanics.statics import load_case_along_path
from dpra_pin.params import ACTUATOR_NAMES

dm = dpra_pin.load()
print("load case: |f| = 300 N, |m| = 60 N m, payload 50 kg, path x = -0.6 .. 0.6 m, z = 1.7 m")
for gravity in (False, True):
    r = load_case_along_path(dm, n_points=25, gravity=gravity)
    title = "with the robot's own link weights" if gravity else "wrench and payload only"
    print(f"\n{title}:")
    print(
        f"{'actuator':<9}{'worst load':>14}{'worst motor':>14}{'nominal load':>15}"
        f"{'nominal motor':>15}"
    )
    nominal = np.abs(r.nominal_forces).max(axis=0)
    for k, name in enumerate(ACTUATOR_NAMES):
        unit = "N m" if k == 5 else "N"
        print(
            f"{name:<9}{r.max_worst_forces[k]:10.1f} {unit:<3}"
            f"{r.max_worst_motor_torques[k]:10.3f} N m"
            f"{nominal[k]:11.1f} {unit:<3}{r.max_nominal_motor_torques[k]:11.3f} N m"
        )
    print(
        f"max motor torque: worst case {r.max_worst_motor_torques.max():.3f} N m, "
        f"nominal {r.max_nominal_motor_torques.max():.3f} N m (paper: < 1.6 N m)"
    )
