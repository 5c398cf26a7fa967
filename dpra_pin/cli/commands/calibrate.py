"""``dpra calibrate``: identify the robot's deviations from measured tool poses, or plan
which configurations to measure (docs/calibration.md)."""

from __future__ import annotations

import argparse
import sys

from ...calibration.identify import (
    DEFAULT_MAX_EVALUATIONS,
    DEFAULT_SIGMA_ORIENTATION,
    DEFAULT_SIGMA_POSITION,
    MAX_EVALUATIONS,
    MAX_SIGMA,
    MIN_SIGMA,
)
from ...calibration.plan import DEFAULT_POOL, MAX_PLAN, MAX_POOL
from ..options import (
    add_count_option,
    add_file_option,
    add_flag,
    add_json_option,
    add_output_option,
    add_params_options,
    add_real_option,
    params_from_args,
    seed,
)
from ..output import emit_json, report_written

DESCRIPTION = (
    "Kinematic calibration. MEASUREMENTS.csv has the columns L1..L5 (m), "
    "theta6 (rad), x, y, z (the measured tool point O6, m, world axes) and optionally "
    "roll, pitch, yaw (the measured orientation, rad, R = Rz(yaw) Ry(pitch) Rx(roll)). "
    "The 35 deviations (leg{i}_base_d{x,y,z}, leg{i}_platform_d{x,y,z}, leg{i}_offset, "
    "m) are fitted by nonlinear least squares through the paper's direct kinematics; "
    "those the data cannot identify (the null space of the identification Jacobian) "
    "stay at their starting values. Writes a parameter file for --params. With --plan "
    "N: N configurations within the limits and collision-free that make the "
    "identification well conditioned, written as a CSV of actuators to measure."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra calibrate``."""
    add_file_option(
        parser,
        "measurements",
        "MEASUREMENTS.csv",
        "the measured poses",
        what="MEASUREMENTS.csv",
        nargs="?",
    )
    add_output_option(
        parser,
        "the calibrated parameter file (YAML), or with --plan the CSV of configurations",
        required=True,
    )
    add_count_option(
        parser,
        "--plan",
        1,
        MAX_PLAN,
        metavar="N",
        help="plan N configurations to measure instead of calibrating (at least 6, or 12 "
        f"with --position-only; at most {MAX_PLAN})",
    )
    add_flag(
        parser,
        "--position-only",
        "with --plan: plan for measured positions only (no orientation)",
    )
    add_count_option(
        parser,
        "--pool",
        1,
        MAX_POOL,
        default=DEFAULT_POOL,
        metavar="M",
        help=f"with --plan: candidate configurations drawn (default {DEFAULT_POOL})",
    )
    parser.add_argument("--seed", type=seed, default=0, help="with --plan: random seed, >= 0")
    add_real_option(
        parser,
        "--sigma-position",
        MIN_SIGMA,
        MAX_SIGMA,
        unit="m",
        default=DEFAULT_SIGMA_POSITION,
        metavar="M",
        help=f"standard deviation of a measured coordinate (m, default {DEFAULT_SIGMA_POSITION:g})",
    )
    add_real_option(
        parser,
        "--sigma-orientation",
        MIN_SIGMA,
        MAX_SIGMA,
        unit="rad",
        default=DEFAULT_SIGMA_ORIENTATION,
        metavar="RAD",
        help=f"standard deviation of a measured angle (rad, default {DEFAULT_SIGMA_ORIENTATION:g})",
    )
    add_count_option(
        parser,
        "--max-evaluations",
        1,
        MAX_EVALUATIONS,
        default=DEFAULT_MAX_EVALUATIONS,
        metavar="K",
        help=f"most residual evaluations of the fit (default {DEFAULT_MAX_EVALUATIONS}); a "
        "fit that needs more has not converged",
    )
    add_json_option(parser)
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Calibrate (or plan) and write ``--output`` atomically ("wrote FILE" on stderr)."""
    from ...errors import InputError
    from ...files import check_output_file

    if (args.plan is None) == (args.measurements is None):
        raise InputError(
            "MEASUREMENTS.csv", args.measurements, "give either MEASUREMENTS.csv or --plan N"
        )
    check_output_file(args.output, "-o")
    params = params_from_args(args)
    if args.plan is not None:
        return _plan(args, params)
    if args.position_only:
        raise InputError("--position-only", True, "is for --plan (the CSV says what was measured)")
    return _calibrate(args, params)


def _calibrate(args: argparse.Namespace, params) -> int:
    import yaml

    from ...calibration import calibrate, read_measurements
    from ...files import atomic_write

    m = read_measurements(args.measurements, params)
    res = calibrate(
        params,
        m,
        sigma_position=args.sigma_position,
        sigma_orientation=args.sigma_orientation,
        max_evaluations=args.max_evaluations,
    )
    header = (
        f"# dpra calibrate {args.measurements}: {res.measurements} measurements, tool-point "
        f"error rms {res.rms_before:.6g} m -> {res.rms_after:.6g} m\n"
        f"# fixed (not identifiable from these data): "
        f"{', '.join(res.identifiability.unidentifiable) or 'none'}\n"
    )
    text = header + yaml.safe_dump(res.params.as_dict(), sort_keys=False)
    path = atomic_write(args.output, text, "-o")
    if args.json:
        emit_json({**res.as_dict(), "output": str(path)})
    else:
        sys.stdout.write(_table(res, m.full_pose))
    report_written([path])
    return 0


def _table(res, full_pose: bool) -> str:
    ident = res.identifiability
    lines = [
        f"measurements          {res.measurements} "
        f"({'full pose' if full_pose else 'positions only'})",
        f"identified            {len(res.identified)} of 35 deviations (rank {ident.rank}), "
        f"condition number {ident.condition_number:.3g}",
        f"unidentifiable        {', '.join(ident.unidentifiable) or 'none'}",
    ]
    lines += [f"  unobservable        {c}" for c in ident.combinations]
    lines += [
        f"tool-point error      rms {res.rms_before * 1e3:.4g} mm -> {res.rms_after * 1e3:.4g} "
        f"mm, max {res.max_before * 1e3:.4g} mm -> {res.max_after * 1e3:.4g} mm",
    ]
    if res.rotation_rms_before is not None:
        lines.append(
            f"rotation error        rms {res.rotation_rms_before * 1e3:.4g} mrad -> "
            f"{res.rotation_rms_after * 1e3:.4g} mrad"
        )
    lines += [
        f"time                  {res.seconds:.3g} s ({res.evaluations} evaluations)",
        "",
        f"{'deviation':<22}{'value (mm)':>12}{'sigma (mm)':>12}",
    ]
    for name, value in res.identified.items():
        sd = res.standard_deviations[name]
        lines.append(f"{name:<22}{value * 1e3:>12.4f}{sd * 1e3:>12.4f}")
    return "\n".join(lines) + "\n"


def _plan(args: argparse.Namespace, params) -> int:
    import numpy as np

    from ...calibration import plan_measurements, write_actuators

    plan = plan_measurements(
        params,
        args.plan,
        np.random.default_rng(args.seed),
        full_pose=not args.position_only,
        pool=args.pool,
        sigma_position=args.sigma_position,
        sigma_orientation=args.sigma_orientation,
    )
    d = plan.as_dict()
    what = "positions only" if args.position_only else "full pose"
    comment = (
        f"dpra calibrate --plan {args.plan}: configurations to measure ({what}); add the "
        "columns x, y, z (m) and roll, pitch, yaw (rad)\n"
        f"condition number {d['condition_number']:.4g} (random sets from the same pool: "
        f"median {d['random_condition_number_median']:.4g})"
    )
    path = write_actuators(args.output, plan.actuators, comment)
    if args.json:
        emit_json({**d, "output": str(path)})
    else:
        sys.stdout.write(
            f"planned               {d['configurations']} configurations ({what}), from a "
            f"pool of {d['pool']} within the limits and collision-free\n"
            f"identifiable          {d['identifiable']} of 35 deviations\n"
            f"condition number      {d['condition_number']:.4g} planned, "
            f"{d['random_condition_number_median']:.4g} median of {d['random_sets']} random "
            f"sets (best {d['random_condition_number_best']:.4g})\n"
        )
    report_written([path])
    return 0
