"""Newton's method on the GC equations (paper Eq. 18): the paper's constant-Jacobian
iteration and full Newton, for one configuration (floats) or N at once (arrays).

``X <- X - M F(X)``: the paper evaluates the Jacobian once, at the initial value, and
keeps ``M = J(X^0)^-1`` (after Merlet); full Newton (``newton=True``) re-evaluates and
inverts it at every step. Both share the residuals of :mod:`.constraints`, the small
inverses below and one stopping rule (:func:`step_converged`): the constant-Jacobian
iteration converges linearly, so with ``s_k`` the step sizes the error left after a step
is ``s_k rho / (1 - rho)`` with the observed rate ``rho = s_k / s_(k-1)``, i.e.
``s_k^2 / (s_(k-1) - s_k)``; a step counts as converged when that (or ``s_k`` itself) is
at most ``tol`` and it was taken from a point with ``max |F| <= ftol``. For full Newton
the estimate is conservative (its convergence is quadratic). A step larger than
:data:`MAX_STEP` is divergence. Where an iteration fails, :func:`line_search` (full
Newton with backtracking) is the fallback.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .constraints import first_initial, first_residual, second_initial, second_residual
from .geometry import KinematicConstants
from .xp import ARRAY, SCALAR

__all__ = [
    "DEFAULT_FTOL",
    "DEFAULT_MAX_ITER",
    "DEFAULT_TOL",
    "FIRST",
    "MAX_STEP",
    "SECOND",
    "Mechanism",
    "inverse2",
    "inverse3",
    "line_search",
    "newton_batch",
    "newton_scalar",
    "step2",
    "step3",
    "step_converged",
]

#: Step tolerance (inf-norm of the step; m for theta3, rad otherwise). The
#: constant-Jacobian iteration converges with a rate of about 0.01-0.1, so the error
#: left after a step below 1e-13 is ~1e-14 m at the tool.
DEFAULT_TOL = 1e-13
#: Residual tolerance on max |cf_i| (m^2). cf ~ 2 L dL, so 1e-12 m^2 is ~5e-13 m of leg
#: length; the step tolerance is the binding one.
DEFAULT_FTOL = 1e-12
#: Iteration bound of the Newton iterations.
DEFAULT_MAX_ITER = 50
#: A step larger than this (m or rad) is divergence.
MAX_STEP = 1.0
#: Iteration budget of the line-search fallback, at least.
FALLBACK_MIN_ITER = 100
_HALF_PI = 0.5 * math.pi


# ------------------------------------------------------------------------------------
# small linear algebra, over xp
# ------------------------------------------------------------------------------------


def _regular(xp, det, entries: Sequence, power: int):
    """``det`` finite and ``|det| > 1e-14 max|entries|^power``: invertible in practice."""
    scale = abs(entries[0])
    for v in entries[1:]:
        scale = xp.maximum(scale, abs(v))
    return xp.isfinite(det) & (abs(det) > 1e-14 * scale**power)


def inverse3(xp, J: Sequence) -> tuple:
    """``(M, ok)``: the inverse of a 3x3 matrix (row-major 9-tuple) by its adjugate, and
    whether it is regular (:func:`_regular`; where not, ``M`` is meaningless)."""
    a, b, c, d, e, f, g, h, i = J
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    det = a * A + b * B + c * C
    ok = _regular(xp, det, J, 3)
    r = 1.0 / xp.where(ok, det, 1.0)
    M = (
        A * r,
        (c * h - b * i) * r,
        (b * f - c * e) * r,
        B * r,
        (a * i - c * g) * r,
        (c * d - a * f) * r,
        C * r,
        (b * g - a * h) * r,
        (a * e - b * d) * r,
    )
    return M, ok


def inverse2(xp, J: Sequence) -> tuple:
    """``(M, ok)``: the inverse of a 2x2 matrix (row-major 4-tuple), as :func:`inverse3`."""
    a, b, c, d = J
    det = a * d - b * c
    ok = _regular(xp, det, J, 2)
    r = 1.0 / xp.where(ok, det, 1.0)
    return (d * r, -b * r, -c * r, a * r), ok


def step3(xp, M: Sequence, F: Sequence, x: Sequence) -> tuple:
    """``(x - M F, max |M F|)`` for 3-vectors."""
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = M
    f1, f2, f3 = F
    d1 = m11 * f1 + m12 * f2 + m13 * f3
    d2 = m21 * f1 + m22 * f2 + m23 * f3
    d3 = m31 * f1 + m32 * f2 + m33 * f3
    last = xp.maximum(xp.maximum(abs(d1), abs(d2)), abs(d3))
    return (x[0] - d1, x[1] - d2, x[2] - d3), last


def step2(xp, M: Sequence, F: Sequence, x: Sequence) -> tuple:
    """``(x - M F, max |M F|)`` for 2-vectors."""
    m11, m12, m21, m22 = M
    f1, f2 = F
    d1 = m11 * f1 + m12 * f2
    d2 = m21 * f1 + m22 * f2
    return (x[0] - d1, x[1] - d2), xp.maximum(abs(d1), abs(d2))


def step_converged(last, prev, tol: float):
    """The stopping rule on the step sizes: ``s_k <= tol`` or ``s_k^2 <= tol (s_(k-1) -
    s_k)`` (remaining error of a linear convergence at the observed rate)."""
    return (last <= tol) | (last * last <= tol * (prev - last))


# ------------------------------------------------------------------------------------
# the two mechanisms
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Mechanism:
    """What the solvers need of one parallel mechanism.

    Attributes:
        name: ``"first"`` (legs 1-3, ``X1 = (t1, t2, t3)``) or ``"second"`` (legs 4-5,
            ``X2 = (t4, t5)``).
        size: Number of unknowns (3 or 2).
        legs: Its slice of ``a``.
        residual: ``(xp, k, x, Lsq, jacobian) -> F`` or ``(F, J)`` (:mod:`.constraints`).
        initial: ``(xp, k, *L) -> X^0`` from the simplified DPRA.
        inverse: :func:`inverse3` or :func:`inverse2`.
        step: :func:`step3` or :func:`step2`.
    """

    name: str
    size: int
    legs: slice
    residual: Callable
    initial: Callable
    inverse: Callable
    step: Callable

    def valid(self, x: Sequence[float]) -> bool:
        """Inside the joint ranges that make the solution unique: ``|t1|, |t2| < 90 deg``
        and ``t3 > 0`` (first), ``|t4|, |t5| < 90 deg`` (second)."""
        ok = -_HALF_PI < x[0] < _HALF_PI and -_HALF_PI < x[1] < _HALF_PI
        return ok and (self.size == 2 or x[2] > 0.0)


FIRST = Mechanism("first", 3, slice(0, 3), first_residual, first_initial, inverse3, step3)
SECOND = Mechanism("second", 2, slice(3, 5), second_residual, second_initial, inverse2, step2)


# ------------------------------------------------------------------------------------
# one configuration
# ------------------------------------------------------------------------------------


def newton_scalar(
    mech: Mechanism,
    k: KinematicConstants,
    x: Sequence[float],
    Lsq: Sequence[float],
    newton: bool,
    tol: float,
    ftol: float,
    max_iter: int,
) -> tuple | None:
    """Eq. 18 from ``x`` on one mechanism: ``(x, iterations, max|F|)``, or ``None`` when
    it fails (a singular Jacobian, divergence, NaN, no convergence in ``max_iter``).

    ``newton=False`` is the paper's constant Jacobian (evaluated at ``x``), ``True`` full
    Newton. The reported residual is ``max |F|`` at the point the last step was taken
    from (the final point's is smaller still).
    """
    residual, inverse, step = mech.residual, mech.inverse, mech.step
    xp = SCALAR
    F, J = residual(xp, k, x, Lsq, True)
    M, ok = inverse(xp, J)
    if not ok:
        return None
    prev = math.inf
    for it in range(1, max_iter + 1):
        x, last = step(xp, M, F, x)
        if step_converged(last, prev, tol):
            fm = max(map(abs, F))
            if fm <= ftol and math.isfinite(sum(x)):
                return x, it, fm
        elif not last < MAX_STEP:  # divergent, or NaN
            return None
        prev = last
        if newton:
            F, J = residual(xp, k, x, Lsq, True)
            M, ok = inverse(xp, J)
            if not ok:
                return None
        else:
            F = residual(xp, k, x, Lsq, False)
    return None


def line_search(
    mech: Mechanism,
    k: KinematicConstants,
    x: Sequence[float],
    Lsq: Sequence[float],
    tol: float,
    ftol: float,
    max_iter: int,
) -> tuple:
    """Full Newton with a backtracking (Armijo) line search on ``|F|^2 / 2``: the fallback.

    Returns:
        ``(x, iterations, max|F|)``; ``x`` is ``None`` on failure.
    """
    xp = SCALAR
    residual = mech.residual
    last = fm = math.inf
    for it in range(max_iter + 1):
        F, J = residual(xp, k, x, Lsq, True)
        fm = max(map(abs, F))
        if not math.isfinite(fm):
            return None, it, fm
        if fm <= ftol and last <= tol:
            return x, it, fm
        M, ok = mech.inverse(xp, J)
        if it == max_iter or not ok:
            return None, it, fm
        full, size = mech.step(xp, M, F, x)
        merit = sum(v * v for v in F)
        lam = 1.0
        while True:
            trial = tuple(xi + lam * (fi - xi) for xi, fi in zip(x, full, strict=True))
            if sum(v * v for v in residual(xp, k, trial, Lsq, False)) <= (
                1.0 - 1e-4 * lam
            ) * merit or lam < 1e-10:
                break
            lam *= 0.5
        x = trial
        last = lam * size
    return None, max_iter, fm  # pragma: no cover


# ------------------------------------------------------------------------------------
# N configurations at once
# ------------------------------------------------------------------------------------


def newton_batch(
    mech: Mechanism,
    k: KinematicConstants,
    X: Sequence[np.ndarray],
    Lsq: Sequence[np.ndarray],
    newton: bool,
    tol: float,
    ftol: float,
    max_iter: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`newton_scalar` on N samples at once (a loop over the iterations).

    Each sample is recorded at the iteration where :func:`newton_scalar` stops and then
    leaves the working set, as do the samples that fail.

    Returns:
        ``(X (n, N), iterations (N,), residual (N,), ok (N,))``; NaN and ``-1`` where
        the iteration failed.
    """
    xp = ARRAY
    n = mech.size
    N = X[0].shape[0]
    X_out = np.full((n, N), np.nan)
    it_out = np.full(N, -1, dtype=np.int64)
    res_out = np.full(N, np.nan)
    idx = np.arange(N)
    F, J = mech.residual(xp, k, X, Lsq, True)
    M, ok = mech.inverse(xp, J)
    prev = np.full(N, np.inf)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for it in range(1, max_iter + 1):
            X, last = mech.step(xp, M, F, X)
            fm = abs(F[0])
            for f in F[1:]:
                fm = np.maximum(fm, abs(f))
            done = ok & step_converged(last, prev, tol) & (fm <= ftol)
            if done.any():
                sel = idx[done]
                for r in range(n):
                    X_out[r, sel] = X[r][done]
                it_out[sel] = it
                res_out[sel] = fm[done]
            keep = ok & ~done & (last < MAX_STEP)
            if not keep.all():
                if not keep.any():
                    break
                idx, X, Lsq, last = idx[keep], [x[keep] for x in X], [q[keep] for q in Lsq], last[keep]
                if not newton:
                    M = [m[keep] for m in M]
            prev = last
            if newton:
                F, J = mech.residual(xp, k, X, Lsq, True)
                M, ok = mech.inverse(xp, J)
            else:
                F = mech.residual(xp, k, X, Lsq, False)
                ok = True
    return X_out, it_out, res_out, it_out > 0
