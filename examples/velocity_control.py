"""The paper's velocity-control experiment (Fig. 13, 14): full vs simplified Jacobian.

Usage: python examples/velocity_control.py [OUTPUT_DIR]   (plots and trajectory.csv,
default out/)
"""

import sys
from pathlib import Path

import dpra_pin
from dpra_pin.control.plots import plot_simulation
from dpra_pin.control.velocity_control import simulate, write_csv
from dpra_pin.paper import PERIODS

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")
params = dpra_pin.load_params()
for kind, period in PERIODS.items():  # each Jacobian at the paper's cycle time
    result = simulate(params, jacobian=kind, period=period)
    s = result.summary()
    print(
        f"{kind:<10} T = {period * 1e3:.2f} ms: path deviation max "
        f"{s['max_deviation_m'] * 1e3:.3f} mm, RMS {s['rms_deviation_m'] * 1e3:.3f} mm"
    )
    plot_simulation(result, out)
write_csv(simulate(params), out / "trajectory.csv")  # full Jacobian, 1 ms
print(f"plots and trajectory.csv in {out}; play it with: dpra view --animate {out}/trajectory.csv")
