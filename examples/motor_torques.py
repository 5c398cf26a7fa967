"""Static and dynamic motor torques along the velocity-control path (the paper's Fig. 15).

The tool goes from (-0.6, 0, 1.7) m to (0.6, 0, 1.7) m at 0.2 m/s with 0.1 s ramps,
grinding with 300 N and 60 N m and carrying 50 kg. The static torques hold the loads;
the dynamic ones also accelerate the robot, the payload and the motors' rotors (the
inverse dynamics of the closed loop, Pinocchio's rnea with the closures' drift terms).

Usage: python examples/motor_torques.py [OUTPUT_DIR]   (the plot goes there, default out/)
"""

import sys
from pathlib import Path

import dpra_pin
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.mechanics.torque_plots import plot_torques
from dpra_pin.mechanics.torques import torques_along_path
from dpra_pin.paper import MAX_MOTOR_TORQUE
from dpra_pin.params import ACTUATOR_NAMES

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")
dm = dpra_pin.load()
for speed in (0.2, 0.5):
    profile = torques_along_path(dm, LinePath(speed=speed), points=200)
    static = abs(profile.static_motor_torques).max(axis=0)
    dynamic = abs(profile.dynamic_motor_torques).max(axis=0)
    print(f"\n{speed} m/s: max |motor torque| (N m), static / dynamic")
    for name, s, d in zip(ACTUATOR_NAMES, static, dynamic, strict=True):
        print(f"  {name:<7} {s:7.3f} {d:7.3f}")
    print(f"  paper: leg motors < {MAX_MOTOR_TORQUE} N m")
for path in plot_torques(profile, out):
    print(f"wrote {path}")
