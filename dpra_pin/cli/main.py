"""The ``dpra`` command line: one subcommand per use.

Every subcommand lives in :mod:`dpra_pin.cli.commands` (their shared options in
:mod:`dpra_pin.cli.options`, re-exported here); this module builds the parser and
turns what can go wrong into one line on stderr, never a traceback:

* a bad argument or a library error (:class:`~dpra_pin.errors.DpraError`): ``dpra
  COMMAND: error: ...``, exit status 2;
* stdout that cannot be written (a full device, a closed pipe): the same, exit 2;
* Ctrl-C: ``dpra COMMAND: interrupted``, exit status 130 (files are written atomically,
  so none is left half-written);
* each warning (:class:`~dpra_pin.errors.DpraWarning`, e.g. an ill-conditioned result):
  one ``dpra COMMAND: warning: ...`` line after the command's output (none when the
  command fails: the error line is then the only one).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from .. import __version__
from ..errors import DpraError, DpraWarning, OutputError
from .commands import COMMANDS
from .options import NEGATIVE_NUMBER

__all__ = ["build_parser", "main"]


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
    """An argument parser whose usage errors are one line on stderr, exit status 2, and
    which takes every negative number (``-2e-1`` too) for a value, not an option."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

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
        "'dpra view --screenshot' (default: chromium, chromium-browser or google-chrome on "
        "PATH). Progress bars go to stderr when it is a terminal, never with --json.",
    )
    parser.add_argument("--version", action="version", version=f"dpra_pin {__version__}")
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


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI.

    Args:
        argv: Arguments without the program name; ``None`` reads ``sys.argv``.

    Returns:
        The exit status: 0 on success, 1 when a check fails, 2 on bad input (or output
        that cannot be written), 130 when interrupted.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors (already printed)
        return int(exc.code or 0)
    except KeyboardInterrupt:
        sys.stderr.write("dpra: interrupted\n")
        return 130
    stdout = sys.stdout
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
        except KeyboardInterrupt:
            status, message = 130, f"dpra {args.command}: interrupted\n"
        finally:
            sys.stdout = stdout
    if out.failed:
        _discard_stdout(stdout)
    if message is None:
        for line in _warning_lines(args.command, caught):
            sys.stderr.write(line)
    else:  # the error alone: one line
        sys.stderr.write(message)
    return int(status or 0)
