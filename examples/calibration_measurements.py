"""Synthetic calibration measurements: the tool poses a built robot (the drawing plus
random deviations of about 1 mm on the anchors and 2 mm on the leg offsets) reaches at 60
planned configurations, measured with 10 um and 20 urad of noise.

Writes ``measurements.csv`` into ``out/`` (or into the folder given as the first
argument: ``python examples/calibration_measurements.py examples`` rewrites
``examples/measurements.csv``, the file of ``dpra calibrate examples/measurements.csv -o
out/calibrated.yaml``, docs/calibration.md), and prints the true deviations for comparison.

Usage: python examples/calibration_measurements.py [OUTPUT_DIR]
"""

import csv
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

from dpra_pin import direct_kinematics_batch, load_params
from dpra_pin.calibration import plan_measurements
from dpra_pin.params import DEVIATION_NAMES

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")
folder.mkdir(parents=True, exist_ok=True)
out = folder / "measurements.csv"
rng = np.random.default_rng(1998)
truth = load_params(
    overrides={
        name: float(rng.normal(0.0, 2e-3 if name.endswith("offset") else 1e-3))
        for name in DEVIATION_NAMES
    }
)
A = plan_measurements(load_params(), 60, rng).actuators  # planned on the drawing
dk = direct_kinematics_batch(truth, A)
positions = dk.positions + rng.normal(0.0, 1e-5, size=(60, 3))
rotations = [pin.exp3(rng.normal(0.0, 2e-5, size=3)) @ R for R in dk.rotations]
with out.open("w", newline="") as fh:
    writer = csv.writer(fh, lineterminator="\n")
    writer.writerow(["L1", "L2", "L3", "L4", "L5", "theta6", "x", "y", "z", "roll", "pitch", "yaw"])
    for a, p, R in zip(A, positions, rotations, strict=True):
        writer.writerow([f"{v:.9f}" for v in (*a, *p, *pin.rpy.matrixToRpy(R))])
print(f"wrote {out}: 60 measured poses of a robot with these deviations (mm):")
for name in DEVIATION_NAMES:
    print(f"  {name:20} {getattr(truth, name) * 1e3:8.4f}")
