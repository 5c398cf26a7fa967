"""``dpra COMMAND --help``: every default printed once, numbers short, angles in rad
with degrees beside; checked against the parsers' own defaults."""

import argparse
import math
import re

import pytest

from dpra_pin.cli import main
from dpra_pin.cli.commands import COMMANDS
from dpra_pin.cli.main import build_parser


def _help(capsys, command):
    with pytest.raises(SystemExit) as exc:  # argparse exits after --help
        build_parser([command]).parse_args([command, "--help"])
    assert exc.value.code == 0
    return " ".join(capsys.readouterr().out.split())


def _actions(command):
    parser = build_parser([command])
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[command]._actions


@pytest.mark.parametrize("command", list(COMMANDS))
def test_each_default_is_printed_once(command, capsys):
    text = _help(capsys, command)
    # a value in brackets right before "(default: ...)" is the default typed twice
    assert not re.search(r"\(([^()]*)\) \(default: \1\)", text), text
    assert not re.search(r"default[^()]*\(default:", text), text
    # no default in full float precision (0.008726646259971648)
    assert not re.search(r"\(default: [-0-9.e]{12,}", text), text
    for action in _actions(command):
        d = action.default
        if isinstance(d, float) and action.option_strings and "default" not in (action.help or ""):
            shown = (
                f"{d:.6g} rad = {math.degrees(d):.6g} deg"
                if action.metavar == "RAD"
                else f"{d:.6g}"
            )
            assert f"(default: {shown})" in text, (action.option_strings, text)
            assert float(shown.split()[0]) == pytest.approx(d, rel=1e-5)


def test_zero_defaults_are_shown(capsys):
    text = _help(capsys, "sweep")
    assert "seed of the sample and of the points (default: 0)" in text
    assert "(default: 0.00872665 rad = 0.5 deg)" in text


def test_help_exits_0_through_main(capsys):
    assert main(["dk", "--help"]) == 0
    assert "--method {paper,newton,pinocchio}" in " ".join(capsys.readouterr().out.split())
