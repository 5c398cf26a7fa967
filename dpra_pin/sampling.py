"""Seeded random feasible configurations across the workspace.

Not every vector of the stroke box is an assembly (legs 1-3 at (min, min, max) cannot
all meet Platform-1), so samples are drawn in joint space: central joints uniform within
their limits (the parameter file's passive limits and the roll range), kept when all
five leg lengths (the inverse kinematics of each leg) fall inside the strokes. Used by
``dpra check``, the Jacobian checks and the benchmark.
"""

from __future__ import annotations

import numpy as np

from .kinematics import leg_lengths_batch
from .params import Params

__all__ = ["sample_actuators", "sample_central_joints"]


def sample_central_joints(params: Params, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` feasible central-joint vectors theta1..theta6, shape (n, 6)."""
    p = params
    lim12, lim45 = p.theta12_limit, p.theta45_limit
    low = np.array([-lim12, -lim12, p.theta3_min, -lim45, -lim45, p.theta6_min])
    high = np.array([lim12, lim12, p.theta3_max, lim45, lim45, p.theta6_max])
    out: list[np.ndarray] = []
    count = 0
    while count < n:
        theta = rng.uniform(low, high, size=(max(4 * n, 1000), 6))
        lengths = leg_lengths_batch(p, theta)
        ok = np.all((lengths >= p.stroke_low[:5]) & (lengths <= p.stroke_high[:5]), axis=1)
        out.append(theta[ok])
        count += int(ok.sum())
    return np.concatenate(out)[:n]


def sample_actuators(params: Params, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` feasible actuator vectors ``(L1, .., L5, theta6)``, shape (n, 6)."""
    theta = sample_central_joints(params, n, rng)
    return np.column_stack([leg_lengths_batch(params, theta), theta[:, 5]])
