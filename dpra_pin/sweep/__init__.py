"""Design sweeps: the workspace, dexterity and loads of many DPRA designs, in parallel.

* :mod:`.designs`: the designs, a grid or a seeded random sample of ranges
  (:class:`VaryRange`, the CLI's ``--vary NAME=START:STOP:COUNT``);
* :mod:`.evaluation`: the metrics of one design (:data:`METRICS`, :func:`evaluate_design`)
  under :class:`SweepSettings`, one :class:`DesignResult` each;
* :mod:`.run`: every design, in this process or on Dask (:func:`run_sweep`), with
  :mod:`.cluster` (the Dask clients);
* :mod:`.table`, :mod:`.analysis`, :mod:`.plots`: the table (CSV, Parquet, ``--resume``),
  the Pareto front and main effects, and the plots.
"""

from __future__ import annotations

from .cluster import DEFAULT_TIMEOUT, dask_available, dask_client
from .designs import MAX_DESIGNS, PARAMETER_NAMES, VaryRange, design_grid, design_samples
from .evaluation import (
    DEFAULT_ANGLE_STEP,
    DEFAULT_POINTS,
    DEFAULT_STEP,
    ERROR_KINDS,
    MAX_POINTS,
    METRICS,
    DesignResult,
    SweepSettings,
    config_fingerprint,
    design_metrics,
    design_points,
    evaluate_design,
)
from .run import run_sweep

__all__ = [
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_POINTS",
    "DEFAULT_STEP",
    "DEFAULT_TIMEOUT",
    "ERROR_KINDS",
    "MAX_DESIGNS",
    "MAX_POINTS",
    "METRICS",
    "PARAMETER_NAMES",
    "DesignResult",
    "SweepSettings",
    "VaryRange",
    "config_fingerprint",
    "dask_available",
    "dask_client",
    "design_grid",
    "design_metrics",
    "design_points",
    "design_samples",
    "evaluate_design",
    "run_sweep",
]
