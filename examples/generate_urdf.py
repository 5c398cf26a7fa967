"""Generate the DPRA's open-tree URDF, with one parameter overridden, and load it.

Usage: python examples/generate_urdf.py [OUTPUT_DIR]   (writes OUTPUT_DIR/dpra.urdf,
default out/dpra.urdf)
"""

import sys
from pathlib import Path

import pinocchio as pin

from dpra_pin import load_params
from dpra_pin.model.description import write_urdf

out = (Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out")) / "dpra.urdf"
params = load_params(overrides={"d6": 0.15})  # a longer tool than the default 0.1 m
write_urdf(out, params)
model = pin.buildModelFromUrdf(str(out))
print(f"wrote {out}: {model.nq} joints, {len(model.frames)} frames")
