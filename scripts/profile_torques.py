"""Peak motor torques along the velocity-control path: jerk-limited s-curve against the
paper's trapezoid (the Fig. 15 load case); ``make docs`` (group ``dynamics``) writes it
into docs/measured.md.

For each profile (trapezoid with 0.1 s ramps; s-curve with the same ramps, the same
duration and twice the peak acceleration; s-curve with 0.2 s ramps, the trapezoid's
peak acceleration), at 0.2 m/s: the largest |dynamic motor torque| of each motor, and
the largest change of the leg motors' torques between two instants 2 ms and 1 ms apart
(a jump keeps its size as the spacing halves; a continuous torque halves its change).

Usage: python scripts/profile_torques.py   (prints the table; the stamped copy of the docs:
``python scripts/make_docs.py --only dynamics``)
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import dpra_pin
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.mechanics.torques import torques_along_path
from dpra_pin.params import ACTUATOR_NAMES

CASES = (("trapezoid", 0.1), ("s-curve", 0.1), ("s-curve", 0.2))


def measure(spacings: tuple[float, ...] = (2e-3, 1e-3)) -> tuple[list[dict], float]:
    """Per case of ``CASES``, the path's summary, the peak torques and, per spacing (s),
    the largest change of the leg motors' torques; and the CPU time (s)."""
    dm = dpra_pin.load()
    rows = []
    t0 = time.process_time()
    for kind, ramp in CASES:
        path = LinePath(accel_time=ramp, profile=kind)
        row = {"profile": kind, "ramp": ramp, "path": path.summary(), "spacings": spacings}
        for spacing in spacings:
            n = round(path.duration / spacing) + 1
            prof = torques_along_path(dm, path, points=n)
            T = prof.dynamic_motor_torques
            row.setdefault("peak", np.abs(T).max(axis=0))
            row[spacing] = float(np.abs(np.diff(T[:, :5], axis=0)).max())
        rows.append(row)
    return rows, time.process_time() - t0


def table_lines(rows: list[dict]) -> list[str]:
    """The Markdown table of :func:`measure`'s rows, one line each."""
    head = "| | " + " | ".join(f"{r['profile']}, {r['ramp']:g} s ramps" for r in rows) + " |"
    lines = [head, "| --- |" + " --- |" * len(rows)]

    def add(label, values):
        lines.append(f"| {label} | " + " | ".join(values) + " |")

    add("duration (s)", [f"{r['path']['duration_s']:.4g}" for r in rows])
    add("peak acceleration (m/s^2)", [f"{r['path']['peak_acceleration_mps2']:.4g}" for r in rows])
    add(
        "peak jerk (m/s^3)",
        [
            f"{r['path']['peak_jerk_mps3']:.4g}" if r["path"]["peak_jerk_mps3"] else "infinite"
            for r in rows
        ],
    )
    for k, name in enumerate(ACTUATOR_NAMES):
        add(f"peak dynamic torque, {name} (N m)", [f"{r['peak'][k]:.4f}" for r in rows])
    for spacing in rows[0]["spacings"]:
        add(
            f"largest leg-motor torque change in {spacing * 1e3:g} ms (N m)",
            [f"{r[spacing]:.4f}" for r in rows],
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    rows, seconds = measure()
    sys.stdout.write("\n".join(table_lines(rows)) + f"\n({seconds:.1f} s CPU)\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
