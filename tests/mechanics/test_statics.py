"""Statics: Pinocchio's equilibrium against the paper's Jacobian, virtual work by finite
differences of the potential energy, signs, the load case, bad input and the CLI."""

import math

import numpy as np
import pinocchio as pin
import pytest
from reference import home_theta3, leg_joint_angles, random_feasible_theta

from dpra_pin.errors import InputError, SingularityError
from dpra_pin.jacobians import paper_jacobian
from dpra_pin.mechanics.drives import motor_torques
from dpra_pin.mechanics.statics import load_case_along_path, static_forces
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.home import home_configuration
from dpra_pin.params import ACTUATOR_NAMES


def _configs(params, rng, n):
    return [(th, leg_joint_angles(params, th)) for th in random_feasible_theta(params, rng, n)]


def test_pure_wrench_equals_minus_J_transpose_inverse(dm, params, rng):
    """tau_a = -J_closed^T w = -J^-T w, with J the paper's Jacobian (no Pinocchio)."""
    worst = 0.0
    for th, legs in _configs(params, rng, 50):
        w = np.r_[rng.normal(size=3) * 300, rng.normal(size=3) * 60]
        res = static_forces(
            dm, dm.configuration(th, legs), force=w[:3], moment=w[3:], gravity=False
        )
        J = paper_jacobian(params, th, legs).J
        ref = -np.linalg.solve(J.T, w)
        worst = max(worst, np.linalg.norm(res.tau_a - ref) / np.linalg.norm(ref))
        np.testing.assert_allclose(res.tau_a, -res.J_closed.T @ w, rtol=1e-9, atol=1e-9)
    assert worst <= 1e-9


def test_payload_adds_exactly_the_weight_of_a_point_mass_at_O6(dm, params, rng):
    g_vec = np.asarray(dm.model.gravity.linear)
    for th, legs in _configs(params, rng, 10):
        q = dm.configuration(th, legs)
        a = static_forces(dm, q, payload=50.0)
        b = static_forces(dm, q, payload=0.0)
        J = paper_jacobian(params, th, legs).J
        share = -np.linalg.solve(J.T, np.r_[50.0 * g_vec, 0, 0, 0])
        np.testing.assert_allclose(a.tau_a - b.tau_a, share, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(a.wrench, np.r_[50.0 * g_vec, 0, 0, 0])


def test_zero_load_without_gravity_is_zero(dm, params, rng):
    th, legs = _configs(params, rng, 1)[0]
    res = static_forces(dm, dm.configuration(th, legs), gravity=False)
    assert np.all(res.tau_a == 0) and np.all(res.motor_torques == 0)
    assert np.abs(res.lambdas).max() == 0


def test_virtual_work_balance_with_random_actuator_motions(dm, params, rng):
    """tau_a . da + w . twist - dV = 0 for random da, with dV and the tool displacement
    from finite differences of closed-loop solves (independent of the Jacobians)."""
    data = dm.model.createData()

    def state(a, q0):
        q = solve_closed_loop(dm, a, q0, tol=1e-14).q
        V = pin.computePotentialEnergy(dm.model, data, q)
        pin.framesForwardKinematics(dm.model, data, q)
        return q, V, data.oMf[dm.tool_frame].copy()

    for th, legs in _configs(params, rng, 5):
        q = dm.configuration(th, legs)
        a = q[dm.actuated_idx]
        f, m = rng.normal(size=3) * 300, rng.normal(size=3) * 60
        res = static_forces(dm, q, force=f, moment=m, payload=20.0)
        g_vec = np.asarray(dm.model.gravity.linear)
        for _ in range(3):
            da = rng.normal(size=6)
            h = 1e-6
            _, Vp, Mp = state(a + h * da, q)
            _, Vm, Mm = state(a - h * da, q)
            v = (Mp.translation - Mm.translation) / (2 * h)
            w_ang = pin.log3(Mp.rotation @ Mm.rotation.T) / (2 * h)
            dV_links = (Vp - Vm) / (2 * h)
            dV_payload = -20.0 * g_vec @ v
            power = res.tau_a @ da + f @ v + m @ w_ang - dV_links - dV_payload
            scale = np.abs(res.tau_a) @ np.abs(da)
            assert abs(power) <= 1e-6 * scale


def test_signs_at_home(dm, params):
    """Pressing the tool down loads legs 1-3 in compression: they must push (> 0); a
    moment +z on the tool is held by a negative roll torque."""
    th = np.array([0.0, 0.0, home_theta3(params), 0.0, 0.0, 0.0])
    q = dm.configuration(th, leg_joint_angles(params, th))
    res = static_forces(dm, q, force=(0, 0, -300.0), gravity=False)
    assert np.all(res.actuator_forces[:3] > 0)
    assert res.actuator_forces[:3].sum() * 0.9 < 300 < res.actuator_forces[:3].sum() * 1.2
    res = static_forces(dm, q, moment=(0, 0, 60.0), gravity=False)
    assert res.roll_torque == pytest.approx(-60.0, rel=1e-9)
    res = static_forces(dm, q)  # own weight: legs 1-3 hold the arm up
    assert np.all(res.actuator_forces[:3] > 0)


def test_motor_torques(params):
    tau_a = np.array([100.0, -200.0, 300.0, 40.0, -50.0, 9.0])
    mt = motor_torques(params, tau_a)
    lead, eta = params.screw_lead, params.screw_efficiency
    np.testing.assert_allclose(mt[:5], tau_a[:5] * lead / (2 * math.pi * eta))
    assert mt[5] == pytest.approx(9.0 / (params.worm_ratio * params.worm_efficiency))


def test_drive_use_against_the_rated_loads(dm, params):
    q = home_configuration(dm).q
    res = static_forces(dm, q, force=(0, 0, 300.0), moment=(0, 0, 60.0), payload=50.0)
    rated = 2 * math.pi * params.screw_efficiency * params.leg_motor_rated_torque
    limits = [rated / params.screw_lead] * 5
    limits.append(params.roll_motor_rated_torque * params.worm_ratio * params.worm_efficiency)
    np.testing.assert_allclose(res.drive_use, np.abs(res.tau_a) / limits, rtol=1e-12)
    assert res.over_limit == ()
    big = static_forces(dm, q, force=(0, 0, -20000.0))
    assert {"L1", "L2", "L3"} <= set(big.over_limit)
    assert all(big.drive_use[ACTUATOR_NAMES.index(n)] > 1 for n in big.over_limit)


def test_load_case_along_the_path(dm, params):
    r = load_case_along_path(dm, n_points=9)
    assert r.positions.shape == (9, 3) and r.worst_forces.shape == (9, 6)
    np.testing.assert_allclose(r.positions[0], [-0.6, 0, 1.7])
    np.testing.assert_allclose(r.positions[-1], [0.6, 0, 1.7])
    assert np.all(r.worst_forces >= np.abs(r.nominal_forces) - 1e-9)
    # the worst case is attained: rebuild the worst wrench of leg 3 at the first point
    from dpra_pin import kinematics as pk

    ik = pk.inverse_kinematics(params, pin.SE3(np.eye(3), r.positions[0]))
    q = dm.configuration(ik.central_joints, pk.leg_joints(params, ik.central_joints))
    s0 = static_forces(dm, q, payload=50.0)
    i = 2
    c = -s0.J_closed[:, i]  # tau_i = tau0_i + c . w
    sgn = np.sign(s0.tau_a[i])
    f = sgn * 300.0 * c[:3] / np.linalg.norm(c[:3])
    m = sgn * 60.0 * c[3:] / np.linalg.norm(c[3:])
    s = static_forces(dm, q, force=f, moment=m, payload=50.0)
    assert abs(s.tau_a[i]) == pytest.approx(r.worst_forces[0, i], rel=1e-9)
    print("max worst-case motor torques (N m):", r.max_worst_motor_torques.round(3))
    print("max nominal motor torques (N m):", r.max_nominal_motor_torques.round(3))
    # the paper reports < 1.6 N m; ours for the nominal wrench has the same magnitude
    assert 0.3 < r.max_nominal_motor_torques[:5].max() < 5.0
    # within the drives' rating for the nominal wrench
    assert np.all(r.max_nominal_drive_use < 1.0)
    np.testing.assert_allclose(
        r.max_worst_drive_use, r.max_worst_forces / params.actuator_force_limits, rtol=1e-12
    )


@pytest.mark.parametrize(
    ("kwargs", "what"),
    [
        ({"force": (1.0, 2.0)}, "force"),
        ({"moment": (0.0, np.nan, 0.0)}, "moment"),
        ({"payload": -1.0}, "payload"),
        ({"payload": "heavy"}, "payload"),
    ],
)
def test_bad_loads(dm, params, rng, kwargs, what):
    th, legs = _configs(params, rng, 1)[0]
    with pytest.raises(InputError) as exc:
        static_forces(dm, dm.configuration(th, legs), **kwargs)
    assert exc.value.what == what


def test_unclosed_or_singular_configuration(dm, params, rng):
    th, legs = _configs(params, rng, 1)[0]
    q = dm.configuration(th, legs)
    q[dm.passive_idx[0]] += 0.05
    with pytest.raises(InputError):
        static_forces(dm, q)
    th = np.zeros(6)  # Platform-1 in the base plane: a forward singularity
    with pytest.raises(SingularityError):
        static_forces(dm, dm.configuration(th, leg_joint_angles(params, th)))
