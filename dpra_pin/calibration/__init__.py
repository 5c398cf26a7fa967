"""Kinematic calibration of the DPRA (docs/calibration.md): the 35 deviations of the
anchors and leg offsets (:data:`~dpra_pin.params.DEVIATION_NAMES`) identified from
measured tool poses, and the planning of the configurations to measure.

* :mod:`.measurements`: the measurement CSV, read and checked;
* :mod:`.model`: predicted poses and their exact derivatives with respect to the
  deviations;
* :mod:`.identify`: identifiability (rank, null space) and the least-squares fit;
* :mod:`.plan`: the A-optimal choice of configurations.

Needs scipy (``least_squares``), a dependency of dpra_pin.
"""

from __future__ import annotations

from .identify import (
    DEFAULT_SIGMA_ORIENTATION,
    DEFAULT_SIGMA_POSITION,
    CalibrationResult,
    Identifiability,
    calibrate,
    identifiability,
)
from .measurements import Measurements, read_measurements, write_actuators
from .model import Prediction, deviation_jacobian, predict
from .plan import MeasurementPlan, plan_measurements

__all__ = [
    "DEFAULT_SIGMA_ORIENTATION",
    "DEFAULT_SIGMA_POSITION",
    "CalibrationResult",
    "Identifiability",
    "MeasurementPlan",
    "Measurements",
    "Prediction",
    "calibrate",
    "deviation_jacobian",
    "identifiability",
    "plan_measurements",
    "predict",
    "read_measurements",
    "write_actuators",
]
