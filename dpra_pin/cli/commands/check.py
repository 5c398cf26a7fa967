"""``dpra check``: the closed-loop checks, paper against Pinocchio."""

from __future__ import annotations

import argparse
import sys

from ...checks import DEFAULT_COND_THRESHOLD, MAX_CHECK_SAMPLES
from ..options import add_params_options, count, params_from_args, real, seed
from ..output import emit_json
from ..progress import ProgressBar

DESCRIPTION = (
    "Compare the paper's direct kinematics, inverse kinematics and "
    "Jacobians with Pinocchio's closed-loop model over seeded random feasible "
    "samples; print the worst errors with their tolerances. Exit status 1 if any "
    "check exceeds its tolerance."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra check``."""
    parser.add_argument(
        "--samples",
        type=count(1, MAX_CHECK_SAMPLES),
        default=1000,
        help=f"random configurations within the joint limits, 1 to {MAX_CHECK_SAMPLES}",
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="random seed of the configurations, >= 0"
    )
    parser.add_argument(
        "--cond-threshold",
        type=real(1.0, 1e16, low_open=True),
        default=DEFAULT_COND_THRESHOLD,
        metavar="C",
        help="fail configurations whose Jacobian condition number exceeds C",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Run the checks and print the table (or JSON)."""
    from ...checks import format_report, run_checks
    from ...model.robot import load

    dm = load(params_from_args(args))
    with ProgressBar("dpra check", enabled=not args.json) as bar:
        report = run_checks(
            dm, args.samples, args.seed, cond_threshold=args.cond_threshold, progress=bar
        )
    if args.json:
        emit_json(report.as_dict())
    else:
        sys.stdout.write(format_report(report) + "\n")
    return 0 if report.passed else 1
