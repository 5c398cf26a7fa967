"""Options shared by the ``dpra`` subcommands: design parameters, actuator values, loads,
and the one parser of numbers, counts and seeds with their bounds.

Every number on the command line goes through :func:`number` (any float form, ``-2e-1``
and ``-1.73e-17`` included, finite only) or a bounded variant (:func:`real`,
:func:`count`, :func:`seed`), so a bad value is one argparse error line naming the option
and the allowed range. :data:`NEGATIVE_NUMBER` is what the parser takes for a negative
number rather than an option (argparse's own pattern misses exponents).

The subcommands import these from here, and :mod:`dpra_pin.cli.main` imports the subcommands:
no import circle.
"""

from __future__ import annotations

import argparse
import math
import os
import re
from collections.abc import Callable, Sequence

import numpy as np

from ..errors import InputError
from ..files import check_output_file, check_path_text
from ..params import ACTUATOR_NAMES, Params, load_params, parse_overrides
from ..validation import MAX_SEED, check_actuators, int_from_text

__all__ = [
    "NEGATIVE_NUMBER",
    "actuators_from_args",
    "add_actuators",
    "add_count_option",
    "add_file_option",
    "add_flag",
    "add_json_option",
    "add_load_options",
    "add_numbers",
    "add_output_option",
    "add_params_options",
    "add_path_options",
    "add_payload_option",
    "add_plots_option",
    "add_real_option",
    "add_table_options",
    "add_xyz_option",
    "check_table_args",
    "count",
    "get_numbers",
    "model_from_args",
    "number",
    "params_from_args",
    "path",
    "path_from_args",
    "path_options_given",
    "real",
    "seed",
]

#: A command-line word taken for a value, not an option: every word that starts like a
#: negative number (``-2e-1``, ``-1.73e-17``, ``-.5``, ``-1_000``), and ``-inf`` / ``-nan``.
#: One that is not a number after all (``-1e``, ``-2x``) is then refused by :func:`number`
#: naming it, rather than as an unknown option or a missing argument.
NEGATIVE_NUMBER = re.compile(r"^-(?:\.?\d|inf$|infinity$|nan$)", re.IGNORECASE)


def number(text: str) -> float:
    """A finite float from any of Python's float forms (``1``, ``-2e-1``, ``.5``).

    Raises:
        argparse.ArgumentTypeError: Not a number, or NaN/inf.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


def _span(low, high, low_open, high_open, unit) -> str:
    left = "(" if low_open or low is None else "["
    right = ")" if high_open or high is None else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return f"{left}{lo}, {hi}{right}" + (f" {unit}" if unit else "")


def real(
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> Callable[[str], float]:
    """An argparse ``type``: a finite float within the bounds (the range is named)."""
    span = _span(low, high, low_open, high_open, unit)

    def parse(text: str) -> float:
        value = number(text)
        if (low is not None and (value < low or (low_open and value == low))) or (
            high is not None and (value > high or (high_open and value == high))
        ):
            raise argparse.ArgumentTypeError(f"{text}: must be in {span}")
        return value

    parse.__name__ = "number"
    return parse


def count(low: int, high: int, span: str | None = None) -> Callable[[str], int]:
    """An argparse ``type``: an integer in ``[low, high]`` (``1e3`` is read as 1000;
    :func:`dpra_pin.validation.int_from_text`).

    ``span`` words the range in the message (default ``"in [low, high]"``).
    """
    span = span or f"in [{low}, {high}]"

    def parse(text: str) -> int:
        try:
            return int_from_text(text, "count", low, high)
        except InputError:
            raise argparse.ArgumentTypeError(f"{text}: must be an integer {span}") from None

    parse.__name__ = "integer"
    return parse


def path(what: str) -> Callable[[str], str]:
    """An argparse ``type``: a file or folder path, checked as text
    (:func:`dpra_pin.files.check_path_text`: not empty, not ``-``, no line break, no
    over-long name), so ``--html ""`` is a usage error rather than no file."""

    def parse(text: str) -> str:
        try:
            check_path_text(text, what)
        except InputError as exc:
            raise argparse.ArgumentTypeError(exc.reason) from None
        return text

    parse.__name__ = "path"
    return parse


#: The argparse ``type`` of ``--seed``: an integer in [0, 2^63 - 1].
seed = count(0, MAX_SEED, ">= 0 (at most 2^63 - 1)")


def add_real_option(
    parser,
    option: str,
    low: float | None,
    high: float | None,
    *,
    unit: str,
    metavar: str,
    help: str,
    default: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> None:
    """Add ``option`` taking one number within ``[low, high]`` (:func:`real`) in ``unit``.

    Args:
        parser: A parser or an argument group.
        option: The option (e.g. ``"--step"``).
        low, high, unit, low_open, high_open: The bounds, as for :func:`real`.
        metavar, help, default: As for ``add_argument`` (``None``: not given).
    """
    kind = real(low, high, low_open=low_open, high_open=high_open, unit=unit)
    parser.add_argument(option, type=kind, default=default, metavar=metavar, help=help)


def add_count_option(
    parser, option: str, low: int, high: int, *, metavar: str, help: str, default: int | None = None
) -> None:
    """Add ``option`` taking one integer in ``[low, high]`` (:func:`count`)."""
    parser.add_argument(option, type=count(low, high), default=default, metavar=metavar, help=help)


def add_xyz_option(
    parser,
    option: str,
    kind: Callable[[str], float],
    help: str,
    *,
    metavar: tuple[str, str, str] = ("X", "Y", "Z"),
    default: list[float] | None = None,
) -> None:
    """Add ``option`` taking three numbers (a point or a vector, world axes) of type ``kind``
    (e.g. ``real(-1, 1, unit="m")``), named ``metavar`` in the usage."""
    parser.add_argument(option, nargs=3, type=kind, metavar=metavar, default=default, help=help)


def add_file_option(
    parser, option: str, metavar: str, help: str, *, what: str | None = None, **extra
) -> None:
    """Add ``option`` taking a file or folder path (:func:`path`, named ``what``, by
    default ``option``); ``extra`` goes to ``add_argument`` (e.g. ``nargs="?"`` for an
    optional positional)."""
    parser.add_argument(option, type=path(what or option), metavar=metavar, help=help, **extra)


def add_plots_option(parser, help: str) -> None:
    """Add ``--plots DIR``: the folder the plots are written into."""
    add_file_option(parser, "--plots", "DIR", help)


def add_output_option(
    parser, help: str, *, metavar: str = "FILE", required: bool = False, default: str | None = None
) -> None:
    """Add ``-o``/``--output`` taking a path (:func:`path`, named ``-o``)."""
    kind = path("-o")
    parser.add_argument(
        "-o", "--output", type=kind, default=default, metavar=metavar, required=required, help=help
    )


def add_flag(parser, option: str, help: str) -> None:
    """Add ``option``, a switch that takes no value (``False`` unless given)."""
    parser.add_argument(option, action="store_true", help=help)


def add_json_option(parser) -> None:
    """Add ``--json``: machine-readable output (one JSON document on stdout)."""
    add_flag(parser, "--json", "machine-readable output")


def add_payload_option(parser, default: float, help: str) -> None:
    """Add ``--payload KG``: a point mass at the tool point O6, kg, within
    ``[0, MAX_PAYLOAD]`` (:data:`dpra_pin.validation.MAX_PAYLOAD`)."""
    from ..validation import MAX_PAYLOAD

    add_real_option(
        parser, "--payload", 0.0, MAX_PAYLOAD, unit="kg", default=default, metavar="KG", help=help
    )


def add_load_options(
    parser: argparse.ArgumentParser,
    force: Sequence[float],
    moment: Sequence[float],
    payload: float,
) -> None:
    """Add ``--force FX FY FZ``, ``--moment MX MY MZ`` (the environment's wrench on the
    tool at O6, world axes) and ``--payload KG`` with their bounds and these defaults."""
    from ..validation import MAX_FORCE, MAX_MOMENT, MAX_PAYLOAD

    wrench = (
        ("--force", "F", MAX_FORCE, "N", force, "force on the tool at O6"),
        ("--moment", "M", MAX_MOMENT, "N m", moment, "moment on the tool"),
    )
    for option, letter, bound, unit, values, what in wrench:
        add_xyz_option(
            parser,
            option,
            real(-bound, bound, unit=unit),
            f"{what} by the environment, world axes "
            f"({unit}; default {' '.join(f'{v:g}' for v in values)})",
            metavar=tuple(letter + axis for axis in "XYZ"),
            default=[float(v) for v in values],
        )
    add_payload_option(
        parser, float(payload), f"point mass at O6 (kg, 0 to {MAX_PAYLOAD:g}; default {payload:g})"
    )


def add_path_options(parser: argparse.ArgumentParser, speed_help: str = "") -> None:
    """Add the straight tool path of the velocity control: ``--start X Y Z``, ``--end X
    Y Z``, ``--speed M_S``, ``--accel-time S`` and ``--profile trapezoid|s-curve``
    (defaults: the paper's experiment, :class:`~dpra_pin.control.velocity_control.LinePath`).

    Args:
        parser: The subcommand's parser.
        speed_help: More words for ``--speed``.
    """
    from ..control.profiles import PROFILES
    from ..control.velocity_control import (
        MAX_ACCEL_TIME,
        MAX_COORDINATE,
        MAX_SPEED,
        MIN_ACCEL_TIME,
        MIN_SPEED,
    )
    from ..paper import PATH

    group = parser.add_argument_group("the straight tool path (R = I)")
    coordinate = real(-MAX_COORDINATE, MAX_COORDINATE, unit="m")
    start, end = (" ".join(f"{v:g}" for v in p) for p in (PATH.start, PATH.end))
    add_xyz_option(group, "--start", coordinate, f"start of the tool point O6 (m; default {start})")
    add_xyz_option(group, "--end", coordinate, f"end of O6 (m; default {end})")
    add_real_option(
        group,
        "--speed",
        MIN_SPEED,
        MAX_SPEED,
        unit="m/s",
        metavar="M_S",
        help=f"cruise speed of the tool (m/s; default {PATH.speed:g}){speed_help}",
    )
    add_real_option(
        group,
        "--accel-time",
        MIN_ACCEL_TIME,
        MAX_ACCEL_TIME,
        unit="s",
        metavar="S",
        help=f"duration of each speed ramp (s; default {PATH.accel_time:g})",
    )
    group.add_argument(
        "--profile",
        choices=PROFILES,
        help="speed profile of the ramps: trapezoid (constant acceleration, the paper's) "
        "or s-curve (jerk-limited: constant jerk in each half ramp, continuous "
        "acceleration, twice the peak; same duration) (default: trapezoid)",
    )


def path_from_args(args: argparse.Namespace):
    """The :class:`~dpra_pin.control.velocity_control.LinePath` of
    :func:`add_path_options` (what is not given is the paper's).

    Raises:
        InputError: The path is refused (start = end, too fast for its length).
    """
    from ..control.velocity_control import LinePath

    base = LinePath()
    return LinePath(
        start=tuple(args.start) if args.start else base.start,
        end=tuple(args.end) if args.end else base.end,
        speed=args.speed if args.speed is not None else base.speed,
        accel_time=args.accel_time if args.accel_time is not None else base.accel_time,
        rotation=base.rotation,
        profile=args.profile or base.profile,
    )


def path_options_given(args: argparse.Namespace) -> list[str]:
    """The options of :func:`add_path_options` given, ``--speed`` apart."""
    names = ("start", "end", "accel_time", "profile")
    return [f"--{n.replace('_', '-')}" for n in names if getattr(args, n) is not None]


def add_params_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--params YAML`` and ``--set NAME=VALUE`` to a subcommand."""
    group = parser.add_argument_group("design parameters")
    add_file_option(
        group, "--params", "YAML", "a YAML file of parameters (SI) overriding the defaults (once)"
    )
    group.add_argument(
        "--set",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override one parameter, SI units (repeatable, each name once), e.g. --set cp=0.03",
    )


def params_from_args(args: argparse.Namespace) -> Params:
    """The validated parameters named by ``--params`` and ``--set``."""
    overrides = parse_overrides(getattr(args, "overrides", []))
    return load_params(getattr(args, "params", None), overrides)


def add_numbers(
    parser: argparse.ArgumentParser,
    names: Sequence[str],
    help: str | Sequence[str],
    *,
    optional: bool = False,
) -> None:
    """Add one float positional per name (so a missing one is named in the error).

    Args:
        parser: The subcommand's parser.
        names: The positionals' names (their metavar is the name in capitals).
        help: One help text for each name, or one text shown once for all of them.
        optional: The positionals may be left out (``--csv`` instead); then
            :func:`check_table_args` names the missing ones.
    """
    helps = [help] * len(names) if isinstance(help, str) else list(help)
    extra = {"nargs": "?", "default": None} if optional else {}
    for k, name in enumerate(names):
        text = helps[k] if not isinstance(help, str) or k == 0 else argparse.SUPPRESS
        parser.add_argument(name, type=number, metavar=name.upper(), help=text, **extra)


def add_table_options(parser: argparse.ArgumentParser, columns: str) -> None:
    """Add ``--csv IN`` and ``-o OUT``: the command over every row of a CSV file."""
    group = parser.add_argument_group("batch over a CSV file")
    add_file_option(
        group,
        "--csv",
        "IN",
        f"solve every row of IN (columns {columns}, by a header or in this order) "
        "instead of the positionals; needs -o",
    )
    add_output_option(
        group,
        "the CSV file written with --csv (atomically; 'wrote OUT' on stderr)",
        metavar="OUT",
    )


def check_table_args(args: argparse.Namespace, names: Sequence[str]) -> bool:
    """Whether the command runs over a table (``--csv``), after checking that the
    positionals and ``--csv``/``-o`` agree (and that OUT can be written).

    Raises:
        InputError: Positionals with ``--csv``, ``--csv`` without ``-o`` or ``-o``
            without ``--csv``, missing positionals, or an OUT that cannot be written.
    """
    given = [n for n in names if getattr(args, n) is not None]
    if args.csv is None:
        if args.output is not None:
            raise InputError("-o", args.output, "is the output of --csv: give --csv IN too")
        if len(given) < len(names):
            missing = ", ".join(n.upper() for n in names if getattr(args, n) is None)
            raise InputError(
                "arguments",
                None,
                f"the following arguments are required: {missing} (or --csv IN -o OUT)",
            )
        return False
    if given:
        raise InputError("--csv", args.csv, "takes no positional values: the rows come from IN")
    if args.output is None:
        raise InputError("--csv", args.csv, "needs -o OUT, the CSV file to write")
    out = check_output_file(args.output, "-o")
    try:
        same = os.path.samefile(args.csv, out)
    except OSError:
        same = False
    if same:
        raise InputError("-o", args.output, "is the input file: give another OUT")
    return True


def get_numbers(args: argparse.Namespace, names: Sequence[str]) -> list[float]:
    """The positionals added by :func:`add_numbers`, in order."""
    return [getattr(args, name) for name in names]


_ACTUATOR_HELP = "leg lengths L1..L5 (m), roll theta6 (rad)"
_ACTUATOR_HELPS = [f"length of leg {i} (m)" for i in range(1, 6)] + ["roll theta6 (rad)"]


def add_actuators(parser, option: str | None = None, *, optional: bool = False) -> None:
    """Add the six actuator values ``L1..L5 (m), theta6 (rad)``.

    Args:
        parser: A parser or an argument group.
        option: ``None``: six positionals (each named in a usage error); else an
            optional flag (e.g. ``"--actuators"``) taking the six values.
        optional: The positionals may be left out (:func:`add_numbers`).
    """
    if option is None:
        add_numbers(parser, ACTUATOR_NAMES, _ACTUATOR_HELPS, optional=optional)
    else:
        parser.add_argument(
            option,
            nargs=6,
            type=number,
            dest="actuators",
            metavar=tuple(n.upper() for n in ACTUATOR_NAMES),
            help=_ACTUATOR_HELP,
        )


def model_from_args(args: argparse.Namespace):
    """The parameters of ``--params``/``--set``, the actuator values of
    :func:`add_actuators` checked against their strokes, and the loaded model:
    ``(params, actuators, model)``."""
    from ..model.robot import load

    params = params_from_args(args)
    return params, actuators_from_args(args, params), load(params)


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
