"""Peak motor torques along the velocity-control path: jerk-limited s-curve against the
paper's trapezoid (the Fig. 15 load case), written into docs/dynamics.md.

For each profile (trapezoid with 0.1 s ramps; s-curve with the same ramps, the same
duration and twice the peak acceleration; s-curve with 0.2 s ramps, the trapezoid's
peak acceleration), at 0.2 m/s: the largest |dynamic motor torque| of each motor, and
the largest change of the leg motors' torques between two instants 2 ms and 1 ms apart
(a jump keeps its size as the spacing halves; a continuous torque halves its change).

Usage: python scripts/profile_torques.py [--write]   (--write: replace the block between
the profile-torques markers of docs/dynamics.md, stamped with the date and the machine)
"""

from __future__ import annotations

import argparse
import datetime
import platform
import re
import sys
import time
from pathlib import Path

import numpy as np

import dpra_pin
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.mechanics.torques import torques_along_path
from dpra_pin.params import ACTUATOR_NAMES

DOC = Path(__file__).resolve().parents[1] / "docs" / "dynamics.md"
START, END = "<!-- profile-torques:start -->", "<!-- profile-torques:end -->"
CASES = (("trapezoid", 0.1), ("s-curve", 0.1), ("s-curve", 0.2))


def measure() -> tuple[list[dict], float]:
    dm = dpra_pin.load()
    rows = []
    t0 = time.process_time()
    for kind, ramp in CASES:
        path = LinePath(accel_time=ramp, profile=kind)
        row = {"profile": kind, "ramp": ramp, "path": path.summary()}
        for spacing in (2e-3, 1e-3):
            n = round(path.duration / spacing) + 1
            prof = torques_along_path(dm, path, points=n)
            T = prof.dynamic_motor_torques
            row.setdefault("peak", np.abs(T).max(axis=0))
            row[spacing] = float(np.abs(np.diff(T[:, :5], axis=0)).max())
        rows.append(row)
    return rows, time.process_time() - t0


def table(rows: list[dict], seconds: float) -> str:
    stamp = (
        f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC on {platform.node()} "
        f"({platform.machine()}, Python {platform.python_version()}), "
        f"{seconds:.1f} s CPU, `python scripts/profile_torques.py --write`"
    )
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
    for spacing in (2e-3, 1e-3):
        add(
            f"largest leg-motor torque change in {spacing * 1e3:g} ms (N m)",
            [f"{r[spacing]:.4f}" for r in rows],
        )
    return "\n".join([f"Measured {stamp}:", "", *lines])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="update docs/dynamics.md")
    args = parser.parse_args(argv)
    text = table(*measure())
    if not args.write:
        sys.stdout.write(text + "\n")
        return 0
    doc = DOC.read_text()
    block = f"{START}\n{text}\n{END}"
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), re.S)
    if not pattern.search(doc):
        sys.stderr.write(f"no {START} ... {END} block in {DOC}\n")
        return 1
    DOC.write_text(pattern.sub(lambda _: block, doc))
    sys.stderr.write(f"wrote {DOC}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
