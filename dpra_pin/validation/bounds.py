"""The bounds and tolerances of the checks: slack at the limits, condition numbers,
seeds, angles, loads, rotations."""

from __future__ import annotations

__all__ = [
    "DEFAULT_THRESHOLD",
    "LIMIT_TOLERANCE",
    "MAX_ANGLE",
    "MAX_FORCE",
    "MAX_MOMENT",
    "MAX_PAYLOAD",
    "MAX_SEED",
    "MAX_TIME",
    "MIN_TIME_STEP",
    "ROTATION_TOLERANCE",
    "WARN_CONDITION",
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
#: Largest magnitude of a time in a trajectory (s): 11.6 days; beyond it rates and
#: their finite differences overflow or lose every digit.
MAX_TIME = 1e6
#: Smallest step between two times of a trajectory (s): rates up to 1e9 times a
#: displacement stay finite (the simulation's periods are above 1e-6 s).
MIN_TIME_STEP = 1e-9
