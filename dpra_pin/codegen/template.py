"""The hand-written C of the kernel: control flow only.

The Newton loop and its stopping rule (:class:`~dpra_pin.kinematics.newton.ScalarStop`),
the line-search fallback (:func:`~dpra_pin.kinematics.newton.line_search`), the warm and
cold starts (:func:`~dpra_pin.kinematics.direct.solve_mechanism`), the stroke check and
clipping of :func:`~dpra_pin.kinematics.direct.direct_kinematics`, the limit verdict, the
1-norm conditioning check of ``J_c`` (:func:`~dpra_pin.jacobians.common.condition_1`),
``da = J twist`` and the status codes. Every formula they call is generated
(:mod:`.functions`). :data:`MECHANISM` is written once per mechanism (``${m}`` its name,
``${n}`` its unknowns), :data:`COMMON` once.
"""

from __future__ import annotations

from string import Template

__all__ = ["COMMON", "MECHANISM", "PRELUDE"]

#: Helpers of both mechanisms.
PRELUDE = """\
/* ---- hand-written: control flow only (every formula is generated above) ---- */

/* max |F_i|, as Python's max(map(abs, F)) */
static double residual(const double *F, int n)
{
    double m = fabs(F[0]);
    int i;
    for (i = 1; i < n; ++i)
        if (fabs(F[i]) > m)
            m = fabs(F[i]);
    return m;
}
"""

#: One mechanism's solver: Newton's method, the fallback, warm and cold starts.
MECHANISM = Template("""\
/* The paper's iteration (Eq. 18) of the ${m} mechanism from x0: M = J(x0)^-1 kept,
   X <- X - M F(X) until step_ends and max |F| <= DPRA_FTOL. 0: the solution in x;
   -1: divergence (a step >= DPRA_MAX_STEP, NaN) or DPRA_MAX_ITER steps. */
static int ${m}_newton(const double x0[${n}], const double Lsq[${n}], double x[${n}])
{
    double M[${nn}], F[${n}], xn[${n}], size[1], s[2];
    int it, i;
    s[1] = DPRA_MAX_STEP; /* the first step has no predecessor */
    for (it = 1; it <= DPRA_MAX_ITER; ++it) {
        if (it == 1)
            ${m}_step_jacobian(x0, Lsq, F, xn, size, M);
        else
            ${m}_step_constant(x, Lsq, M, F, xn, size);
        for (i = 0; i < ${n}; ++i)
            x[i] = xn[i];
        s[0] = size[0];
        if (step_ends(s)) {
            if (!(s[0] < DPRA_MAX_STEP))
                return -1;
            if (residual(F, ${n}) <= DPRA_FTOL)
                return 0;
        }
        s[1] = s[0];
    }
    return -1;
}

/* The fallback: full Newton from x0 with a backtracking (Armijo) line search on |F|^2/2,
   at most DPRA_FALLBACK_ITER steps. 0: the solution in x; -1: none. */
static int ${m}_line_search(const double x0[${n}], const double Lsq[${n}], double x[${n}])
{
    double F[${n}], full[${n}], Ft[${n}], xt[${n}], trial[${n}], M[${nn}], size[1];
    double last = INFINITY, fm, merit, merit_t, lam, sum;
    int it, i;
    for (i = 0; i < ${n}; ++i)
        x[i] = x0[i];
    for (it = 0; it <= DPRA_FALLBACK_ITER; ++it) {
        ${m}_step_jacobian(x, Lsq, F, full, size, M);
        fm = residual(F, ${n});
        if (!isfinite(fm))
            return -1;
        if (fm <= DPRA_FTOL && last <= DPRA_TOL)
            return 0;
        sum = 0.0;
        merit = 0.0;
        for (i = 0; i < ${n}; ++i) {
            sum += full[i];
            merit += F[i] * F[i];
        }
        if (it == DPRA_FALLBACK_ITER || !isfinite(sum))
            return -1;
        lam = 1.0;
        for (;;) {
            for (i = 0; i < ${n}; ++i)
                trial[i] = x[i] + lam * (full[i] - x[i]);
            ${m}_step_jacobian(trial, Lsq, Ft, xt, size, M);
            merit_t = 0.0;
            for (i = 0; i < ${n}; ++i)
                merit_t += Ft[i] * Ft[i];
            if (merit_t <= (1.0 - 1e-4 * lam) * merit || lam < 1e-10)
                break;
            lam *= 0.5;
        }
        sum = 0.0;
        for (i = 0; i < ${n}; ++i)
            sum += (x[i] - full[i]) * (x[i] - full[i]);
        last = lam * sqrt(sum);
        for (i = 0; i < ${n}; ++i)
            x[i] = trial[i];
    }
    return -1;
}

/* Within the joint ranges that make the solution unique (Mechanism.valid). */
static int ${m}_valid(const double x[${n}])
{
    return -DPRA_HALF_PI < x[0] && x[0] < DPRA_HALF_PI && -DPRA_HALF_PI < x[1]
        && x[1] < DPRA_HALF_PI${valid};
}

/* Steps 1-3 for the ${m} mechanism from its true leg lengths L: from warm (if not null;
   kept if it converges within the valid ranges), else cold from X^0, else the fallback.
   0: the solution in x; -1: no assembly. */
static int ${m}_solve(const double L[${n}], const double *warm, double x[${n}])
{
    double Lsq[${n}], x0[${n}];
    int i;
    for (i = 0; i < ${n}; ++i)
        Lsq[i] = L[i] * L[i];
    if (warm != 0 && ${m}_newton(warm, Lsq, x) == 0 && ${m}_valid(x))
        return 0;
    ${m}_initial(L, x0);
    if (${m}_newton(x0, Lsq, x) == 0)
        return 0;
    return ${m}_line_search(x0, Lsq, x);
}
""")

#: The checks, the solve of both mechanisms and the public functions.
COMMON = """\
/* a within the strokes, copied to b and clipped onto a stroke end within
   DPRA_LIMIT_TOLERANCE; DPRA_OUT_OF_STROKE beyond (or for NaN) */
static int strokes(const double a[6], double b[6])
{
    const double low[6] = DPRA_STROKE_LOW, high[6] = DPRA_STROKE_HIGH;
    int j;
    for (j = 0; j < 6; ++j) {
        b[j] = a[j];
        if (!(low[j] <= b[j] && b[j] <= high[j])) {
            if (!(low[j] - DPRA_LIMIT_TOLERANCE <= b[j] && b[j] <= high[j] + DPRA_LIMIT_TOLERANCE))
                return DPRA_OUT_OF_STROKE;
            b[j] = b[j] < low[j] ? low[j] : high[j];
        }
    }
    return DPRA_OK;
}

/* the central joints theta of the actuators a, warm-started from warm if not null */
static int solve(const double a[6], const double *warm, double theta[6])
{
    const double offsets[5] = DPRA_LEG_OFFSETS;
    double b[6], L[5];
    int j;
    if (strokes(a, b) != DPRA_OK)
        return DPRA_OUT_OF_STROKE;
    for (j = 0; j < 5; ++j)
        L[j] = b[j] + offsets[j]; /* the true lengths: readings plus offsets */
    if (first_solve(L, warm, theta) != 0)
        return DPRA_NO_ASSEMBLY;
    if (second_solve(L + 3, warm != 0 ? warm + 3 : 0, theta + 3) != 0)
        return DPRA_NO_ASSEMBLY;
    theta[5] = b[5];
    return DPRA_OK;
}

/* every margin at least -DPRA_LIMIT_TOLERANCE */
static int within_limits(const double m[DPRA_N_LIMITS])
{
    int i;
    for (i = 0; i < DPRA_N_LIMITS; ++i)
        if (m[i] < -DPRA_LIMIT_TOLERANCE)
            return 0;
    return 1;
}

/* ||J_c||_1 ||J_c^-1||_1 <= DPRA_THRESHOLD and J_c^-1 finite */
static int conditioned(const double cols[36], const double rows[36])
{
    double norm = 0.0, norm_inv = 0.0, s;
    int i, j;
    for (j = 0; j < 6; ++j) {
        s = 0.0;
        for (i = 0; i < 6; ++i)
            s += fabs(cols[6 * j + i]);
        if (s > norm)
            norm = s;
        s = 0.0;
        for (i = 0; i < 6; ++i) {
            if (!isfinite(rows[6 * i + j]))
                return 0;
            s += fabs(rows[6 * i + j]);
        }
        if (s > norm_inv)
            norm_inv = s;
    }
    return norm * norm_inv <= DPRA_THRESHOLD;
}

/* a previous solution to start from: t1..t5 finite (as direct_kinematics(initial=)) */
static int warm_ok(const double theta[6])
{
    return theta != 0 && isfinite(theta[0] + theta[1] + theta[2] + theta[3] + theta[4]);
}

static int dk(const double a[6], const double *warm, double T[16], double theta[6])
{
    double th[6], t[16], m[DPRA_N_LIMITS];
    int status, i;
    if (a == 0 || T == 0 || theta == 0)
        return DPRA_BAD_INPUT;
    status = solve(a, warm, th);
    if (status != DPRA_OK)
        return status;
    pose_limits(th, t, m);
    for (i = 0; i < 16; ++i)
        T[i] = t[i];
    for (i = 0; i < 6; ++i)
        theta[i] = th[i];
    return within_limits(m) ? DPRA_OK : DPRA_BEYOND_LIMITS;
}

/* the DK and J at a (status as dk; DPRA_SINGULAR where J_c is ill-conditioned) */
static int dk_jacobian(const double a[6], const double *warm, double theta[6], double J[36])
{
    double T[16], m[DPRA_N_LIMITS], cols[36], rows[36];
    int status = solve(a, warm, theta);
    if (status != DPRA_OK)
        return status;
    pose_limits_jacobian(theta, T, m, cols, rows, J);
    if (!conditioned(cols, rows))
        return DPRA_SINGULAR;
    return within_limits(m) ? DPRA_OK : DPRA_BEYOND_LIMITS;
}

/* da = J twist; DPRA_BAD_INPUT unless twist and da are finite */
static int velocity_map(const double J[36], const double twist[6], double da[6])
{
    int i, j;
    for (i = 0; i < 6; ++i) {
        double s = 0.0;
        for (j = 0; j < 6; ++j)
            s += J[6 * i + j] * twist[j];
        if (!isfinite(s))
            return DPRA_BAD_INPUT;
        da[i] = s;
    }
    return DPRA_OK;
}

static int cycle(const double a[6], const double *warm, const double twist[6], double theta[6],
                 double da[6])
{
    double th[6], J[36], d[6];
    int status, i;
    if (a == 0 || twist == 0 || da == 0)
        return DPRA_BAD_INPUT;
    for (i = 0; i < 6; ++i)
        if (!isfinite(twist[i]))
            return DPRA_BAD_INPUT;
    status = dk_jacobian(a, warm, th, J);
    if (status < 0)
        return status;
    if (velocity_map(J, twist, d) != DPRA_OK)
        return DPRA_BAD_INPUT;
    for (i = 0; i < 6; ++i)
        da[i] = d[i];
    if (theta != 0)
        for (i = 0; i < 6; ++i)
            theta[i] = th[i];
    return status;
}

/* ---- the API (dpra_kernel.h) ---- */

int dpra_direct_kinematics(const double a[6], double T[16], double theta[6])
{
    return dk(a, 0, T, theta);
}

int dpra_direct_kinematics_warm(const double a[6], const double theta_prev[6], double T[16],
                                double theta[6])
{
    if (!warm_ok(theta_prev))
        return DPRA_BAD_INPUT;
    return dk(a, theta_prev, T, theta);
}

int dpra_jacobian(const double a[6], double J[36])
{
    double th[6], j[36];
    int status, i;
    if (a == 0 || J == 0)
        return DPRA_BAD_INPUT;
    status = dk_jacobian(a, 0, th, j);
    if (status < 0)
        return status;
    for (i = 0; i < 36; ++i)
        J[i] = j[i];
    return status;
}

int dpra_control_cycle(const double a[6], const double twist[6], double da[6])
{
    return cycle(a, 0, twist, 0, da);
}

int dpra_control_cycle_warm(const double a[6], const double twist[6], double theta[6],
                            double da[6])
{
    if (!warm_ok(theta))
        return DPRA_BAD_INPUT;
    return cycle(a, theta, twist, theta, da);
}

const char *dpra_status_message(int status)
{
    switch (status) {
    case DPRA_OK:
        return "ok";
    case DPRA_BEYOND_LIMITS:
        return "beyond a joint limit (outputs written)";
    case DPRA_NO_ASSEMBLY:
        return "no convergence: no assembly of the legs";
    case DPRA_OUT_OF_STROKE:
        return "an actuator outside its stroke (or not a number)";
    case DPRA_SINGULAR:
        return "J_c singular or ill-conditioned";
    case DPRA_BAD_INPUT:
        return "a null pointer or a value that is not finite";
    default:
        return "unknown status";
    }
}
"""
