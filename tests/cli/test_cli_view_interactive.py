"""``dpra view --interactive`` through ``main([...])``: bad input and the printed URL."""

from __future__ import annotations

import pytest

from dpra_pin.cli.main import main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--port", "0"], "--interactive"),
        (["--interactive", "--html", "v.html"], "--html"),
        (["--interactive", "--animate", "demo"], "--animate"),
        (["--interactive", "--size", "100", "100"], "--size"),
        (["--interactive", "--port", "70000"], "--port"),
        (["--interactive", "--actuators", "2", "0.9", "0.9", "0.7", "0.7", "0"], "L1"),
        (["--interactive", "--pose", "0", "0", "0.3", "0", "0", "0"], "unreachable"),
    ],
)
def test_cli_interactive_bad_input_is_one_line_exit_2(argv, message, capsys):
    assert main(["view", *argv]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and message in lines[-1], captured.err
    assert "http" not in captured.out


def test_cli_interactive_no_wait_builds_it_and_exits(capsys):
    assert (
        main(["view", "--interactive", "--no-wait", "--pose", "0.05", "0", "1.7", "0", "0", "0"])
        == 0
    )
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
