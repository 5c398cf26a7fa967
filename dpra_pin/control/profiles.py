"""Speed profiles along a path of length ``L``: rest to the cruise speed ``V`` in a ramp
of ``ta`` seconds, cruise, and the mirror ramp back to rest.

* ``"trapezoid"`` (the paper's): constant acceleration ``V / ta`` during each ramp. The
  acceleration jumps at the four ends of the ramps: the jerk is infinite there, and the
  dynamic torques jump with it.
* ``"s-curve"``: jerk-limited. Each ramp is two phases of ``ta / 2`` with constant jerk
  ``+J`` then ``-J``, ``J = 4 V / ta^2``: the acceleration rises linearly to
  ``2 V / ta`` and falls back to 0, so it is continuous everywhere and the jerk is
  bounded by ``J``. The speed follows ``v = J u^2 / 2`` then ``V - J (ta - u)^2 / 2``
  (``u`` the time into the ramp), so ``v(u) + v(ta - u) = V``: the ramp covers
  ``V ta / 2``, as the trapezoid's does.

Both ramps cover ``V ta / 2``: with the same ``L``, ``V``, ``ta`` both profiles take
``T = L / V + ta`` and need ``V ta <= L``. The s-curve's peak acceleration is twice the
trapezoid's; with ramps of ``2 ta`` it has the trapezoid's peak acceleration (and takes
``ta`` longer). All functions are vectorised over the times.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = [
    "PROFILES",
    "check_profile",
    "peak_acceleration",
    "peak_jerk",
    "profile_duration",
    "profile_state",
]

#: The speed profiles, by name.
PROFILES = ("trapezoid", "s-curve")


def check_profile(kind: object) -> str:
    """The profile's name, checked.

    Raises:
        InputError: Not one of :data:`PROFILES`.
    """
    if kind not in PROFILES:
        raise InputError("profile", kind, "must be 'trapezoid' or 's-curve'")
    return str(kind)


def profile_duration(length: float, speed: float, ramp: float) -> float:
    """Total time (s) of either profile: ``L / V + ta``."""
    return length / speed + ramp


def peak_acceleration(kind: str, speed: float, ramp: float) -> float:
    """Largest ``|acceleration|`` (m/s^2): ``V / ta`` (trapezoid), ``2 V / ta`` (s-curve)."""
    return (2.0 if kind == "s-curve" else 1.0) * speed / ramp


def peak_jerk(kind: str, speed: float, ramp: float) -> float:
    """Largest ``|jerk|`` (m/s^3) between the breakpoints: ``4 V / ta^2`` for the s-curve;
    0 for the trapezoid (whose jerk is infinite at the ends of its ramps)."""
    return 4.0 * speed / ramp**2 if kind == "s-curve" else 0.0


def _ramp(kind: str, u: np.ndarray, V: float, ta: float) -> tuple:
    """Distance, speed, acceleration and jerk at ``u`` in ``[0, ta]`` into the ramp up."""
    if kind == "trapezoid":
        acc = V / ta
        return 0.5 * acc * u**2, acc * u, np.full_like(u, acc), np.zeros_like(u)
    J = 4.0 * V / ta**2
    w = ta - u
    first = u <= 0.5 * ta
    s = np.where(first, J * u**3 / 6.0, 0.5 * V * ta - V * w + J * w**3 / 6.0)
    v = np.where(first, 0.5 * J * u**2, V - 0.5 * J * w**2)
    a = np.where(first, J * u, J * w)
    j = np.where(first, J, -J)
    return s, v, a, j


def profile_state(
    kind: str, t: np.ndarray | float, length: float, speed: float, ramp: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Distance along the path, speed, acceleration and jerk at times ``t``.

    Args:
        kind: One of :data:`PROFILES` (checked by the caller).
        t: Times (s); before 0 the motion has not started, after ``T`` it has ended.
        length: Path length ``L`` (m).
        speed: Cruise speed ``V`` (m/s).
        ramp: Ramp time ``ta`` (s), with ``V ta <= L``.

    Returns:
        ``(s, v, a, j)`` (m, m/s, m/s^2, m/s^3), each of the shape of ``t``. At a
        breakpoint of the trapezoid, the acceleration is that of the phase that
        starts there (the ramp up's at 0, the ramp down's at ``T``).
    """
    t = np.asarray(t, dtype=float)
    T = profile_duration(length, speed, ramp)
    tc = np.clip(t, 0.0, T)
    up = tc < ramp
    down = ~up & (tc > T - ramp)
    s1, v1, a1, j1 = _ramp(kind, np.where(up, tc, 0.0), speed, ramp)
    s3, v3, a3, j3 = _ramp(kind, np.where(down, T - tc, 0.0), speed, ramp)
    cruise = 0.5 * speed * ramp + speed * (tc - ramp)
    s = np.where(up, s1, np.where(down, length - s3, cruise))
    v = np.where(up, v1, np.where(down, v3, speed))
    a = np.where(up, a1, np.where(down, -a3, 0.0))
    j = np.where(up, j1, np.where(down, j3, 0.0))
    moving = (t >= 0.0) & (t <= T)
    return s, np.where(moving, v, 0.0), np.where(moving, a, 0.0), np.where(moving, j, 0.0)
