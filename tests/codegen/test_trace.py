"""The C generator without a compiler: the tracing namespace, the named constants and the
text of the header and the source (the compiled kernel is tested in test_kernel.py)."""

import math
import re
import struct

import numpy as np
import pytest
from reference import random_deviations

from dpra_pin.codegen import STATUS, generate_kernel
from dpra_pin.codegen.symbols import DESIGN_PARAMETERS, SYMBOLIC_ATTRIBUTES, symbolic_constants
from dpra_pin.codegen.trace import CFunction, Expr, Tracer, TracingError, literal
from dpra_pin.kinematics import xp_float
from dpra_pin.kinematics.constants import constants
from dpra_pin.kinematics.limits import LIMIT_NAMES
from dpra_pin.params import load_params

DEFINE = re.compile(r"^#define (DPRA_\w+) (\S+)", re.MULTILINE)


def _c_double(text: str) -> float:
    """A C double literal as C reads it (decimal, NAN, INFINITY, parenthesised)."""
    text = text.strip("()")
    special = {"NAN": math.nan, "INFINITY": math.inf, "-INFINITY": -math.inf}
    return special[text] if text in special else float(text)


@pytest.fixture(scope="module")
def deviated():
    return load_params(overrides=random_deviations(np.random.default_rng(21), 3e-3, 5e-3))


def test_literals_read_back_to_the_bit(rng):
    values = np.concatenate([rng.normal(size=200), rng.uniform(-1e-300, 1e300, 50)])
    values = [*values.tolist(), 0.1, 1 / 3, -2.5e-17, 5e-324, 1e308, 0.0]
    for v in values:
        back = _c_double(literal(v))
        assert struct.pack("<d", back) == struct.pack("<d", v), (v, literal(v))
    assert literal(math.nan) == "NAN" and literal(-math.inf) == "(-INFINITY)"
    assert literal(-0.5) == "(-0.5)"  # parenthesised: safe after any operator


def test_the_namespace_has_every_name_of_the_float_one():
    tr = Tracer()
    for name in xp_float.__all__:
        assert callable(getattr(tr, name)), name


def test_branching_on_a_traced_value_is_refused():
    tr = Tracer()
    (x,) = tr.input("x", 1)
    with pytest.raises(TracingError, match="branched"):
        if tr.sin(x) > 0.5:
            pass
    with pytest.raises(TracingError):
        max(x, 1.0)
    with pytest.raises(TracingError):
        float(x)
    with pytest.raises(TracingError):
        _ = x + 1.0 & x


def test_equal_operations_are_one_value_and_the_order_of_rounding_is_kept():
    tr = Tracer()
    x = tr.input("x", 2)
    assert tr.sin(x[0]) is tr.sin(x[0]) and (x[0] * x[1]) is (x[0] * x[1])
    f = CFunction("f", (("x", x),), (("y", (2.0 * x[0] / x[1], tr.sin(x[0]) + tr.sin(x[0]))),))
    src = f.source(tr)
    assert "= (2.0 * x[0]) / x[1];" in src  # Python's order: (2 x0) / x1, not 2 (x0 / x1)
    assert src.count("sin(x[0])") == 1  # computed once, used twice
    assert "static void f(const double x[2], double y[2])" in src


def test_a_generated_function_reads_only_its_own_inputs():
    tr = Tracer()
    x, z = tr.input("x", 1), tr.input("z", 1)
    with pytest.raises(TracingError, match="not one of its inputs"):
        CFunction("f", (("x", x),), (("y", (x[0] + z[0],)),)).source(tr)


def test_a_cut_hands_on_values_as_inputs_of_the_next_function():
    from dpra_pin.codegen.trace import Cut

    tr = Tracer()
    x = tr.input("x", 1)
    cut = Cut(tr, (("s", 2),))
    a, b = (v[cut] for v in (tr.cos(x[0]), x[0] * 3.0))
    assert cut.complete() and a.code == "s[0]" and b.code == "s[1]"
    with pytest.raises(TracingError):
        x[0][cut]
    assert isinstance(cut.outgoing[0], Expr)


def _leaves(value, k_value, tr):
    """Pairs (C value, Python value) of a symbolic attribute and its KinematicConstants."""
    if isinstance(value, Expr):
        return [(tr.constants[value.code][0], float(k_value))]
    assert len(value) == len(k_value)
    return [pair for v, kv in zip(value, k_value, strict=True) for pair in _leaves(v, kv, tr)]


def test_the_named_constants_mirror_the_kinematic_constants(deviated):
    k = constants(deviated)
    tr = Tracer()
    ks = symbolic_constants(tr, k)
    for name in SYMBOLIC_ATTRIBUTES:
        pairs = _leaves(getattr(ks, name), getattr(k, name), tr)
        assert pairs and all(c == v for c, v in pairs), name
    # the anchors are the drawing's plus the deviations, read from the parameter fields
    assert tr.constants["DPRA_LEG2_BX"][0] == pytest.approx(
        deviated.rB1 * math.cos(math.radians(240)) + deviated.leg2_base_dx, abs=1e-15
    )
    assert tr.constants["DPRA_LEG5_PZ"][0] == deviated.leg5_platform_dz


def test_the_header_names_every_parameter_of_the_design(deviated):
    kernel = generate_kernel(deviated)
    defines = dict(DEFINE.findall(kernel.header))
    for name in DESIGN_PARAMETERS:
        assert _c_double(defines[f"DPRA_{name.upper()}"]) == getattr(deviated, name), name
    for name, value in deviated.as_dict().items():  # every parameter, in the comment
        assert f" {name} " in kernel.header and repr(value) in kernel.header
    for name, value, _ in STATUS:
        assert int(defines[name].strip("()")) == value
    assert int(defines["DPRA_N_LIMITS"]) == len(LIMIT_NAMES)
    assert "dpra_pin " in kernel.header and "DPRA_KERNEL_VERSION" in kernel.header
    for signature in (
        "int dpra_direct_kinematics(const double a[6], double T[16], double theta[6]);",
        "int dpra_jacobian(const double a[6], double J[36]);",
        "int dpra_control_cycle(const double a[6], const double twist[6], double da[6]);",
    ):
        assert signature in kernel.header


def test_the_source_needs_only_math_h_and_holds_no_state(params):
    kernel = generate_kernel(params)
    includes = re.findall(r"#include\s*(\S+)", kernel.source)
    assert includes == ["<math.h>", '"dpra_kernel.h"']
    assert "#include" not in kernel.header
    for word in ("malloc", "free(", "printf", "errno"):
        assert word not in kernel.source
    # nothing at file scope but function definitions (no variable, const or not)
    definition = re.compile(r"^(static )?(void|int|double|const char \*)\s*\w+\(")
    for line in kernel.source.splitlines():
        if line.startswith(("static", "double", "int", "const", "extern", "char")):
            assert definition.match(line) and not line.rstrip().endswith(";"), line
    assert kernel.generated_lines > kernel.template_lines
    assert kernel.lines == kernel.header.count("\n") + kernel.source.count("\n")


def test_another_design_changes_only_the_header(params, deviated):
    a, b = generate_kernel(params), generate_kernel(deviated)
    # the formulas read named constants, never values: one source for every design
    assert a.source == b.source
    assert a.header != b.header
    values = dict(DEFINE.findall(b.header))
    assert _c_double(values["DPRA_LEG1_OFFSET"]) == deviated.leg1_offset
