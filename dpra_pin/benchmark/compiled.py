"""Timings of the generated C kernel (``dpra bench``'s ``compiled`` section).

The kernel (:mod:`dpra_pin.codegen`) is compiled with a small C harness that times its
functions in a loop, in C: per configuration, consecutive calls between two readings of
the thread's CPU clock (and of the monotonic wall clock), so that neither Python nor
ctypes is in the timed loop; the functions take turns in rounds. Beside them, in the
same run and also in CPU time: the Python control cycle (:func:`~.timing.control_cycle`)
and Pinocchio's warm-started closed-loop solve, whose ratios to the compiled cycle the
section reports. Nothing here asserts a speed.
"""

from __future__ import annotations

import ctypes
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ..codegen.build import build_kernel, find_compiler
from ..errors import CompilerError
from ..params import Params
from .timing import median_us as median_cpu_us

__all__ = ["HARNESS", "KINDS", "measure_compiled", "median_cpu_us"]

#: What the harness times: ``{name: code}`` (the ``what`` argument of ``dpra_bench``).
KINDS = {"dk": 0, "dk_warm": 1, "jacobian": 2, "cycle": 3, "cycle_warm": 4}

#: The timing harness (POSIX clocks; compiled into the kernel's shared library).
HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <time.h>
#include "dpra_kernel.h"

static double now(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Time `reps` calls of function `what` at each of the n configurations (A: actuators,
   thetas: the previous cycle's joints, twist: the commanded twist); seconds per call in
   cpu[i] (thread CPU time) and wall[i]. Returns the number of calls that failed. */
int dpra_bench(int what, int n, int reps, const double *A, const double *thetas,
               const double *twist, double *cpu, double *wall)
{
    double T[16], th[6], J[36], da[6];
    int i, r, j, failed = 0, s = 0;
    for (i = 0; i < n; ++i) {
        const double *a = A + 6 * i, *prev = thetas + 6 * i;
        double c0 = now(CLOCK_THREAD_CPUTIME_ID), w0 = now(CLOCK_MONOTONIC);
        for (r = 0; r < reps; ++r) {
            switch (what) {
            case 0: s = dpra_direct_kinematics(a, T, th); break;
            case 1: s = dpra_direct_kinematics_warm(a, prev, T, th); break;
            case 2: s = dpra_jacobian(a, J); break;
            case 3: s = dpra_control_cycle(a, twist, da); break;
            default:
                for (j = 0; j < 6; ++j)
                    th[j] = prev[j];
                s = dpra_control_cycle_warm(a, twist, th, da);
            }
            failed += s < 0;
        }
        cpu[i] = (now(CLOCK_THREAD_CPUTIME_ID) - c0) / reps;
        wall[i] = (now(CLOCK_MONOTONIC) - w0) / reps;
    }
    return failed;
}
"""


def measure_compiled(
    params: Params,
    A: np.ndarray,
    thetas: np.ndarray,
    twist: Sequence[float],
    *,
    reps: int,
    rounds: int = 5,
    python_cycle: Callable[[np.ndarray], object],
    pinocchio_warm: Sequence[Callable[[], object]],
    python_reps: int,
) -> dict:
    """The ``compiled`` section of ``dpra bench``.

    Args:
        params: The design.
        A: Actuator vectors, shape (n, 6), within the limits.
        thetas: The previous cycle's central joints of each, shape (n, 6) (warm starts).
        twist: The commanded tool twist.
        reps: Calls per configuration timed in C, in ``rounds`` rounds in which the
            functions take turns (so that a change of the machine's load spreads over
            all of them); each configuration's time per call in each round is one
            sample of the median.
        rounds: How many rounds.
        python_cycle: The Python control cycle ``a -> da``.
        pinocchio_warm: One closure per configuration: Pinocchio's warm-started solve.
        python_reps: Calls per configuration timed in Python.

    Returns:
        ``{"available": False, "reason": ...}`` without a compiler; else ``dk_us``,
        ``dk_warm_us``, ``jacobian_us``, ``cycle_us``, ``cycle_warm_us`` (CPU medians)
        with their ``*_wall_us``, ``python_cycle_us``, ``pinocchio_warm_us`` (CPU, wall
        beside), the ratios ``pinocchio_warm_over_cycle`` and
        ``python_cycle_over_cycle``, and the generated code's ``lines`` and ``bytes``.
    """
    if find_compiler() is None:
        return {"available": False, "reason": "no C compiler (set CC or install gcc)"}
    A = np.ascontiguousarray(A, dtype=np.float64)
    thetas = np.ascontiguousarray(thetas, dtype=np.float64)
    v = np.ascontiguousarray(twist, dtype=np.float64)
    n = len(A)
    with tempfile.TemporaryDirectory(prefix="dpra-bench-") as tmp:
        harness = Path(tmp) / "harness.c"
        harness.write_text(HARNESS, encoding="utf-8")
        try:
            kernel = build_kernel(params, tmp, extra_sources=[harness])
        except CompilerError as exc:
            return {"available": False, "reason": str(exc)}
        bench = kernel.lib.dpra_bench
        p = ctypes.POINTER(ctypes.c_double)
        bench.restype = ctypes.c_int
        bench.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int, p, p, p, p, p]
        out: dict = {"available": True}
        times = {name: ([], []) for name in KINDS}
        failed = dict.fromkeys(KINDS, 0)
        per_round = max(1, reps // rounds)
        for r in range(rounds + 1):  # round 0 warms up; the kinds take turns
            for name, what in KINDS.items():
                cpu, wall = np.empty(n), np.empty(n)
                args = (A, thetas, v, cpu, wall)
                f = bench(
                    what, n if r else min(n, 3), per_round, *(x.ctypes.data_as(p) for x in args)
                )
                if r:
                    times[name][0].append(cpu)
                    times[name][1].append(wall)
                    failed[name] += int(f)
        for name, (cpu, wall) in times.items():
            out[f"{name}_us"] = float(np.median(np.concatenate(cpu)) * 1e6)
            out[f"{name}_wall_us"] = float(np.median(np.concatenate(wall)) * 1e6)
            out[f"{name}_failed"] = failed[name]
        out["lines"] = kernel.kernel.lines
        out["bytes"] = kernel.kernel.size_bytes
    out["python_cycle_us"], out["python_cycle_wall_us"] = median_cpu_us(
        [lambda a=a: python_cycle(a) for a in A], python_reps
    )
    out["pinocchio_warm_us"], out["pinocchio_warm_wall_us"] = median_cpu_us(
        pinocchio_warm, python_reps
    )
    out["pinocchio_warm_over_cycle"] = out["pinocchio_warm_us"] / out["cycle_us"]
    out["pinocchio_warm_over_cycle_warm"] = out["pinocchio_warm_us"] / out["cycle_warm_us"]
    out["python_cycle_over_cycle"] = out["python_cycle_us"] / out["cycle_us"]
    out["configurations"], out["reps"], out["rounds"] = n, per_round * rounds, rounds
    return out
