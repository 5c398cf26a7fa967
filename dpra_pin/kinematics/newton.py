"""Newton's method on the GC equations (paper Eq. 18): the paper's constant-Jacobian
iteration and full Newton, for one configuration (floats) or N at once (arrays).

``X <- X - M F(X)``: the paper evaluates the Jacobian once, at the initial value, and
keeps ``M = J(X^0)^-1`` (after Merlet); full Newton (``newton=True``) re-evaluates and
inverts it at every step. Both run the step functions of :mod:`.constraints` and share
one stopping rule (:func:`step_converged`): the constant-Jacobian iteration converges
linearly, so with ``s_k`` the step sizes (Euclidean norms) the error left after a step is
``s_k rho / (1 - rho)`` with the observed rate ``rho = s_k / s_(k-1)``, i.e.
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

from .constraints import first_initial, first_step, second_initial, second_step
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
    "line_search",
    "newton_batch",
    "newton_scalar",
    "step_converged",
]

#: Step tolerance (Euclidean norm of the step; m for theta3, rad otherwise). The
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
        step: ``(xp, k, x, Lsq, M) -> (x_next, |step|, F, J, M, ok)``, one step of Eq. 18
            (:func:`~.constraints.first_step`, :func:`~.constraints.second_step`).
        initial: ``(xp, k, *L) -> X^0`` from the simplified DPRA.
    """

    name: str
    size: int
    legs: slice
    step: Callable
    initial: Callable

    def valid(self, x: Sequence[float]) -> bool:
        """Inside the joint ranges that make the solution unique: ``|t1|, |t2| < 90 deg``
        and ``t3 > 0`` (first), ``|t4|, |t5| < 90 deg`` (second)."""
        ok = -_HALF_PI < x[0] < _HALF_PI and -_HALF_PI < x[1] < _HALF_PI
        return ok and (self.size == 2 or x[2] > 0.0)


FIRST = Mechanism("first", 3, slice(0, 3), first_step, first_initial)
SECOND = Mechanism("second", 2, slice(3, 5), second_step, second_initial)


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

    ``newton=False`` is the paper's constant Jacobian (evaluated at ``x``: the first step
    is a full Newton step), ``True`` full Newton. The reported residual is ``max |F|`` at
    the point the last step was taken from (the final point's is smaller still).
    """
    step, xp = mech.step, SCALAR
    x, size, F, _, M, ok = step(xp, k, x, Lsq, None)
    prev = math.inf
    for it in range(1, max_iter + 1):
        if not ok:
            return None
        if step_converged(size, prev, tol):
            fm = max(map(abs, F))
            if fm <= ftol and math.isfinite(sum(x)):
                return x, it, fm
        elif not size < MAX_STEP:  # divergent, or NaN
            return None
        prev = size
        x, size, F, _, M, ok = step(xp, k, x, Lsq, None if newton else M)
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
    xp, step = SCALAR, mech.step
    last = fm = math.inf
    for it in range(max_iter + 1):
        full, size, F, _, M, ok = step(xp, k, x, Lsq, None)
        fm = max(map(abs, F))
        if not math.isfinite(fm):
            return None, it, fm
        if fm <= ftol and last <= tol:
            return x, it, fm
        if it == max_iter or not ok:
            return None, it, fm
        merit = sum(v * v for v in F)
        lam = 1.0
        while True:
            trial = tuple(xi + lam * (fi - xi) for xi, fi in zip(x, full, strict=True))
            Ft = step(xp, k, trial, Lsq, M)[2]
            if sum(v * v for v in Ft) <= (1.0 - 1e-4 * lam) * merit or lam < 1e-10:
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
    xp, step = ARRAY, mech.step
    n = mech.size
    N = X[0].shape[0]
    X_out = np.full((n, N), np.nan)
    it_out = np.full(N, -1, dtype=np.int64)
    res_out = np.full(N, np.nan)
    idx = np.arange(N)
    prev = np.full(N, np.inf)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        X, size, F, _, M, ok = step(xp, k, X, Lsq, None)
        for it in range(1, max_iter + 1):
            fm = xp.absmax(F)
            done = ok & step_converged(size, prev, tol) & (fm <= ftol)
            if done.any():
                sel = idx[done]
                for r in range(n):
                    X_out[r, sel] = X[r][done]
                it_out[sel] = it
                res_out[sel] = fm[done]
            keep = ok & ~done & (size < MAX_STEP)
            if not keep.all():
                if not keep.any():
                    break
                idx, size = idx[keep], size[keep]
                X, Lsq = [x[keep] for x in X], [q[keep] for q in Lsq]
                M = [m[keep] for m in M]
            prev = size
            X, size, F, _, M, ok = step(xp, k, X, Lsq, None if newton else M)
    return X_out, it_out, res_out, it_out > 0
