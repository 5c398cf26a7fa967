"""Workspace figures of the DPRA and the comparison Stewart platform (paper, Fig. 7-12).

Usage: ``python examples/workspace_plots.py [OUT_DIR] [--fine]``. Writes PNG and SVG
files into ``OUT_DIR`` (default ``out/workspace_plots``) and prints the volumes and areas.
The default grids are coarse so that the script runs in a few seconds; ``--fine`` uses
the library defaults (the figures of ``docs/workspace.md``).
"""

import math
import sys
from pathlib import Path

from dpra_pin import workspace as ws
from dpra_pin.params import load_params
from dpra_pin.workspace.plots import plot_all


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    fine = "--fine" in sys.argv[1:]
    out = Path(args[0]) if args else Path("out") / "workspace_plots"
    params = load_params()
    layout = ws.StewartLayout()
    step = 0.01 if fine else 0.03
    dpra, dpra_lim = ws.positional_workspace(params, step)
    sp, _ = ws.stewart_positional_workspace(params, layout, step)
    sec = ws.positional_section(params, 0.83, 0.002 if fine else 0.006)
    orient = ws.orientational_workspace(params, step=math.radians(0.25 if fine else 1.0))
    print(
        f"DPRA positional volume {dpra.volume:.4f} m^3 (step {step} m), with joint limits "
        f"{dpra_lim.volume:.4f} m^3; height {dpra.height:.3f} m, width {dpra.width:.3f} m"
    )
    print(f"section z = 0.83 m: {sec.area:.4f} m^2")
    print(
        "orientational: theta4 {:.1f}..{:.1f} deg, theta5 {:.1f}..{:.1f} deg, {:.3f} rad^2".format(
            *map(math.degrees, orient.a_range), *map(math.degrees, orient.b_range), orient.area
        )
    )
    print(f"Stewart positional volume {sp.volume:.4f} m^3 (beta_B = beta_P = 15 deg)")
    kw = (
        {} if fine else {"section_step": 0.006, "angle_step": math.radians(1.0), "cloud_step": 0.04}
    )
    for path in plot_all(params, out, layout=layout, **kw):
        print("wrote", path)


if __name__ == "__main__":
    main()
