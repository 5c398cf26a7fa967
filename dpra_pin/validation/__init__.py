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

The modules: :mod:`.bounds` (the bounds and tolerances), :mod:`.scalars`, :mod:`.arrays`,
:mod:`.strokes` and :mod:`.results`; every name is importable from here.
"""

from __future__ import annotations

from . import arrays, bounds, results, scalars, strokes
from .arrays import *  # noqa: F403
from .bounds import *  # noqa: F403
from .results import *  # noqa: F403
from .scalars import *  # noqa: F403
from .strokes import *  # noqa: F403

__all__ = sorted(
    {*arrays.__all__, *bounds.__all__, *results.__all__, *scalars.__all__, *strokes.__all__}
)
