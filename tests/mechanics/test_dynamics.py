"""Closed-loop dynamics: statics at rest, the closed-loop kinematics against finite
differences of closed-loop solves, power balance, forward/inverse round trips, the
motor-torque decomposition, and ``dpra torques`` (library and CLI, bad input)."""

import math

import numpy as np
import pytest
from reference import leg_joint_angles, random_feasible_theta

from dpra_pin.control.velocity_control import LinePath
from dpra_pin.errors import (
    DpraError,
    DriveSpeedError,
    InputError,
    OutOfStrokeError,
    UnreachablePoseError,
)
from dpra_pin.jacobians import velocity_jacobian
from dpra_pin.mechanics.drives import gear_ratios, reflected_inertias
from dpra_pin.mechanics.dynamic_model import closed_loop_dynamics
from dpra_pin.mechanics.dynamics import inverse_dynamics
from dpra_pin.mechanics.integration import forward_dynamics, mechanical_energy, simulate_dynamics
from dpra_pin.mechanics.motion import closed_loop_state, tool_state
from dpra_pin.mechanics.statics import load_case_along_path, static_forces
from dpra_pin.mechanics.torques import torques_along_path, torques_along_trajectory
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.home import home_actuators

FORCE = np.array([20.0, -40.0, 300.0])
MOMENT = np.array([6.0, -4.0, 60.0])
#: A smooth actuator trajectory about a central configuration: a0 + amp sin(om t).
AMP = np.array([0.02, -0.015, 0.01, 0.01, -0.01, 0.3])
OM = np.array([3.0, 4.0, 5.0, 6.0, 7.0, 2.0])
OFFSET = np.array([0.03, -0.02, 0.04, 0.02, -0.01, 0.2])


@pytest.fixture(scope="module")
def dyn(dm):
    return closed_loop_dynamics(dm, payload=50.0)


def _trajectory(params):
    a0 = home_actuators(params) + OFFSET

    def traj(t):
        s, c = np.sin(OM * t), np.cos(OM * t)
        return a0 + AMP * s, AMP * OM * c, -AMP * OM**2 * s

    return traj


def test_rotor_inertia_is_the_reflected_rotor_of_each_drive(params):
    """J_r (2 pi / lead)^2 on the legs, J_r ratio^2 on the roll, from the YAML values."""
    leg = params.leg_motor_rotor_inertia * (2 * math.pi / params.screw_lead) ** 2
    roll = params.roll_motor_rotor_inertia * params.worm_ratio**2
    np.testing.assert_allclose(reflected_inertias(params), [leg] * 5 + [roll], rtol=1e-15)
    # the lossless ratio times the efficiency is the drive ratio of the statics
    eff = np.array([params.screw_efficiency] * 5 + [params.worm_efficiency])
    np.testing.assert_allclose(gear_ratios(params) * eff, params.drive_ratios, rtol=1e-15)


def test_dynamic_model_leaves_the_kinematic_model_alone(dm, dyn):
    assert not np.any(dm.model.armature)
    np.testing.assert_array_equal(dyn.model.armature[dm.actuated_idx], dyn.armature)
    np.testing.assert_array_equal(dyn.model.armature[dm.passive_idx], 0.0)


def test_inverse_dynamics_at_rest_equals_statics(dm, dyn, params, rng):
    """Zero speed and acceleration: the paper's load case, tau_a and motor torques to 1e-9."""
    ws = dyn.create_workspace()
    worst_f = worst_t = 0.0
    for th in random_feasible_theta(params, rng, 25):
        q = dm.configuration(th, leg_joint_angles(params, th))
        st = closed_loop_state(dyn, q[dm.actuated_idx], np.zeros(6), np.zeros(6), q0=q, ws=ws)
        res = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT, ws=ws)
        ref = static_forces(dm, st.q, force=FORCE, moment=MOMENT, payload=50.0)
        worst_f = max(worst_f, np.abs(res.tau_a - ref.tau_a).max() / np.abs(ref.tau_a).max())
        worst_t = max(
            worst_t,
            np.abs(res.motor_torques - ref.motor_torques).max() / np.abs(ref.motor_torques).max(),
        )
        np.testing.assert_array_equal(res.rotor_forces, 0.0)
    assert worst_f <= 1e-9 and worst_t <= 1e-9, (worst_f, worst_t)


def test_closed_loop_rates_match_finite_differences_of_closed_loop_solves(dm, dyn, params):
    """dq and ddq (constraint drift terms) against a 4th-order central difference of q(t),
    each q a Newton solve of the loops (no Jacobian, no classical acceleration)."""
    traj = _trajectory(params)
    ws = dyn.create_workspace()
    h = 1e-3
    for t in (0.05, 0.4, 0.9):
        st = closed_loop_state(dyn, *traj(t), ws=ws)
        qs = [solve_closed_loop(dm, traj(t + k * h)[0], st.q).q for k in (-2, -1, 0, 1, 2)]
        dq_fd = (qs[0] - 8 * qs[1] + 8 * qs[3] - qs[4]) / (12 * h)
        ddq_fd = (-qs[0] + 16 * qs[1] - 30 * qs[2] + 16 * qs[3] - qs[4]) / (12 * h * h)
        np.testing.assert_allclose(st.dq, dq_fd, atol=1e-8 * np.abs(st.dq).max())
        np.testing.assert_allclose(st.ddq, ddq_fd, atol=1e-6 * np.abs(st.ddq).max())
        assert np.abs(st.K @ st.dq).max() < 1e-12
        assert np.abs(st.K @ st.ddq + st.c).max() < 1e-10


def test_tool_state_reproduces_the_tool_motion_and_the_paper_jacobian(dm, dyn, params, rng):
    ws = dyn.create_workspace()
    for th in random_feasible_theta(params, rng, 5):
        q = dm.configuration(th, leg_joint_angles(params, th))
        cl = closed_loop_state(dyn, q[dm.actuated_idx], np.zeros(6), np.zeros(6), q0=q, ws=ws)
        twist = np.r_[rng.normal(size=3) * 0.2, rng.normal(size=3) * 0.3]
        acc = np.r_[rng.normal(size=3) * 2.0, rng.normal(size=3) * 3.0]
        st = tool_state(dyn, cl.tool_pose, twist, acc, ws=ws)
        np.testing.assert_allclose(st.q, cl.q, atol=1e-12)
        np.testing.assert_allclose(st.tool_twist, twist, atol=1e-12)
        np.testing.assert_allclose(st.tool_acceleration, acc, atol=1e-10)
        # the paper's Jacobian (its own derivation, Eq. 28) gives the same da
        J = velocity_jacobian(params, th, "full")
        np.testing.assert_allclose(st.da, J @ twist, atol=1e-10)


def test_power_balance_along_a_trajectory(dyn, params):
    """tau_a . da + w . V = d/dt (T + V_g), integrated by Simpson's rule over 1 s."""
    traj = _trajectory(params)
    ws = dyn.create_workspace()
    ts = np.linspace(0.0, 1.0, 801)
    P, E = np.empty(ts.size), np.empty(ts.size)
    for k, t in enumerate(ts):
        st = closed_loop_state(dyn, *traj(t), ws=ws)
        res = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT, ws=ws)
        P[k] = res.tau_a @ st.da + res.wrench @ st.tool_twist
        E[k] = sum(mechanical_energy(dyn, st.q, st.dq, ws))
    h = ts[1] - ts[0]
    work = np.concatenate(([0.0], np.cumsum((P[0:-2:2] + 4 * P[1:-1:2] + P[2::2]) * h / 3)))
    gap = np.abs(E[::2] - E[0] - work).max()
    scale = np.abs(P).sum() * h
    assert scale > 10.0  # a trajectory that moves
    # Simpson's error bound h^4/180 max|P''''| over 1 s, with max|P''''| < 1e5 W/s^4
    assert gap <= 1e-8 * scale, (gap, scale)


def test_forward_dynamics_inverts_inverse_dynamics(dm, dyn, params, rng):
    """At random states, the accelerations of pin.constraintDynamics for the inverse
    dynamics' forces are the planned ones, and back."""
    traj = _trajectory(params)
    ws = dyn.create_workspace()
    for t in rng.uniform(0, 1, 5):
        st = closed_loop_state(dyn, *traj(t), ws=ws)
        res = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT, ws=ws)
        fd = forward_dynamics(dyn, st.q, st.dq, res.tau_a, force=FORCE, moment=MOMENT, ws=ws)
        np.testing.assert_allclose(fd.ddq, st.ddq, atol=1e-9 * np.abs(st.ddq).max())
        back = closed_loop_state(dyn, st.a, st.da, fd.ddq[dm.actuated_idx], q0=st.q, ws=ws)
        again = inverse_dynamics(dyn, back, force=FORCE, moment=MOMENT, ws=ws)
        np.testing.assert_allclose(again.tau_a, res.tau_a, atol=1e-8 * np.abs(res.tau_a).max())


# Without the projection the states drift off the loops (1e-12 m, 1e-11 m/s in 0.2 s) and
# the Baumgarte terms accelerate them back: the forces are recovered a little less well.
@pytest.mark.parametrize(("project", "rtol"), [(True, 1e-9), (False, 1e-7)])
def test_simulated_motion_follows_the_planned_one_and_forces_are_recovered(
    dm, dyn, params, project, rtol
):
    """Integrate the forward dynamics with the inverse dynamics' forces of a planned
    trajectory: the actuators follow it, the closures stay closed, and the inverse
    dynamics of every simulated state returns the forces that were applied."""
    traj = _trajectory(params)
    plan_ws = dyn.create_workspace()

    def tau_fn(t, q, dq):
        st = closed_loop_state(dyn, *traj(t), ws=plan_ws)
        return inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT, ws=plan_ws).tau_a

    st0 = closed_loop_state(dyn, *traj(0.0))
    res = simulate_dynamics(
        dyn, st0.q, st0.dq, tau_fn, 0.2, dt=2e-3, force=FORCE, moment=MOMENT, project=project
    )
    follow = max(
        np.abs(q[dm.actuated_idx] - traj(t)[0]).max() for t, q in zip(res.times, res.q, strict=True)
    )
    assert follow < 1e-10, follow
    assert res.max_closure_drift < 1e-11 and res.max_velocity_drift < 1e-9
    ws = dyn.create_workspace()
    for k in range(0, len(res.times), 20):
        q, dq, ddq = res.q[k], res.dq[k], res.ddq[k]
        act = dm.actuated_idx
        st = closed_loop_state(dyn, q[act], dq[act], ddq[act], q0=q, ws=ws)
        back = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT, ws=ws)
        np.testing.assert_allclose(back.tau_a, res.tau_a[k], atol=rtol * np.abs(res.tau_a[k]).max())


def test_motor_torques_split_into_drive_load_and_rotor(dm, params):
    """Linear in the rotor inertia: tau_a(with rotors) - tau_a(without) = J_r n^2 dda, and
    the motor torque is the load through the drive plus J_r n dda."""
    traj = _trajectory(params)
    with_r = closed_loop_dynamics(dm, payload=10.0)
    without = closed_loop_dynamics(dm, payload=10.0, rotor_inertia=False)
    st = closed_loop_state(with_r, *traj(0.3))
    a = inverse_dynamics(with_r, st, force=FORCE, moment=MOMENT)
    b = inverse_dynamics(
        without, closed_loop_state(without, *traj(0.3)), force=FORCE, moment=MOMENT
    )
    rotor = reflected_inertias(params) * st.dda
    np.testing.assert_allclose(a.tau_a - b.tau_a, rotor, atol=1e-9 * np.abs(a.tau_a).max())
    np.testing.assert_allclose(a.drive_loads, b.tau_a, atol=1e-9 * np.abs(a.tau_a).max())
    lead, eta = params.screw_lead, params.screw_efficiency
    n = 2 * math.pi / lead
    expect_legs = (
        b.tau_a[:5] * lead / (2 * math.pi * eta) + params.leg_motor_rotor_inertia * n * st.dda[:5]
    )
    np.testing.assert_allclose(a.motor_torques[:5], expect_legs, rtol=1e-9)
    expect_roll = b.tau_a[5] / (params.worm_ratio * params.worm_efficiency) + (
        params.roll_motor_rotor_inertia * params.worm_ratio * st.dda[5]
    )
    assert abs(a.motor_torques[5] - expect_roll) <= 1e-9 * abs(expect_roll)


def test_bad_input_is_a_typed_error(dm, dyn):
    with pytest.raises(InputError):
        closed_loop_dynamics(dm, payload=-1.0)
    with pytest.raises(OutOfStrokeError):
        closed_loop_state(dyn, [0.5, 0.9, 0.9, 0.7, 0.7, 0.0], np.zeros(6), np.zeros(6))
    a = home_actuators(dm.params)
    with pytest.raises(InputError):
        closed_loop_state(dyn, a, np.zeros(5), np.zeros(6))
    st = closed_loop_state(dyn, a, np.zeros(6), np.zeros(6))
    with pytest.raises(InputError):
        inverse_dynamics(dyn, st, force=[1.0, math.nan, 0.0])
    with pytest.raises(InputError):
        simulate_dynamics(dyn, st.q, st.dq, np.zeros(6), 0.0)


# ------------------------------------------------------------------------------------
# dpra torques
# ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def profile_slow_fast(dm):
    return (
        torques_along_path(dm, LinePath(speed=0.005, accel_time=1.0), points=60),
        torques_along_path(dm, LinePath(speed=0.2), points=60),
    )


def test_dynamic_loads_tend_to_static_ones_as_the_motion_slows(profile_slow_fast):
    slow, fast = profile_slow_fast
    # 5 mm/s with 1 s ramps (5 mm/s^2) against 0.2 m/s with 0.1 s ramps (2 m/s^2): the
    # inertial loads scale with the acceleration, 1/400 (the velocity terms are smaller)
    gap_slow = np.abs(slow.dynamic_forces - slow.static_forces).max()
    gap_fast = np.abs(fast.dynamic_forces - fast.static_forces).max()
    assert gap_slow < 3e-3 * np.abs(slow.static_forces).max(), gap_slow
    assert gap_fast > 100.0  # the rotors alone: 237 kg at ~1 m/s^2 of leg acceleration
    assert 1 / 800 < gap_slow / gap_fast < 1 / 200, (gap_slow, gap_fast)


def test_static_loads_along_the_path_within_the_worst_case_bound(dm, profile_slow_fast):
    """Max |tau_a| of the nominal load case never exceeds the statics' worst-case bound
    over all directions of the same force and moment magnitudes, at the same positions."""
    slow, _ = profile_slow_fast
    bound = load_case_along_path(dm, n_points=25)
    assert np.all(np.abs(slow.static_forces).max(axis=0) <= bound.max_worst_forces * (1 + 1e-9))
    # the nominal case of the statics module is the same load: same maxima on the path
    np.testing.assert_allclose(
        np.abs(slow.static_motor_torques).max(axis=0),
        bound.max_nominal_motor_torques,
        rtol=1e-9,
    )


def test_library_errors_are_typed(dm):
    with pytest.raises(DriveSpeedError) as info:
        torques_along_path(dm, LinePath(speed=2.0, accel_time=0.05), points=20)
    assert isinstance(info.value, DpraError) and 0 < info.value.max_speed < 2.0
    # the speed it names is feasible
    torques_along_path(dm, LinePath(speed=0.9 * info.value.max_speed, accel_time=0.05), points=20)
    with pytest.raises((UnreachablePoseError, OutOfStrokeError)):
        torques_along_path(dm, LinePath(start=(-1.5, 0.0, 1.7)), points=20)
    for speed in (0.0, -0.2, math.nan):
        with pytest.raises(InputError):
            torques_along_path(dm, LinePath(speed=speed), points=20)
    rows = np.tile(home_actuators(dm.params), (3, 1))
    with pytest.raises(InputError):
        torques_along_trajectory(dm, np.array([0.0, 0.2, 0.1]), rows)
    with pytest.raises(InputError):
        torques_along_trajectory(dm, np.array([0.0, 0.1, 0.2]), rows, speed=-1.0)


@pytest.mark.slow
def test_the_s_curve_makes_the_dynamic_torques_continuous(dm):
    """The trapezoid's torques jump at the ends of the ramps (the change between two
    instants keeps its size as they come closer); the s-curve's change halves with the
    spacing. Same path, same peak acceleration (s-curve ramps twice as long)."""
    line = {"start": (-0.1, 0.0, 1.7), "end": (0.1, 0.0, 1.7)}  # 1.1 s, 1.2 s
    trap = LinePath(**line, accel_time=0.1)
    scurve = LinePath(**line, accel_time=0.2, profile="s-curve")
    steps = {}
    for name, path in (("trapezoid", trap), ("s-curve", scurve)):
        # only the start of the motion: two spacings over the first 0.3 s
        for dt in (4e-3, 2e-3):
            n = round(path.duration / dt) + 1
            prof = torques_along_path(dm, path, points=n)
            early = prof.times <= 0.3
            steps[name, dt] = np.abs(np.diff(prof.dynamic_motor_torques[early, :5], axis=0)).max()
        # the acceleration the inverse dynamics saw is the profile's (finite differences
        # of its speed)
        h = 1e-6
        t = prof.times[(prof.times > 0.01) & (prof.times < 0.29)]
        half = path.accel_time / 2  # away from the breakpoints (the trapezoid's jumps)
        t = t[np.abs(t / half - np.round(t / half)) * half > 1e-5]
        slope = (path.speed_at(t + h) - path.speed_at(t - h)) / (2 * h)
        np.testing.assert_allclose(path.acceleration_at(t), slope, atol=1e-6)
    assert steps["trapezoid", 2e-3] > 0.8 * steps["trapezoid", 4e-3]  # a jump
    assert steps["s-curve", 2e-3] < 0.6 * steps["s-curve", 4e-3]  # continuous
    assert steps["s-curve", 2e-3] < 0.1 * steps["trapezoid", 2e-3]
