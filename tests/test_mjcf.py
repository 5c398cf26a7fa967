"""The MJCF in MuJoCo, checked against the description, the paper's direct kinematics,
the statics and the Pinocchio dynamics."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

mujoco = pytest.importorskip("mujoco")

from dpra_pin.cli import main  # noqa: E402
from dpra_pin.kinematics import direct_kinematics, leg_joints  # noqa: E402
from dpra_pin.mechanics.dynamic_model import closed_loop_dynamics  # noqa: E402
from dpra_pin.mechanics.dynamics import inverse_dynamics  # noqa: E402
from dpra_pin.mechanics.integration import forward_dynamics  # noqa: E402
from dpra_pin.mechanics.motion import closed_loop_state  # noqa: E402
from dpra_pin.mechanics.statics import static_forces  # noqa: E402
from dpra_pin.mjcf import (  # noqa: E402
    FRAME_SITES,
    MujocoSettings,
    build_spec,
    mjcf_string,
    mujoco_indices,
    settle,
)
from dpra_pin.model.description import load_closures, srdf_string, urdf_string  # noqa: E402
from dpra_pin.model.home import home_actuators, home_configuration  # noqa: E402
from dpra_pin.workspace.sampling import sample_actuators  # noqa: E402

ACTUATED = load_closures().actuated_joints
FORCE = np.array([20.0, -40.0, 300.0])
MOMENT = np.array([6.0, -4.0, 60.0])
OFFSET = np.array([0.03, -0.02, 0.04, 0.02, -0.01, 0.2])


@pytest.fixture(scope="module")
def names(dm):
    return [dm.model.names[j] for j in range(1, dm.model.njoints)]


@pytest.fixture(scope="module")
def xml_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("mjcf") / "dpra.xml"
    assert main(["mjcf", "-o", str(path)]) == 0
    return path


@pytest.fixture(scope="module")
def model(xml_file):
    return mujoco.MjModel.from_xml_path(str(xml_file))


def _site_gap(m, d):
    return max(
        np.linalg.norm(d.site_xpos[m.site(c.frame1).id] - d.site_xpos[m.site(c.frame2).id])
        for c in load_closures().closures
    )


def test_file_compiles_to_the_in_memory_model_bit_for_bit(model):
    """MuJoCo's writer rounds to 6 digits; ours restores every number it wrote."""
    ref = build_spec().compile()
    checked = 0
    for name in dir(ref):
        a = getattr(ref, name, None)
        if isinstance(a, np.ndarray) and a.dtype.kind == "f" and a.size:
            np.testing.assert_array_equal(getattr(model, name), a, err_msg=name)
            checked += 1
    assert checked > 50


def test_every_urdf_link_is_a_body_and_every_frame_a_site(model):
    links = [e.get("name") for e in ET.fromstring(urdf_string()).iter("link")]
    bodies = [model.body(i).name for i in range(1, model.nbody)]
    assert sorted(bodies) == sorted(links)
    assert sorted(model.site(i).name for i in range(model.nsite)) == sorted(FRAME_SITES)
    for name in FRAME_SITES:  # each site at the origin of its frame link
        s = model.site(name)
        assert model.body(s.bodyid[0]).name == name and np.all(s.pos == 0)


def test_closures_limits_exclusions_and_actuators(model, params):
    closures = load_closures().closures
    assert model.neq == len(closures) == 5
    for k, c in enumerate(closures):
        assert model.eq_type[k] == mujoco.mjtEq.mjEQ_CONNECT
        assert model.eq_objtype[k] == mujoco.mjtObj.mjOBJ_SITE
        assert model.site(model.eq_obj1id[k]).name == c.frame1
        assert model.site(model.eq_obj2id[k]).name == c.frame2
    urdf = ET.fromstring(urdf_string())
    for j in urdf.iter("joint"):
        if j.get("type") in ("revolute", "prismatic"):
            lim = j.find("limit")
            mj = model.joint(j.get("name"))
            assert mj.limited[0]
            np.testing.assert_array_equal(
                mj.range, [float(lim.get("lower")), float(lim.get("upper"))]
            )
    srdf = {
        frozenset((e.get("link1"), e.get("link2")))
        for e in ET.fromstring(srdf_string()).iter("disable_collisions")
    }
    excluded = set()
    for k in range(model.nexclude):
        signature = int(model.exclude_signature[k])
        b1, b2 = signature >> 16, signature & 0xFFFF
        excluded.add(frozenset((model.body(b1).name, model.body(b2).name)))
    assert excluded == srdf
    assert [model.actuator(i).name for i in range(model.nu)] == list(ACTUATED)
    for i, joint in enumerate(ACTUATED):
        assert model.joint(model.actuator_trnid[i, 0]).name == joint
        np.testing.assert_array_equal(
            model.actuator_ctrlrange[i], [params.stroke_low[i], params.stroke_high[i]]
        )


def test_home_keyframe_is_closed(dm, model, names):
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, model.key("home").id)
    mujoco.mj_forward(model, d)
    assert _site_gap(model, d) < 1e-14
    iq, _ = mujoco_indices(model, names)
    np.testing.assert_array_equal(d.qpos[iq], home_configuration(dm).q)
    np.testing.assert_array_equal(d.ctrl, home_actuators(dm.params))
    # motors: the keyframe's ctrl holds the robot and payload at home
    m2 = build_spec(dm=dm, actuators="motor", payload=50.0).compile()
    d2 = mujoco.MjData(m2)
    mujoco.mj_resetDataKeyframe(m2, d2, 0)
    np.testing.assert_allclose(
        d2.ctrl, static_forces(dm, home_configuration(dm).q, payload=50.0).tau_a
    )
    np.testing.assert_allclose(m2.actuator_forcerange[:, 1], dm.params.actuator_force_limits)


def test_masses_inertia_and_bias_forces_equal_pinocchio(dm, model, names, rng):
    """Same total mass, and at a random closed state the same joint-space inertia matrix
    (rotor armature included) and bias forces as Pinocchio's crba and rnea."""
    dyn = closed_loop_dynamics(dm)
    base = model.body("base_1").id
    moving = model.body_subtreemass[base] - model.body_mass[base]
    assert abs(moving - pin.computeTotalMass(dyn.model)) < 1e-12
    iq, iv = mujoco_indices(model, names)
    d = mujoco.MjData(model)
    q = home_configuration(dm).q + rng.normal(size=21) * 0.05  # (the loops need not close)
    v = rng.normal(size=21)
    d.qpos[iq], d.qvel[iv] = q, v
    mujoco.mj_forward(model, d)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, M)
    data = dyn.model.createData()
    Mp = pin.crba(dyn.model, data, q)
    Mp = np.triu(Mp) + np.triu(Mp, 1).T
    np.testing.assert_allclose(M[np.ix_(iv, iv)], Mp, atol=1e-12 * np.abs(Mp).max())
    bias = pin.rnea(dyn.model, data, q, v, np.zeros(21))
    np.testing.assert_allclose(d.qfrc_bias[iv], bias, atol=1e-12 * np.abs(bias).max())


@pytest.fixture(scope="module")
def holdable(dm, params):
    """>= 20 seeded configurations within the limits, 5 mm inside the strokes (a servo
    sags below its target), that the drives can hold (static loads < 80 % of the limit;
    about a fifth of the workspace needs more than the assumed motors give)."""
    out = []
    for a in sample_actuators(params, 200, np.random.default_rng(7)):
        if np.any(a - params.stroke_low < 5e-3) or np.any(params.stroke_high - a < 5e-3):
            continue
        theta = direct_kinematics(params, a).central_joints
        q = dm.configuration(theta, leg_joints(params, theta))
        if np.all(np.abs(static_forces(dm, q).tau_a) < 0.8 * params.actuator_force_limits):
            out.append((a, q))
        if len(out) == 20:
            return out
    pytest.fail("fewer than 20 holdable samples")


@pytest.mark.slow
def test_servos_settle_where_the_direct_kinematics_says_and_hold_the_static_loads(
    dm, model, names, params, holdable, rng
):
    """Start 1 cm / 10 mrad off the loops, command the actuators, let MuJoCo settle: the
    tool site is where the paper's DK of the settled actuators puts O6 (1e-6 m), and the
    servos hold the statics' forces (1e-3 relative)."""
    iq, _ = mujoco_indices(model, names)
    act = iq[dm.actuated_idx]
    tool = model.site("tool").id
    d = mujoco.MjData(model)
    worst_pos = worst_rot = worst_force = worst_gap = 0.0
    for a, q in holdable:
        mujoco.mj_resetData(model, d)
        d.qpos[iq] = q + rng.uniform(-0.01, 0.01, 21)
        d.ctrl[:] = a
        settle(model, d, max_time=4.0, velocity_tol=1e-9)
        assert np.abs(d.qvel).max() < 1e-8
        settled = d.qpos[act]
        dk = direct_kinematics(params, settled)
        worst_pos = max(worst_pos, np.linalg.norm(d.site_xpos[tool] - dk.pose.translation))
        R = d.site_xmat[tool].reshape(3, 3)
        worst_rot = max(worst_rot, np.linalg.norm(pin.log3(dk.pose.rotation.T @ R)))
        worst_gap = max(worst_gap, _site_gap(model, d))
        qk = dm.configuration(dk.central_joints, leg_joints(params, dk.central_joints))
        ref = static_forces(dm, qk).tau_a
        worst_force = max(worst_force, np.abs(d.actuator_force - ref).max() / np.abs(ref).max())
    assert worst_pos < 1e-6 and worst_rot < 1e-6, (worst_pos, worst_rot)
    assert worst_gap < 1e-7 and worst_force < 1e-3, (worst_gap, worst_force)


def test_mj_inverse_equals_our_inverse_dynamics(dm, names, params, rng):
    """MuJoCo's inverse dynamics at a moving, accelerating state with a payload, projected
    on the closed-loop motions with MuJoCo's own site Jacobians, gives our tau_a."""
    m = build_spec(dm=dm, payload=50.0).compile()
    d = mujoco.MjData(m)
    iq, iv = mujoco_indices(m, names)
    dyn = closed_loop_dynamics(dm, payload=50.0)
    act, pas = dm.actuated_idx, dm.passive_idx

    def jac(site):
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, m.site(site).id)
        return np.vstack((jp, jr))[:, iv]

    a = home_actuators(params) + OFFSET
    worst = 0.0
    for _ in range(3):
        da, dda = rng.normal(size=6) * 0.08, rng.normal(size=6) * 1.0
        st = closed_loop_state(dyn, a, da, dda)
        ours = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT).tau_a
        d.qpos[iq], d.qvel[iv], d.qacc[iv] = st.q, st.dq, st.ddq
        mujoco.mj_inverse(m, d)
        K = np.vstack([jac(c.frame1)[:3] - jac(c.frame2)[:3] for c in load_closures().closures])
        G = np.zeros((21, 6))
        G[act] = np.eye(6)
        G[pas] = -np.linalg.solve(K[:, pas], K[:, act])
        theirs = G.T @ (d.qfrc_inverse[iv] - jac("tool").T @ np.r_[FORCE, MOMENT])
        worst = max(worst, np.abs(theirs - ours).max() / np.abs(ours).max())
    assert worst < 1e-9, worst


def test_mj_forward_with_motors_accelerates_as_pinocchio_within_its_softness(dm, names, rng):
    """Force motors driven with our inverse dynamics' tau_a at moving states. MuJoCo's
    accelerations differ from ours only by the softness of its closures: the difference
    is a change of closure forces, M dqacc = K^T df, so it is worth no actuator force,
    G^T M dqacc = 0 (1e-11 of tau_a measured), and the closures accelerate apart by
    K qacc + c = R f (~1e-3 m/s^2 measured; see docs/dynamics.md)."""
    m = build_spec(dm=dm, payload=50.0, actuators="motor").compile()
    d = mujoco.MjData(m)
    iq, iv = mujoco_indices(m, names)
    dyn = closed_loop_dynamics(dm, payload=50.0)
    data = dyn.model.createData()
    a = home_actuators(dm.params) + OFFSET
    tool = m.body("tool").id  # the wrench at its origin, O6 (its centre of mass)
    worst = soft = 0.0
    tried, states = 0, []
    while len(states) < 3 and tried < 50:  # states that no motor saturates
        tried += 1
        st = closed_loop_state(dyn, a, rng.normal(size=6) * 0.08, rng.normal(size=6) * 0.5)
        tau = inverse_dynamics(dyn, st, force=FORCE, moment=MOMENT).tau_a
        if np.all(np.abs(tau) < m.actuator_ctrlrange[:, 1]):
            states.append((st, tau))
    assert len(states) == 3
    for st, tau in states:
        d.qpos[iq], d.qvel[iv], d.ctrl[:] = st.q, st.dq, tau
        d.xfrc_applied[tool] = np.r_[FORCE, MOMENT]
        mujoco.mj_forward(m, d)
        M = pin.crba(dyn.model, data, st.q)
        M = np.triu(M) + np.triu(M, 1).T
        equivalent = st.G.T @ M @ (d.qacc[iv] - st.ddq)
        worst = max(worst, np.abs(equivalent).max() / np.abs(tau).max())
        soft = max(soft, np.abs(st.K @ d.qacc[iv] + st.c).max())
        # Pinocchio's forward dynamics returns the plan to solver precision
        fd = forward_dynamics(dyn, st.q, st.dq, tau, force=FORCE, moment=MOMENT)
        assert np.abs(fd.ddq - st.ddq).max() < 1e-9 * np.abs(st.ddq).max()
    assert worst < 1e-9 and soft < 1e-2, (worst, soft)


def test_mujoco_rk4_follows_the_pinocchio_plan_open_loop(dm, names):
    """Force motors fed open-loop with our inverse dynamics along a smooth trajectory
    (payload 50 kg), MuJoCo's RK4 at 1 ms: after 0.25 s the actuators are where the plan
    says to 1e-6 m (measured 2e-8 m; implicit-fast, first order, 3e-5 m) and the loops
    stay closed to 1e-7 m."""
    m = build_spec(
        dm=dm, payload=50.0, actuators="motor", settings=MujocoSettings(integrator="rk4")
    ).compile()
    d = mujoco.MjData(m)
    iq, iv = mujoco_indices(m, names)
    dyn = closed_loop_dynamics(dm, payload=50.0)
    ws = dyn.create_workspace()
    a0 = home_actuators(dm.params) + OFFSET
    amp = np.array([0.01, -0.0075, 0.005, 0.005, -0.005, 0.15])
    om = np.array([3.0, 4.0, 5.0, 6.0, 7.0, 2.0])

    def plan(t):
        return a0 + amp * np.sin(om * t), amp * om * np.cos(om * t), -amp * om**2 * np.sin(om * t)

    st = closed_loop_state(dyn, *plan(0.0), ws=ws)
    d.qpos[iq], d.qvel[iv] = st.q, st.dq
    dt, worst_gap = m.opt.timestep, 0.0
    for k in range(250):
        mid = closed_loop_state(dyn, *plan((k + 0.5) * dt), ws=ws)
        d.ctrl[:] = inverse_dynamics(dyn, mid, ws=ws).tau_a
        assert np.all(np.abs(d.ctrl) < m.actuator_ctrlrange[:, 1])
        mujoco.mj_step(m, d)
        worst_gap = max(worst_gap, _site_gap(m, d))
    err = np.abs(d.qpos[iq[dm.actuated_idx]] - plan(250 * dt)[0]).max()
    assert err < 1e-6 and worst_gap < 1e-7, (err, worst_gap)


def test_settings_are_validated():
    with pytest.raises(ValueError):
        MujocoSettings(timestep=0)
    with pytest.raises(ValueError):
        MujocoSettings(integrator="leapfrog")
    with pytest.raises(ValueError):
        MujocoSettings(solimp=(1.0, 0.99, 0.001, 0.5, 2))
    assert MujocoSettings(timestep=5e-4).closure_solref == (1e-3, 1.0)
    assert 'timestep="0.0005"' in mjcf_string(settings=MujocoSettings(timestep=5e-4))
    assert math.isfinite(MujocoSettings().servo_frequency)
