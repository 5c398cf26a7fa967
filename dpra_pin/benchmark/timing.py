"""The clocks of ``dpra bench``: thread CPU time, with the wall clock beside it.

Every timing here reads the calling thread's CPU clock (``time.thread_time``) and the
monotonic wall clock around the same calls. The CPU time is what the figures and their
ratios use: a process descheduled by the other jobs of a shared machine loses wall time,
not CPU time, and a long timing window (Pinocchio's solve) is descheduled more often
than a short one, so ratios of wall times move with the load where ratios of CPU times
do not (issue 20: 12.4x by the wall clock, 7.0x in CPU time, in the same run). The wall
times are reported beside them, never instead.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..jacobians import paper_jacobian, simplified_jacobian, velocity_jacobian
from ..kinematics import direct_kinematics, inverse_kinematics
from ..params import Params
from ..workspace.sampling import sample_actuators

__all__ = [
    "CycleTiming",
    "control_cycle",
    "machine_info",
    "measure_cycle",
    "measure_tracking_cycle",
    "median_us",
    "time_call",
    "time_calls",
    "time_cycles",
]


@dataclass(frozen=True)
class CycleTiming:
    """Times of whole control cycles (DK + Jacobian + velocity map), s.

    Attributes:
        median_s: Median cycle time (thread CPU time).
        p99_s: 99th percentile (CPU time).
        samples: Number of cycles timed.
        jacobian: ``"full"`` or ``"simplified"``.
        wall_median_s: Median cycle time by the wall clock.
    """

    median_s: float
    p99_s: float
    samples: int
    jacobian: str
    wall_median_s: float = float("nan")


def time_calls(fn: Callable[[], object], reps: int) -> tuple[float, float]:
    """``(CPU s, wall s)`` per call of ``fn``, over ``reps`` consecutive calls."""
    c0, w0 = time.thread_time(), time.perf_counter()
    for _ in range(reps):
        fn()
    return (time.thread_time() - c0) / reps, (time.perf_counter() - w0) / reps


def time_call(fn: Callable[[], object], reps: int) -> float:
    """Thread CPU seconds per call of ``fn``, over ``reps`` consecutive calls."""
    return time_calls(fn, reps)[0]


def median_us(fns: Sequence[Callable[[], object]], reps: int) -> tuple[float, float]:
    """Medians over the closures of the per-call time, ``(CPU us, wall us)``: ``reps``
    consecutive calls of each between readings of both clocks (the first three closures
    are called once before, to warm up)."""
    for fn in fns[:3]:
        fn()
    times = np.array([time_calls(fn, reps) for fn in fns])
    return float(np.median(times[:, 0]) * 1e6), float(np.median(times[:, 1]) * 1e6)


def control_cycle(
    params: Params, jacobian: str = "full", *, inspectable: bool = False
) -> Callable[[np.ndarray], np.ndarray]:
    """One control cycle of Fig. 5 as a function ``a -> da/dt`` (200 mm/s along x).

    Args:
        params: Design parameters.
        jacobian: ``"full"`` or ``"simplified"``.
        inspectable: Build the Jacobian piece by piece (:func:`paper_jacobian`, every
            matrix of Eq. 27 kept) instead of the control-loop path
            (:func:`velocity_jacobian`, the same matrix to 1e-12).
    """
    twist = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    if inspectable:
        build = paper_jacobian if jacobian == "full" else simplified_jacobian

        def cycle(a: np.ndarray) -> np.ndarray:
            dk = direct_kinematics(params, a)
            return build(params, dk.central_joints, dk.leg_joints).J @ twist

    else:

        def cycle(a: np.ndarray) -> np.ndarray:
            dk = direct_kinematics(params, a)
            return velocity_jacobian(params, dk.central_joints, jacobian) @ twist

    return cycle


def time_cycles(run: Callable[[int], object], n: int, jacobian: str) -> CycleTiming:
    """Time ``run(i)`` for ``i < n``, one call each: CPU median and p99, wall median."""
    cpu, wall = np.empty(n), np.empty(n)
    thread, clock = time.thread_time, time.perf_counter
    for i in range(n):
        c0, w0 = thread(), clock()
        run(i)
        w1, c1 = clock(), thread()
        cpu[i], wall[i] = c1 - c0, w1 - w0
    return CycleTiming(
        float(np.median(cpu)), float(np.percentile(cpu, 99)), n, jacobian, float(np.median(wall))
    )


def measure_cycle(
    params: Params,
    jacobian: str = "full",
    n: int = 2000,
    seed: int = 0,
    *,
    inspectable: bool = False,
) -> CycleTiming:
    """Time ``n`` single control cycles, each at a different seeded configuration."""
    A = sample_actuators(params, n, np.random.default_rng(seed))
    cycle = control_cycle(params, jacobian, inspectable=inspectable)
    rows = list(A)
    for a in rows[:50]:  # warm-up
        cycle(a)
    return time_cycles(lambda i: cycle(rows[i]), n, jacobian)


def measure_tracking_cycle(params: Params, n: int = 2000, period: float = 1e-3) -> CycleTiming:
    """Time the cycles of a 1 kHz loop along the paper's path, DK warm-started.

    Each cycle starts the direct kinematics from the previous cycle's central joints
    (``initial=``), as a controller tracking the robot can; full Jacobian.
    """
    from ..control.velocity_control import LinePath

    path = LinePath()
    ts = np.linspace(0.0, path.duration, n)
    A = [inverse_kinematics(params, path.pose(t)).actuators for t in ts]
    twist = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    prev = [direct_kinematics(params, A[0]).central_joints]

    def run(i: int) -> None:
        dk = direct_kinematics(params, A[i], initial=prev[0])
        velocity_jacobian(params, dk.central_joints, "full") @ twist
        prev[0] = dk.central_joints

    return time_cycles(run, n, "full")


def machine_info() -> dict:
    """What the timings were measured on."""
    import pinocchio as pin

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "pinocchio": pin.__version__,
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "platform": platform.platform(),
        "clock": "thread CPU time (time.thread_time), wall time beside",
        "clock_resolution_s": time.get_clock_info("thread_time").resolution,
        "timestamp": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "note": "medians over seeded random feasible configurations; shared machine",
    }
