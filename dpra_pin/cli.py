"""The ``dpra`` command line: one subcommand per use.

Every subcommand lives in :mod:`dpra_pin.commands`; this module builds the parser and
turns library errors into one line on stderr with exit status 2 (never a traceback).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from . import __version__
from .errors import DpraError
from .params import Params, load_params, parse_overrides

__all__ = [
    "add_numbers",
    "add_params_options",
    "emit_json",
    "get_numbers",
    "main",
    "params_from_args",
]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr, exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def add_params_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--params YAML`` and ``--set NAME=VALUE`` to a subcommand."""
    group = parser.add_argument_group("design parameters")
    group.add_argument(
        "--params", metavar="YAML", help="a YAML file of parameters (SI) overriding the defaults"
    )
    group.add_argument(
        "--set",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override one parameter, SI units (repeatable), e.g. --set cp=0.03",
    )


def params_from_args(args: argparse.Namespace) -> Params:
    """The validated parameters named by ``--params`` and ``--set``."""
    overrides = parse_overrides(getattr(args, "overrides", []))
    return load_params(getattr(args, "params", None), overrides)


def add_numbers(parser: argparse.ArgumentParser, names: Sequence[str], help: str) -> None:
    """Add one float positional per name (so a missing one is named in the error)."""
    for name in names:
        parser.add_argument(name, type=float, metavar=name.upper(), help=help)


def get_numbers(args: argparse.Namespace, names: Sequence[str]) -> list[float]:
    """The positionals added by :func:`add_numbers`, in order."""
    return [getattr(args, name) for name in names]


def emit_json(data: object) -> None:
    """Write ``data`` as JSON to stdout."""
    sys.stdout.write(json.dumps(data, indent=2) + "\n")


def _commands() -> list[Callable[[argparse._SubParsersAction], None]]:
    from .commands import REGISTRY

    return REGISTRY


def build_parser() -> argparse.ArgumentParser:
    """The ``dpra`` parser with every subcommand."""
    parser = _Parser(
        prog="dpra",
        description="Double Parallel Robot Arm (Lee and Park 1998) with Pinocchio. SI units.",
    )
    parser.add_argument("--version", action="version", version=f"dpra_pin {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for register in _commands():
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
