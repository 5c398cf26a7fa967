"""Newton's method on the GC equations (paper Eq. 18): its stopping rule, the records
of where it stopped (one configuration or N), and the line-search fallback.

``X <- X - M F(X)``: the paper evaluates the Jacobian once, at the initial value, and
keeps ``M = J(X^0)^-1`` (after Merlet); full Newton re-evaluates and inverts it at every
step. The iteration itself is written once per mechanism (the GC equations' module), for
floats and arrays alike; it reports the steps that may end it (:func:`step_ends`, or
every step when the record's ``every_step`` is set) to a *stop record* whose ``settle``
decides when to stop:
:class:`ScalarStop` (one configuration), :class:`BatchStop` (N at once: every sample is
recorded at the step where it stops, the iteration runs until all have stopped) or
:class:`Probe` (one step: ``F`` and ``J`` at a point and the full Newton step from it).
The C kernel's generator traces the same iterations with a record of its own
(:class:`dpra_pin.codegen.functions.TracedStop`), which cuts the loop after its first step.

The stopping rule (:func:`step_ends`): the constant-Jacobian iteration converges
linearly, so with ``s_k`` the step sizes (Euclidean norms) the error left after a step is
``s_k rho / (1 - rho)`` with the observed rate ``rho = s_k / s_(k-1)``, i.e.
``s_k^2 / (s_(k-1) - s_k)``; a step counts as converged when that (or ``s_k`` itself) is
at most ``tol`` and it was taken from a point with ``max |F| <= ftol``. For full Newton
the estimate is conservative (its convergence is quadratic). A step of at least
:data:`MAX_STEP`, or NaN (a singular Jacobian, see :mod:`.linalg`), is divergence. Where
the iteration fails, :func:`line_search` (full Newton with backtracking) is the fallback.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..validation import check_int, check_real
from .xp import ARRAY, SCALAR

if TYPE_CHECKING:
    from .constants import KinematicConstants

__all__ = [
    "COMPRESS",
    "DEFAULT_FTOL",
    "DEFAULT_MAX_ITER",
    "DEFAULT_TOL",
    "FALLBACK_MIN_ITER",
    "MAX_STEP",
    "BatchStop",
    "Probe",
    "ScalarStop",
    "check_solver_options",
    "line_search",
    "line_search_batch",
    "step_ends",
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
#: A step this large (m or rad) is divergence.
MAX_STEP = 1.0
#: Iteration budget of the line-search fallback, at least.
FALLBACK_MIN_ITER = 100
#: The batch iteration drops its stopped rows when at most this fraction is left open.
COMPRESS = 0.5
#: Ranges of the solver options: below ``MIN_TOL`` (``MIN_FTOL``) the steps (residuals)
#: are rounding noise and the iteration could not stop; above ``MAX_TOL`` it stops far
#: from the solution; ``MAX_ITER`` bounds the work.
MIN_TOL, MAX_TOL = 1e-15, 1e-3
MIN_FTOL, MAX_FTOL = 1e-15, 1e-3
MAX_ITER = 10_000


def check_solver_options(tol: object, ftol: object, max_iter: object) -> tuple[float, float, int]:
    """``(tol, ftol, max_iter)`` validated: ``tol`` in [MIN_TOL, MAX_TOL] (m or rad),
    ``ftol`` in [MIN_FTOL, MAX_FTOL] (m^2), ``max_iter`` an integer in [1, MAX_ITER].

    Raises:
        InputError: A value of the wrong type or out of range.
    """
    return (
        check_real(tol, "tol", MIN_TOL, MAX_TOL),
        check_real(ftol, "ftol", MIN_FTOL, MAX_FTOL),
        check_int(max_iter, "max_iter", 1, MAX_ITER),
    )


def step_ends(size, prev, tol):
    """Whether the iteration ends after a step of size ``size`` (the previous one
    ``prev``), elementwise: the stopping rule holds (``s_k <= tol`` or ``s_k^2 <= tol
    (s_(k-1) - s_k)``) or the step diverges (``>= MAX_STEP``, or NaN).

    Where the rule holds, the stop records still require ``max |F| <= ftol``. The scalar
    iterations inline this test (a function call per step would cost more than it).
    """
    return (
        (size <= tol) | (size * size <= tol * (prev - size)) | (size >= MAX_STEP) | (size != size)
    )


class ScalarStop:
    """Where the iteration of one configuration stopped.

    Attributes:
        tol, ftol, max_iter: The stopping rule's tolerances and the iteration bound.
        x: The solution (a tuple), or ``None`` while (or if) there is none.
        iterations: The number of steps taken to it (set with :attr:`x`).
        residual: ``max |F|`` at the point the last step was taken from (m^2; the final
            point's is smaller still; set with :attr:`x`).
    """

    __slots__ = ("ftol", "iterations", "max_iter", "residual", "tol", "x")
    #: Only the steps that :func:`step_ends` are settled.
    every_step = False

    def __init__(self, tol: float, ftol: float, max_iter: int) -> None:
        self.tol, self.ftol, self.max_iter = tol, ftol, max_iter
        self.x = None

    def settle(self, it: int, size: float, prev: float, F: tuple, x: tuple, J: tuple) -> bool:
        """Called by the iteration when :func:`step_ends`: whether to stop (converged,
        or divergent: then :attr:`x` stays ``None``)."""
        if size < MAX_STEP:
            fm = max(map(abs, F))
            if not fm <= self.ftol:
                return False
            self.x, self.iterations, self.residual = x, it, fm
        return True


class BatchStop:
    """Where the iteration of N configurations stopped, sample by sample.

    Each sample is recorded at the step where it satisfies the rule of
    :class:`ScalarStop` (so its result and iteration count are those of the scalar
    solve); samples that diverge, or reach ``max_iter``, are failures. When at most
    :data:`COMPRESS` of the rows the iteration works on are still open, :meth:`settle`
    returns their indices and the iteration goes on with those rows only.

    Attributes:
        X: The solutions, shape (n, N); NaN where the iteration failed.
        iterations: Steps taken per sample, shape (N,); ``-1`` where it failed.
        residual: ``max |F|`` per sample (m^2), shape (N,); NaN where it failed.
    """

    def __init__(self, n: int, N: int, tol: float, ftol: float, max_iter: int) -> None:
        self.tol, self.ftol, self.max_iter = tol, ftol, max_iter
        self.X = np.full((n, N), np.nan)
        self.iterations = np.full(N, -1, dtype=np.int64)
        self.residual = np.full(N, np.nan)
        self._rows = np.arange(N)  # the sample of each row the iteration works on
        self._open = np.ones(N, dtype=bool)

    #: Every step is settled: :meth:`settle` looks at them sample by sample.
    every_step = True

    @property
    def ok(self) -> np.ndarray:
        """Where the iteration converged, shape (N,)."""
        return self.iterations > 0

    def settle(self, it: int, size, prev, F: tuple, x: tuple, J: tuple):
        """Record the samples that stop at this step.

        Returns:
            ``True`` when all have stopped, the indices of the rows to go on with when
            few are left open, else ``False``.
        """
        ends = step_ends(size, prev, self.tol) & self._open
        if ends.any():
            fm = ARRAY.absmax(F)
            finite = size < MAX_STEP
            done = ends & finite & (fm <= self.ftol)
            if done.any():
                samples = self._rows[done]
                for r, v in enumerate(x):
                    self.X[r, samples] = v[done]
                self.iterations[samples] = it
                self.residual[samples] = fm[done]
            self._open &= ~(done | (ends & ~finite))
        n_open = np.count_nonzero(self._open)
        if n_open == 0:
            return True
        if n_open > COMPRESS * self._open.size:
            return False
        keep = np.flatnonzero(self._open)
        self._rows = self._rows[keep]
        self._open = np.ones(n_open, dtype=bool)
        return keep


class Probe:
    """A stop record for one step: ``F`` and ``J`` at the starting point and the point
    ``x`` the full Newton step leads to (NaN if ``J`` is singular)."""

    __slots__ = ("F", "J", "x")
    tol = math.inf
    max_iter = 1
    #: The one step is settled.
    every_step = True

    def settle(self, it: int, size, prev, F: tuple, x: tuple, J: tuple) -> bool:
        self.F, self.J, self.x = F, J, x
        return True


def line_search(
    iterate: Callable,
    k: KinematicConstants,
    x: Sequence[float],
    Lsq: Sequence[float],
    tol: float,
    ftol: float,
    max_iter: int,
) -> tuple:
    """Full Newton with a backtracking (Armijo) line search on ``|F|^2 / 2``: the fallback.

    Each evaluation is one :class:`Probe` step of the mechanism's iteration ``iterate``
    (``(xp, k, x, Lsq, newton, stop) -> stop``).

    Returns:
        ``(x, iterations, max|F|)``; ``x`` is ``None`` on failure.
    """
    last = fm = math.inf
    for it in range(max_iter + 1):
        probe = iterate(SCALAR, k, x, Lsq, True, Probe())
        F, full = probe.F, probe.x
        fm = max(map(abs, F))
        if not math.isfinite(fm):
            return None, it, fm
        if fm <= ftol and last <= tol:
            return tuple(x), it, fm
        if it == max_iter or not math.isfinite(sum(full)):
            return None, it, fm
        merit = sum(v * v for v in F)
        lam = 1.0
        while True:
            trial = tuple(xi + lam * (fi - xi) for xi, fi in zip(x, full, strict=True))
            Ft = iterate(SCALAR, k, trial, Lsq, True, Probe()).F
            if sum(v * v for v in Ft) <= (1.0 - 1e-4 * lam) * merit or lam < 1e-10:
                break
            lam *= 0.5
        last = lam * math.dist(x, full)
        x = trial
    return None, max_iter, fm  # pragma: no cover


def line_search_batch(
    iterate: Callable,
    k: KinematicConstants,
    x: Sequence[np.ndarray],
    Lsq: Sequence[np.ndarray],
    tol: float,
    ftol: float,
    max_iter: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`line_search` on N starting points at once: the same steps, sample by
    sample (each with its own backtracking factor), on arrays.

    Each pass evaluates the open samples together (one :class:`Probe` of ``iterate``
    with arrays), so the N searches cost about as many array evaluations as the
    longest of them, not N times as many scalar ones.

    Args:
        iterate: The mechanism's iteration, as for :func:`line_search`.
        k: The kinematic constants.
        x: The starting points, one array of N per unknown.
        Lsq: The squared true leg lengths, one array of N per leg (m^2).
        tol, ftol, max_iter: As for :func:`line_search`.

    Returns:
        ``(X, iterations, residual)``: the solutions, shape (n, N), NaN where the
        search failed; the iterations, (N,), ``-1`` where it failed; ``max |F|`` at the
        solutions (m^2), (N,).
    """
    x = [np.array(v, dtype=float) for v in x]
    Lsq = [np.asarray(v, dtype=float) for v in Lsq]
    n, N = len(x), x[0].size
    X = np.full((n, N), np.nan)
    iterations = np.full(N, -1, dtype=np.int64)
    residual = np.full(N, np.nan)
    rows = np.arange(N)  # the sample of each open row
    last = np.full(N, math.inf)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for it in range(max_iter + 1):
            if rows.size == 0:
                break
            probe = iterate(ARRAY, k, x, Lsq, True, Probe())
            F, full = probe.F, probe.x
            fm = ARRAY.absmax(F)
            finite = np.isfinite(fm)
            done = finite & (fm <= ftol) & (last <= tol)
            if done.any():
                for r, v in enumerate(x):
                    X[r, rows[done]] = v[done]
                iterations[rows[done]] = it
                residual[rows[done]] = fm[done]
            failed = ~finite | ~np.isfinite(sum(full)) if it < max_iter else ~done
            keep = np.flatnonzero(~(done | failed))
            if keep.size < rows.size:
                rows, last = rows[keep], last[keep]
                x, Lsq = [v[keep] for v in x], [v[keep] for v in Lsq]
                F, full = [v[keep] for v in F], [v[keep] for v in full]
            if rows.size == 0:
                break
            merit = sum(v * v for v in F)
            lam = np.ones(rows.size)
            trial = [v.copy() for v in x]
            pending = np.arange(rows.size)
            while pending.size:
                lp = lam[pending]
                for t, xi, fi in zip(trial, x, full, strict=True):
                    t[pending] = xi[pending] + lp * (fi[pending] - xi[pending])
                sub = [t[pending] for t in trial]
                Ft = iterate(ARRAY, k, sub, [v[pending] for v in Lsq], True, Probe()).F
                accept = (sum(v * v for v in Ft) <= (1.0 - 1e-4 * lp) * merit[pending]) | (
                    lp < 1e-10
                )
                pending = pending[~accept]
                lam[pending] *= 0.5
            last = lam * np.sqrt(sum((xi - fi) ** 2 for xi, fi in zip(x, full, strict=True)))
            x = trial
    return X, iterations, residual
