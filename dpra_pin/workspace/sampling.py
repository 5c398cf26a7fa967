"""Seeded random configurations across the workspace, within every joint limit.

Not every vector of the stroke box is an assembly (legs 1-3 at (min, min, max) cannot
all meet Platform-1), so samples are drawn in joint space: the central joints uniform
within their limits, kept when the configuration they close (the inverse kinematics of
each leg) respects every limit of :mod:`dpra_pin.kinematics.limits` (strokes, leg universal joints,
spherical-joint cones) and, on request, collides nowhere (:mod:`dpra_pin.model.collision`).
Used by ``dpra check``, the Jacobian checks and the benchmark.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, SamplingError
from ..kinematics import leg_joints_batch
from ..kinematics.limits import compute_within_limits
from ..model.collision import BatchCollision
from ..params import Params

__all__ = ["MAX_SAMPLES", "sample_actuators", "sample_central_joints"]

#: Largest number of samples asked for at once.
MAX_SAMPLES = 10_000_000
_ROUNDS = 50  # batches drawn before giving up on a design with no feasible sample


def sample_central_joints(
    params: Params,
    n: int,
    rng: np.random.Generator,
    *,
    collision: BatchCollision | None = None,
) -> np.ndarray:
    """``n`` central-joint vectors theta1..theta6 within every limit, shape (n, 6).

    Args:
        params: Design parameters.
        n: How many (1 to :data:`MAX_SAMPLES`).
        rng: The random generator (seeded by the caller).
        collision: If given, keep only configurations where its links collide nowhere
            (its model must have been built from ``params``).

    Raises:
        InputError: ``n`` is not an integer in range.
        SamplingError: Fewer than ``n`` feasible samples among ``50 max(4 n, 1000)``
            drawn (a design whose limits leave almost no workspace).
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_SAMPLES:
        raise InputError("n", n, f"must be an integer in [1, {MAX_SAMPLES}]")
    p = params
    lim12, lim45 = p.theta12_limit, p.theta45_limit
    low = np.array([-lim12, -lim12, p.theta3_min, -lim45, -lim45, p.theta6_min])
    high = np.array([lim12, lim12, p.theta3_max, lim45, lim45, p.theta6_max])
    out: list[np.ndarray] = []
    count = drawn = 0
    budget = _ROUNDS * max(4 * int(n), 1000)
    batch = min(max(4 * int(n), 1000), 200_000)
    while drawn < budget:
        theta = rng.uniform(low, high, size=(batch, 6))
        legs = leg_joints_batch(p, theta)
        ok = compute_within_limits(p, theta, legs)
        if collision is not None and ok.any():
            q = collision.dm.assemble(theta[ok], legs[ok])
            ok[ok] = collision.compute_collision_free(q)
        drawn += batch
        out.append(theta[ok])
        count += int(ok.sum())
        if count >= n:
            return np.concatenate(out)[:n]
    raise SamplingError(n, count, drawn)


def sample_actuators(
    params: Params,
    n: int,
    rng: np.random.Generator,
    *,
    collision: BatchCollision | None = None,
) -> np.ndarray:
    """``n`` actuator vectors ``(L1, .., L5, theta6)`` within every limit, shape (n, 6)."""
    theta = sample_central_joints(params, n, rng, collision=collision)
    return np.column_stack([leg_joints_batch(params, theta)[:, :, 2], theta[:, 5]])
