"""Joint limits in one place (dpra_pin.kinematics.limits), the sampler, and the direct kinematics'
report of them, against the URDF's limits (yourdfpy) and Pinocchio's frames."""

import math

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from reference import leg_joint_angles

from dpra_pin.errors import ConvergenceError, SamplingError
from dpra_pin.kinematics import direct_kinematics, leg_joints_batch
from dpra_pin.kinematics.limits import (
    LIMIT_NAMES,
    check_limits,
    limit_margins,
    spherical_cone_angles,
    within_limits,
)
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.description import write_urdf
from dpra_pin.workspace.sampling import sample_actuators, sample_central_joints


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    return yourdfpy.URDF.load(str(write_urdf(tmp_path_factory.mktemp("u") / "dpra.urdf")))


def _wide_theta(params, rng, n):
    """Central joints beyond the limits too (theta1, theta2 up to 80 deg)."""
    lo = [-1.4, -1.4, 0.6, -1.4, -1.4, -3.0]
    hi = [1.4, 1.4, 1.25, 1.4, 1.4, 3.0]
    return rng.uniform(lo, hi, size=(n, 6))


def test_cone_angles_match_pinocchio_frames(dm, params, rng):
    """The cone angle is the angle between the leg rod's axis and the anchor frame's z."""
    theta = sample_central_joints(params, 40, rng)
    legs = leg_joints_batch(params, theta)
    cones = spherical_cone_angles(params, theta, legs)
    data = dm.model.createData()
    plates = ["platform_1"] * 3 + ["base_2"] * 2
    for t, g, c in zip(theta, legs, cones, strict=True):
        pin.framesForwardKinematics(dm.model, data, dm.configuration(t, g))
        for i in range(5):
            rod = data.oMf[dm.frame_id(f"leg{i + 1}_rod")].rotation[:, 2]
            normal = data.oMf[dm.frame_id(plates[i])].rotation[:, 2]
            angle = math.acos(np.clip(rod @ normal, -1, 1))
            assert c[i] == pytest.approx(angle, abs=1e-9)


def test_margins_agree_with_the_urdf_limits(params, robot, rng):
    """Every joint limit but the cones is in the URDF: compare the verdicts joint by joint."""
    theta = _wide_theta(params, rng, 400)
    legs = leg_joints_batch(params, theta)
    m = limit_margins(params, theta, legs)
    names = {n: k for k, n in enumerate(LIMIT_NAMES)}
    for t, g, row in zip(theta, legs, m, strict=True):
        values = dict(zip([f"theta{k}" for k in range(1, 7)], t, strict=True))
        for i in range(5):
            values |= {f"leg{i + 1}_u1": g[i, 0], f"leg{i + 1}_u2": g[i, 1]}
            values[f"leg{i + 1}_prismatic"] = g[i, 2]
        for name, v in values.items():
            lim = robot.joint_map[name].limit
            inside = lim.lower <= v <= lim.upper
            assert (row[names[name]] >= 0) == inside, name
            assert abs(row[names[name]]) == pytest.approx(
                min(abs(v - lim.lower), abs(v - lim.upper)), abs=1e-12
            )


def test_cone_limits_count(params, rng):
    theta = sample_central_joints(params, 200, rng)
    legs = leg_joints_batch(params, theta)
    assert np.all(within_limits(params, theta, legs))
    tight = params.replace(sph13_cone_limit=0.05, sph45_cone_limit=0.05)
    report = check_limits(tight, theta[0], legs[0])
    assert not report.within_limits
    assert {f"leg{i}_spherical" for i in range(1, 6)} <= set(report.violations)


def test_sampler_stays_within_every_limit(params, robot):
    rng = np.random.default_rng(3)
    th = sample_central_joints(params, 500, rng)
    for t in th[:100]:
        g = leg_joint_angles(params, t)  # independent leg inverse kinematics
        for i in range(5):
            for k, kind in enumerate(("u1", "u2", "prismatic")):
                lim = robot.joint_map[f"leg{i + 1}_{kind}"].limit
                assert lim.lower <= g[i, k] <= lim.upper
    assert np.all(within_limits(params, th, leg_joints_batch(params, th)))
    a = sample_actuators(params, 50, np.random.default_rng(3))
    assert np.all((a >= params.stroke_low) & (a <= params.stroke_high))


def test_sampler_gives_up_on_a_design_without_workspace(params):
    with pytest.raises(SamplingError) as info:
        sample_central_joints(params.replace(leg_u_limit=1e-3), 10, np.random.default_rng(0))
    assert info.value.found < 10 and info.value.drawn > 0
    assert "no workspace" in str(info.value)


def test_direct_kinematics_reports_the_limits(params):
    # the example: Platform-1 below the base, theta2 = -96.5 deg
    # (issue 10's L3 = 1.1236142700649348 lies 4.4e-13 m beyond the fold where leg 3
    # crosses its U-joint axis: whether a solver accepts it depends on the last bit)
    res = direct_kinematics(params, [0.754, 0.754, 1.1236, 0.7, 0.7, 0.0])
    assert not res.within_limits
    assert "theta2" in res.limits.violations
    a = sample_actuators(params, 200, np.random.default_rng(11))
    assert all(direct_kinematics(params, x).within_limits for x in a)


def test_unique_solution_within_the_limits(dm, params):
    """The paper's claim: within the limits the assembly is unique. Newton from random
    starts (Pinocchio's closed-loop solve) either lands on the direct kinematics'
    solution or on one outside the limits."""
    rng = np.random.default_rng(7)
    A = sample_actuators(params, 12, rng)
    starts = sample_central_joints(params, 12 * 8, rng)
    landed_outside = 0
    for k, a in enumerate(A):
        ref = direct_kinematics(params, a)
        q_ref = dm.configuration(ref.central_joints, ref.leg_joints)
        for t in starts[8 * k : 8 * k + 8]:
            q0 = dm.configuration(t, leg_joints_batch(params, t[None])[0])
            try:
                q = solve_closed_loop(dm, a, q0, max_iter=60).q
            except ConvergenceError:
                continue
            th = q[dm.central_idx]
            th[5] = a[5]
            if check_limits(params, th, q[dm.leg_idx]).within_limits:
                np.testing.assert_allclose(th[:5], ref.central_joints[:5], atol=1e-8)
                np.testing.assert_allclose(q[dm.leg_idx], q_ref[dm.leg_idx], atol=1e-8)
            else:
                landed_outside += 1
    assert landed_outside < len(starts)
