"""Identification of the calibration deviations from measured tool poses: which of them
the data can see (the rank and null space of the identification Jacobian), and the
nonlinear least-squares fit of those it can (docs/calibration.md).

The residuals are the predicted minus the measured tool points divided by
``sigma_position`` (m) and, with full-pose data, the rotation errors ``log3(R_predicted
R_measured^T)`` divided by ``sigma_orientation`` (rad); the unknowns are the deviations
(m). Which deviations the data can identify is judged at the drawing (no deviations:
the design and the measured configurations decide it, not the starting values), by the
rank of the weighted identification Jacobian. The fit is scipy's ``least_squares``
(Levenberg-Marquardt, MINPACK) with the exact Jacobian of :mod:`.model`, from the
starting values; a trial step that leaves the parameters' bounds (``+-MAX_DEVIATION``) or
breaks an assembly is rejected. The deviations the data cannot identify stay at their
starting values. (The trust-region solvers spend most of their time in scipy's SVD,
which contends for the cores of a loaded machine: 10x slower here.)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError, DpraError, InputError, MeasurementError
from ..params import DEVIATION_NAMES, Params
from ..validation import check_int, check_real
from .measurements import Measurements, check_measurements
from .model import Prediction, deviation_jacobian, pose_errors, predict, rotation_error_jacobian

__all__ = [
    "DEFAULT_MAX_EVALUATIONS",
    "DEFAULT_SIGMA_ORIENTATION",
    "DEFAULT_SIGMA_POSITION",
    "MAX_EVALUATIONS",
    "MAX_SIGMA",
    "MIN_SIGMA",
    "RANK_TOLERANCE",
    "CalibrationResult",
    "Identifiability",
    "calibrate",
    "identifiability",
    "weighted_jacobian",
]

#: Default standard deviation of a measured coordinate of the tool point (m): a laser
#: tracker's 10 micrometres.
DEFAULT_SIGMA_POSITION = 1e-5
#: Default standard deviation of a measured orientation angle (rad): 20 microradians.
DEFAULT_SIGMA_ORIENTATION = 2e-5
#: A singular value below this fraction of the largest is zero: a direction the data
#: cannot see (the exact null directions come out at ~1e-14, rounding).
RANK_TOLERANCE = 1e-8
#: Sigmas outside these bounds are typos (m or rad).
MIN_SIGMA, MAX_SIGMA = 1e-12, 1.0
#: Residual evaluations of the fit allowed by default, and at most.
DEFAULT_MAX_EVALUATIONS, MAX_EVALUATIONS = 100, 10_000


@dataclass(frozen=True, eq=False)
class Identifiability:
    """What a set of measurements can identify.

    Attributes:
        rank: Rank of the weighted identification Jacobian (at most 35).
        singular_values: Its singular values, largest first.
        identifiable: The deviations fitted.
        unidentifiable: The deviations held at their starting values, one per direction
            the data cannot see.
        combinations: Those directions, one readable line each: moving the deviations
            by any multiple of ``name + c other + ...`` changes no measured pose.
        condition_number: 2-norm condition number of the Jacobian's identifiable
            columns (the fit's conditioning).
    """

    rank: int
    singular_values: np.ndarray
    identifiable: tuple[str, ...]
    unidentifiable: tuple[str, ...]
    combinations: tuple[str, ...]
    condition_number: float


def _null_basis(V: np.ndarray, rank: int) -> tuple[np.ndarray, list[int]]:
    """A basis of the null space in reduced row-echelon form: each vector has a 1 at its
    pivot (the largest entry left) and 0 at the other pivots. Returns ``(rows, pivots)``."""
    A = V[:, rank:].T.copy()
    pivots: list[int] = []
    for r in range(A.shape[0]):
        free = [c for c in range(A.shape[1]) if c not in pivots]
        c = free[int(np.argmax(np.abs(A[r, free])))]
        A[r] /= A[r, c]
        for other in range(A.shape[0]):
            if other != r:
                A[other] -= A[other, c] * A[r]
        pivots.append(c)
    A[np.abs(A) < 1e-9] = 0.0
    return A, pivots


def _describe(row: np.ndarray, pivot: int, names: tuple[str, ...]) -> str:
    parts = [names[pivot]]
    for c in np.argsort(-np.abs(row)):
        if c == pivot or row[c] == 0.0:
            continue
        sign = "-" if row[c] < 0 else "+"
        parts.append(f"{sign} {abs(row[c]):.4g} {names[c]}")
    return " ".join(parts)


def identifiability(W: np.ndarray, names: tuple[str, ...] = DEVIATION_NAMES) -> Identifiability:
    """Rank, null space and the identifiable subset of a weighted identification
    Jacobian ``W`` (M, 35) (:func:`weighted_jacobian`).

    The null space (singular values below :data:`RANK_TOLERANCE` of the largest) is
    written in reduced row-echelon form; its pivots are the unidentifiable deviations, so
    that the remaining columns have full rank.
    """
    _, s, Vt = np.linalg.svd(W, full_matrices=W.shape[0] < W.shape[1])  # Vt: 35 x 35
    rank = int(np.sum(s > RANK_TOLERANCE * s[0])) if s.size and s[0] > 0 else 0
    rows, pivots = _null_basis(Vt.T, rank)
    keep = [c for c in range(len(names)) if c not in pivots]
    sk = np.linalg.svd(W[:, keep], compute_uv=False) if keep else np.array([1.0])
    cond = float(sk[0] / sk[-1]) if sk[-1] > 0 else math.inf
    return Identifiability(
        rank,
        s,
        tuple(names[c] for c in keep),
        tuple(names[c] for c in sorted(pivots)),
        tuple(_describe(row, p, names) for row, p in zip(rows, pivots, strict=True)),
        cond,
    )


def weighted_jacobian(
    params: Params,
    m: Measurements,
    prediction: Prediction,
    sigma_position: float,
    sigma_orientation: float,
) -> np.ndarray:
    """d(weighted residuals)/d(deviations), shape (3N or 6N, 35): per measurement its
    three position rows over ``sigma_position`` then, with full-pose data, its three
    rotation rows over ``sigma_orientation``."""
    twist = deviation_jacobian(params, prediction.central_joints)
    blocks = [twist[:, :3] / sigma_position]
    if m.rotations is not None:
        blocks.append(rotation_error_jacobian(prediction, m.rotations, twist) / sigma_orientation)
    return np.concatenate(blocks, axis=1).reshape(-1, len(DEVIATION_NAMES))


def _residuals(m: Measurements, prediction: Prediction, sp: float, so: float) -> np.ndarray:
    dp, dr = pose_errors(prediction, m.positions, m.rotations)
    blocks = [dp / sp] if dr is None else [dp / sp, dr / so]
    return np.concatenate(blocks, axis=1).ravel()


@dataclass(frozen=True, eq=False)
class CalibrationResult:
    """The outcome of :func:`calibrate`.

    Attributes:
        params: The calibrated parameters (the starting ones with the identified
            deviations).
        identified: ``{name: value}`` of the fitted deviations (m).
        standard_deviations: ``{name: sigma}`` of each fitted value (m), from the fit's
            covariance scaled by its residual variance.
        identifiability: The :class:`Identifiability` of the measurements.
        rms_before, max_before, rms_after, max_after: RMS and largest distance between
            predicted and measured tool points (m), with the starting and the calibrated
            parameters.
        rotation_rms_before, rotation_rms_after: RMS rotation error (rad), full-pose data
            only (else ``None``).
        measurements: N.
        evaluations: Residual evaluations of the fit.
        seconds: Wall time of the calibration (s).
    """

    params: Params
    identified: dict[str, float]
    standard_deviations: dict[str, float]
    identifiability: Identifiability
    rms_before: float
    max_before: float
    rms_after: float
    max_after: float
    rotation_rms_before: float | None
    rotation_rms_after: float | None
    measurements: int
    evaluations: int
    seconds: float = field(default=0.0)

    def as_dict(self) -> dict:
        """JSON-ready (SI units)."""
        ident = self.identifiability
        return {
            "identified": self.identified,
            "unidentifiable": list(ident.unidentifiable),
            "rms_before_m": self.rms_before,
            "rms_after_m": self.rms_after,
            "max_after_m": self.max_after,
            "condition_number": ident.condition_number,
            "measurements": self.measurements,
            "max_before_m": self.max_before,
            "rotation_rms_before_rad": self.rotation_rms_before,
            "rotation_rms_after_rad": self.rotation_rms_after,
            "standard_deviations": self.standard_deviations,
            "rank": ident.rank,
            "unobservable_combinations": list(ident.combinations),
            "evaluations": self.evaluations,
            "time_s": self.seconds,
        }


def _stats(m: Measurements, prediction: Prediction) -> tuple[float, float, float | None]:
    dp, dr = pose_errors(prediction, m.positions, m.rotations)
    dist = np.linalg.norm(dp, axis=1)
    rot = None if dr is None else float(np.sqrt(np.mean(np.sum(dr * dr, axis=1))))
    return float(np.sqrt(np.mean(dist * dist))), float(dist.max()), rot


def calibrate(
    params: Params,
    measurements: Measurements,
    *,
    sigma_position: float = DEFAULT_SIGMA_POSITION,
    sigma_orientation: float = DEFAULT_SIGMA_ORIENTATION,
    max_evaluations: int = DEFAULT_MAX_EVALUATIONS,
) -> CalibrationResult:
    """Identify the deviations of ``params`` from ``measurements`` (module docstring).

    Args:
        params: The starting parameters (their deviations are the starting values, 0 for
            the drawing).
        measurements: The measured poses (:func:`~.measurements.read_measurements`).
        sigma_position: Standard deviation of a measured coordinate (m).
        sigma_orientation: Standard deviation of a measured angle (rad).
        max_evaluations: Largest number of residual evaluations of the fit.

    Returns:
        The calibrated parameters, the fitted values with their standard deviations, the
        unidentifiable deviations and the errors before and after.

    Raises:
        MeasurementError: Fewer residuals than unknown deviations, or a reading outside
            its stroke.
        InputError: A sigma out of range.
        ConvergenceError: A measurement the starting parameters cannot assemble, or a fit
            that does not converge.
    """
    from scipy.optimize import least_squares

    start = time.perf_counter()
    sp = check_real(sigma_position, "sigma_position", MIN_SIGMA, MAX_SIGMA)
    so = check_real(sigma_orientation, "sigma_orientation", MIN_SIGMA, MAX_SIGMA)
    max_evaluations = check_int(max_evaluations, "max_evaluations", 1, MAX_EVALUATIONS)
    if not isinstance(measurements, Measurements):
        raise InputError("measurements", measurements, "must be a Measurements")
    m = measurements
    check_measurements(m, params)
    per = 6 if m.full_pose else 3
    n_dev = len(DEVIATION_NAMES)
    if per * m.count <= n_dev:
        kind = "full pose" if per == 6 else "positions only"
        raise MeasurementError(
            "measurements",
            m.count,
            f"{m.count} measurements give {per * m.count} equations for the {n_dev} unknown "
            f"deviations: at least {n_dev // per + 1} are needed ({kind})",
        )
    first = predict(params, m.actuators)
    rms0, max0, rot0 = _stats(m, first)
    # identifiability is a property of the design and the poses: judged at the drawing
    # (no deviations), where the exact symmetries show, whatever the starting values
    # (or at the starting values if the drawing cannot assemble some readings)
    drawing = params.replace(**dict.fromkeys(DEVIATION_NAMES, 0.0))
    try:
        at_drawing = predict(drawing, m.actuators)
    except ConvergenceError:
        drawing, at_drawing = params, first
    ident = identifiability(weighted_jacobian(drawing, m, at_drawing, sp, so))
    names = ident.identifiable
    if not names:
        raise MeasurementError("measurements", m.count, "identify none of the 35 deviations")
    cols = [DEVIATION_NAMES.index(n) for n in names]
    cache: dict[str, object] = {}

    def at(x: np.ndarray) -> tuple[Params, Prediction]:
        key = x.tobytes()
        if cache.get("key") != key:
            p = params.replace(**{n: float(v) for n, v in zip(names, x, strict=True)})
            cache.update(key=key, value=(p, predict(p, m.actuators)))
        return cache["value"]  # type: ignore[return-value]

    def fun(x: np.ndarray) -> np.ndarray:
        try:
            _, pred = at(x)
        except DpraError:  # a trial step that breaks an assembly: reject it
            return np.full(per * m.count, np.inf)
        return _residuals(m, pred, sp, so)

    def jac(x: np.ndarray) -> np.ndarray:
        p, pred = at(x)
        return weighted_jacobian(p, m, pred, sp, so)[:, cols]

    x0 = np.array([getattr(params, n) for n in names])
    fit = least_squares(
        fun,
        x0,
        jac=jac,
        method="lm",
        x_scale="jac",
        ftol=1e-12,
        xtol=1e-12,
        gtol=1e-12,
        max_nfev=max_evaluations,
    )
    if fit.status <= 0 or not np.all(np.isfinite(fit.fun)):
        rms = float(np.sqrt(np.mean(fit.fun * fit.fun)))
        exc = ConvergenceError("calibration least squares", int(fit.nfev), rms, 1.0)
        exc.args = (
            f"the calibration did not converge after {fit.nfev} evaluations "
            f"({fit.message.rstrip('.').lower()}): weighted residual rms {rms:.3g} (1 is the "
            "noise); allow more evaluations or check the measurements",
        )
        raise exc
    calibrated, pred = at(fit.x)
    rms1, max1, rot1 = _stats(m, pred)
    W = jac(fit.x)
    dof = W.shape[0] - W.shape[1]
    scale = 2.0 * float(fit.cost) / dof
    cov = np.linalg.pinv(W.T @ W) * scale
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return CalibrationResult(
        calibrated,
        {n: float(v) for n, v in zip(names, fit.x, strict=True)},
        {n: float(v) for n, v in zip(names, sd, strict=True)},
        ident,
        rms0,
        max0,
        rms1,
        max1,
        rot0,
        rot1,
        m.count,
        int(fit.nfev),
        time.perf_counter() - start,
    )
