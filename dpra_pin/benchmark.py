"""Timings of the velocity-control computation against the paper's Table 1.

Everything here measures; nothing asserts a speed. Figures are medians over many calls
at seeded random feasible configurations, in microseconds, with ratios against
baselines measured in the same run (the machine is shared and noisy).
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .checks import sample_actuators
from .jacobians import paper_jacobian, simplified_jacobian
from .paper_kinematics import direct_kinematics
from .params import Params

__all__ = ["CycleTiming", "machine_info", "measure_cycle", "time_call"]

#: The paper's Table 1 (ms), by step.
PAPER_TABLE_MS = {
    "1 initial value X_p^0, J_p^0": 0.08,
    "2 Newton's iterations": 2.09,
    "3 Kin_center": 0.25,
    "4 J_c^-1": 0.40,
    "5 A": 3.01,
    "6 B": 0.82,
    "7 A B J_c^-1": 0.99,
    "5s A_s": 0.11,
    "6s B_s": 0.66,
    "7s A_s B_s J_c^-1": 0.71,
    "total full": 7.64,
    "total simplified": 4.3,
}


@dataclass(frozen=True)
class CycleTiming:
    """Times of whole control cycles (DK + Jacobian + velocity map), s.

    Attributes:
        median_s: Median cycle time.
        p99_s: 99th percentile.
        samples: Number of cycles timed.
        jacobian: ``"full"`` or ``"simplified"``.
    """

    median_s: float
    p99_s: float
    samples: int
    jacobian: str


def time_call(fn: Callable[[], object], reps: int) -> float:
    """Seconds per call of ``fn``, timed over ``reps`` consecutive calls."""
    t0 = time.perf_counter()
    for _ in range(reps):
        fn()
    return (time.perf_counter() - t0) / reps


def control_cycle(params: Params, jacobian: str = "full") -> Callable[[np.ndarray], np.ndarray]:
    """One control cycle as a function ``a -> da/dt`` for a unit x twist (Fig. 5)."""
    twist = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    build = paper_jacobian if jacobian == "full" else simplified_jacobian

    def cycle(a: np.ndarray) -> np.ndarray:
        dk = direct_kinematics(params, a)
        return build(params, dk.central_joints, dk.leg_joints).J @ twist

    return cycle


def measure_cycle(
    params: Params, jacobian: str = "full", n: int = 2000, seed: int = 0
) -> CycleTiming:
    """Time ``n`` single control cycles, each at a different seeded configuration."""
    A = sample_actuators(params, n, np.random.default_rng(seed))
    cycle = control_cycle(params, jacobian)
    for a in A[:50]:  # warm-up
        cycle(a)
    times = np.empty(n)
    clock = time.perf_counter
    for i, a in enumerate(A):
        t0 = clock()
        cycle(a)
        times[i] = clock() - t0
    return CycleTiming(float(np.median(times)), float(np.percentile(times, 99)), n, jacobian)


def machine_info() -> dict:
    """What the timings were measured on."""
    import pinocchio as pin

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "pinocchio": pin.__version__,
        "processor": platform.processor() or platform.machine(),
        "cpus": __import__("os").cpu_count(),
        "platform": platform.platform(),
        "clock_resolution_s": time.get_clock_info("perf_counter").resolution,
        "timestamp": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "note": "medians over seeded random feasible configurations; shared machine",
    }
