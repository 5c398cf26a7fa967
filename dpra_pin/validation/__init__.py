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

from .arrays import (
    as_bounded_vector,
    as_legs,
    as_matrix,
    as_pose,
    as_rotations,
    as_theta,
    as_vector,
    as_wrench,
    legs_list,
    real_array,
    theta_list,
)
from .bounds import (
    DEFAULT_THRESHOLD,
    LIMIT_TOLERANCE,
    MAX_ANGLE,
    MAX_FORCE,
    MAX_MOMENT,
    MAX_PAYLOAD,
    MAX_SEED,
    ROTATION_TOLERANCE,
    WARN_CONDITION,
)
from .results import collect_condition_warnings, require_conditioned, require_finite, warn_condition
from .scalars import (
    check_bool,
    check_instance,
    check_int,
    check_params,
    check_payload,
    check_real,
    check_seed,
    check_threshold,
    check_type,
    int_from_text,
    is_real_scalar,
    reduce_angle,
)
from .strokes import (
    check_actuators,
    clip_strokes,
    clip_strokes_array,
    clip_strokes_rows,
    raise_out_of_stroke,
    stroke_violations,
)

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
    "is_real_scalar",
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
