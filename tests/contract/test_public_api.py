import subprocess
import sys

import dpra_pin


def test_all_names_exist():
    assert dpra_pin.__version__
    missing = [n for n in dpra_pin.__all__ if not hasattr(dpra_pin, n)]
    assert missing == []
    assert issubclass(dpra_pin.NoAssemblyError, dpra_pin.DpraError)


def test_python_m_runs_the_cli():
    out = subprocess.run(
        [sys.executable, "-m", "dpra_pin", "--version"], capture_output=True, text=True
    )
    assert out.returncode == 0 and out.stdout.startswith("dpra_pin ")
