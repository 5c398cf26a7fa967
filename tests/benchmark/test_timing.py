"""``dpra bench``'s clocks: thread CPU time, the wall clock beside it (no speed asserted)."""

import time

import numpy as np

from dpra_pin.benchmark.timing import median_us, time_call, time_calls, time_cycles


def _spin(seconds: float) -> None:
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        pass


def test_cpu_time_excludes_waiting_and_wall_time_includes_it():
    cpu, wall = time_calls(lambda: time.sleep(0.02), 3)
    assert wall >= 0.02 and cpu < 0.5 * wall  # asleep: no CPU time
    cpu, wall = time_calls(lambda: _spin(0.01), 2)
    assert cpu >= 0.01 and wall >= cpu * 0.999  # busy: both clocks advance
    assert time_call(lambda: time.sleep(0.01), 2) < 0.005


def test_medians_over_closures():
    waits = [0.0, 0.0, 0.004, 0.004, 0.004]
    cpu_us, wall_us = median_us([lambda w=w: time.sleep(w) for w in waits], 2)
    assert wall_us >= 4000.0 and cpu_us < 2000.0  # the median closure sleeps 4 ms
    timing = time_cycles(lambda i: time.sleep(0.002 * (i % 2)), 6, "full")
    assert timing.samples == 6 and timing.jacobian == "full"
    assert timing.wall_median_s >= 0.001 and timing.median_s < 0.001
    assert timing.p99_s >= timing.median_s and np.isfinite(timing.p99_s)
