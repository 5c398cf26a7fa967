"""``dpra bench``: timings against the paper's Table 1 (a benchmark, not a test)."""

from __future__ import annotations

import argparse
import sys

from ..options import add_params_options, params_from_args, seed
from ..output import emit_json
from ..progress import ProgressBar

DESCRIPTION = (
    "Medians over many calls at seeded random feasible configurations, in "
    "microseconds, beside the paper's milliseconds; Pinocchio's closed-loop solve "
    "(warm and cold) and Jacobian as baselines in the same run; batch direct "
    "kinematics throughput; the generated C kernel (dpra codegen) timed in C where a C "
    "compiler is present, beside the Python cycle and Pinocchio's warm solve in CPU "
    "time. A progress bar on stderr shows how far it is; the figures of a "
    "reference run are in docs/measured.md (make docs)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra bench``."""
    parser.add_argument("--quick", action="store_true", help="few repetitions: a smoke run")
    parser.add_argument(
        "--seed", type=seed, default=0, help="random seed of the configurations, >= 0"
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)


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
