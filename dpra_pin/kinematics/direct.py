"""The direct kinematics of the DPRA by the paper's method (section 3, Eq. 18), or by
full Newton from the same initial value, for one actuator vector or N at once.

1. Initial values ``X1^0``, ``X2^0`` from the simplified DPRA (Eq. 13', 17').
2. Newton's method on each mechanism's GC equations (:mod:`.newton`): the paper's
   constant Jacobian (``method="paper"``) or the Jacobian at every step
   (``method="newton"``, quadratic convergence: fewer, dearer iterations).
3. Where that fails (divergence, NaN, a singular Jacobian, ``max_iter`` reached), full
   Newton with a backtracking line search restarts from the initial value.
4. ``Kin_center(t1..t6)`` (Eq. 1) gives the tool pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InputError, NoAssemblyError, OutOfStrokeError
from ..params import Params
from ..validation import (
    as_matrix,
    as_vector,
    check_bool,
    clip_strokes,
    clip_strokes_rows,
    raise_out_of_stroke,
    real_array,
    stroke_violations,
)
from .constraints import FIRST, SECOND, Mechanism
from .geometry import KinematicConstants, constants, leg_joints, tool_pose
from .limits import LimitReport, limit_report
from .newton import (
    DEFAULT_FTOL,
    DEFAULT_MAX_ITER,
    DEFAULT_TOL,
    FALLBACK_MIN_ITER,
    BatchStop,
    ScalarStop,
    check_solver_options,
    line_search,
    line_search_batch,
)
from .xp import ARRAY, SCALAR

__all__ = [
    "BATCH_BLOCK",
    "DEFAULT_BATCH_METHOD",
    "METHODS",
    "METHOD_CONSTANT",
    "METHOD_FALLBACK",
    "METHOD_NEWTON",
    "METHOD_WARM",
    "BatchDirectKinematics",
    "DirectKinematicsResult",
    "direct_kinematics",
    "direct_kinematics_batch",
    "solve_mechanism",
]

#: The ``method`` arguments: the paper's constant-Jacobian Newton, or full Newton.
METHODS = ("paper", "newton")
#: Names of the solver paths in the results.
METHOD_CONSTANT = "constant-jacobian"
METHOD_WARM = "constant-jacobian (warm)"
METHOD_NEWTON = "newton"
METHOD_NEWTON_WARM = "newton (warm)"
METHOD_FALLBACK = "newton-line-search"
_COLD = (METHOD_CONSTANT, METHOD_NEWTON)  # by newton = False, True
_WARM = (METHOD_WARM, METHOD_NEWTON_WARM)
#: The batch default: full Newton, the faster of the two on arrays (docs/benchmark.md).
DEFAULT_BATCH_METHOD = "newton"
#: Samples per block of the batch solver (its arrays stay in the cache).
BATCH_BLOCK = 16384


def _method(method: object) -> bool:
    """Whether ``method`` is full Newton (``"newton"``) rather than the paper's."""
    if method == "paper":
        return False
    if method == "newton":
        return True
    raise InputError("method", method, "must be 'paper' or 'newton'")


def solve_mechanism(
    mech: Mechanism,
    k: KinematicConstants,
    L: Sequence[float],
    Lsq: Sequence[float],
    newton: bool,
    tol: float,
    ftol: float,
    max_iter: int,
    warm: Sequence[float] | None = None,
    stop: ScalarStop | None = None,
) -> tuple:
    """Steps 1-3 for one mechanism: ``(x, iterations, max|F|, path)``.

    ``L`` are its true leg lengths (m: the readings plus the offsets) and ``Lsq`` their
    squares. ``warm``: a previous
    solution to start from (the Jacobian is then evaluated there); if that fails, or
    ends outside :meth:`Mechanism.valid`, the cold start follows. ``stop``: a
    :class:`~.newton.ScalarStop` of ``(tol, ftol, max_iter)`` to use (and reset), so that
    the two mechanisms of one solve share one (its construction costs a few percent of a
    warm solve); by default a new one.

    Raises:
        NoAssemblyError: Even the line-search fallback did not converge.
    """
    if stop is None:
        stop = ScalarStop(tol, ftol, max_iter)
    else:
        stop.x = None
    if warm is not None:
        mech.iterate(SCALAR, k, warm, Lsq, newton, stop)
        if stop.x is not None and mech.valid(stop.x):
            return stop.x, stop.iterations, stop.residual, _WARM[newton]
        stop.x = None
    x0 = mech.initial(SCALAR, k, *L)
    mech.iterate(SCALAR, k, x0, Lsq, newton, stop)
    if stop.x is not None:
        return stop.x, stop.iterations, stop.residual, _COLD[newton]
    x, it, fm = line_search(
        mech.iterate, k, x0, Lsq, tol, ftol, max(2 * max_iter, FALLBACK_MIN_ITER)
    )
    if x is None:
        readings = [v - o for v, o in zip(L, k.offsets[mech.legs], strict=True)]
        raise NoAssemblyError(mech.name, readings, it, fm, ftol)
    return x, it, fm, METHOD_FALLBACK


class DirectKinematicsResult:
    """Result of :func:`direct_kinematics` (read-only).

    Attributes:
        pose: The tool frame {6} in {0} (``pin.SE3``; translation m).
        central_joints: ``(t1..t6)`` (rad, rad, m, rad, rad, rad), shape (6,).
        actuators: The input ``a = (L1..L5, theta6)``, shape (6,).
        iterations: Newton iterations of the first and of the second mechanism.
        residual: ``max |cf_i|`` over the five GC equations at the solution (m^2).
        methods: Solver path of each mechanism: ``"constant-jacobian"`` (Eq. 18 from the
            simplified-DPRA initial value), ``"constant-jacobian (warm)"`` (from the
            ``initial`` joints), ``"newton"`` / ``"newton (warm)"`` (``method="newton"``)
            or ``"newton-line-search"`` (the fallback).
        params: The design parameters used (for :attr:`leg_joints`).
        within_limits: Whether the solution respects every joint limit
            (:mod:`dpra_pin.kinematics.limits`: strokes, central and leg U-joints, spherical cones).
            Outside them the Newton iteration may have landed on another assembly mode.
        limits: The full :class:`~dpra_pin.kinematics.limits.LimitReport` (margins per joint).

    The tool pose (Eq. 1), the arrays and the ``pin.SE3`` are built on first access (the
    control loop often needs only :attr:`central_joints`), then cached.
    """

    __slots__ = (
        "_a",
        "_actuators",
        "_central",
        "_iterations",
        "_legs",
        "_limits",
        "_methods",
        "_params",
        "_pose",
        "_residual",
        "_t",
    )

    def __init__(
        self,
        pose: pin.SE3,
        central_joints: np.ndarray,
        actuators: np.ndarray,
        iterations: tuple[int, int],
        residual: float,
        methods: tuple[str, str],
        params: Params,
    ) -> None:
        self._t = self._a = self._legs = self._limits = None
        self._pose = pose
        self._central = central_joints
        self._actuators = actuators
        self._iterations = iterations
        self._residual = residual
        self._methods = methods
        self._params = params

    @classmethod
    def _lazy(cls, t, a, iterations, residual, methods, params):
        """The result from the plain floats of the solver (pose and arrays built on access)."""
        res = cls.__new__(cls)
        res._t, res._a = t, a
        res._pose = res._central = res._actuators = res._legs = res._limits = None
        res._iterations, res._residual = iterations, residual
        res._methods, res._params = methods, params
        return res

    @property
    def pose(self) -> pin.SE3:
        p = self._pose
        if p is None:
            R, O = tool_pose(SCALAR, constants(self._params), *self._t)
            p = self._pose = pin.SE3(np.array(R).reshape(3, 3), np.array(O))
        return p

    @property
    def central_joints(self) -> np.ndarray:
        c = self._central
        if c is None:
            c = self._central = np.array(self._t)
        return c

    @property
    def actuators(self) -> np.ndarray:
        c = self._actuators
        if c is None:
            c = self._actuators = np.array(self._a)
        return c

    @property
    def iterations(self) -> tuple[int, int]:
        return self._iterations

    @property
    def residual(self) -> float:
        return self._residual

    @property
    def methods(self) -> tuple[str, str]:
        return self._methods

    @property
    def params(self) -> Params:
        return self._params

    @property
    def method(self) -> str:
        """The worse of the two solver paths (fallback, then cold, then warm)."""
        m = self._methods
        if METHOD_FALLBACK in m:
            return METHOD_FALLBACK
        return m[0] if m[0] in (METHOD_CONSTANT, METHOD_NEWTON) else m[1]

    @property
    def leg_joints(self) -> np.ndarray:
        """Passive leg joints ``(u1, u2, L)`` per leg, shape (5, 3) (see :func:`leg_joints`).

        Together with :attr:`central_joints` this is the full 21-joint configuration.
        """
        q = self._legs
        if q is None:
            q = self._legs = leg_joints(self._params, self.central_joints)
        return q

    @property
    def limits(self) -> LimitReport:
        """The :class:`~dpra_pin.kinematics.limits.LimitReport` of the solution (built lazily)."""
        r = self._limits
        if r is None:
            r = self._limits = limit_report(self._params, self.central_joints, self.leg_joints)
        return r

    @property
    def within_limits(self) -> bool:
        """Whether the solution respects every joint limit (see :attr:`limits`)."""
        return self.limits.within_limits

    def __repr__(self) -> str:
        return (
            f"DirectKinematicsResult(pose={self.pose!r}, central_joints={self.central_joints!r}, "
            f"actuators={self.actuators!r}, iterations={self._iterations!r}, "
            f"residual={self._residual!r}, methods={self._methods!r})"
        )


def _initial(initial: object) -> list:
    """``(t1..t5)`` from a 5- or 6-vector of central joints (``t6`` is ignored)."""
    x = real_array(initial, "initial", "5 or 6 central joints")
    if x.shape not in ((5,), (6,)):
        raise InputError("initial", initial, "must have shape (5,) or (6,): theta1..theta5(6)")
    x = x.tolist()
    if not math.isfinite(x[0] + x[1] + x[2] + x[3] + x[4]):
        raise InputError("initial", initial, "must be finite")
    return x


def direct_kinematics(
    params: Params,
    a: Sequence[float] | np.ndarray,
    *,
    initial: Sequence[float] | np.ndarray | None = None,
    tol: float = DEFAULT_TOL,
    ftol: float = DEFAULT_FTOL,
    max_iter: int = DEFAULT_MAX_ITER,
    method: str = "paper",
) -> DirectKinematicsResult:
    """Direct kinematics of the DPRA (section 3, Eq. 18): actuators to tool pose.

    Steps 1-4 of the module docstring. ``method="paper"`` inverts the Jacobian of the
    full GC equations once, at the initial value, and repeats ``X <- X - J0^-1 F(X)``
    until the stopping rule of :mod:`.newton` holds (``max |step| <= tol`` or its
    remaining-error estimate, with ``max |F| <= ftol``); ``method="newton"`` uses the
    Jacobian at each iterate instead.

    Warm start (tracking in a control loop): with ``initial`` = the previous cycle's
    central joints, the iteration starts from ``X^0 = initial`` (its Jacobian is
    evaluated there). If that fails for a mechanism, or ends outside ``|t1|, |t2|, |t4|,
    |t5| < 90 deg``, ``t3 > 0``, that mechanism is solved cold. The methods then read
    ``"... (warm)"``.

    Args:
        params: Design parameters.
        a: Actuator coordinates ``(L1, L2, L3, L4, L5, theta6)`` (m, rad), shape (6,).
        initial: Optional warm start: ``(t1..t5)`` or ``(t1..t6)`` (``t6`` is ignored).
        tol: Step tolerance (Euclidean norm of the step; m for ``t3``, rad otherwise).
        ftol: Residual tolerance on ``max |cf_i|`` (m^2).
        max_iter: Iteration bound of the Newton phase.
        method: ``"paper"`` (constant Jacobian, the default) or ``"newton"``.

    Returns:
        The pose, the central joints, iteration counts, residual and solver paths.

    Raises:
        InputError: ``a`` is not 6 finite numbers, ``initial`` is malformed or
            ``method`` unknown.
        OutOfStrokeError: An actuator is outside its stroke (each one is listed).
        NoAssemblyError: Even the line-search fallback did not converge (e.g. leg
            lengths that no configuration of the mechanism realises).
    """
    k = constants(params)
    if type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (6,):
        av = a.tolist()
    else:
        av = as_vector(a, 6, "a").tolist()
    a0, a1, a2, a3, a4, t6 = av
    low, high = k.low, k.high
    if not (
        low[0] <= a0 <= high[0]
        and low[1] <= a1 <= high[1]
        and low[2] <= a2 <= high[2]
        and low[3] <= a3 <= high[3]
        and low[4] <= a4 <= high[4]
        and low[5] <= t6 <= high[5]
    ):
        raise_out_of_stroke(low, high, av)  # returns if within the slack: clip
        av = clip_strokes(low, high, av)
        a0, a1, a2, a3, a4, t6 = av
    newton = _method(method)
    if tol is not DEFAULT_TOL or ftol is not DEFAULT_FTOL or max_iter is not DEFAULT_MAX_ITER:
        tol, ftol, max_iter = check_solver_options(tol, ftol, max_iter)
    w1 = w2 = None
    if initial is not None:
        x = _initial(initial)
        w1, w2 = x[0:3], x[3:5]
    o1, o2, o3, o4, o5 = k.offsets  # the true lengths: readings plus offsets
    L1, L2, L3, L4, L5 = a0 + o1, a1 + o2, a2 + o3, a3 + o4, a4 + o5
    stop = ScalarStop(tol, ftol, max_iter)  # one for both mechanisms
    x1, it1, r1, m1 = solve_mechanism(
        FIRST, k, (L1, L2, L3), (L1 * L1, L2 * L2, L3 * L3), newton, tol, ftol, max_iter, w1, stop
    )
    x2, it2, r2, m2 = solve_mechanism(
        SECOND, k, (L4, L5), (L4 * L4, L5 * L5), newton, tol, ftol, max_iter, w2, stop
    )
    t = [x1[0], x1[1], x1[2], x2[0], x2[1], t6]
    return DirectKinematicsResult._lazy(t, av, (it1, it2), r1 if r1 > r2 else r2, (m1, m2), params)


@dataclass(frozen=True, eq=False)
class BatchDirectKinematics:
    """Result of :func:`direct_kinematics_batch` (N samples).

    Attributes:
        positions: Tool points O6 in {0}, shape (N, 3) (m).
        rotations: Tool orientations R6, shape (N, 3, 3).
        central_joints: ``(t1..t6)`` per sample, shape (N, 6).
        iterations: Newton iterations of the first and second mechanism, shape (N, 2).
        residual: ``max |cf_i|`` per sample (m^2), shape (N,).
        fallback: True where either mechanism needed the line-search fallback, (N,).
        converged: False where even the fallback failed (those rows are NaN), (N,).
        method: The method used, ``"paper"`` or ``"newton"``.
    """

    positions: np.ndarray
    rotations: np.ndarray
    central_joints: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    fallback: np.ndarray
    converged: np.ndarray
    method: str = DEFAULT_BATCH_METHOD


def direct_kinematics_batch(
    params: Params,
    A: np.ndarray,
    *,
    tol: float = DEFAULT_TOL,
    ftol: float = DEFAULT_FTOL,
    max_iter: int = DEFAULT_MAX_ITER,
    check_strokes: bool = True,
    method: str = DEFAULT_BATCH_METHOD,
) -> BatchDirectKinematics:
    """Vectorised :func:`direct_kinematics`: the same algorithm on N inputs at once.

    The Newton iteration runs on a block of samples together (a loop over the
    iterations, not over the samples); samples where it fails are finished by the
    line-search fallback, all at once (:func:`~.newton.line_search_batch`: the same steps
    as the scalar solver's, sample by sample). A sample where even that fails is reported with
    ``converged = False`` and NaN rows instead of raising. The default ``method`` is
    full Newton, which is the faster of the two here; ``method="paper"`` gives the
    paper's iteration (and iteration counts) exactly.

    Args:
        params: Design parameters.
        A: Actuator coordinates, shape (N, 6) (m, rad).
        tol: Step tolerance, as in :func:`direct_kinematics`.
        ftol: Residual tolerance (m^2).
        max_iter: Iteration bound of the Newton phase.
        check_strokes: Raise :class:`OutOfStrokeError` if any sample is out of stroke.
        method: ``"newton"`` (default) or ``"paper"``.

    Returns:
        Poses, central joints, iterations, residuals and masks.

    Raises:
        InputError: ``A`` is not an (N, 6) finite array, or ``method`` is unknown.
        OutOfStrokeError: With ``check_strokes``, the violations of the first offending
            sample (its row index is the exception's ``sample`` attribute).
    """
    newton = _method(method)
    k = constants(params)
    tol, ftol, max_iter = check_solver_options(tol, ftol, max_iter)
    check_strokes = check_bool(check_strokes, "check_strokes")
    A = as_matrix(A, 6, "A")
    N = A.shape[0]
    AT = np.ascontiguousarray(A.T)  # one row per actuator: contiguous blocks
    if check_strokes:
        AT, within = clip_strokes_rows(k.low, k.high, AT)
        if not within.all():
            row = int(np.flatnonzero(~within)[0])
            exc = OutOfStrokeError(stroke_violations(k.low, k.high, A[row].tolist()))
            exc.sample = row
            raise exc
    X = np.empty((5, N))
    its = np.empty((2, N), dtype=np.int64)
    res = np.empty((2, N))
    ok = np.empty((2, N), dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for lo in range(0, N, BATCH_BLOCK):
            sl = slice(lo, min(N, lo + BATCH_BLOCK))
            for m, (mech, rows) in enumerate(((FIRST, slice(0, 3)), (SECOND, slice(3, 5)))):
                L = [AT[j, sl] + k.offsets[j] for j in range(mech.legs.start, mech.legs.stop)]
                stop = BatchStop(mech.size, sl.stop - lo, tol, ftol, max_iter)
                mech.iterate(ARRAY, k, mech.initial(ARRAY, k, *L), [v * v for v in L], newton, stop)
                X[rows, sl], its[m, sl], res[m, sl], ok[m, sl] = (
                    stop.X,
                    stop.iterations,
                    stop.residual,
                    stop.ok,
                )
    fallback = ~(ok[0] & ok[1])
    converged = np.ones(N, dtype=bool)
    fallback_iter = max(2 * max_iter, FALLBACK_MIN_ITER)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for m, (mech, rows) in enumerate(((FIRST, slice(0, 3)), (SECOND, slice(3, 5)))):
            # the samples whose iteration failed: the line search of solve_mechanism, all
            # at once (the same steps sample by sample)
            idx = np.flatnonzero(~ok[m])
            if not idx.size:
                continue
            L = [AT[j, idx] + k.offsets[j] for j in range(mech.legs.start, mech.legs.stop)]
            x0 = mech.initial(ARRAY, k, *L)
            Xf, its[m, idx], res[m, idx] = line_search_batch(
                mech.iterate, k, x0, [v * v for v in L], tol, ftol, fallback_iter
            )
            X[rows, idx] = Xf
            converged[idx[its[m, idx] < 0]] = False
    X[:, ~converged] = np.nan
    theta = np.concatenate([X, AT[5:6]]).T
    R, O = tool_pose(ARRAY, k, *X, AT[5])
    return BatchDirectKinematics(
        np.stack(O, axis=1),
        np.stack(R, axis=1).reshape(N, 3, 3),
        theta,
        its.T.copy(),
        np.maximum(res[0], res[1]),
        fallback,
        converged,
        method,
    )
