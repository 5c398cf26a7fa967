"""``dpra bench``: timings against the paper's Table 1 (a benchmark, not a test)."""

from __future__ import annotations

import argparse
import sys

from ..options import add_params_options, emit_json, params_from_args, seed
from ..progress import ProgressBar


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``bench`` subcommand."""
    parser = sub.add_parser(
        "bench",
        help="time each step of the paper's Table 1, whole cycles and Pinocchio baselines",
        description="Medians over many calls at seeded random feasible configurations, in "
        "microseconds, beside the paper's milliseconds; Pinocchio's closed-loop solve "
        "(warm and cold) and Jacobian as baselines in the same run; batch direct "
        "kinematics throughput. Takes about 20 s (--quick: a few seconds); a progress bar on "
        "stderr shows how far it is.",
    )
    parser.add_argument(
        "--quick", action="store_true", help="few repetitions: a smoke run of a few seconds"
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="random seed of the configurations, >= 0"
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print it."""
    from ...benchmark.table1 import format_report, run_benchmark

    with ProgressBar("dpra bench", enabled=not args.json) as bar:
        report = run_benchmark(
            params_from_args(args), quick=args.quick, seed=args.seed, progress=bar
        )
    if args.json:
        emit_json(report.as_dict())
    else:
        sys.stdout.write(format_report(report) + "\n")
    return 0
