"""Every example script runs to completion and writes only into ``out/`` (or into the
folder given as its argument): never into the working directory itself, nor into the
repository's ``examples/``.

Each runs as ``python examples/NAME.py [ARG]`` would (``__name__ == "__main__"``, its own
``sys.argv`` and working directory, its folder first on ``sys.path``), in this process: a
fresh interpreter per run spent more on importing numpy, Pinocchio and matplotlib (about
1.5 s of CPU each) than most scripts spend on their work. Each run gets a fresh
namespace; the figures it leaves open are closed.
"""

import os
import runpy
import sys
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")  # as a script run without a display
import matplotlib.pyplot as plt

from dpra_pin import BrowserNotFoundError
from dpra_pin.viewer import find_chromium

EXAMPLES_DIR = Path(__file__).parents[2] / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.glob("*.py"))


def _files(folder: Path) -> set[Path]:
    return {p.relative_to(folder) for p in folder.rglob("*") if p.is_file()}


def _snapshot(folder: Path) -> dict[Path, int]:
    return {p: p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


def _run(script: Path, cwd: Path, *args: str) -> None:
    old_cwd, old_argv, old_path = os.getcwd(), sys.argv, list(sys.path)
    os.chdir(cwd)
    sys.argv = [str(script), *args]
    sys.path.insert(0, str(script.parent))  # as python puts the script's folder
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as exc:  # a script may end with sys.exit(0)
        assert exc.code in (None, 0), exc
    finally:
        os.chdir(old_cwd)
        sys.argv = old_argv
        sys.path[:] = old_path
        plt.close("all")


@pytest.fixture(scope="module")
def run_into_folder(tmp_path_factory):
    """``run(script) -> (cwd, folder)``: the script run from an empty working directory
    with a folder given as its argument; each script once per module (the measurements
    example's run serves both tests that need it)."""
    runs: dict[str, tuple[Path, Path]] = {}

    def run(script: Path) -> tuple[Path, Path]:
        if script.name not in runs:
            root = tmp_path_factory.mktemp(script.stem)
            (root / "again").mkdir()
            _run(script, root / "again", str(root / "given"))
            runs[script.name] = (root / "again", root / "given")
        return runs[script.name]

    return run


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs_and_writes_into_out(script, tmp_path, run_into_folder):
    before = _snapshot(EXAMPLES_DIR)
    work = tmp_path / "work"
    work.mkdir()
    _run(script, work)
    written = _files(work)
    assert all(p.parts[0] == "out" for p in written), sorted(map(str, written))
    assert _snapshot(EXAMPLES_DIR) == before  # the repository's examples untouched
    if not written:
        return
    # with a folder given, everything goes there instead (relative to out/'s layout)
    again, folder = run_into_folder(script)
    assert not _files(again), sorted(map(str, _files(again)))
    given = _files(folder)
    assert {p.name for p in given} == {p.name for p in written}
    if script.name == "view_robot.py":  # the page holds the scene; with Chromium, a PNG
        _check_view_robot(folder)


def _check_view_robot(folder: Path) -> None:
    assert (folder / "dpra.html").stat().st_size > 500_000
    try:
        find_chromium()
    except BrowserNotFoundError:
        return
    assert (folder / "dpra.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_the_measurements_example_makes_the_tracked_file(run_into_folder):
    """``examples/measurements.csv`` is what ``calibration_measurements.py`` writes."""
    _, folder = run_into_folder(EXAMPLES_DIR / "calibration_measurements.py")
    made = (folder / "measurements.csv").read_text()
    assert made == (EXAMPLES_DIR / "measurements.csv").read_text()
