"""Measurement planning: which actuator configurations to measure so that the calibration
is well conditioned (docs/calibration.md).

A pool of configurations within every joint limit and free of collisions
(:mod:`dpra_pin.sampling`, :mod:`dpra_pin.collision`) is drawn; from it a greedy
A-optimal design picks one configuration at a time, the one that most lowers the trace of
``(W^T W)^-1``, the sum of the variances of the identifiable deviations (``W`` the
weighted identification Jacobian, judged at the drawing as in
:func:`~.identify.calibrate`). On this robot that lowers the condition number more than a
D-optimal choice (``log det``) does (docs/calibration.md). The condition number of the
chosen set is compared with that of random sets of the same size from the same pool.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kinematics import leg_joints_batch
from ..params import DEVIATION_NAMES, Params
from ..validation import check_bool, check_int, check_real
from .identify import (
    DEFAULT_SIGMA_ORIENTATION,
    DEFAULT_SIGMA_POSITION,
    MAX_SIGMA,
    MIN_SIGMA,
    identifiability,
)
from .model import deviation_jacobian

__all__ = ["DEFAULT_POOL", "MAX_PLAN", "MAX_POOL", "MeasurementPlan", "plan_measurements"]

#: Most configurations planned at once.
MAX_PLAN = 10_000
#: Candidate configurations drawn by default, and at most.
DEFAULT_POOL, MAX_POOL = 2000, 1_000_000
#: Random sets compared with the plan.
RANDOM_SETS = 50


@dataclass(frozen=True, eq=False)
class MeasurementPlan:
    """The outcome of :func:`plan_measurements`.

    Attributes:
        actuators: The planned configurations ``(L1..L5, theta6)``, shape (N, 6) (m, rad).
        central_joints: Their central joints ``theta1..theta6``, shape (N, 6).
        condition_number: 2-norm condition number of the weighted identification
            Jacobian of the plan (identifiable deviations).
        random_condition_numbers: The same for random sets of N from the pool, shape
            (RANDOM_SETS,).
        identifiable: How many of the 35 deviations the pool can identify.
        pool: How many configurations the plan was chosen from.
        full_pose: Whether it was planned for measured orientations too.
    """

    actuators: np.ndarray
    central_joints: np.ndarray
    condition_number: float
    random_condition_numbers: np.ndarray
    identifiable: int
    pool: int
    full_pose: bool

    def as_dict(self) -> dict:
        """JSON-ready."""
        r = self.random_condition_numbers
        return {
            "configurations": int(self.actuators.shape[0]),
            "condition_number": self.condition_number,
            "random_condition_number_median": float(np.median(r)),
            "random_condition_number_best": float(np.min(r)),
            "random_sets": int(r.size),
            "identifiable": self.identifiable,
            "pool": self.pool,
            "full_pose": self.full_pose,
        }


def _condition(W: np.ndarray) -> float:
    s = np.linalg.svd(W, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def _greedy(blocks: np.ndarray, n: int) -> list[int]:
    """Greedy A-optimal choice of ``n`` of the row blocks (P, r, k): each step adds the
    block ``J`` that most lowers ``trace(M^-1)`` (the sum of the deviations' variances),
    by ``trace((I + J M^-1 J^T)^-1 J M^-2 J^T)`` (Sherman-Morrison-Woodbury)."""
    P, r, k = blocks.shape
    info = np.einsum("prk,prl->kl", blocks, blocks) / P
    M = np.eye(k) * 1e-6 * np.trace(info) / k  # a small prior: the first steps are regular
    chosen: list[int] = []
    free = np.ones(P, dtype=bool)
    eye = np.eye(r)
    blocks_t = blocks.transpose(0, 2, 1)
    for _ in range(n):
        B = blocks @ np.linalg.inv(M)
        S = eye + B @ blocks_t
        gain = np.trace(np.linalg.solve(S, B @ B.transpose(0, 2, 1)), axis1=1, axis2=2)
        gain[~free] = -np.inf
        best = int(np.argmax(gain))
        chosen.append(best)
        free[best] = False
        M = M + blocks[best].T @ blocks[best]
    return chosen


def plan_measurements(
    params: Params,
    n: int,
    rng: np.random.Generator,
    *,
    full_pose: bool = True,
    pool: int = DEFAULT_POOL,
    collision_free: bool = True,
    sigma_position: float = DEFAULT_SIGMA_POSITION,
    sigma_orientation: float = DEFAULT_SIGMA_ORIENTATION,
) -> MeasurementPlan:
    """``n`` configurations to measure for a well-conditioned calibration (module
    docstring).

    Args:
        params: The parameters (limits, collision shapes; the Jacobian is taken at their
            drawing).
        n: How many configurations (at least enough equations for the 35 deviations:
            6 with full-pose data, 12 with positions only).
        rng: The random generator of the pool (seeded by the caller).
        full_pose: Plan for measured orientations too (else positions only).
        pool: How many candidate configurations to draw (at least ``n``).
        collision_free: Keep only candidates where no links collide.
        sigma_position, sigma_orientation: The measurement's standard deviations (m,
            rad), which weigh positions against orientations.

    Raises:
        InputError: ``n`` or ``pool`` out of range, or a bad sigma.
        SamplingError: The limits leave too few configurations for the pool.
    """
    full_pose = check_bool(full_pose, "full_pose")
    per = 6 if full_pose else 3
    least = len(DEVIATION_NAMES) // per + 1
    n = check_int(n, "n", least, MAX_PLAN)
    pool = check_int(pool, "pool", 1, MAX_POOL)
    if pool < n:
        raise InputError("pool", pool, f"must be at least the number planned, {n}")
    sp = check_real(sigma_position, "sigma_position", MIN_SIGMA, MAX_SIGMA)
    so = check_real(sigma_orientation, "sigma_orientation", MIN_SIGMA, MAX_SIGMA)
    from ..workspace.sampling import sample_central_joints

    collision = None
    if check_bool(collision_free, "collision_free"):
        from ..model.collision import BatchCollision
        from ..model.robot import load

        collision = BatchCollision(load(params))
    theta = sample_central_joints(params, pool, rng, collision=collision)
    actuators = np.column_stack([leg_joints_batch(params, theta)[:, :, 2], theta[:, 5]])
    drawing = params.replace(**dict.fromkeys(DEVIATION_NAMES, 0.0))
    twist = deviation_jacobian(drawing, theta)
    blocks = np.concatenate([twist[:, :3] / sp, twist[:, 3:] / so], axis=1)[:, :per]
    ident = identifiability(blocks.reshape(-1, len(DEVIATION_NAMES)))
    keep = [DEVIATION_NAMES.index(name) for name in ident.identifiable]
    blocks = blocks[:, :, keep]
    chosen = _greedy(blocks, n)
    planned = _condition(blocks[chosen].reshape(-1, len(keep)))
    random = np.array(
        [
            _condition(blocks[rng.choice(pool, n, replace=False)].reshape(-1, len(keep)))
            for _ in range(RANDOM_SETS)
        ]
    )
    return MeasurementPlan(
        actuators[chosen], theta[chosen], planned, random, len(keep), pool, full_pose
    )
