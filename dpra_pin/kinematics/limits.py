"""Every joint limit of the DPRA in one place: the feasibility of a configuration.

A configuration is given by its central joints ``theta1..theta6`` and the leg joints
``(u1, u2, L)`` of the five legs (the 21 joints of the open tree). It is *within limits*
when every margin below is non-negative (to :data:`LIMIT_TOLERANCE`):

* the actuators: the strokes of ``leg{i}_prismatic`` (``L13_min..L13_max``,
  ``L45_min..L45_max``) and the roll range ``theta6_min..theta6_max``;
* the passive joints of the central axis: ``|theta1|, |theta2| <= theta12_limit``,
  ``theta3_min <= theta3 <= theta3_max``, ``|theta4|, |theta5| <= theta45_limit``;
* the leg universal joints: ``|leg{i}_u1|, |leg{i}_u2| <= leg_u_limit``;
* the five spherical joints (the loop cuts, ``leg{i}_spherical``): the angle between
  the leg's axis and the normal of the plate that carries the joint (``z3`` of Platform-1
  for legs 1-3, ``z2`` of Base-2 for legs 4-5) at most ``sph13_cone_limit`` or
  ``sph45_cone_limit``.

The margin of a limit is the distance to its nearest bound (rad, or m for ``theta3`` and
the leg lengths): positive inside, negative outside. An angle computed from a pose (the
roll ``theta6`` of the inverse kinematics) has many values, ``theta6 + 2 pi k``: before it
is compared with its stroke it is taken inside it (:func:`roll_in_stroke`). Collisions are
the business of :mod:`dpra_pin.model.collision`. All functions take arrays with any
leading batch shape.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..params import Params
from ..validation import LIMIT_TOLERANCE, real_array
from .constants import JointLimits, KinematicConstants, constants
from .xp import ARRAY, SCALAR

__all__ = [
    "LIMIT_NAMES",
    "PASSIVE_LIMIT_NAMES",
    "LimitReport",
    "central_margins",
    "check_limits",
    "compute_limit_margins",
    "compute_within_limits",
    "cone_angle",
    "cone_angles",
    "cone_cosine_first",
    "cone_cosine_second",
    "configuration_margins",
    "leg_margins",
    "limit_margins",
    "limit_report",
    "roll_in_stroke",
    "spherical_cone_angles",
    "within_limits",
]


_CENTRAL = tuple(f"theta{k}" for k in range(1, 7))
_LEG = tuple(
    f"leg{i}_{kind}" for i in range(1, 6) for kind in ("u1", "u2", "prismatic", "spherical")
)
#: Names of the margins returned by :func:`limit_margins`, in order: the six central
#: joints, then per leg ``u1``, ``u2``, ``prismatic`` (the stroke), ``spherical`` (cone).
LIMIT_NAMES: tuple[str, ...] = _CENTRAL + _LEG
#: The passive joints among them (central theta1..theta5, leg U-joints, spherical joints).
PASSIVE_LIMIT_NAMES: tuple[str, ...] = tuple(
    n for n in LIMIT_NAMES if n != "theta6" and not n.endswith("_prismatic")
)


_TWO_PI = 2.0 * math.pi


def roll_in_stroke(xp, roll, low: float, high: float, tol: float = LIMIT_TOLERANCE):
    """The value of an angle (``roll + 2 pi k``) inside the range ``[low, high]``.

    The angle itself when it lies in the range (to ``tol``), else the nearest of its
    values that does; when none does, the angle itself (then out of its stroke). A range
    wider than one turn holds two values of some angles: the second is returned too.

    Args:
        xp: Function namespace (:mod:`.xp`): a float or an array of angles.
        roll: The angle (rad), e.g. ``atan2``'s in ``(-pi, pi]``.
        low, high: The range (rad), e.g. ``theta6_min``, ``theta6_max``.
        tol: Slack at both ends (rad).

    Returns:
        ``(value, other)``: the value to use, and the other value inside the range
        (NaN where there is none).
    """
    lo, hi = low - tol, high + tol
    up = roll - _TWO_PI * ((roll - lo) // _TWO_PI)  # the smallest value >= lo
    down = roll + _TWO_PI * ((hi - roll) // _TWO_PI)  # the largest value <= hi
    value = xp.where((roll < lo) & (up <= hi), up, xp.where((roll > hi) & (down >= lo), down, roll))
    above, below = value + _TWO_PI, value - _TWO_PI
    inside = (value >= lo) & (value <= hi)
    other = xp.where(
        inside & (above <= hi), above, xp.where(inside & (below >= lo), below, math.nan)
    )
    return value, other


def _arrays(central: object, legs: object) -> tuple[np.ndarray, np.ndarray]:
    c = real_array(central, "central", "an array of central joints (..., 6)")
    g = real_array(legs, "legs", "an array of leg joints (..., 5, 3)")
    if c.shape[-1:] != (6,):
        raise InputError("central", central, f"must have shape (..., 6), got {c.shape}")
    if g.shape[-2:] != (5, 3) or g.shape[:-2] != c.shape[:-1]:
        raise InputError("legs", legs, f"must have shape {(*c.shape[:-1], 5, 3)}, got {g.shape}")
    return c, g


def spherical_cone_angles(params: Params, central: object, legs: object) -> np.ndarray:
    """Angle of each leg's axis to the normal of its spherical joint's plate (rad).

    Legs 1-3: the axis ``Rx(u1) Ry(u2) ez`` against ``z3 = Rx(t1) Ry(t2) ez``, so
    ``cos c = s2 s_u2 + c2 c_u2 cos(t1 - u1)``. Legs 4-5: the axis from Base-2 up to
    Platform-2, ``R5 Rx(u1) Ry(u2) ez`` with ``R5 = R3 Ry(t4) Rx(t5)``, against
    ``z2 = R3 ez``, so ``cos c = -s4 s_u2 + c4 c_u2 cos(t5 + u1)``.

    Args:
        params: Design parameters (unused by the formulas; kept for a uniform signature).
        central: Central joints, shape (..., 6).
        legs: Leg joints ``(u1, u2, L)``, shape (..., 5, 3).

    Returns:
        Shape (..., 5), rad, in ``[0, pi]``.
    """
    return cone_angles(*_arrays(central, legs))


# ------------------------------------------------------------------------------------
# the formulas, over a function namespace xp (floats, arrays, or traced into C)
# ------------------------------------------------------------------------------------


def cone_cosine_first(xp, t1, t2, u1, u2):
    """``cos`` of the cone angle of a leg 1-3 (see :func:`spherical_cone_angles`)."""
    return xp.sin(t2) * xp.sin(u2) + xp.cos(t2) * xp.cos(u2) * xp.cos(t1 - u1)


def cone_cosine_second(xp, t4, t5, u1, u2):
    """``cos`` of the cone angle of a leg 4-5 (see :func:`spherical_cone_angles`)."""
    return -xp.sin(t4) * xp.sin(u2) + xp.cos(t4) * xp.cos(u2) * xp.cos(t5 + u1)


def cone_angle(xp, cosine):
    """The angle (rad, in ``[0, pi]``) of a cosine, clipped to ``[-1, 1]`` first."""
    return xp.acos(xp.clip(cosine, -1.0, 1.0))


def central_margins(xp, lim: JointLimits, t1, t2, t3, t4, t5, t6) -> tuple:
    """The margins of ``theta1..theta6`` (the first six of :data:`LIMIT_NAMES`)."""
    return (
        lim.theta12 - abs(t1),
        lim.theta12 - abs(t2),
        xp.minimum(t3 - lim.theta3_min, lim.theta3_max - t3),
        lim.theta45 - abs(t4),
        lim.theta45 - abs(t5),
        xp.minimum(t6 - lim.theta6_min, lim.theta6_max - t6),
    )


def leg_margins(xp, u_limit, low, high, cone_limit, u1, u2, L, cone_cosine) -> tuple:
    """The margins ``(u1, u2, prismatic, spherical)`` of one leg: its universal joint
    against ``u_limit``, its reading ``L`` against the stroke ``[low, high]`` (m), the
    cone angle of ``cone_cosine`` against ``cone_limit``."""
    return (
        u_limit - abs(u1),
        u_limit - abs(u2),
        xp.minimum(L - low, high - L),
        cone_limit - cone_angle(xp, cone_cosine),
    )


def configuration_margins(xp, k: KinematicConstants, t: Sequence, legs: Sequence) -> list:
    """The 26 margins of one configuration, in the order of :data:`LIMIT_NAMES`.

    Args:
        xp: Function namespace.
        k: The constants of the parameters (their strokes and :class:`JointLimits`).
        t: The central joints ``theta1..theta6``.
        legs: Five ``(u1, u2, L)``, ``L`` the reading.
    """
    t1, t2, _, t4, t5, _ = t
    lim = k.limits
    out = list(central_margins(xp, lim, *t))
    for i, (u1, u2, L) in enumerate(legs):
        if i < 3:
            cosine = cone_cosine_first(xp, t1, t2, u1, u2)
        else:
            cosine = cone_cosine_second(xp, t4, t5, u1, u2)
        out.extend(leg_margins(xp, lim.leg_u, k.low[i], k.high[i], lim.cones[i], u1, u2, L, cosine))
    return out


def _cone_cosines(c: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The cone cosines of arrays (..., 6) and (..., 5, 3), shape (..., 5)."""
    u1, u2 = g[..., 0], g[..., 1]
    cos = np.empty(u1.shape)
    cos[..., :3] = cone_cosine_first(ARRAY, c[..., 0:1], c[..., 1:2], u1[..., :3], u2[..., :3])
    cos[..., 3:] = cone_cosine_second(ARRAY, c[..., 3:4], c[..., 4:5], u1[..., 3:], u2[..., 3:])
    return cos


def cone_angles(c: np.ndarray, g: np.ndarray) -> np.ndarray:
    """:func:`spherical_cone_angles` of checked arrays (..., 6) and (..., 5, 3)."""
    return cone_angle(ARRAY, _cone_cosines(c, g))


def limit_margins(params: Params, central: object, legs: object) -> np.ndarray:
    """The margin of every limit, in the order of :data:`LIMIT_NAMES`.

    Args:
        params: Design parameters (the limits).
        central: Central joints ``theta1..theta6``, shape (..., 6).
        legs: Leg joints ``(u1, u2, L)`` per leg, shape (..., 5, 3).

    Returns:
        Shape (..., 26): rad, or m for ``theta3`` and the strokes; negative outside.
    """
    return compute_limit_margins(params, *_arrays(central, legs))


def compute_limit_margins(params: Params, c: np.ndarray, g: np.ndarray) -> np.ndarray:
    """:func:`limit_margins` of checked arrays: central (..., 6), legs (..., 5, 3).

    One configuration is computed with floats (:func:`configuration_margins`), a batch
    with arrays, the five legs at once.
    """
    k = constants(params)
    if c.ndim == 1:
        return np.array(configuration_margins(SCALAR, k, c.tolist(), g.tolist()))
    out = np.empty((*c.shape[:-1], len(LIMIT_NAMES)))
    for j, m in enumerate(central_margins(ARRAY, k.limits, *np.moveaxis(c, -1, 0))):
        out[..., j] = m
    legs_m = out[..., 6:].reshape(*c.shape[:-1], 5, 4)
    margins = leg_margins(
        ARRAY,
        k.limits.leg_u,
        np.array(k.low[:5]),
        np.array(k.high[:5]),
        np.array(k.limits.cones),
        g[..., 0],
        g[..., 1],
        g[..., 2],
        _cone_cosines(c, g),
    )
    for j, m in enumerate(margins):
        legs_m[..., j] = m
    return out


def within_limits(
    params: Params, central: object, legs: object, tol: float = LIMIT_TOLERANCE
) -> np.ndarray | bool:
    """Whether every limit holds (margins >= ``-tol``).

    Returns:
        A bool for one configuration, a bool array of the batch shape otherwise.
    """
    ok = np.all(limit_margins(params, central, legs) >= -tol, axis=-1)
    return bool(ok) if np.ndim(ok) == 0 else ok


def compute_within_limits(params: Params, c: np.ndarray, g: np.ndarray) -> np.ndarray:
    """:func:`within_limits` of checked batch arrays (N, 6), (N, 5, 3): a mask (N,)."""
    return np.all(compute_limit_margins(params, c, g) >= -LIMIT_TOLERANCE, axis=-1)


@dataclass(frozen=True)
class LimitReport:
    """The limits of one configuration.

    Attributes:
        margins: Limit name -> margin (rad, or m for ``theta3`` and the strokes),
            for every name of :data:`LIMIT_NAMES`.
        within_limits: Every margin is at least ``-LIMIT_TOLERANCE``.
        violations: Names of the limits that do not hold, worst first.
    """

    margins: dict[str, float]
    within_limits: bool
    violations: tuple[str, ...]

    def passive_margins(self) -> dict[str, float]:
        """The margins of the passive joints only (:data:`PASSIVE_LIMIT_NAMES`)."""
        return {n: self.margins[n] for n in PASSIVE_LIMIT_NAMES}


def check_limits(params: Params, central: object, legs: object) -> LimitReport:
    """The :class:`LimitReport` of one configuration (central (6,), legs (5, 3))."""
    c, g = _arrays(central, legs)
    if c.ndim != 1:
        raise InputError("central", central, "check_limits takes one configuration")
    return limit_report(params, c, g)


def limit_report(params: Params, c: np.ndarray, g: np.ndarray) -> LimitReport:
    """:func:`check_limits` of checked arrays (6,) and (5, 3)."""
    m = compute_limit_margins(params, c, g)
    margins = {n: float(v) for n, v in zip(LIMIT_NAMES, m, strict=True)}
    bad = sorted((v, n) for n, v in margins.items() if v < -LIMIT_TOLERANCE)
    return LimitReport(margins, not bad, tuple(n for _, n in bad))
