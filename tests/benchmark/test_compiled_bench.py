"""``dpra bench``'s ``compiled`` section: the kernel timed in a C harness (a smoke test:
every figure is there and consistent; no speed is asserted)."""

import numpy as np
import pytest

from dpra_pin.benchmark.compiled import KINDS, measure_compiled
from dpra_pin.benchmark.table1 import compiled_lines, control_cycle
from dpra_pin.codegen import generate_kernel
from dpra_pin.codegen.build import find_compiler
from dpra_pin.kinematics import direct_kinematics
from dpra_pin.workspace.sampling import sample_actuators


@pytest.mark.slow
@pytest.mark.skipif(find_compiler() is None, reason="no C compiler (.ci/run installs gcc)")
def test_compiled_section_has_every_figure(params):
    A = sample_actuators(params, 5, np.random.default_rng(0))
    thetas = np.array([direct_kinematics(params, a).central_joints for a in A])
    calls = []
    out = measure_compiled(
        params,
        A + 1e-5,
        thetas,
        (0.2, 0.0, 0.0, 0.0, 0.0, 0.0),
        reps=20,
        rounds=2,
        python_cycle=control_cycle(params),
        pinocchio_warm=[lambda a=a: calls.append(a) for a in A],
        python_reps=2,
    )
    assert out["available"] and out["configurations"] == 5 and out["reps"] == 20
    assert out["rounds"] == 2
    for name in KINDS:
        assert out[f"{name}_us"] > 0 and out[f"{name}_wall_us"] > 0
        assert out[f"{name}_failed"] == 0
    assert len(calls) == 3 + 5 * 2  # warm-up, then every closure reps times
    assert out["pinocchio_warm_over_cycle"] == out["pinocchio_warm_us"] / out["cycle_us"]
    assert out["python_cycle_over_cycle"] == out["python_cycle_us"] / out["cycle_us"]
    kernel = generate_kernel(params)
    assert (out["lines"], out["bytes"]) == (kernel.lines, kernel.size_bytes)
    text = "\n".join(compiled_lines(out))
    assert "control cycle" in text and "Pinocchio warm solve" in text


def test_compiled_section_without_a_compiler():
    lines = compiled_lines({"available": False, "reason": "no C compiler"})
    assert lines[-1] == "compiled C kernel: not timed (no C compiler)"
    assert compiled_lines({}) == []
