"""Checks of single values: types, integers, reals with their ranges, booleans, seeds,
payloads, condition-number thresholds, angles."""

from __future__ import annotations

import contextlib
import math
import numbers

import numpy as np

from ..errors import InputError, InputTypeError
from ..params import Params
from .bounds import MAX_ANGLE, MAX_PAYLOAD, MAX_SEED

__all__ = [
    "check_bool",
    "check_instance",
    "check_int",
    "check_params",
    "check_payload",
    "check_real",
    "check_seed",
    "check_threshold",
    "check_type",
    "int_from_text",
    "is_float_text",
    "is_real_scalar",
    "reduce_angle",
]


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


def is_real_scalar(value: object) -> bool:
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


def is_float_text(text: str) -> bool:
    """Whether a word reads as a float (``float(text)`` takes it, ``nan`` and ``inf``
    included): how a CSV reader tells a header line from a row of numbers."""
    try:
        float(text)
    except ValueError:
        return False
    return True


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
    if not is_real_scalar(value):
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
