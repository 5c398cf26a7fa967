"""The figures of docs/calibration.md: synthetic calibrations of several random robots.

    python scripts/calibration_study.py [--robots 10] [--json]

Each robot is the drawing plus normal deviations (1 mm per anchor coordinate, 2 mm per
leg offset); its tool poses at 60 configurations are measured with 10 um and 20 urad of
noise, once at random configurations (within the limits) and once at the 60 of the
A-optimal plan (``dpra calibrate --plan 60``, planned on the drawing); 40 more random
configurations are held out. Reported per case, as medians over the robots: the
tool-point error before and after (RMS and max, m), the held-out error (max over
coordinates, m), the largest |error / sigma| of the identified deviations, the
identifiable count and the condition number, and the CPU time of one calibration.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import numpy as np
import pinocchio as pin

from dpra_pin.calibration import Measurements, calibrate, plan_measurements, predict
from dpra_pin.params import DEVIATION_NAMES, load_params
from dpra_pin.workspace.sampling import sample_actuators


def _robot(rng):
    return load_params(
        overrides={
            name: float(rng.normal(0.0, 2e-3 if name.endswith("offset") else 1e-3))
            for name in DEVIATION_NAMES
        }
    )


def _measure(truth, A, rng):
    exact = predict(truth, A)
    P = exact.positions + rng.normal(0.0, 1e-5, size=exact.positions.shape)
    R = np.array([pin.exp3(rng.normal(0.0, 2e-5, size=3)) @ M for M in exact.rotations])
    return P, R


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=10, help="random robots (default 10)")
    ap.add_argument("--json", action="store_true", help="machine-readable output")
    args = ap.parse_args(argv)
    table = study(args.robots)
    if args.json:
        sys.stdout.write(json.dumps(table, indent=2) + "\n")
        return
    lines = [f"medians over {args.robots} robots (60 measurements, 10 um / 20 urad noise)"]
    for case, m in table.items():
        lines.append(
            f"  {case:26} rms {m['rms_before_m'] * 1e3:6.2f} mm -> {m['rms_after_m'] * 1e6:5.1f} um"
            f"  max {m['max_before_m'] * 1e3:6.2f} mm -> {m['max_after_m'] * 1e6:5.1f} um"
            f"  held-out max {m['held_out_max_m'] * 1e6:5.1f} um  max|z| {m['max_abs_z']:4.2f}"
            f"  identified {m['identified']:.0f}  cond {m['condition_number']:.3g}"
            f"  {m['cpu_s']:.2f} s CPU"
        )
    sys.stdout.write("\n".join(lines) + "\n")


def study(robots: int) -> dict[str, dict[str, float]]:
    """Per case (``"full pose, random"`` ...), the medians over ``robots`` robots."""
    drawing = load_params()
    plan = plan_measurements(drawing, 60, np.random.default_rng(0)).actuators
    rows: dict[str, list[dict]] = {}
    for r in range(robots):
        rng = np.random.default_rng(100 + r)
        truth = _robot(rng)
        held = sample_actuators(truth, 40, rng)
        exact_held = predict(truth, held)
        for layout, A in (("random", sample_actuators(truth, 60, rng)), ("planned", plan)):
            P, R = _measure(truth, A, rng)
            for kind, rot in (("full pose", R), ("positions only", None)):
                c0 = time.process_time()
                res = calibrate(drawing, Measurements(A, P, rot))
                cpu = time.process_time() - c0
                held_err = float(
                    np.abs(predict(res.params, held).positions - exact_held.positions).max()
                )
                z = [
                    abs(v - getattr(truth, n)) / res.standard_deviations[n]
                    for n, v in res.identified.items()
                ]
                rows.setdefault(f"{kind}, {layout}", []).append(
                    {
                        "rms_before_m": res.rms_before,
                        "max_before_m": res.max_before,
                        "rms_after_m": res.rms_after,
                        "max_after_m": res.max_after,
                        "held_out_max_m": held_err,
                        "max_abs_z": float(max(z)),
                        "identified": len(res.identified),
                        "condition_number": res.identifiability.condition_number,
                        "cpu_s": cpu,
                    }
                )
    return {
        case: {key: statistics.median(r[key] for r in rs) for key in rs[0]}
        for case, rs in rows.items()
    }


if __name__ == "__main__":
    main()
