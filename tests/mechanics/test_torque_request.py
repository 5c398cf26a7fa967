"""The torque request (:mod:`dpra_pin.mechanics.torque_request`): its inputs read once,
then one entry point; and the path sampled up front (``LinePath.sample``)."""

import numpy as np
import pytest

from dpra_pin.control.trajectory import write_trajectory_csv
from dpra_pin.control.velocity_control import LinePath
from dpra_pin.errors import InputError, ParameterError
from dpra_pin.kinematics import inverse_kinematics_batch
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.mechanics.torque_request import compute_torques, read_torque_request
from dpra_pin.mechanics.torques import torques_along_trajectory
from dpra_pin.model.closed_loop import solve_closed_loop
from dpra_pin.model.home import home_actuators
from dpra_pin.model.robot import load
from dpra_pin.params import load_params

LOAD = {"force": (0.0, 20.0, 300.0), "moment": (0.0, 5.0, 60.0), "payload": 12.0}


def test_line_path_sample_against_its_own_formulas():
    """Times evenly spaced over the duration; O6, twist and acceleration from the speed
    profile one instant at a time (``position``, ``speed_at``, ``acceleration_at``)."""
    path = LinePath(start=(0.0, 0.0, 0.5), end=(0.1, 0.05, 0.55), profile="s-curve")
    times, x, v, a = path.sample(17)
    assert times[0] == 0.0 and times[-1] == pytest.approx(path.duration) and len(times) == 17
    for k, t in enumerate(times):
        np.testing.assert_allclose(x[k], path.position(t), rtol=0, atol=1e-15)
        np.testing.assert_allclose(v[k, :3], path.speed_at(t) * path.direction, atol=1e-15)
        np.testing.assert_allclose(a[k, :3], path.acceleration_at(t) * path.direction, atol=1e-15)
    assert not np.any(v[:, 3:]) and not np.any(a[:, 3:])


def test_path_request_carries_its_inputs_to_the_profile(dm):
    """The request of a path: the parameters with their override, the load case, the
    sampled path; its static loads are the statics' at each point (a second method)."""
    path = LinePath(speed=0.1)
    request = read_torque_request(
        None,
        [f"leg_motor_rated_torque={1.5 * dm.params.leg_motor_rated_torque!r}"],
        points=5,
        path=path,
        **LOAD,
    )
    rated = 1.5 * dm.params.leg_motor_rated_torque
    assert request.params == load_params(overrides={"leg_motor_rated_torque": rated})
    profile = compute_torques(request)
    assert profile.points == 5 and profile.path == path and profile.source == "path"
    assert (profile.force, profile.moment, profile.payload) == (
        LOAD["force"],
        LOAD["moment"],
        LOAD["payload"],
    )
    np.testing.assert_array_equal(profile.times, np.linspace(0.0, path.duration, 5))
    np.testing.assert_allclose(profile.positions, path.position(profile.times), atol=1e-9)
    np.testing.assert_allclose(
        profile.rated_motor_torques[0], 1.5 * dm.params.leg_motor_rated_torque
    )
    model = load(request.params)
    for k in (0, 2, 4):
        q = solve_closed_loop(model, profile.actuators[k]).q
        ref = static_forces(model, q, **LOAD)
        np.testing.assert_allclose(profile.static_forces[k], ref.tau_a, rtol=1e-7, atol=1e-6)


def test_trajectory_request_equals_the_public_function(dm, tmp_path):
    """A CSV trajectory read by the request gives the profile of
    :func:`torques_along_trajectory` on the same rows."""
    path = LinePath()
    times, x, _, _ = path.sample(60)
    A = np.array(inverse_kinematics_batch(dm.params, x, np.tile(np.eye(3), (60, 1, 1))).actuators)
    csv = write_trajectory_csv(times, A, tmp_path / "t.csv")
    request = read_torque_request(points=20, csv=csv, speed=0.1, **LOAD)
    assert request.source == str(csv) and request.path is None
    got = compute_torques(request)
    ref = torques_along_trajectory(dm, times, A, points=20, speed=0.1, source=str(csv), **LOAD)
    assert got.speed == pytest.approx(0.1)
    for name in ("times", "actuators", "static_motor_torques", "dynamic_motor_torques"):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), rtol=1e-12, atol=1e-12)


def test_request_refusals_in_order(tmp_path):
    """The plots folder is checked first; a CSV needs a time column and enough rows."""
    a_file = tmp_path / "f.txt"
    a_file.write_text("x\n")
    with pytest.raises(InputError, match="not a folder"):
        read_torque_request(None, ["nosuch=1"], points=5, plots=a_file, **LOAD)
    with pytest.raises(ParameterError, match="nosuch"):
        read_torque_request(None, ["nosuch=1"], points=5, **LOAD)
    path = LinePath()
    times = path.sample(4)[0]
    A = np.tile(home_actuators(load_params()), (4, 1))
    csv = write_trajectory_csv(times, A, tmp_path / "t.csv")
    with pytest.raises(InputError, match="at most the 4 rows"):
        read_torque_request(points=5, csv=csv, **LOAD)
    no_time = tmp_path / "n.csv"
    no_time.write_text("\n".join(",".join(repr(float(v)) for v in a) for a in A) + "\n")
    with pytest.raises(InputError, match="needs a time column"):
        read_torque_request(points=3, csv=no_time, **LOAD)
