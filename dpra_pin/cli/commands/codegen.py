"""``dpra codegen``: the C kernel of a design (direct kinematics, Jacobian, control cycle)."""

from __future__ import annotations

import argparse
import sys

from ...files import check_output_dir
from ..options import add_flag, add_output_option, add_params_options, params_from_args
from ..output import report_written

DESCRIPTION = (
    "Write the real-time kernel of a design as plain C: dpra_kernel.h and dpra_kernel.c "
    "(C99, <math.h> only, no allocation, no global state; the direct kinematics, the "
    "Jacobian and the velocity control cycle, cold or warm-started, with status codes), "
    "generated from the package's own formulas, the design's parameters as named "
    "constants; and dpra_kernel_test.c, a self-test with the Python's answers. --check "
    "compiles them with the system's C compiler (cc -std=c99 -Wall -Wextra -Werror -O2) "
    "and runs the self-test (exit status 1 if it fails). See docs/realtime.md."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra codegen``."""
    add_output_option(parser, "folder to write into (created)", metavar="DIR", required=True)
    add_flag(
        parser,
        "--check",
        "compile the kernel and its self-test with the system's compiler, run it",
    )
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Write the kernel (atomically; "wrote FILE" on stderr), then check it if asked."""
    from ...codegen.files import run_self_test, write_kernel

    params = params_from_args(args)
    folder = check_output_dir(args.output, "-o")
    kernel, paths = write_kernel(params, folder)
    report_written(paths)
    sys.stdout.write(
        f"kernel: {kernel.lines} lines, {kernel.size_bytes} bytes "
        f"({kernel.generated_lines} generated from the formulas, {kernel.template_lines} of "
        "hand-written control flow)\n"
    )
    if not args.check:
        return 0
    result = run_self_test(folder)
    sys.stdout.write(result.output if result.output.endswith("\n") else result.output + "\n")
    return 0 if result.passed else 1
