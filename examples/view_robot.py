"""Show the DPRA in meshcat, save a self-contained HTML page and, with Chromium, a PNG.

Usage: ``python examples/view_robot.py [OUTPUT_DIR]`` (default: ``out/``).
It does not block: the meshcat server is stopped before the script ends. For an
interactive viewer, run ``dpra view`` and open the URL it prints.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from dpra_pin import BrowserNotFoundError
from dpra_pin.model.home import home_actuators
from dpra_pin.model.robot import load
from dpra_pin.viewer import show


def main(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    dm = load()
    home = home_actuators(dm=dm)
    print("home actuators (m, rad):", home.round(6).tolist())
    tilted = home + np.array([0.06, -0.04, 0.0, 0.03, -0.03, 0.6])
    with show(dm, actuators=tilted) as dv:
        print("viewer at", dv.url)
        html_path = out_dir / "dpra.html"
        html_path.write_text(dv.static_html(), encoding="utf-8")
        print("wrote", html_path)
        try:
            print("wrote", dv.screenshot(out_dir / "dpra.png"))
        except BrowserNotFoundError as exc:
            print("no screenshot:", exc)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out"))
