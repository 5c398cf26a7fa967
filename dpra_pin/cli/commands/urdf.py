"""``dpra urdf``: write the generated open-tree URDF."""

from __future__ import annotations

import argparse
import sys

from ...files import check_output_file
from ...model.description import urdf_string, write_urdf
from ..options import add_output_option, add_params_options, params_from_args
from ..output import report_written

DESCRIPTION = (
    "Generate the open-tree URDF from the xacro description and the "
    "parameters; the five spherical joints are the loop cuts listed in closures.yaml."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra urdf``."""
    add_output_option(parser, "output file (default: stdout)")
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Write the URDF to ``--output`` (atomically; "wrote FILE" on stderr) or stdout."""
    if args.output:
        check_output_file(args.output, "-o")
    params = params_from_args(args)
    if args.output:
        path = write_urdf(args.output, params)
        report_written([path])
    else:
        sys.stdout.write(urdf_string(params))
    return 0
