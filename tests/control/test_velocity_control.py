"""Velocity-control simulation: error bound, scaling with the period, stroke guard."""

import csv

import numpy as np
import pinocchio as pin
import pytest
from reference import central_chain

from dpra_pin.control.velocity_control import LinePath, WorkspaceExitError, simulate, write_csv
from dpra_pin.errors import InputError
from dpra_pin.jacobians import paper_jacobian
from dpra_pin.kinematics import direct_kinematics, inverse_kinematics
from dpra_pin.kinematics.limits import LIMIT_NAMES
from dpra_pin.model.closed_loop import closure_distances


@pytest.fixture(scope="module")
def full_1ms(params):
    return simulate(params, period=1e-3)


def _euler_bound(params, path, dt, n=400):
    """Forward-Euler drift off the line: 1/2 dt * integral of |x''_perp| dt.

    Over one period the actuators move at a constant rate, so the tool point follows
    x(a + s da/dt), whose curvature term x'' = d2/ds2 x(a + s da/dt) leaves the line
    by dt^2 |x''_perp| / 2 per period. x'' is taken by central differences of the
    direct kinematics along the exact path (inverse kinematics), independent of the
    simulation loop.
    """
    ts = np.linspace(0, path.duration, n)
    acc = []
    for t in ts:
        a = inverse_kinematics(params, path.pose(t)).actuators
        dk = direct_kinematics(params, a)
        v = np.zeros(6)
        v[:3] = path.direction * path.speed_at(t)
        ad = paper_jacobian(params, dk.central_joints, dk.leg_joints).J @ v
        h = 1e-3
        xp = direct_kinematics(params, a + h * ad).pose.translation
        xm = direct_kinematics(params, a - h * ad).pose.translation
        x2 = (xp - 2 * dk.pose.translation + xm) / h**2
        acc.append(np.linalg.norm(x2 - (x2 @ path.direction) * path.direction))
    return 0.5 * dt * np.trapezoid(acc, ts)


@pytest.mark.slow
def test_full_jacobian_deviation_is_the_euler_drift(params, full_1ms):
    bound = _euler_bound(params, full_1ms.path, 1e-3)
    dev = full_1ms.deviation.max()
    assert dev <= 1.02 * bound
    assert dev >= 0.9 * bound  # the drift is the whole story: no other error source
    assert full_1ms.max_deviation_mm < 0.1  # the paper's "within 0.1 mm"
    assert full_1ms.cycles == 6100


@pytest.mark.slow
def test_deviation_grows_with_the_period(params, full_1ms):
    d2 = simulate(params, period=2e-3).max_deviation_mm
    d4 = simulate(params, period=4.3e-3).max_deviation_mm
    assert full_1ms.max_deviation_mm < d2 < d4
    assert d2 / full_1ms.max_deviation_mm == pytest.approx(2.0, rel=0.05)  # first order


@pytest.mark.slow
def test_delay_makes_it_worse(params, full_1ms):
    delayed = simulate(params, period=1e-3, delay=True)
    assert delayed.max_deviation_mm > full_1ms.max_deviation_mm


def test_tool_reaches_the_end_with_the_profile(params, full_1ms):
    np.testing.assert_allclose(full_1ms.positions[0], full_1ms.path.start, atol=1e-12)
    assert np.linalg.norm(full_1ms.positions[-1] - full_1ms.path.end) < 2e-4
    assert full_1ms.orientation_errors.max() < 1e-3
    v = np.diff(full_1ms.positions[:, 0]) / full_1ms.period
    assert v.max() == pytest.approx(0.2, rel=1e-3)


@pytest.mark.slow
def test_simplified_jacobian_runs_slower_or_faster_but_off_speed(params, full_1ms):
    simp = simulate(params, jacobian="simplified", period=1e-3)
    # the simplified J ignores the offsets: the speed along the line is off by ~1 %
    assert simp.tracking_error.max() > 10 * full_1ms.tracking_error.max()
    assert simp.tracking_error.max() < 0.05 * full_1ms.path.length


def test_actuators_stay_in_stroke(params, full_1ms):
    assert np.all(full_1ms.actuators >= params.stroke_low)
    assert np.all(full_1ms.actuators <= params.stroke_high)


def test_speed_and_joint_limits_are_reported(params, full_1ms):
    out = full_1ms.summary()
    speed = np.abs(full_1ms.commands).max(axis=0)
    limits = [params.leg_motor_rated_speed * params.screw_lead / (2 * np.pi)] * 5
    limits.append(params.roll_motor_rated_speed / params.worm_ratio)
    np.testing.assert_allclose(out["speed_use"], speed / limits, rtol=1e-12)
    assert out["over_speed_limit"] == [] and out["within_limits"]
    assert out["min_limit_margin"] > 0 and out["min_limit_margin_joint"] in LIMIT_NAMES


def test_leaving_the_workspace_stops_before_the_stroke(params):
    path = LinePath(start=(0.0, 0.0, 1.7), end=(0.0, 0.0, 2.4), speed=0.2)
    with pytest.raises(WorkspaceExitError) as info:
        simulate(params, path, period=2e-3)
    err = info.value
    assert 0 < err.time < path.duration
    for name, value, _low, high in err.violations:
        assert name.startswith("L") and value > high
        assert value - high < 0.2 * 2e-3 * 2  # one step beyond, not more
    assert "leaves the workspace" in str(err)


def test_bad_simulation_input(params):
    with pytest.raises(InputError, match="period"):
        simulate(params, period=0.0)
    with pytest.raises(InputError, match="full"):
        simulate(params, jacobian="approximate")
    with pytest.raises(InputError, match="speed"):
        LinePath(speed=-1.0)


@pytest.mark.slow
def test_csv_round_trip(full_1ms, tmp_path, dm, params):
    f = write_csv(full_1ms, tmp_path / "out" / "traj.csv")  # the folder is created
    rows = list(csv.reader(f.open()))
    assert rows[0][:7] == ["t", "L1", "L2", "L3", "L4", "L5", "theta6"]
    assert rows[0][7:13] == ["x", "y", "z", "roll", "pitch", "yaw"]
    assert len(set(rows[0])) == len(rows[0])  # each name once
    # the roll joint theta6 is the roll actuator's column: the other 20 follow
    assert set(rows[0][13:]) == set(dm.joint_names) - {"theta6"}
    np.testing.assert_array_equal(
        data_theta6 := np.array(rows[1:], dtype=float)[:, 6], full_1ms.central_joints[:, 5]
    )
    assert data_theta6.size == len(full_1ms.times)
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(data[:, 1:7], full_1ms.actuators)
    np.testing.assert_array_equal(data[:, 0], full_1ms.times)
    # the joint columns pose the open tree: its loops close and its tool is the pose
    col = {name: k for k, name in enumerate(rows[0])}
    for row in data[:: len(data) // 5]:
        q = dm.q_from_joint_values({n: row[col[n]] for n in dm.joint_names})
        assert closure_distances(dm, q).max() < 1e-12
        tool = central_chain(params, q[dm.central_idx])["tool"]
        np.testing.assert_allclose(row[[col["x"], col["y"], col["z"]]], tool[1], atol=1e-12)
        R = pin.rpy.rpyToMatrix(row[col["roll"]], row[col["pitch"]], row[col["yaw"]])
        np.testing.assert_allclose(R, tool[0], atol=1e-12)


@pytest.mark.slow
def test_simulate_reports_its_progress(params):
    seen = []
    result = simulate(params, period=1e-3, progress=seen.append)
    assert seen == sorted(seen) and 0 < seen[0] < seen[-1] < 1
    assert len(seen) == result.cycles // 1000
