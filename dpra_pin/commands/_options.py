"""Options shared by the ``dpra`` subcommands: design parameters, actuator values, JSON.

The subcommands import these from here, and :mod:`dpra_pin.cli` imports the subcommands:
no import circle.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

import numpy as np

from ..closed_loop import check_actuators
from ..params import ACTUATOR_NAMES, Params, load_params, parse_overrides

__all__ = [
    "actuators_from_args",
    "add_actuators",
    "add_numbers",
    "add_params_options",
    "emit_json",
    "get_numbers",
    "params_from_args",
]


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


def add_numbers(
    parser: argparse.ArgumentParser, names: Sequence[str], help: str | Sequence[str]
) -> None:
    """Add one float positional per name (so a missing one is named in the error).

    Args:
        parser: The subcommand's parser.
        names: The positionals' names (their metavar is the name in capitals).
        help: One help text for each name, or one text shown once for all of them.
    """
    helps = [help] * len(names) if isinstance(help, str) else list(help)
    for k, name in enumerate(names):
        text = helps[k] if not isinstance(help, str) or k == 0 else argparse.SUPPRESS
        parser.add_argument(name, type=float, metavar=name.upper(), help=text)


def get_numbers(args: argparse.Namespace, names: Sequence[str]) -> list[float]:
    """The positionals added by :func:`add_numbers`, in order."""
    return [getattr(args, name) for name in names]


_ACTUATOR_HELP = "leg lengths L1..L5 (m), roll theta6 (rad)"
_ACTUATOR_HELPS = [f"length of leg {i} (m)" for i in range(1, 6)] + ["roll theta6 (rad)"]


def add_actuators(parser, option: str | None = None) -> None:
    """Add the six actuator values ``L1..L5 (m), theta6 (rad)``.

    Args:
        parser: A parser or an argument group.
        option: ``None``: six positionals (each named in a usage error); else an
            optional flag (e.g. ``"--actuators"``) taking the six values.
    """
    if option is None:
        add_numbers(parser, ACTUATOR_NAMES, _ACTUATOR_HELPS)
    else:
        parser.add_argument(
            option,
            nargs=6,
            type=float,
            dest="actuators",
            metavar=tuple(n.upper() for n in ACTUATOR_NAMES),
            help=_ACTUATOR_HELP,
        )


def actuators_from_args(args: argparse.Namespace, params: Params) -> np.ndarray | None:
    """The actuator values of :func:`add_actuators`, validated against the strokes.

    Returns ``None`` when the optional flag was not given.

    Raises:
        InputError, OutOfStrokeError: Not finite, or outside the strokes.
    """
    values = getattr(args, "actuators", None)
    if values is None:
        if not hasattr(args, ACTUATOR_NAMES[0]):
            return None
        values = get_numbers(args, ACTUATOR_NAMES)
    return check_actuators(params, values)


def emit_json(data: object) -> None:
    """Write ``data`` as JSON to stdout."""
    sys.stdout.write(json.dumps(data, indent=2) + "\n")
