"""Every command line of the README runs as written, from a fresh clone's root.

The lines are read from the README's command block; each runs through ``main([...])``
in a temporary folder that holds what a clone has there (the example parameter file), so
a line that needs a file the repository does not ship, or a folder it does not create,
fails here. The live ``dpra view`` line gets ``--no-wait``.
"""

import shlex
import shutil
from pathlib import Path

import pytest

from dpra_pin.cli import main

ROOT = Path(__file__).resolve().parents[2]
SLOW = (
    "dpra check",
    "dpra bench",
    "dpra workspace",
    "dpra sweep",
    "dpra simulate",
    "dpra torques",
    "dpra view",
)
#: Slow too (issue 20: make quick within 30 s of CPU): the calibration lines and the lines
#: that read what they wrote, so that a quick run never reads a file it did not write.
SLOW_PARTS = ("dpra calibrate", "out/poses", "out/calibrated.yaml")


def _lines() -> list[str]:
    text = (ROOT / "README.md").read_text()
    block = text.split("## Command line", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    return [ln.split("#", 1)[0].strip() for ln in block.splitlines() if ln.startswith("dpra ")]


def _marks(line: str) -> list:
    marks = []
    if "--screenshot" in line:
        marks.append(pytest.mark.browser)
    if line.startswith(SLOW) or any(part in line for part in SLOW_PARTS):
        marks.append(pytest.mark.slow)
    return marks


LINES = _lines()


def test_the_readme_has_its_command_lines():
    assert len(LINES) >= 15 and any(ln.startswith("dpra view") for ln in LINES)


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A folder laid out like a clone's root for the README's lines, shared by all of
    them in README order (a later line may use an earlier one's output)."""
    root = tmp_path_factory.mktemp("clone")
    shutil.copytree(ROOT / "examples", root / "examples")
    return root


@pytest.mark.parametrize("line", [pytest.param(ln, marks=_marks(ln), id=ln[:60]) for ln in LINES])
def test_readme_line_runs(line, clone, monkeypatch, capsys):
    monkeypatch.chdir(clone)
    argv = shlex.split(line)[1:]
    if argv[0] == "view" and not {"--html", "--screenshot", "--no-wait"} & set(argv):
        argv.append("--no-wait")
    if argv[0] == "view" and "--animate" in argv:
        csv = argv[argv.index("--animate") + 1]
        if csv.endswith(".csv") and not (clone / csv).exists():  # made by an earlier line
            assert main(["simulate", "--period", "0.01", "--csv", csv]) == 0
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 0, err
    assert "Traceback" not in err
