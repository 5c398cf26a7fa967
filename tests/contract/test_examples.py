"""Every example script runs to completion.

Each runs as ``python examples/NAME.py`` would (``__name__ == "__main__"``, its own
``sys.argv``, from a temporary folder), in this process: a fresh interpreter per script
spent more on importing numpy, Pinocchio and matplotlib (about 1.5 s of CPU each) than
most scripts spend on their work. One script's state cannot reach the next: each gets a
fresh namespace, and the figures it leaves open are closed.
"""

import runpy
import sys
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")  # as a script run without a display
import matplotlib.pyplot as plt

EXAMPLES = sorted((Path(__file__).parents[2] / "examples").glob("*.py"))


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", [str(script)])
    monkeypatch.syspath_prepend(str(script.parent))  # as python puts the script's folder
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as exc:  # a script may end with sys.exit(0)
        assert exc.code in (None, 0), exc
    finally:
        plt.close("all")
