"""Every check of the library, in one place: argument types, ranges, arrays, strokes,
wrenches, poses, and the guards of computed results.

Checks once, at the boundary: a public function checks its arguments here and hands them
to a ``compute_*`` function (Pinocchio's ``(model, data, q)`` order) that trusts them;
internal callers and the CLI (whose parsers check every value) call the ``compute_*``
functions. A check raises :class:`~dpra_pin.errors.InputError` naming the argument and
the allowed range, :class:`~dpra_pin.errors.InputTypeError` for a wrong type. Arrays are
real (a complex one is refused, never cast). Strokes have the slack
:data:`LIMIT_TOLERANCE`: a value that close outside is clipped onto its end. Results:
:func:`require_finite` (overflow: :class:`~dpra_pin.errors.NumericalError`),
:func:`require_conditioned` (:class:`~dpra_pin.errors.SingularityError`) and
:func:`warn_condition` (:class:`~dpra_pin.errors.IllConditionedWarning`).
"""

from __future__ import annotations

import contextlib
import math
import numbers
import warnings
from collections.abc import Iterator, Sequence

import numpy as np

from .errors import (
    IllConditionedWarning,
    InputError,
    InputTypeError,
    NumericalError,
    OutOfStrokeError,
    SingularityError,
)
from .params import ACTUATOR_NAMES, Params

__all__ = [
    "DEFAULT_THRESHOLD",
    "LIMIT_TOLERANCE",
    "MAX_ANGLE",
    "MAX_FORCE",
    "MAX_MOMENT",
    "MAX_PAYLOAD",
    "MAX_SEED",
    "ROTATION_TOLERANCE",
    "WARN_CONDITION",
    "as_bounded_vector",
    "as_legs",
    "as_matrix",
    "as_pose",
    "as_rotations",
    "as_theta",
    "as_vector",
    "as_wrench",
    "check_actuators",
    "check_bool",
    "check_instance",
    "check_int",
    "check_params",
    "check_payload",
    "check_real",
    "check_seed",
    "check_threshold",
    "check_type",
    "clip_strokes",
    "clip_strokes_array",
    "clip_strokes_rows",
    "collect_condition_warnings",
    "int_from_text",
    "legs_list",
    "raise_out_of_stroke",
    "real_array",
    "reduce_angle",
    "require_conditioned",
    "require_finite",
    "stroke_violations",
    "theta_list",
    "warn_condition",
]

#: Slack at every bound (m or rad): a few ulps of the robot's size, so that a value
#: computed exactly on a limit (an actuator on its stroke end, a round trip through the
#: inverse kinematics) counts as within it.
LIMIT_TOLERANCE = 1e-12
#: The 2-norm condition number above which a result gets an
#: :class:`~dpra_pin.errors.IllConditionedWarning` (``dpra check``'s default
#: ``--cond-threshold``). Within every joint limit ``J`` stays below 30 (median 17, 3000
#: random configurations); beyond 1e3 modest tool loads need tens of kN in the legs.
WARN_CONDITION = 1e3
#: Largest condition number accepted before a matrix counts as singular (the default
#: ``threshold`` of the Jacobians, the statics and the dynamics).
DEFAULT_THRESHOLD = 1e8
#: Largest seed accepted (numpy's generators take any non-negative integer; 2^63 - 1
#: keeps seeds within a signed 64-bit integer for JSON and other tools).
MAX_SEED = 2**63 - 1
#: Largest angle accepted where an angle is reduced to (-pi, pi] (rad), and largest
#: joint value (rad or m): beyond it the reduction loses more than ~1e-13 rad to
#: rounding, and such a value is a typo.
MAX_ANGLE = 1e3
#: Largest magnitude of each component of a tool force (N) and moment (N m), and the
#: largest payload (kg): far beyond the robot (its drives give 2.7 kN), small enough that
#: every load computed from them is finite.
MAX_FORCE = 1e7
MAX_MOMENT = 1e7
MAX_PAYLOAD = 1e4
#: Largest deviation from orthonormality (``max |R^T R - I|``) of a pose's rotation.
ROTATION_TOLERANCE = 1e-9

_isfinite = math.isfinite


def check_instance(value: object, cls: type | tuple[type, ...], what: str, expected: str) -> None:
    """Raise :class:`InputTypeError` unless ``value`` is an instance of ``cls``."""
    if not isinstance(value, cls):
        raise InputTypeError(what, value, f"must be {expected}, got {type(value).__name__}")


def check_type(value: object, cls: type, what: str) -> object:
    """``value`` if it is a ``cls``, whose ``MADE_BY`` attribute says where one comes from
    (e.g. ``DpraModel.MADE_BY = "dpra_pin.load()"``).

    Raises:
        InputTypeError: Anything else.
    """
    if not isinstance(value, cls):
        made_by = getattr(cls, "MADE_BY", "")
        source = f" (from {made_by})" if made_by else ""
        raise InputTypeError(
            what, value, f"must be a {cls.__name__}{source}, got {type(value).__name__}"
        )
    return value


def check_params(params: object, what: str = "params") -> Params:
    """``params`` if it is a :class:`~dpra_pin.params.Params`.

    Raises:
        InputTypeError: Anything else (``None``, a path, a mapping: build one with
            :func:`~dpra_pin.params.load_params`).
    """
    if not isinstance(params, Params):
        raise InputTypeError(
            what,
            params,
            f"must be a dpra_pin.params.Params (from load_params), got {type(params).__name__}",
        )
    return params


def _is_real_scalar(value: object) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, numbers.Real):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def check_int(value: object, what: str, low: int, high: int | None = None) -> int:
    """``value`` as an ``int`` in ``[low, high]`` (``high=None``: no upper bound); not an
    integer (``1.5``, ``3.0``, a bool): :class:`InputTypeError`; out of range: InputError."""
    span = f"in [{low}, {high}]" if high is not None else f">= {low}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral)):
        raise InputTypeError(what, value, f"must be an integer {span}")
    v = int(value)
    if v < low or (high is not None and v > high):
        raise InputError(what, value, f"must be an integer {span}")
    return v


def int_from_text(text: str, what: str, low: int, high: int | None = None) -> int:
    """An integer in ``[low, high]`` from a command-line word: ``1000``, ``1_000``, ``1e3``
    (a non-integer, ``x`` or ``1e400``: :class:`InputError`, as out of range)."""
    value = None
    with contextlib.suppress(ValueError):
        value = int(text)
    if value is None:  # 1e3; and int() refuses 5000 digits, whose float is inf
        with contextlib.suppress(ValueError):
            x = float(text)
            value = int(x) if x.is_integer() else None
    if value is None:
        span = f"in [{low}, {high}]" if high is not None else f">= {low}"
        raise InputError(what, text, f"must be an integer {span}")
    return check_int(value, what, low, high)


def check_real(
    value: object,
    what: str,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a finite ``float`` within ``[low, high]`` (``None``: no bound; an open
    end excludes the bound); ``what`` and ``unit`` name it in the message.

    Raises:
        InputTypeError: Not a real number (a string, ``None``, a complex, a bool).
        InputError: Not finite, or out of range.
    """
    left = "(" if low_open or low is None else "["
    right = ")" if high_open or high is None else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    span = f"in {left}{lo}, {hi}{right}" + (f" {unit}" if unit else "")
    if not _is_real_scalar(value):
        raise InputTypeError(what, value, f"must be a real number {span}")
    v = float(value)
    if not math.isfinite(v):
        raise InputError(what, value, f"must be finite, {span}")
    if low is not None and (v < low or (low_open and v == low)):
        raise InputError(what, value, f"must be {span}")
    if high is not None and (v > high or (high_open and v == high)):
        raise InputError(what, value, f"must be {span}")
    return v


def check_bool(value: object, what: str) -> bool:
    """``value`` as a ``bool`` (``True``/``False`` or numpy's); anything else (``0``,
    ``"yes"``, ``None``) is an :class:`InputTypeError`."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputTypeError(what, value, "must be True or False")
    return bool(value)


def check_seed(seed: object, what: str = "seed") -> int:
    """A seed for ``numpy.random.default_rng``: an integer in ``[0, MAX_SEED]``."""
    return check_int(seed, what, 0, MAX_SEED)


def check_payload(payload: object) -> float:
    """A point mass at the tool, in ``[0, MAX_PAYLOAD]`` kg."""
    return check_real(payload, "payload", 0.0, MAX_PAYLOAD, unit="kg")


def check_threshold(threshold: object) -> float:
    """A condition-number threshold: a real number >= 1 (``inf``: nothing is singular
    but an exactly singular matrix).

    Raises:
        InputError: Anything else (an :class:`InputTypeError` for a non-number).
    """
    if isinstance(threshold, float) and threshold == math.inf:
        return threshold
    return check_real(threshold, "threshold", 1.0)


def reduce_angle(value: object, what: str) -> float:
    """An angle reduced to ``(-pi, pi]``.

    Raises:
        InputError: Not a finite real number, or ``|value| > MAX_ANGLE`` rad.
    """
    v = check_real(value, what, -MAX_ANGLE, MAX_ANGLE, unit="rad")
    r = math.remainder(v, 2.0 * math.pi)  # in [-pi, pi]
    return math.pi if r <= -math.pi else r


def real_array(value: object, what: str, expected: str = "numbers") -> np.ndarray:
    """``value`` as a float64 array (any shape), refusing what is not real numbers.

    Integers are converted; complex numbers, booleans, strings and other objects are
    refused (numpy would cast a complex array with only a warning).

    Raises:
        InputTypeError: Not an array of real numbers (``expected`` says what is wanted).
    """
    if type(value) is np.ndarray and value.dtype == np.float64:
        return value
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):  # ragged lists, ...
        raise InputTypeError(what, value, f"must be {expected}") from None
    kind = arr.dtype.kind
    if kind in "iuf":
        if isinstance(value, (list, tuple)) and _has_bool(value):  # [True, 0.9] is float
            raise InputTypeError(what, value, f"must be {expected} (not booleans)")
        return arr.astype(np.float64, copy=False)
    if kind == "c":
        raise InputTypeError(what, value, f"must be {expected} (real, not complex)")
    if kind == "O":
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", np.exceptions.ComplexWarning)
                return np.asarray(
                    [_real_item(v, what, value, expected) for v in arr.ravel()], dtype=np.float64
                ).reshape(arr.shape)
        except (TypeError, ValueError, OverflowError, np.exceptions.ComplexWarning):
            raise InputTypeError(what, value, f"must be {expected}") from None
    raise InputTypeError(what, value, f"must be {expected}")


def _has_bool(value: list | tuple) -> bool:
    """Whether a (nested) list holds a boolean, which numpy turns into 0 or 1."""
    for v in value:
        if isinstance(v, (bool, np.bool_)) or (isinstance(v, (list, tuple)) and _has_bool(v)):
            return True
    return False


def _real_item(v: object, what: str, value: object, expected: str) -> float:
    if not _is_real_scalar(v):
        raise InputTypeError(what, value, f"must be {expected}")
    return float(v)


def as_vector(value: object, n: int, what: str) -> np.ndarray:
    """``value`` as a float array of shape (n,); an :class:`InputError` naming ``what``
    unless it is ``n`` finite numbers."""
    arr = real_array(value, what, f"a sequence of {n} numbers")
    if arr.shape != (n,):
        raise InputError(what, value, f"must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def as_bounded_vector(value: object, n: int, what: str, unit: str, bound: float) -> np.ndarray:
    """``value`` as a float array of shape (n,) with every component within ``+-bound``.

    Raises:
        InputError: Not ``n`` finite numbers, or a component beyond ``bound`` (the error
            names ``what`` and ``unit``).
    """
    arr = real_array(value, what, f"a sequence of {n} numbers ({unit})")
    if arr.shape != (n,):
        raise InputError(what, value, f"must be {n} numbers ({unit}), got shape {arr.shape}")
    if not np.all(np.abs(arr) <= bound):
        finite = np.all(np.isfinite(arr))
        reason = "each component must be within" if finite else "must be finite, within"
        raise InputError(what, value, f"{reason} +-{bound:g} {unit}")
    return arr


def as_matrix(value: object, ncols: int, what: str) -> np.ndarray:
    """``value`` as a float array (N, ncols) of finite numbers, else an InputError."""
    arr = real_array(value, what, f"an (N, {ncols}) array of numbers")
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(what, value, f"must have shape (N, {ncols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(what, value, "must be finite")
    return arr


def as_wrench(force: object, moment: object) -> np.ndarray:
    """A tool wrench ``(f, m)`` (6,): each component within ``+-MAX_FORCE`` N and
    ``+-MAX_MOMENT`` N m.

    Raises:
        InputError: Not 3 finite numbers each, or a component beyond its bound.
    """
    return np.concatenate(
        (
            as_bounded_vector(force, 3, "force", "N", MAX_FORCE),
            as_bounded_vector(moment, 3, "moment", "N m", MAX_MOMENT),
        )
    )


def _as_joints(value: object, shape: tuple[int, ...], what: str, expected: str) -> np.ndarray:
    if type(value) is not np.ndarray or value.dtype != np.float64:
        value = real_array(value, what, expected)
    if value.shape != shape:
        raise InputError(what, value, f"expected shape {shape} of {expected}, got {value.shape}")
    if not np.all(np.abs(value) <= MAX_ANGLE):
        raise InputError(what, value, f"must be finite, each within +-{MAX_ANGLE:g} (rad, m)")
    return value


def as_theta(theta: object) -> np.ndarray:
    """The central joints ``theta1..theta6`` as a float array (6,), each finite and
    within ``+-MAX_ANGLE``.

    Raises:
        InputError: Anything else.
    """
    return _as_joints(theta, (6,), "theta", "6 numbers (theta1..theta6)")


def as_legs(legs: object) -> np.ndarray:
    """The leg joints ``(u1, u2, L)`` per leg as a float array (5, 3).

    Raises:
        InputError: Not a (5, 3) array of finite numbers within ``+-MAX_ANGLE``.
    """
    return _as_joints(legs, (5, 3), "legs", "a (5, 3) array of (u1, u2, L)")


def theta_list(theta: object) -> list:
    """:func:`as_theta` as a list of floats (fast for a float array, the usual input)."""
    if type(theta) is np.ndarray and theta.dtype == np.float64 and theta.shape == (6,):
        t = theta.tolist()
        if _isfinite(t[0] + t[1] + t[2] + t[3] + t[4] + t[5]) and (
            -MAX_ANGLE <= min(t) and max(t) <= MAX_ANGLE
        ):
            return t
    return as_theta(theta).tolist()


def legs_list(legs: object) -> list:
    """:func:`as_legs` as a list of five ``[u1, u2, L]``."""
    if type(legs) is np.ndarray and legs.dtype == np.float64 and legs.shape == (5, 3):
        lg = legs.tolist()
        if _isfinite(sum(lg[0]) + sum(lg[1]) + sum(lg[2]) + sum(lg[3]) + sum(lg[4])) and all(
            -MAX_ANGLE <= min(r) and max(r) <= MAX_ANGLE for r in lg
        ):
            return lg
    return as_legs(legs).tolist()


def _check_rotation(R: np.ndarray, what: str) -> None:
    if np.max(np.abs(R.T @ R - np.eye(3))) > ROTATION_TOLERANCE or np.linalg.det(R) < 0:
        raise InputError(what, R, "must be a rotation matrix (orthonormal, det +1)")


def as_pose(pose: object) -> tuple[np.ndarray, np.ndarray]:
    """A tool pose as ``(position (3,), rotation (3, 3))``: a ``pin.SE3`` or a
    ``(position, rotation)`` pair, finite, the rotation orthonormal to
    :data:`ROTATION_TOLERANCE` with det +1.

    Raises:
        InputError: Anything else.
    """
    translation = getattr(pose, "translation", None)
    rotation = getattr(pose, "rotation", None)
    if isinstance(translation, np.ndarray) and isinstance(rotation, np.ndarray):  # pin.SE3
        p, R = np.array(translation, dtype=float), np.array(rotation, dtype=float)
    else:
        try:
            p_in, R_in = pose  # type: ignore[misc]
        except (TypeError, ValueError):
            raise InputError(
                "pose", pose, "must be a pin.SE3 or a (position (3,), rotation (3, 3)) pair"
            ) from None
        p = as_vector(p_in, 3, "pose position")
        R = real_array(R_in, "pose rotation", "a 3x3 matrix")
        if R.shape != (3, 3):
            raise InputError("pose rotation", R_in, f"must have shape (3, 3), got {R.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
        raise InputError("pose", pose, "must be finite")
    _check_rotation(R, "pose rotation")
    return p, R


def as_rotations(rotations: object, n: int) -> np.ndarray:
    """``n`` rotation matrices (n, 3, 3), as :func:`as_pose` checks one.

    Raises:
        InputError: Wrong shape, non-finite values, or a matrix that is not a rotation
            (the first such row is named).
    """
    R = real_array(rotations, "rotations", "an (N, 3, 3) array")
    if R.shape != (n, 3, 3):
        raise InputError("rotations", rotations, f"must have shape ({n}, 3, 3), got {R.shape}")
    if not np.all(np.isfinite(R)):
        raise InputError("rotations", rotations, "must be finite")
    if R.size:
        err = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
        bad = (err > ROTATION_TOLERANCE) | (np.linalg.det(R) < 0)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise InputError(
                "rotations",
                R[row],
                "must be rotation matrices (orthonormal, det +1); row "
                f"{row} is not (max |R^T R - I| = {err[row]:.3g})",
            )
    return R


def stroke_violations(
    low: Sequence[float], high: Sequence[float], a: Sequence[float], tol: float = LIMIT_TOLERANCE
) -> list[tuple[str, float, float, float]]:
    """One ``(name, value, low, high)`` per actuator of ``a`` outside
    ``[low - tol, high + tol]``."""
    return [
        (ACTUATOR_NAMES[j], float(a[j]), float(low[j]), float(high[j]))
        for j in range(6)
        if not low[j] - tol <= a[j] <= high[j] + tol
    ]


def clip_strokes(low: Sequence[float], high: Sequence[float], a: Sequence[float]) -> list[float]:
    """``a`` (six floats) clipped into ``[low, high]`` (for values within the slack)."""
    return [min(max(float(a[j]), low[j]), high[j]) for j in range(6)]


def clip_strokes_array(low: np.ndarray, high: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Rows ``A`` (..., 6) clipped into the strokes, with a mask (...) of the rows that
    were within ``[low - tol, high + tol]``: ``(clipped, within)``."""
    within = np.all((A >= low - LIMIT_TOLERANCE) & (A <= high + LIMIT_TOLERANCE), axis=-1)
    return np.clip(A, low, high), within


def clip_strokes_rows(
    low: Sequence[float], high: Sequence[float], AT: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`clip_strokes_array` of actuator rows ``AT`` (6, N), one row per actuator
    (contiguous rows: a comparison per row instead of a broadcast over (N, 6)):
    ``(clipped rows (6, N), within (N,))``."""
    within = np.ones(AT.shape[1], dtype=bool)
    out = np.empty_like(AT)
    for j in range(6):
        v = AT[j]
        within &= (v >= low[j] - LIMIT_TOLERANCE) & (v <= high[j] + LIMIT_TOLERANCE)
        np.clip(v, low[j], high[j], out=out[j])
    return out, within


def raise_out_of_stroke(low: Sequence[float], high: Sequence[float], a: Sequence[float]) -> None:
    """Raise the error for an actuator vector (six floats) found outside its strokes.

    Only called when the strict check failed: returns normally when every value is
    within :data:`LIMIT_TOLERANCE` of its stroke (the caller then clips it).

    Raises:
        InputError: A non-finite value.
        OutOfStrokeError: Some actuator out of stroke (each one is listed).
    """
    if not math.isfinite(a[0] + a[1] + a[2] + a[3] + a[4] + a[5]):
        raise InputError("a", a, "must be finite")
    violations = stroke_violations(low, high, a)
    if violations:
        raise OutOfStrokeError(violations)


def check_actuators(params: Params, a: object) -> np.ndarray:
    """An actuator vector ``a = (L1, .., L5, theta6)`` within its strokes (to
    :data:`LIMIT_TOLERANCE`, clipped onto a stroke end within it).

    Returns:
        ``a`` as a float array of shape (6,) (a new array when a value was clipped).

    Raises:
        InputError: Not six finite numbers.
        OutOfStrokeError: Some actuator outside its stroke (each one named).
    """
    check_params(params)
    expected = "6 numbers (L1..L5 in m, theta6 in rad)"
    arr = real_array(a, "actuators", expected)
    if arr.shape != (6,):
        raise InputError("actuators", a, f"expected {expected}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = [n for n, v in zip(ACTUATOR_NAMES, arr, strict=True) if not np.isfinite(v)]
        raise InputError("actuators", a, "non-finite value for " + ", ".join(bad))
    low, high = params.stroke_low, params.stroke_high
    if np.all((arr >= low) & (arr <= high)):
        return arr
    out = np.flatnonzero((arr < low - LIMIT_TOLERANCE) | (arr > high + LIMIT_TOLERANCE))
    if out.size:
        raise OutOfStrokeError([(ACTUATOR_NAMES[k], arr[k], low[k], high[k]) for k in out])
    return np.clip(arr, low, high)


def require_finite(values: object, what: str, hint: str = "") -> None:
    """Raise :class:`NumericalError` if a computed result ``values`` (``what``) holds NaN
    or inf; ``hint`` (which input is likely too large) is appended to the message."""
    if not np.all(np.isfinite(values)):
        extra = f"; {hint}" if hint else ""
        raise NumericalError(what, "the result is not finite (overflow)" + extra)


def require_conditioned(name: str, condition: float, threshold: float) -> None:
    """Raise :class:`SingularityError` for ``name`` unless ``condition <= threshold``
    (NaN counts as singular); a ``threshold`` that is not a number >= 1 is an
    :class:`InputError` instead (checked only then, so the guard costs one comparison)."""
    try:
        ok = condition <= threshold
    except TypeError:
        ok = False
    if not ok:
        threshold = check_threshold(threshold)
        c = condition if _isfinite(condition) else math.inf
        raise SingularityError(name, c, threshold)


def warn_condition(
    matrix: str, condition_number: float, threshold: float = WARN_CONDITION, stacklevel: int = 3
) -> None:
    """Issue an :class:`IllConditionedWarning` when ``condition_number > threshold``."""
    if condition_number > threshold:
        warnings.warn(
            IllConditionedWarning(matrix, float(condition_number), threshold),
            stacklevel=stacklevel,
        )


@contextlib.contextmanager
def collect_condition_warnings(what: str, stacklevel: int = 3) -> Iterator[None]:
    """Turn the :class:`IllConditionedWarning` of many evaluations (a path of points)
    into one warning for the worst of them; other warnings pass through unchanged.

    Args:
        what: What was evaluated, e.g. ``"along the path"``.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", IllConditionedWarning)
        yield
    worst, count = None, 0
    for w in caught:
        if issubclass(w.category, IllConditionedWarning):
            count += 1
            if worst is None or w.message.condition_number > worst.condition_number:
                worst = w.message
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if worst is not None:
        warnings.warn(
            IllConditionedWarning(
                f"{worst.matrix} {what} (at {count} points, the worst shown)",
                worst.condition_number,
                worst.threshold,
            ),
            stacklevel=stacklevel,
        )
