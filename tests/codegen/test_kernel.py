"""The compiled kernel against the package's Python: the direct kinematics, the Jacobian,
the warm start, the control cycle and the status codes, on the default design and on
others with calibration deviations; its self-test program; what it does with bad input
(under AddressSanitizer); that it holds no state and allocates nothing.

Compiled with the system's compiler, ``cc -std=c99 -Wall -Wextra -Werror -O2``
(``dpra_pin.codegen.build.COMPILE_FLAGS``), loaded through ctypes."""

import ctypes
import math
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from reference import random_deviations

from dpra_pin.codegen.build import COMPILE_FLAGS, build_kernel, compile_c, find_compiler
from dpra_pin.codegen.files import run_self_test, write_kernel
from dpra_pin.codegen.reference import (
    BAD_INPUT,
    BEYOND_LIMITS,
    NO_ASSEMBLY,
    OK,
    OUT_OF_STROKE,
    reference_call,
)
from dpra_pin.codegen.selftest import status_cases
from dpra_pin.errors import CompilerError
from dpra_pin.jacobians import paper_jacobian, velocity_jacobian
from dpra_pin.kinematics import direct_kinematics
from dpra_pin.params import load_params
from dpra_pin.workspace.sampling import sample_actuators

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(find_compiler() is None, reason="no C compiler (.ci/run installs gcc)"),
]

TOL = 1e-12
TWIST = np.array([0.2, -0.05, 0.1, 0.3, -0.2, 0.5])
STEP = np.array([1.0, -1.0, 0.5, 0.3, -0.2, 0.1]) * 2e-4  # one 1 kHz period


def _designs():
    deviated = random_deviations(np.random.default_rng(5), 3e-3, 5e-3)
    other = dict(rB1=0.3, rP2=0.17, zeta2=0.6, h2=0.08, d6=0.15, cp=0.03)
    other.update(random_deviations(np.random.default_rng(8), 2e-3, 3e-3))
    return {"deviated": deviated, "other": other}


DESIGNS = _designs()


@pytest.fixture(scope="module")
def kernels(tmp_path_factory):
    """``{name: (params, compiled kernel)}``, compiled once each."""
    out = {}
    for name, overrides in {"default": {}, **DESIGNS}.items():
        p = load_params(overrides=overrides)
        out[name] = (p, build_kernel(p, tmp_path_factory.mktemp(name)))
    return out


def _errors(p, K, A):
    """The largest differences C - Python over the actuator vectors A: position (m),
    rotation entries, central joints, Jacobian (relative to its largest entry)."""
    e = np.zeros(4)
    for a in A:
        c, j = K.direct_kinematics(a), K.jacobian(a)
        dk = direct_kinematics(p, a)
        J = velocity_jacobian(p, dk.central_joints)
        assert c.status == j.status == (OK if dk.within_limits else BEYOND_LIMITS)
        e = np.maximum(
            e,
            [
                np.abs(c.T[:3, 3] - dk.pose.translation).max(),
                np.abs(c.T[:3, :3] - dk.pose.rotation).max(),
                np.abs(c.theta - dk.central_joints).max(),
                np.abs(j.J - J).max() / np.abs(J).max(),
            ],
        )
        np.testing.assert_array_equal(c.T[3], [0.0, 0.0, 0.0, 1.0])
    return e


def test_agrees_with_the_python_on_10000_configurations(kernels):
    p, K = kernels["default"]
    A = sample_actuators(p, 10_000, np.random.default_rng(2026))
    e = _errors(p, K, A)
    assert np.all(e <= TOL), e


@pytest.mark.parametrize("name", list(DESIGNS))
def test_agrees_on_other_designs_with_calibration_deviations(kernels, name):
    p, K = kernels[name]
    A = sample_actuators(p, 2000, np.random.default_rng(3))
    e = _errors(p, K, A)
    assert np.all(e <= TOL), e
    # and with the paper's Jacobian built piece by piece (`dpra jacobian --kind full`)
    for a in A[:100]:
        dk = direct_kinematics(p, a)
        J = paper_jacobian(p, dk.central_joints, dk.leg_joints).J
        assert np.abs(K.jacobian(a).J - J).max() <= TOL * np.abs(J).max()


@pytest.mark.parametrize("name", ["default", "deviated"])
def test_warm_start_and_control_cycle_agree(kernels, name):
    p, K = kernels[name]
    A = sample_actuators(p, 1000, np.random.default_rng(11))
    for a in A:
        prev = direct_kinematics(p, a).central_joints
        a2 = np.clip(a + STEP, p.stroke_low, p.stroke_high)
        warm = direct_kinematics(p, a2, initial=prev)
        c = K.direct_kinematics(a2, theta_prev=prev)
        assert c.status == (OK if warm.within_limits else BEYOND_LIMITS)
        assert np.abs(c.theta - warm.central_joints).max() <= TOL
        assert np.abs(c.T[:3, 3] - warm.pose.translation).max() <= TOL
        da = velocity_jacobian(p, warm.central_joints) @ TWIST
        scale = np.abs(da).max()
        cycle = K.control_cycle(a2, TWIST, theta=prev)
        assert cycle.status == c.status
        assert np.abs(cycle.theta - warm.central_joints).max() <= TOL
        assert np.abs(cycle.da - da).max() <= TOL * scale
        cold = K.control_cycle(a2, TWIST)
        assert np.abs(cold.da - da).max() <= TOL * scale


@pytest.mark.parametrize("name", ["default", "deviated"])
def test_status_codes_where_the_python_flags_the_configuration(kernels, name):
    p, K = kernels[name]
    rng = np.random.default_rng(4)
    points = [a for _, a, _ in status_cases(p)] + list(sample_actuators(p, 20, rng))
    points += list(rng.uniform(p.stroke_low - 0.01, p.stroke_high + 0.01, size=(300, 6)))
    seen = set()
    for a in points:
        ref = reference_call(p, a)
        c = K.direct_kinematics(a)
        assert c.status == ref.status, a
        seen.add(ref.status)
        if ref.status >= 0:  # solved, within the limits or not: the outputs agree
            assert np.abs(c.theta - ref.theta).max() <= TOL
            assert np.abs(c.T - ref.T).max() <= TOL
        else:  # nothing written
            assert np.isnan(c.theta).all() and np.isnan(c.T).all()
    assert seen == {OK, BEYOND_LIMITS, NO_ASSEMBLY, OUT_OF_STROKE}
    a = sample_actuators(p, 1, rng)[0]
    theta = direct_kinematics(p, a).central_joints
    bad = np.array([math.nan, 0, 0, 0, 0, 0])
    assert K.direct_kinematics(a, theta_prev=bad).status == BAD_INPUT
    assert reference_call(p, a, initial=bad).status == BAD_INPUT
    for twist in (bad, np.array([0, 0, math.inf, 0, 0, 0]), np.array([0, 0, 0, 0, 0, -math.inf])):
        assert K.control_cycle(a, twist).status == BAD_INPUT
        assert K.control_cycle(a, twist, theta=theta).status == BAD_INPUT
    assert K.status_message(NO_ASSEMBLY).startswith("no convergence")


def test_bad_input_writes_nothing_outside_the_arrays(kernels):
    """Each output array sits between guard values; no input writes past its ends, and a
    negative status leaves the outputs as they were."""
    p, K = kernels["default"]
    lib = K.lib
    P = ctypes.POINTER(ctypes.c_double)
    guard = -12345.0
    good = sample_actuators(p, 1, np.random.default_rng(1))[0]
    inputs = [good, np.full(6, math.nan), np.full(6, math.inf), np.full(6, -1e300)]
    inputs += [np.where(np.arange(6) == j, v, good) for j in range(6) for v in (math.nan, 1e300)]
    for a in inputs:
        for fn, sizes in (
            ("dpra_direct_kinematics", (16, 6)),
            ("dpra_jacobian", (36,)),
            ("dpra_control_cycle", (6,)),
        ):
            bufs = [np.full(n + 16, guard) for n in sizes]
            args = [np.ascontiguousarray(a, dtype=float).ctypes.data_as(P)]
            if fn == "dpra_control_cycle":
                args.append(np.ascontiguousarray(TWIST).ctypes.data_as(P))
            args += [b[8:].ctypes.data_as(P) for b in bufs]
            status = getattr(lib, fn)(*args)
            for b, n in zip(bufs, sizes, strict=True):
                assert (b[:8] == guard).all() and (b[8 + n :] == guard).all(), fn
                if status < 0:
                    assert (b == guard).all(), fn
            if not np.all(np.isfinite(a)) or np.abs(a).max() > 10:
                assert status == OUT_OF_STROKE, (fn, a)


FUZZ = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dpra_kernel.h"

/* every API function on exactly sized heap arrays (AddressSanitizer catches one double
   read or written beyond them) with inputs mixed from the strokes, NaN, inf, huge and
   tiny values; the status must be negative whenever an input is not finite */
static double pick(unsigned *seed, double low, double high)
{
    static const double odd[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e-300, 0.0};
    *seed = *seed * 1103515245u + 12345u;
    if ((*seed >> 16) % 4 == 0)
        return odd[(*seed >> 8) % 7];
    return low + (high - low) * ((double)((*seed >> 8) % 100000) / 99999.0);
}

int main(void)
{
    const double low[6] = DPRA_STROKE_LOW, high[6] = DPRA_STROKE_HIGH;
    unsigned seed = 7;
    int i, j, bad = 0;
    for (i = 0; i < 20000; ++i) {
        double *a = malloc(6 * sizeof *a), *tw = malloc(6 * sizeof *tw);
        double *T = malloc(16 * sizeof *T), *th = malloc(6 * sizeof *th);
        double *J = malloc(36 * sizeof *J), *da = malloc(6 * sizeof *da);
        double *prev = malloc(6 * sizeof *prev);
        int finite = 1, s[6];
        for (j = 0; j < 6; ++j) {
            a[j] = pick(&seed, low[j] - 0.01, high[j] + 0.01);
            tw[j] = pick(&seed, -1.0, 1.0);
            prev[j] = pick(&seed, -1.0, 1.0);
            finite &= isfinite(a[j]) != 0;
        }
        s[0] = dpra_direct_kinematics(a, T, th);
        s[1] = dpra_direct_kinematics_warm(a, prev, T, th);
        s[2] = dpra_jacobian(a, J);
        s[3] = dpra_control_cycle(a, tw, da);
        s[4] = dpra_control_cycle_warm(a, tw, prev, da);
        s[5] = dpra_direct_kinematics(a, T, 0);
        for (j = 0; j < 6; ++j)
            bad += !finite && s[j] >= 0;
        bad += s[5] != DPRA_BAD_INPUT;
        free(a), free(tw), free(T), free(th), free(J), free(da), free(prev);
    }
    printf("%d\n", bad);
    return bad != 0;
}
"""


def test_fuzzed_inputs_under_address_sanitizer(tmp_path, params):
    write_kernel(params, tmp_path, self_test=False)
    (tmp_path / "fuzz.c").write_text(FUZZ)
    flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-g", f"-I{tmp_path}"]
    flags += ["-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
    try:
        program = compile_c(
            [tmp_path / "fuzz.c", tmp_path / "dpra_kernel.c"],
            tmp_path / "fuzz",
            shared=False,
            flags=flags,
        )
    except CompilerError as exc:
        pytest.skip(f"no sanitizers: {exc}")
    done = subprocess.run([str(program)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.strip() == "0"


LIBM = {"sin", "cos", "sincos", "sqrt", "atan2", "asin", "acos", "hypot", "pow", "fabs"}


def test_no_global_state_and_no_allocation(tmp_path, params):
    """The object file defines no variable (no .data or .bss: nothing to share between
    threads) and calls nothing but the C library's maths."""
    write_kernel(params, tmp_path, self_test=False)
    obj = tmp_path / "k.o"
    compile_c([tmp_path / "dpra_kernel.c"], obj, shared=False, flags=[*COMPILE_FLAGS, "-c"])
    symbols = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True)
    kinds = {line.split()[-2]: line for line in symbols.stdout.splitlines() if line.split()}
    assert not set(kinds) & set("bBdDgGsSC"), symbols.stdout
    undefined = {
        line.split()[-1] for line in symbols.stdout.splitlines() if line.split()[-2:-1] == ["U"]
    }
    assert undefined and undefined <= LIBM, undefined


def test_reentrant_from_two_threads(kernels):
    p, K = kernels["deviated"]
    A = sample_actuators(p, 2000, np.random.default_rng(9))
    sequential = [K.control_cycle(a, TWIST).da for a in A]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda a: K.control_cycle(a, TWIST).da, A))
    np.testing.assert_array_equal(np.array(threaded), np.array(sequential))


@pytest.mark.parametrize("name", ["default", "other"])
def test_the_self_test_program_runs_without_python(tmp_path, name):
    p = load_params(overrides=DESIGNS.get(name, {}))
    write_kernel(p, tmp_path)
    result = run_self_test(tmp_path)
    assert result.passed, result.output
    assert "all agree with the Python" in result.output
    assert "20 configurations" in result.output
