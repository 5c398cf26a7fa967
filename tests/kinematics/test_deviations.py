"""The calibration error model (docs/calibration.md): with random deviations of every
anchor and leg offset, each path (the paper's DK and IK, the Jacobians, Pinocchio's model,
the URDF, the statics, the workspace, the home configuration) against an independent
computation: the reference chain of reference.py (which reads the deviations from the
parameter fields itself), Pinocchio's closed-loop solve, yourdfpy's forward kinematics
and finite differences."""

import math

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from reference import (
    EZ,
    Rx,
    Ry,
    anchors,
    central_chain,
    leg_joint_angles,
    leg_length,
    leg_vectors,
    offset,
    random_deviations,
    random_feasible_theta,
    readings,
)

from dpra_pin import kinematics as pk
from dpra_pin import workspace as ws
from dpra_pin.errors import ParameterError
from dpra_pin.jacobians import (
    closed_loop_jacobians,
    paper_jacobian,
    simplified_jacobian,
    velocity_jacobian,
)
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.model.closed_loop import closure_residual, solve_closed_loop
from dpra_pin.model.description import write_urdf
from dpra_pin.model.home import home_actuators, home_central_joints
from dpra_pin.model.robot import load
from dpra_pin.params import DEVIATION_NAMES, MAX_DEVIATION, load_params
from dpra_pin.workspace.sampling import sample_actuators


@pytest.fixture(scope="module")
def perturbed():
    """Deviations five times those of a built robot (5 mm, 10 mm): every term matters."""
    return load_params(overrides=random_deviations(np.random.default_rng(24), 5e-3, 1e-2))


@pytest.fixture(scope="module")
def pdm(perturbed):
    return load(perturbed)


@pytest.fixture(scope="module")
def thetas(perturbed):
    return random_feasible_theta(perturbed, np.random.default_rng(7), 200)


def _a(p, th):
    return np.r_[readings(p, th), th[5]]


# --- the parameters and the URDF -------------------------------------------------------


def test_names_defaults_and_bounds():
    p = load_params()
    assert len(DEVIATION_NAMES) == 35 and len(set(DEVIATION_NAMES)) == 35
    assert all(v == 0.0 for v in p.deviations.values())
    assert list(p.deviations) == list(DEVIATION_NAMES)
    for name in ("leg1_base_dx", "leg5_platform_dz", "leg3_offset"):
        with pytest.raises(ParameterError, match=r"\[-0.05, 0.05\]") as exc:
            load_params(overrides={name: 1.5 * MAX_DEVIATION})
        assert exc.value.name == name
    with pytest.raises(ParameterError, match="leg rods"):
        load_params(overrides={"L45_min": 0.08, "leg4_offset": -0.04})


def test_anchor_properties_are_the_drawing_plus_the_deviations(perturbed):
    B, P1, b, P2 = anchors(perturbed)
    np.testing.assert_allclose(perturbed.base1_anchors, B, atol=1e-16)
    np.testing.assert_allclose(perturbed.platform1_anchors, P1, atol=1e-16)
    np.testing.assert_allclose(perturbed.base2_anchors, b, atol=1e-16)
    np.testing.assert_allclose(perturbed.platform2_anchors, P2, atol=1e-16)
    np.testing.assert_array_equal(
        perturbed.leg_offsets, [offset(perturbed, i) for i in range(1, 6)]
    )


@pytest.fixture(scope="module")
def urdf(perturbed, tmp_path_factory):
    return yourdfpy.URDF.load(str(write_urdf(tmp_path_factory.mktemp("u") / "d.urdf", perturbed)))


def test_urdf_places_the_anchors_and_offsets_where_the_parameters_say(urdf, perturbed):
    B, P1, b, P2 = anchors(perturbed)
    for i in range(3):
        origin = urdf.joint_map[f"platform_1_anchor_{i + 1}_joint"].origin[:3, 3]
        np.testing.assert_allclose(origin, P1[i], atol=1e-15)
        np.testing.assert_allclose(urdf.joint_map[f"leg{i + 1}_u1"].origin[:3, 3], B[i], atol=1e-15)
    for k in range(2):
        origin = urdf.joint_map[f"base_2_anchor_{k + 4}_joint"].origin[:3, 3]
        np.testing.assert_allclose(origin, b[k], atol=1e-15)
        np.testing.assert_allclose(
            urdf.joint_map[f"leg{k + 4}_u1"].origin[:3, 3], P2[k], atol=1e-15
        )
    for i in range(1, 6):
        sign = 1.0 if i <= 3 else -1.0
        origin = urdf.joint_map[f"leg{i}_prismatic"].origin[:3, 3]
        np.testing.assert_allclose(origin, [0.0, 0.0, sign * offset(perturbed, i)], atol=1e-15)


def test_urdf_loops_close_at_the_reference_configuration(urdf, perturbed, thetas):
    """yourdfpy's forward kinematics with the joint values of reference.py (the readings
    for the prismatic joints) puts every leg tip on its anchor."""
    for th in thetas[:20]:
        legs = leg_joint_angles(perturbed, th)
        cfg = {f"theta{k + 1}": th[k] for k in range(6)}
        for i in range(5):
            for j, name in enumerate(("u1", "u2", "prismatic")):
                cfg[f"leg{i + 1}_{name}"] = legs[i, j]
        urdf.update_cfg(cfg)
        for i in range(1, 6):
            anchor = f"platform_1_anchor_{i}" if i <= 3 else f"base_2_anchor_{i}"
            tip = urdf.get_transform(f"leg{i}_tip")[:3, 3]
            np.testing.assert_allclose(tip, urdf.get_transform(anchor)[:3, 3], atol=1e-13)
        tool = urdf.get_transform("tool")
        R6, O6 = central_chain(perturbed, th)["tool"]
        np.testing.assert_allclose(tool[:3, 3], O6, atol=1e-13)
        np.testing.assert_allclose(tool[:3, :3], R6, atol=1e-13)


# --- the paper's kinematics ---------------------------------------------------------


def test_legs_match_the_reference(perturbed, thetas):
    for th in thetas[:100]:
        np.testing.assert_allclose(
            pk.leg_lengths(perturbed, th), readings(perturbed, th), atol=1e-14
        )
        np.testing.assert_allclose(
            pk.leg_joints(perturbed, th), leg_joint_angles(perturbed, th), atol=1e-13
        )
        for i, d in enumerate(leg_vectors(perturbed, th)):  # the leg chain rebuilt
            u1, u2, L = leg_joint_angles(perturbed, th)[i]
            true = L + offset(perturbed, i + 1)
            if i < 3:
                rebuilt = Rx(u1) @ (perturbed.cp * EZ + Ry(u2) @ (true * EZ))
            else:
                rebuilt = Rx(u1) @ (-perturbed.cp * EZ + Ry(u2) @ (-true * EZ))
            np.testing.assert_allclose(rebuilt, d, atol=1e-14)
    np.testing.assert_allclose(
        pk.leg_joints_batch(perturbed, thetas),
        np.array([leg_joint_angles(perturbed, th) for th in thetas]),
        atol=1e-13,
    )


def _fd(fun, x, h=1e-6):
    cols = []
    for j in range(len(x)):
        e = np.zeros(len(x))
        e[j] = h
        cols.append((fun(x + e) - fun(x - e)) / (2 * h))
    return np.array(cols).T


def test_gc_equations_residual_and_jacobians(perturbed, thetas):
    for th in thetas[:60]:
        L = readings(perturbed, th)
        F1 = pk.gc_first(perturbed, th[:3], L[:3])[0]
        F2 = pk.gc_second(perturbed, th[3:5], L[3:])[0]
        assert max(np.abs(F1).max(), np.abs(F2).max()) < 1e-14
        moved = th + np.array([0.01, -0.02, 0.03, 0.02, -0.01, 0.0])
        true = readings(perturbed, moved) + perturbed.leg_offsets
        F1b, J1b = pk.gc_first(perturbed, moved[:3], L[:3])
        F2b, J2b = pk.gc_second(perturbed, moved[3:5], L[3:])
        np.testing.assert_allclose(
            F1b, true[:3] ** 2 - (L[:3] + perturbed.leg_offsets[:3]) ** 2, atol=1e-14
        )
        np.testing.assert_allclose(
            F2b, true[3:] ** 2 - (L[3:] + perturbed.leg_offsets[3:]) ** 2, atol=1e-14
        )
        np.testing.assert_allclose(
            J1b, _fd(lambda x, L=L: pk.gc_first(perturbed, x, L[:3])[0], moved[:3]), atol=1e-8
        )
        np.testing.assert_allclose(
            J2b, _fd(lambda x, L=L: pk.gc_second(perturbed, x, L[3:])[0], moved[3:5]), atol=1e-8
        )


def test_dk_recovers_the_reference_joints_from_the_simplified_initial_value(perturbed, thetas):
    A = np.array([_a(perturbed, th) for th in thetas])
    for method in ("paper", "newton"):
        batch = pk.direct_kinematics_batch(perturbed, A, method=method)
        assert batch.converged.all() and not batch.fallback.any()
        np.testing.assert_allclose(batch.central_joints, thetas, atol=1e-10)
        for i, th in enumerate(thetas[:100]):
            res = pk.direct_kinematics(perturbed, A[i], method=method)
            assert "line-search" not in res.method and max(res.iterations) <= 30
            np.testing.assert_allclose(res.central_joints, th, atol=1e-10)
            np.testing.assert_allclose(batch.central_joints[i], res.central_joints, atol=1e-12)
            R6, O6 = central_chain(perturbed, th)["tool"]
            np.testing.assert_allclose(res.pose.translation, O6, atol=1e-10)
            np.testing.assert_allclose(res.pose.rotation, R6, atol=1e-10)


def test_dk_agrees_with_pinocchio_to_1e12(perturbed, pdm):
    data, cdatas = pdm.create_data()
    worst = 0.0
    for a in sample_actuators(perturbed, 40, np.random.default_rng(12)):
        sol = solve_closed_loop(pdm, a, data=data, cdatas=cdatas)
        pin.framesForwardKinematics(pdm.model, data, sol.q)
        tool = data.oMf[pdm.tool_frame]
        for method in ("paper", "newton"):
            res = pk.direct_kinematics(perturbed, a, method=method)
            worst = max(worst, np.abs(res.pose.translation - tool.translation).max())
            np.testing.assert_allclose(res.pose.rotation, tool.rotation, atol=1e-12)
            np.testing.assert_allclose(res.central_joints, sol.q[pdm.central_idx], atol=1e-12)
            q = pdm.configuration(res.central_joints, res.leg_joints)
            assert np.abs(closure_residual(pdm, data, cdatas, q)).max() < 1e-12
    print(f"largest tool-position difference, paper DK vs Pinocchio: {worst:.2g} m")
    assert worst <= 1e-12


def test_ik_and_dk_round_trips(perturbed, thetas):
    for th in thetas[:100]:
        R6, O6 = central_chain(perturbed, th)["tool"]
        ik = pk.inverse_kinematics(perturbed, (O6, R6))
        np.testing.assert_allclose(ik.central_joints, th, atol=1e-9)
        np.testing.assert_allclose(ik.actuators, _a(perturbed, th), atol=1e-9)
        dk = pk.direct_kinematics(perturbed, ik.actuators)
        np.testing.assert_allclose(dk.pose.translation, O6, atol=1e-9)
        back = pk.inverse_kinematics(perturbed, dk.pose)
        np.testing.assert_allclose(back.actuators, ik.actuators, atol=1e-9)
    P = np.array([central_chain(perturbed, th)["tool"][1] for th in thetas])
    R = np.array([central_chain(perturbed, th)["tool"][0] for th in thetas])
    batch = pk.inverse_kinematics_batch(perturbed, P, R)
    np.testing.assert_allclose(batch.central_joints, thetas, atol=1e-9)


def test_the_drawing_is_a_different_robot(perturbed, thetas):
    """The deviations do move the tool (so the tests above could fail)."""
    drawing = load_params()
    a = _a(perturbed, thetas[0])
    moved = pk.direct_kinematics(perturbed, a).pose.translation
    nominal = pk.direct_kinematics(drawing, a).pose.translation
    assert np.linalg.norm(moved - nominal) > 5e-3


# --- the Jacobians, statics, home and workspace ------------------------------------------


def test_jacobians_against_pinocchio_and_finite_differences(perturbed, pdm, thetas):
    data, cdatas = pdm.create_data()
    for th in thetas[:20]:
        legs = leg_joint_angles(perturbed, th)
        q = pdm.configuration(th, legs)
        pj = paper_jacobian(perturbed, th, legs)
        cl = closed_loop_jacobians(pdm, q, data, cdatas)
        np.testing.assert_allclose(pj.J, cl.J_inverse, rtol=1e-8, atol=1e-8)
        np.testing.assert_allclose(velocity_jacobian(perturbed, th), pj.J, atol=1e-10)
        np.testing.assert_allclose(
            velocity_jacobian(perturbed, th, "simplified"),
            simplified_jacobian(perturbed, th).J,
            atol=1e-10,
        )
        # finite differences of the reference readings along the tool twist
        R6, O6 = central_chain(perturbed, th)["tool"]
        h, fd = 1e-6, np.empty((6, 6))
        for j in range(6):
            xi = np.zeros(6)
            xi[j] = h
            a = []
            for s in (1.0, -1.0):
                pose = pin.SE3(pin.exp3(s * xi[3:]) @ R6, O6 + s * xi[:3])
                a.append(pk.inverse_kinematics(perturbed, pose, check_strokes=False).central_joints)
            fd[:, j] = (_a(perturbed, a[0]) - _a(perturbed, a[1])) / (2 * h)
        np.testing.assert_allclose(pj.J, fd, rtol=1e-6, atol=1e-6)


def test_statics_is_minus_the_inverse_transpose_of_the_paper_jacobian(perturbed, pdm, thetas):
    rng = np.random.default_rng(3)
    for th in thetas[:20]:
        legs = leg_joint_angles(perturbed, th)
        w = np.r_[rng.normal(size=3) * 300, rng.normal(size=3) * 60]
        res = static_forces(
            pdm, pdm.configuration(th, legs), force=w[:3], moment=w[3:], gravity=False
        )
        ref = -np.linalg.solve(paper_jacobian(perturbed, th, legs).J.T, w)
        np.testing.assert_allclose(res.tau_a, ref, rtol=1e-9, atol=1e-9)


def test_home_reads_the_mid_stroke_on_leg_1(perturbed):
    th = home_central_joints(perturbed)
    assert readings(perturbed, th)[0] == pytest.approx(
        0.5 * (perturbed.L13_min + perturbed.L13_max), abs=1e-12
    )
    np.testing.assert_allclose(home_actuators(perturbed)[:5], readings(perturbed, th), atol=1e-12)


@pytest.mark.slow
def test_positional_workspace_matches_the_reference(perturbed):
    rng = np.random.default_rng(5)
    box = ws.positional_box(perturbed)
    # points in a larger box: nothing inside the workspace lies outside positional_box
    lo, hi = np.array(box.lo) - 0.1, np.array(box.hi) + 0.1
    P = rng.uniform(lo, hi, size=(4000, 3))
    mask = ws.positional_mask(perturbed, P)
    theta, valid = ws.central_from_platform1_batch(perturbed, P)
    assert mask.sum() > 100
    for i in range(P.shape[0]):
        inside = False
        if valid[i]:
            th = [*theta[i], 0.0, 0.0, 0.0]
            L = readings(perturbed, th)[:3]
            positive = all(
                math.hypot(d[1], d[2]) > perturbed.cp for d in leg_vectors(perturbed, th)[:3]
            )
            inside = positive and bool(np.all((L >= perturbed.L13_min) & (L <= perturbed.L13_max)))
        assert mask[i] == inside
        if inside:
            assert np.all(P[i] >= box.lo) and np.all(P[i] <= box.hi)


def test_orientational_lengths_are_the_readings(perturbed):
    res = ws.orientational_workspace(perturbed, (0.05, -0.03, 0.9), step=0.05)
    th = [0.05, -0.03, 0.9, res.a[3], res.b[2], 0.0]
    np.testing.assert_allclose(res.lengths[:, 2, 3], readings(perturbed, th)[3:], atol=1e-14)
    assert leg_length(perturbed, leg_vectors(perturbed, th)[3]) != readings(perturbed, th)[3]
