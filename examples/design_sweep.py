"""A small design sweep: how the radius of the Base-1 anchors, rB1, moves the workspace,
the conditioning and the motor torques (coarse steps, so it runs in seconds).

The full sweep of the paper's design neighbourhood, on all cores or a Dask cluster, is
``dpra sweep --vary rB1=0.2:0.3:11 --vary cp=0.0:0.04:5`` (docs/sweep.md).

Usage: python examples/design_sweep.py
"""

import math

from dpra_pin.sweep.analysis import pareto_designs
from dpra_pin.sweep.designs import VaryRange, design_grid
from dpra_pin.sweep.evaluation import SweepSettings
from dpra_pin.sweep.run import run_sweep

designs = design_grid([VaryRange.parse("rB1=0.2:0.3:5")])
settings = SweepSettings(step=0.04, angle_step=math.radians(2.0), points=30)
# workers=0: in this process; leave it out to use every core (needs dpra_pin[dask])
results = run_sweep(designs, settings=settings, workers=0)
front = pareto_designs(results)
print(
    f"{'rB1 (m)':>8} {'volume (m^3)':>13} {'area (rad^2)':>13} {'cond(J)':>8} {'torque (N m)':>13}"
)
for r, on_front in zip(results, front, strict=True):
    m = r.metrics
    print(
        f"{r.values['rB1']:8.3f} {m['positional_volume_m3']:13.4f} "
        f"{m['orientational_area_rad2']:13.4f} {m['jacobian_cond_median']:8.2f} "
        f"{m['motor_torque_max_Nm']:13.2f}" + ("  Pareto" if on_front else "")
    )
