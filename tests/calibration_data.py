"""Synthetic calibration data shared by the calibration tests and their CLI tests: a robot
with random deviations (1 mm anchors, 2 mm offsets) measured with noise."""

from __future__ import annotations

import csv

import numpy as np
import pinocchio as pin
from reference import random_deviations

from dpra_pin.calibration import predict
from dpra_pin.params import Params, load_params
from dpra_pin.workspace.sampling import sample_actuators

#: Measurement noise: 10 um on each coordinate, 20 urad on each rotation axis.
NOISE_P, NOISE_R = 1e-5, 2e-5
#: The columns of a full-pose measurement file.
COLUMNS = ["L1", "L2", "L3", "L4", "L5", "theta6", "x", "y", "z", "roll", "pitch", "yaw"]


def synthetic_truth() -> Params:
    """The built robot: the drawing with seeded random deviations."""
    return load_params(overrides=random_deviations(np.random.default_rng(2024), 1e-3, 2e-3))


def synthetic_data(truth: Params) -> tuple:
    """80 configurations: ``(A, exact, P, R)``, measured poses (noisy) and exact ones."""
    rng = np.random.default_rng(60)
    A = sample_actuators(truth, 80, rng)
    exact = predict(truth, A)
    P = exact.positions + rng.normal(0.0, NOISE_P, size=(80, 3))
    R = np.array([pin.exp3(rng.normal(0.0, NOISE_R, size=3)) @ M for M in exact.rotations])
    return A, exact, P, R


def write_csv(path, header, rows):
    """A CSV file of ``header`` and ``rows``; returns ``path``."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def measurement_rows(data, n: int = 60, orientation: bool = True) -> list[list[str]]:
    """The first ``n`` measurements of ``data`` as CSV rows (full pose or position only)."""
    A, _, P, R = data
    rows = []
    for k in range(n):
        row = [*A[k], *P[k]]
        if orientation:
            row += list(pin.rpy.matrixToRpy(R[k]))
        rows.append([repr(float(v)) for v in row])
    return rows
