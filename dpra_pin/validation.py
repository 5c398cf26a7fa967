"""Argument checks shared by the public functions: types, ranges, arrays, results.

Every check raises an :class:`~dpra_pin.errors.InputError` naming the argument and the
allowed range; a wrong *type* raises :class:`~dpra_pin.errors.InputTypeError` (also a
``TypeError``). Arrays are real: a complex array is refused, never cast (numpy would
drop the imaginary part with only a warning). :func:`require_finite` turns a result that
overflowed into a :class:`~dpra_pin.errors.NumericalError` rather than returning NaN or
inf, and :func:`warn_condition` issues an :class:`~dpra_pin.errors.IllConditionedWarning`
for a result computed through a near-singular matrix.
"""

from __future__ import annotations

import contextlib
import math
import numbers
import warnings
from collections.abc import Iterable, Iterator

import numpy as np

from .errors import IllConditionedWarning, InputError, InputTypeError, NumericalError

__all__ = [
    "MAX_ANGLE",
    "MAX_SEED",
    "WARN_CONDITION",
    "check_bool",
    "check_choice",
    "check_instance",
    "check_int",
    "check_real",
    "check_seed",
    "collect_condition_warnings",
    "real_array",
    "reduce_angle",
    "require_finite",
    "warn_condition",
]

#: The 2-norm condition number above which a result gets an
#: :class:`~dpra_pin.errors.IllConditionedWarning` (the same value as ``dpra check``'s
#: default ``--cond-threshold``). Over 3000 random configurations within every joint
#: limit the paper's Jacobian ``J`` stays below 30 (median 17); beyond 1e3 the
#: configuration is near a singularity, where modest tool loads need tens of kN in the
#: legs (the drives give 2.7 kN). Matrices above the ``threshold`` of each function (1e8
#: by default) count as singular: a :class:`~dpra_pin.errors.SingularityError`.
WARN_CONDITION = 1e3
#: Largest seed accepted (numpy's generators take any non-negative integer; 2^63 - 1
#: keeps seeds within a signed 64-bit integer for JSON and other tools).
MAX_SEED = 2**63 - 1
#: Largest angle accepted where an angle is reduced to (-pi, pi] (rad): beyond it the
#: reduction loses more than ~1e-13 rad to rounding, and such an angle is a typo.
MAX_ANGLE = 1e3


def check_instance(value: object, cls: type | tuple[type, ...], what: str, expected: str) -> None:
    """Raise :class:`InputTypeError` unless ``value`` is an instance of ``cls``."""
    if not isinstance(value, cls):
        raise InputTypeError(what, value, f"must be {expected}, got {type(value).__name__}")


def _is_real_scalar(value: object) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, numbers.Real):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def check_int(value: object, what: str, low: int, high: int | None = None) -> int:
    """``value`` as an ``int`` in ``[low, high]`` (``high=None``: no upper bound).

    Raises:
        InputTypeError: Not an integer (a float such as ``1.5`` or ``3.0``, a bool, ...).
        InputError: Out of range.
    """
    span = f"in [{low}, {high}]" if high is not None else f">= {low}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral)):
        raise InputTypeError(what, value, f"must be an integer {span}")
    v = int(value)
    if v < low or (high is not None and v > high):
        raise InputError(what, value, f"must be an integer {span}")
    return v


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
    """``value`` as a finite ``float`` within the given bounds.

    Args:
        value: The number.
        what: Its name, for the message.
        low, high: Bounds (``None``: none).
        low_open, high_open: Whether the bound itself is excluded.
        unit: The unit, for the message (e.g. ``"s"``).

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
    """``value`` as a ``bool`` (``True``/``False`` or numpy's).

    Raises:
        InputTypeError: Anything else (``0``, ``"yes"``, ``None``).
    """
    if not isinstance(value, (bool, np.bool_)):
        raise InputTypeError(what, value, "must be True or False")
    return bool(value)


def check_choice(value: object, what: str, choices: Iterable[str]) -> str:
    """``value`` if it is one of ``choices``.

    Raises:
        InputError: Anything else (an :class:`InputTypeError` for a non-string).
    """
    options = tuple(choices)
    allowed = "must be one of " + ", ".join(repr(c) for c in options)
    if not isinstance(value, str):
        raise InputTypeError(what, value, allowed)
    if value not in options:
        raise InputError(what, value, allowed)
    return value


def check_seed(seed: object, what: str = "seed") -> int:
    """A seed for ``numpy.random.default_rng``: an integer in ``[0, MAX_SEED]``."""
    return check_int(seed, what, 0, MAX_SEED)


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


def reduce_angle(value: object, what: str) -> float:
    """An angle reduced to ``(-pi, pi]``.

    Raises:
        InputError: Not a finite real number, or ``|value| > MAX_ANGLE`` rad.
    """
    v = check_real(value, what, -MAX_ANGLE, MAX_ANGLE, unit="rad")
    r = math.remainder(v, 2.0 * math.pi)  # in [-pi, pi]
    return math.pi if r <= -math.pi else r


def require_finite(values: object, what: str, hint: str = "") -> None:
    """Raise :class:`NumericalError` if a computed result holds NaN or inf.

    Args:
        values: The result (a number or an array).
        what: What it is.
        hint: Which input is likely too large, appended to the message.
    """
    if not np.all(np.isfinite(values)):
        extra = f"; {hint}" if hint else ""
        raise NumericalError(what, "the result is not finite (overflow)" + extra)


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
