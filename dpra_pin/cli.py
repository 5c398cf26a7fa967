"""The ``dpra`` command line: one subcommand per use.

Every subcommand lives in :mod:`dpra_pin.commands` (their shared options in
:mod:`dpra_pin.commands._options`, re-exported here); this module builds the parser and
turns library errors into one line on stderr with exit status 2 (never a traceback).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from . import __version__
from .commands import REGISTRY
from .commands._options import (
    add_numbers,
    add_params_options,
    emit_json,
    get_numbers,
    params_from_args,
)
from .errors import DpraError

__all__ = [
    "add_numbers",
    "add_params_options",
    "emit_json",
    "get_numbers",
    "main",
    "params_from_args",
]


class _HelpFormatter(argparse.HelpFormatter):
    """Help with the default of every option that has one (unless its text gives it)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or default in (None, False, argparse.SUPPRESS)
            or default == []
            or action.option_strings == []
        ):
            return text
        return f"{text} (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr, exit status 2."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``dpra`` parser with every subcommand."""
    parser = _Parser(
        prog="dpra",
        description="Double Parallel Robot Arm (Lee and Park 1998) with Pinocchio. SI units "
        "(m, rad, N, N m, kg) in and out; human tables add mm and degrees.",
        epilog="environment: DPRA_CHROMIUM=/path/to/chromium selects the browser of "
        "'dpra view --screenshot' (default: chromium, chromium-browser or google-chrome on "
        "PATH). Progress bars go to stderr when it is a terminal, never with --json.",
    )
    parser.add_argument("--version", action="version", version=f"dpra_pin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for register in REGISTRY:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI.

    Args:
        argv: Arguments without the program name; ``None`` reads ``sys.argv``.

    Returns:
        The exit status: 0 on success, 1 when a check fails, 2 on bad input.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors (already printed)
        return int(exc.code or 0)
    try:
        status = args.func(args)
    except DpraError as exc:
        sys.stderr.write(f"dpra {args.command}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"dpra {args.command}: interrupted\n")
        return 130
    return int(status or 0)
