"""Guards of computed results: overflow (:class:`~dpra_pin.errors.NumericalError`), a
matrix too ill-conditioned to invert (:class:`~dpra_pin.errors.SingularityError`), and the
:class:`~dpra_pin.errors.IllConditionedWarning` of a result computed near a singularity."""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Iterator

import numpy as np

from ..errors import IllConditionedWarning, NumericalError, SingularityError
from .bounds import WARN_CONDITION
from .scalars import check_threshold

__all__ = [
    "collect_condition_warnings",
    "require_conditioned",
    "require_finite",
    "warn_condition",
]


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
        c = condition if math.isfinite(condition) else math.inf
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
