"""The command line of the tests of ``test_description.py``: ``main([...])`` and its output."""

import pytest

from dpra_pin.cli import main


def test_cli_urdf_stdout_and_file(tmp_path, capsys):
    assert main(["urdf"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("<?xml") and "leg5_prismatic" in out
    target = tmp_path / "x.urdf"
    assert main(["urdf", "-o", str(target), "--set", "cp=0.025"]) == 0
    assert "0 0 0.025" in target.read_text()


@pytest.mark.parametrize(
    "argv",
    [
        ["urdf", "--set", "cp=abc"],
        ["urdf", "--set", "cp=-1"],
        ["urdf", "--set", "nope=1"],
        ["urdf", "--set", "L13_min=2"],
        ["urdf", "--params", "/no/such.yaml"],
        ["urdf", "--frobnicate"],
    ],
)
def test_cli_urdf_bad_input_is_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err and "Traceback" not in err
