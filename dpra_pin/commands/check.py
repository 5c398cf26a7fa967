"""``dpra check``: the closed-loop checks, paper against Pinocchio."""

from __future__ import annotations

import argparse
import sys

from ..errors import InputError
from ..progress import ProgressBar
from ._options import add_params_options, emit_json, params_from_args


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``check`` subcommand."""
    parser = sub.add_parser(
        "check",
        help="run the closed-loop checks (exit 1 if any fails)",
        description="Compare the paper's direct kinematics, inverse kinematics and "
        "Jacobians with Pinocchio's closed-loop model over seeded random feasible "
        "samples; print the worst errors with their tolerances. Exit status 1 if any "
        "check exceeds its tolerance.",
    )
    parser.add_argument(
        "--samples", type=int, default=1000, help="random configurations within the joint limits"
    )
    parser.add_argument("--seed", type=int, default=0, help="random seed of the configurations")
    parser.add_argument(
        "--cond-threshold",
        type=float,
        default=1e3,
        metavar="C",
        help="fail configurations whose Jacobian condition number exceeds C",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the checks and print the table (or JSON)."""
    from ..checks import format_report, run_checks
    from ..model import load

    if args.samples < 1:
        raise InputError("--samples", args.samples, "must be at least 1")
    if not args.cond_threshold > 1:
        raise InputError("--cond-threshold", args.cond_threshold, "must be greater than 1")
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
