"""The control cycle as plain C (`dpra codegen`): write the kernel of a calibrated design,
compile it where a C compiler is present and run one cycle through ctypes beside the
Python's.

Usage: python examples/realtime_kernel.py [OUTPUT_DIR]   (writes the kernel there,
default out/kernel/)
"""

import sys
from pathlib import Path

import numpy as np

from dpra_pin import direct_kinematics, load_params, velocity_jacobian
from dpra_pin.codegen.build import build_kernel, find_compiler
from dpra_pin.codegen.files import write_kernel

params = load_params(overrides={"leg2_base_dx": 0.002, "leg4_offset": -0.001})
folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out") / "kernel"
kernel, paths = write_kernel(params, folder)
print(f"wrote {', '.join(p.name for p in paths)}: {kernel.lines} lines, {kernel.size_bytes} bytes")

a = np.array([0.95, 0.90, 1.00, 0.70, 0.74, 0.3])  # L1..L5 (m), theta6 (rad)
twist = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])  # 200 mm/s along x
dk = direct_kinematics(params, a)
da = velocity_jacobian(params, dk.central_joints) @ twist
print(f"Python: da = {da}")
if find_compiler() is None:
    print(f"no C compiler: see {folder}/dpra_kernel_test.c to check the kernel elsewhere")
else:
    c = build_kernel(params).control_cycle(a, twist)
    print(f"C:      da = {c.da}, status {c.status}")
    print(f"largest difference {np.abs(c.da - da).max():.1e} m/s")
