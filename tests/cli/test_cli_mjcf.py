"""The command line of the tests of ``test_mjcf.py``: ``main([...])`` and its output."""

import pytest

from dpra_pin.cli import main

mujoco = pytest.importorskip("mujoco")


def test_cli_writes_the_file_atomically(tmp_path, capsys):
    out = tmp_path / "sub" / "dpra.xml"
    assert main(["mjcf", "-o", str(out), "--actuators", "motor", "--payload", "5"]) == 0
    assert capsys.readouterr().err == f"wrote {out}\n"
    assert [p.name for p in out.parent.iterdir()] == ["dpra.xml"]
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.body_mass[m.body("tool").id] == 5.0
    assert main(["mjcf", "--actuators", "nonsense"]) == 2
    assert main(["mjcf", "--payload", "-1"]) == 2
    assert capsys.readouterr().err.count("\n") == 2
