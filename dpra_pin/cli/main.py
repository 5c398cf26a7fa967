"""The ``dpra`` command line: one subcommand per use.

Every subcommand lives in :mod:`dpra_pin.cli.commands` (their shared options in
:mod:`dpra_pin.cli.options`, re-exported here); this module builds the parser and
turns what can go wrong into one line on stderr, never a traceback:

* a bad argument or a library error (:class:`~dpra_pin.errors.DpraError`): ``dpra
  COMMAND: error: ...``, exit status 2;
* stdout that cannot be written (a full device, a closed pipe): the same, exit 2;
* Ctrl-C (SIGINT) and SIGTERM, whenever they arrive (:mod:`dpra_pin.cli.signals`):
  ``dpra COMMAND: interrupted``, exit status 130, or ``dpra COMMAND: terminated``, 143
  (files are written atomically, so none is left half-written; temporary files, worker
  processes and the browser are removed on the way out);
* an option given twice that takes one value (``--params A --params B``): a usage
  error (options that collect values, ``--set`` and ``--vary``, may repeat; a flag
  repeated means the same as once);
* each warning (:class:`~dpra_pin.errors.DpraWarning`, e.g. an ill-conditioned result):
  one ``dpra COMMAND: warning: ...`` line after the command's output (none when the
  command fails: the error line is then the only one).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import math
import os
import signal
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from ..errors import DpraError, DpraWarning, OutputError
from . import signals
from .commands import COMMANDS
from .options import NEGATIVE_NUMBER

__all__ = ["build_parser", "main"]


class _HelpFormatter(argparse.HelpFormatter):
    """Help with the default of every option that has one, printed once: appended as
    ``(default: X)`` unless the text already gives it; numbers in ``%g`` form, angles
    (metavar ``RAD``) in rad with degrees beside."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or default is None
            or default is False
            or default is argparse.SUPPRESS
            or default == []
            or action.option_strings == []
        ):
            return text
        return f"{text} (default: {_default_text(action).replace('%', '%%')})"


def _default_text(action: argparse.Action) -> str:
    """An option's default as its help shows it."""
    default = action.default
    if isinstance(default, float):
        if action.metavar == "RAD":
            return f"{default:.6g} rad = {math.degrees(default):.6g} deg"
        return f"{default:.6g}"
    return str(default)


class _StoreOnce(argparse.Action):
    """argparse's ``store``, but an option given twice is a usage error: ``--params A
    --params B`` would otherwise use B alone, silently."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        if option_string is not None:
            given = vars(namespace).setdefault("_options_given", set())
            if self.dest in given:
                parser.error(f"argument {option_string}: given twice; give it once")
            given.add(self.dest)
        setattr(namespace, self.dest, values)


class _Version(argparse.Action):
    """``--version``: the version read (from the package metadata) only when asked."""

    def __init__(
        self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None
    ):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        from .. import __version__

        sys.stdout.write(f"dpra_pin {__version__}\n")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr, exit status 2,
    which takes every word that starts like a negative number (``-2e-1``, and ``-1e``,
    refused then as a bad number) for a value, not an option, and refuses an option
    given twice (:class:`_StoreOnce`)."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER
        self.register("action", None, _StoreOnce)
        self.register("action", "store", _StoreOnce)

    def error(self, message: str) -> NoReturn:
        message = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _command_in(argv: Sequence[str]) -> str | None:
    """The subcommand named by ``argv``: its first word that is not an option."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def build_parser(argv: Sequence[str] = ()) -> argparse.ArgumentParser:
    """The ``dpra`` parser: every subcommand listed, the one ``argv`` names built whole."""
    parser = _Parser(
        prog="dpra",
        description="Double Parallel Robot Arm (Lee and Park 1998) with Pinocchio. SI units "
        "(m, rad, N, N m, kg) in and out; human tables add mm and degrees.",
        epilog="environment: DPRA_CHROMIUM=/path/to/chromium selects the browser of "
        "'dpra view --screenshot' (when set, the only one tried; default: chromium, "
        "chromium-browser or google-chrome on PATH). Progress bars go to stderr when it "
        "is a terminal, never with --json. An option that takes one value is given once. "
        "Exit status: 0 done, 1 a failed check, 2 bad input, 130 Ctrl-C, 143 SIGTERM.",
    )
    parser.add_argument("--version", action=_Version, help="show the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    chosen = _command_in(argv)
    for name, help_text in COMMANDS.items():
        if name != chosen:
            sub.add_parser(name, help=help_text)  # listed; built when it runs
            continue
        module = importlib.import_module(f"{__package__}.commands.{name}")
        command = sub.add_parser(name, help=help_text, description=module.DESCRIPTION)
        module.configure(command)
        command.set_defaults(func=module.run)
    return parser


class _Output:
    """``sys.stdout`` during a command: a failed write or flush (a full device, a closed
    pipe) becomes an :class:`OutputError`."""

    def __init__(self, stream) -> None:
        self._stream = stream
        self.failed = False

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except OSError as exc:
            self.failed = True
            raise OutputError("stdout", exc.strerror or str(exc)) from None

    def flush(self) -> None:
        try:
            self._stream.flush()
        except OSError as exc:
            self.failed = True
            raise OutputError("stdout", exc.strerror or str(exc)) from None

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def _discard_stdout(stream) -> None:
    """After a failed write to the process's own stdout, point it at /dev/null so that
    the interpreter's final flush does not print a second error."""
    if stream is not sys.__stdout__:
        return
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, stream.fileno())
        os.close(devnull)


def _warning_lines(command: str, caught: list) -> list[str]:
    """One line per distinct warning recorded while the command ran."""
    lines: list[str] = []
    for w in caught:
        text = " ".join(str(w.message).split())
        if not issubclass(w.category, DpraWarning):
            text = f"{w.category.__name__}: {text}"
        line = f"dpra {command}: warning: {text}\n"
        if line not in lines:
            lines.append(line)
    return lines


def _say(text: str) -> None:
    """Write to stderr, if there is one (``2>&-`` closes it: then say nothing)."""
    stream = sys.stderr
    if stream is None:
        return
    with contextlib.suppress(OSError, ValueError):
        stream.write(text)
        stream.flush()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI.

    Args:
        argv: Arguments without the program name; ``None`` reads ``sys.argv``.

    Returns:
        The exit status: 0 on success, 1 when a check fails, 2 on bad input (or output
        that cannot be written), 130 when interrupted (SIGINT), 143 when terminated
        (SIGTERM).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_in(argv)
    with signals.handled():
        received = None
        try:
            status, message = _run(argv)
        except KeyboardInterrupt:
            received = signal.SIGINT
        except signals.Terminated:
            received = signal.SIGTERM
        except BaseException:
            if signals.received() is None:
                raise
        received = signals.received() or received  # a signal tells, whatever happened since
        if received is not None:
            status = signals.EXIT_STATUS[received]
            message = f"dpra {command or ''}: {signals.MESSAGES[received]}\n".replace(" :", ":")
        if message:
            _say(message)
    return status


def _run(argv: list[str]) -> tuple[int, str | None]:
    """Parse and run: ``(exit status, the error line or None)``; the warning lines and
    a failed stdout are dealt with here."""
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors (already printed)
        return int(exc.code or 0), None
    if signals.received() is not None:  # during the imports of the command's module
        return 130, None
    stdout = sys.stdout
    if stdout is None:  # started with stdout closed (>&-)
        return 2, f"dpra {args.command}: error: cannot write to stdout: it is closed\n"
    out = sys.stdout = _Output(stdout)
    status, message = 0, None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DpraWarning)
        try:
            status = args.func(args)
            out.flush()
        except DpraError as exc:
            status, message = 2, f"dpra {args.command}: error: {' '.join(str(exc).split())}\n"
        except MemoryError:
            status, message = 2, f"dpra {args.command}: error: out of memory\n"
        finally:
            sys.stdout = stdout
    if out.failed:
        _discard_stdout(stdout)
    if message is None:
        for line in _warning_lines(args.command, caught):
            _say(line)
    return int(status or 0), message
