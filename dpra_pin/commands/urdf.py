"""``dpra urdf``: write the generated open-tree URDF."""

from __future__ import annotations

import argparse
import sys

from ..description import urdf_string
from ..errors import InputError
from ._options import add_params_options, params_from_args


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``urdf`` subcommand."""
    parser = sub.add_parser(
        "urdf",
        help="write the open-tree URDF (SI units)",
        description="Generate the open-tree URDF from the xacro description and the "
        "parameters; the five spherical joints are the loop cuts listed in closures.yaml.",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="output file (default: stdout)")
    add_params_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the URDF to ``--output`` or stdout."""
    text = urdf_string(params_from_args(args))
    if args.output:
        try:
            with open(args.output, "w") as fh:
                fh.write(text)
        except OSError as exc:
            raise InputError("--output", args.output, f"cannot write: {exc.strerror}") from None
    else:
        sys.stdout.write(text)
    return 0
