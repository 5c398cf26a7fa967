"""The speed profiles (:mod:`dpra_pin.control.profiles`) against finite differences:
speed, acceleration and jerk are the derivatives of the distance; the s-curve's
acceleration is continuous with its jerk bounded by 4 V / ta^2; both reach the end of
the path at L / V + ta and rest there."""

import numpy as np
import pytest

from dpra_pin.control.profiles import PROFILES, profile_state
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.errors import InputError

CASES = [(1.2, 0.2, 0.1), (0.5, 0.05, 2.0), (0.3, 0.3, 1.0)]  # L, V, ta (the last: no cruise)


def _fd(f, t, h):
    return (f(t + h) - f(t - h)) / (2 * h)


@pytest.mark.parametrize("kind", PROFILES)
@pytest.mark.parametrize(("L", "V", "ta"), CASES)
def test_derivatives_are_the_finite_differences_of_the_distance(kind, L, V, ta):
    T = L / V + ta
    breaks = np.array([0.0, 0.5 * ta, ta, T - ta, T - 0.5 * ta, T])
    t = np.linspace(0.0, T, 4001)[1:-1]
    h = 1e-6 * T
    t = t[np.min(np.abs(t[:, None] - breaks[None, :]), axis=1) > 10 * h]  # away from breaks

    def s(x):
        return profile_state(kind, x, L, V, ta)[0]

    def v(x):
        return profile_state(kind, x, L, V, ta)[1]

    def a(x):
        return profile_state(kind, x, L, V, ta)[2]

    _, vel, acc, jerk = profile_state(kind, t, L, V, ta)
    np.testing.assert_allclose(_fd(s, t, h), vel, atol=1e-7 * V)
    np.testing.assert_allclose(_fd(v, t, h), acc, atol=1e-6 * V / ta)
    np.testing.assert_allclose(_fd(a, t, h), jerk, atol=1e-4 * V / ta**2)


@pytest.mark.parametrize(("L", "V", "ta"), CASES)
def test_the_s_curve_has_continuous_acceleration_and_bounded_jerk(L, V, ta):
    T = L / V + ta
    J = 4 * V / ta**2  # two constant-jerk halves reaching V in ta
    t = np.linspace(-0.01 * T, 1.01 * T, 200_001)
    dt = t[1] - t[0]
    acc = profile_state("s-curve", t, L, V, ta)[2]
    # continuous acceleration: no step between neighbours bigger than the jerk allows
    assert np.abs(np.diff(acc)).max() <= J * dt * (1 + 1e-6)
    # bounded jerk, breakpoints and rest included
    assert np.abs(np.diff(acc) / dt).max() <= J * (1 + 1e-6)
    assert np.abs(acc).max() == pytest.approx(2 * V / ta, rel=1e-4)
    # the trapezoid's acceleration jumps by V / ta (infinite jerk) at the ends of its ramps
    _, _, trap, _ = profile_state("trapezoid", t, L, V, ta)
    assert np.abs(np.diff(trap)).max() >= V / ta * (1 - 1e-9)


@pytest.mark.parametrize("kind", PROFILES)
@pytest.mark.parametrize(("L", "V", "ta"), CASES)
def test_the_end_is_reached_at_the_right_time_and_held(kind, L, V, ta):
    T = L / V + ta
    # the distance is the integral of the speed (trapezoidal rule on a fine grid)
    t = np.linspace(0.0, T, 400_001)
    s, vel, _, _ = profile_state(kind, t, L, V, ta)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1]) * np.diff(t))])
    np.testing.assert_allclose(s, integral, atol=1e-9 * L)
    assert s[-1] == pytest.approx(L, abs=1e-12) and vel[-1] == 0.0
    assert np.all(np.diff(s) >= 0) and vel.max() <= V * (1 + 1e-12)
    assert profile_state(kind, T - 0.01 * ta, L, V, ta)[0] < L  # not before T
    after = profile_state(kind, np.array([T + 0.1, T + 10.0]), L, V, ta)
    np.testing.assert_array_equal(after[0], [L, L])
    np.testing.assert_array_equal(after[1], [0.0, 0.0])
    # and the path's O6 is at its end then
    path = LinePath(
        start=(-L / 2, 0.0, 1.7), end=(L / 2, 0.0, 1.7), speed=V, accel_time=ta, profile=kind
    )
    assert path.duration == pytest.approx(T)
    np.testing.assert_allclose(path.position(T), path.end, atol=1e-12)
    np.testing.assert_allclose(path.position(0.0), path.start, atol=1e-12)


def test_a_bad_profile_is_refused():
    with pytest.raises(InputError, match="trapezoid"):
        LinePath(profile="bang-bang")
    with pytest.raises(InputError, match="too fast for the path"):
        LinePath(speed=2.0, accel_time=1.0, profile="s-curve")
