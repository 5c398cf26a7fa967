"""The kernel's self-test: a plain C program (``dpra_kernel_test.c``) with the Python's
answers built in.

``dpra codegen`` writes it beside the kernel, so that the kernel can be checked where it
runs (the controller's compiler, its libm) without Python: ``cc -std=c99 -O2
dpra_kernel_test.c dpra_kernel.c -lm && ./a.out``. It holds, computed by the package
(:func:`~.reference.reference_call`) for the design:

* seeded configurations within every limit: the central joints, the tool pose and the
  Jacobian of ``dpra_direct_kinematics`` / ``dpra_jacobian``, and ``da`` of
  ``dpra_control_cycle``;
* the same moved by one 1 kHz control period, warm-started from the previous joints
  (``dpra_direct_kinematics_warm``, ``dpra_control_cycle_warm``);
* status cases: beyond a joint limit, no assembly, outside a stroke, NaN, inf and huge
  values, a non-finite twist and previous joints.

It prints the largest errors and exits with status 0 when every value agrees within
:data:`TOLERANCE` (pose and joints in m or rad, the Jacobian and ``da`` relative to their
largest entry) and every status is as expected, 1 otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from .. import __version__
from ..params import Params
from .kernel import HEADER
from .reference import BEYOND_LIMITS, NO_ASSEMBLY, OUT_OF_STROKE, reference_call
from .trace import literal

__all__ = ["SELF_TEST", "TOLERANCE", "TWIST", "self_test_program", "status_cases"]

#: The file name of the self-test program.
SELF_TEST = "dpra_kernel_test.c"
#: The agreement required (m, rad; relative for J and da).
TOLERANCE = 1e-12
#: The commanded tool twist of the cycle cases: 200 mm/s along x (the paper's path).
TWIST = (0.2, 0.0, 0.0, 0.0, 0.0, 0.0)
#: One control period's change of the actuators in the warm-start cases (m, rad).
_STEP = np.array([1.0, -1.0, 0.5, 0.3, -0.2, 0.1]) * 2e-4
_CANDIDATES = 400  # random stroke-box points searched for each status case


def _array(name: str, rows: list, width: int) -> str:
    body = ",\n".join(
        "    {" + ", ".join(literal(float(v)) for v in np.ravel(r)) + "}" for r in rows
    )
    return f"static const double {name}[][{width}] = {{\n{body}\n}};\n"


def _ints(name: str, values: list) -> str:
    return f"static const int {name}[] = {{{', '.join(str(int(v)) for v in values)}}};\n"


def status_cases(params: Params, seed: int = 0) -> list[tuple[str, list[float], int]]:
    """``(what, a, expected status)`` cases of :func:`reference_call` for a design: beyond
    a joint limit and no assembly (searched among seeded points of the stroke box; left
    out if none is found), outside a stroke, NaN, inf and a huge value."""
    low, high = params.stroke_low, params.stroke_high
    rng = np.random.default_rng(seed)
    corners = [low + (high - low) * np.array(c) for c in np.ndindex(*(2,) * 5 + (1,))]
    points = corners + list(rng.uniform(low, high, size=(_CANDIDATES, 6)))
    found: dict[int, list[float]] = {}
    for a in points:
        status = reference_call(params, a).status
        if status in (BEYOND_LIMITS, NO_ASSEMBLY) and status not in found:
            found[status] = [float(v) for v in a]
        if len(found) == 2:
            break
    mid = (0.5 * (low + high)).tolist()
    cases = [
        (what, found[s], s)
        for what, s in (("beyond a limit", BEYOND_LIMITS), ("no assembly", NO_ASSEMBLY))
        if s in found
    ]
    over = list(mid)
    over[0] = float(high[0]) + 1e-3
    under = list(mid)
    under[4] = float(low[4]) - 1e-3
    roll = list(mid)
    roll[5] = float(high[5]) + 0.1
    cases += [("L1 beyond its stroke", over, OUT_OF_STROKE)]
    cases += [("L5 below its stroke", under, OUT_OF_STROKE)]
    cases += [("theta6 beyond its range", roll, OUT_OF_STROKE)]
    for what, value in (("NaN", math.nan), ("inf", math.inf), ("-inf", -math.inf)):
        bad = list(mid)
        bad[2] = value
        cases.append((f"{what} in L3", bad, OUT_OF_STROKE))
    huge = list(mid)
    huge[3] = 1e300
    cases.append(("1e300 in L4", huge, OUT_OF_STROKE))
    return cases


_MAIN = r"""
static double err_abs(const double *x, const double *ref, int n)
{
    double e = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        double d = fabs(x[i] - ref[i]);
        if (d != d)
            return INFINITY; /* NaN: no agreement */
        if (d > e)
            e = d;
    }
    return e;
}

static double err_rel(const double *x, const double *ref, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        if (fabs(ref[i]) > s)
            s = fabs(ref[i]);
    return err_abs(x, ref, n) / (s > 0.0 ? s : 1.0);
}

static double worst(double a, double b)
{
    return a >= b ? a : b;
}

int main(void)
{
    const double twist[6] = TWIST, bad_twist[6] = {NAN, 0.0, 0.0, 0.0, 0.0, 0.0};
    const double bad_theta[6] = {NAN, 0.0, 0.0, 0.0, 0.0, 0.0};
    double T[16], theta[6], J[36], da[6], e_pose = 0.0, e_theta = 0.0, e_J = 0.0, e_da = 0.0;
    int i, s, failures = 0, n = (int)(sizeof A / sizeof A[0]);
    int m = (int)(sizeof A_STATUS / sizeof A_STATUS[0]);
    for (i = 0; i < n; ++i) {
        s = dpra_direct_kinematics(A[i], T, theta);
        failures += s != STATUS[i];
        e_pose = worst(e_pose, err_abs(T, T_REF[i], 16));
        e_theta = worst(e_theta, err_abs(theta, THETA[i], 6));
        s = dpra_jacobian(A[i], J);
        failures += s != STATUS[i];
        e_J = worst(e_J, err_rel(J, J_REF[i], 36));
        s = dpra_control_cycle(A[i], twist, da);
        failures += s != STATUS[i];
        e_da = worst(e_da, err_rel(da, DA[i], 6));
        s = dpra_direct_kinematics_warm(A_WARM[i], THETA[i], T, theta);
        failures += s != STATUS_WARM[i];
        e_pose = worst(e_pose, err_abs(T, T_WARM[i], 16));
        e_theta = worst(e_theta, err_abs(theta, THETA_WARM[i], 6));
        theta[0] = THETA[i][0], theta[1] = THETA[i][1], theta[2] = THETA[i][2];
        theta[3] = THETA[i][3], theta[4] = THETA[i][4], theta[5] = THETA[i][5];
        s = dpra_control_cycle_warm(A_WARM[i], twist, theta, da);
        failures += s != STATUS_WARM[i];
        e_theta = worst(e_theta, err_abs(theta, THETA_WARM[i], 6));
        e_da = worst(e_da, err_rel(da, DA_WARM[i], 6));
    }
    for (i = 0; i < m; ++i) {
        s = dpra_direct_kinematics(A_STATUS[i], T, theta);
        if (s != STATUS_EXPECTED[i]) {
            printf("status of case %d (%s): %d (%s), expected %d\n", i, WHAT[i], s,
                   dpra_status_message(s), STATUS_EXPECTED[i]);
            ++failures;
        }
    }
    s = dpra_control_cycle(A[0], bad_twist, da);
    failures += s != DPRA_BAD_INPUT;
    s = dpra_direct_kinematics_warm(A[0], bad_theta, T, theta);
    failures += s != DPRA_BAD_INPUT;
    failures += !(e_pose <= TOL && e_theta <= TOL && e_J <= TOL && e_da <= TOL);
    printf("dpra_kernel_test (dpra_pin %s): %d configurations cold and warm, %d status "
           "cases\n", DPRA_KERNEL_VERSION, n, m + 2);
    printf("largest errors: pose %.3g, joints %.3g, Jacobian %.3g (relative), da %.3g "
           "(relative); allowed %.3g\n", e_pose, e_theta, e_J, e_da, TOL);
    printf("%s\n", failures == 0 ? "all agree with the Python" : "FAILED");
    return failures == 0 ? 0 : 1;
}
"""


def self_test_program(params: Params, n: int = 20, seed: int = 0) -> str:
    """The text of ``dpra_kernel_test.c`` for a design.

    Args:
        params: The design.
        n: Configurations within the limits (cold, and warm one period later).
        seed: The seed of their sampling and of the status cases' search.

    Raises:
        SamplingError: The design's limits leave no workspace to sample.
    """
    from ..workspace.sampling import sample_actuators

    A = sample_actuators(params, n, np.random.default_rng(seed))
    twist = np.array(TWIST)
    cold, warm, a_cold, a_warm = [], [], [], []
    for a in A:
        r = reference_call(params, a, jacobian=True)
        a2 = np.clip(a + _STEP, params.stroke_low, params.stroke_high)
        w = reference_call(params, a2, initial=r.theta, jacobian=True)
        if r.J is None or w.J is None:  # no solution or a singular J_c: not a case here
            continue
        cold.append(r)
        warm.append(w)
        a_cold.append(a)
        a_warm.append(a2)
    cases = status_cases(params, seed)
    rows = [
        f"/* {SELF_TEST} -- self-test of the kernel, generated by dpra_pin {__version__}: the",
        "   Python's answers for this design. Build and run without Python:",
        f"   cc -std=c99 -O2 -o dpra_kernel_test {SELF_TEST} dpra_kernel.c -lm && "
        "./dpra_kernel_test */",
        "#include <math.h>",
        "#include <stdio.h>",
        "",
        f'#include "{HEADER}"',
        "",
        f"#define TOL {literal(TOLERANCE)}",
        f"#define TWIST {{{', '.join(literal(v) for v in TWIST)}}}",
        "",
        _array("A", a_cold, 6),
        _array("THETA", [r.theta for r in cold], 6),
        _array("T_REF", [r.T for r in cold], 16),
        _array("J_REF", [r.J for r in cold], 36),
        _array("DA", [r.J @ twist for r in cold], 6),
        _ints("STATUS", [r.status for r in cold]),
        _array("A_WARM", a_warm, 6),
        _array("THETA_WARM", [w.theta for w in warm], 6),
        _array("T_WARM", [w.T for w in warm], 16),
        _array("DA_WARM", [w.J @ twist for w in warm], 6),
        _ints("STATUS_WARM", [w.status for w in warm]),
        _array("A_STATUS", [a for _, a, _ in cases], 6),
        _ints("STATUS_EXPECTED", [s for _, _, s in cases]),
        "static const char *const WHAT[] = {"
        + ", ".join(f'"{what}"' for what, _, _ in cases)
        + "};",
        _MAIN,
    ]
    return "\n".join(rows)
