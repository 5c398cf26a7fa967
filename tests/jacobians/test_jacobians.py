"""The paper's Jacobians (Eq. 19-30) against Pinocchio, finite differences and the
reference chain formulas of docs/geometry.md; singular configurations; bad input; the CLI."""

import math

import numpy as np
import pinocchio as pin
import pytest
from reference import EZ, Rx, Ry, central_chain, leg_joint_angles, random_feasible_theta

from dpra_pin import kinematics as pk
from dpra_pin.errors import InputError, SingularityError
from dpra_pin.jacobians import (
    central_jacobian,
    central_jacobian_inverse,
    closed_loop_jacobians,
    condition_numbers,
    matrix_A,
    matrix_A_s,
    matrix_B,
    matrix_B_s,
    paper_jacobian,
    simplified_jacobian,
    to_motor_order,
    velocity_jacobian,
)
from dpra_pin.model.closed_loop import closure_residual, constraint_jacobian
from dpra_pin.verification import check_jacobians


def _rel(X, Y):
    return np.linalg.norm(X - Y) / np.linalg.norm(Y)


def _configs(params, rng, n):
    return [(th, leg_joint_angles(params, th)) for th in random_feasible_theta(params, rng, n)]


# ------------------------------------------------------------------------------------
# paper J vs Pinocchio
# ------------------------------------------------------------------------------------


def test_paper_jacobian_equals_pinocchio_inverse_over_500_configurations(dm, params, rng):
    data, cdatas = dm.create_data()
    worst = 0.0
    for th, legs in _configs(params, rng, 500):
        q = dm.configuration(th, legs)
        assert np.abs(closure_residual(dm, data, cdatas, q)).max() < 1e-12
        pj = paper_jacobian(params, th, legs)
        cl = closed_loop_jacobians(dm, q, data, cdatas)
        worst = max(worst, _rel(pj.J, cl.J_inverse))
        np.testing.assert_allclose(cl.J_inverse @ cl.J_closed, np.eye(6), atol=1e-10)
    print(f"worst relative Frobenius error, paper J vs Pinocchio: {worst:.3g}")
    assert worst <= 1e-8


def test_paper_central_jacobian_is_pinocchio_frame_jacobian(dm, params, rng):
    data = dm.model.createData()
    for th, legs in _configs(params, rng, 100):
        q = dm.configuration(th, legs)
        pin.computeJointJacobians(dm.model, data, q)
        pin.updateFramePlacements(dm.model, data)
        J = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        pj = paper_jacobian(params, th, legs)
        np.testing.assert_allclose(pj.J_c, J[:, dm.central_idx], atol=1e-12)
        np.testing.assert_allclose(central_jacobian(params, th), pj.J_c, atol=1e-15)


def test_central_jacobian_matches_finite_differences_of_the_reference_chain(params, rng):
    th = random_feasible_theta(params, rng, 1)[0]
    R0, O0 = central_chain(params, th)["tool"]
    h = 1e-6
    J = np.empty((6, 6))
    for j in range(6):
        d = np.zeros(6)
        d[j] = h
        Rp, Op = central_chain(params, th + d)["tool"]
        Rm, Om = central_chain(params, th - d)["tool"]
        J[:3, j] = (Op - Om) / (2 * h)
        J[3:, j] = pin.log3(Rp @ Rm.T) / (2 * h)
    np.testing.assert_allclose(central_jacobian(params, th), J, atol=1e-8)
    assert R0.shape == (3, 3) and O0.shape == (3,)


# ------------------------------------------------------------------------------------
# J vs finite differences of two independent inverse kinematics
# ------------------------------------------------------------------------------------


def _pinocchio_pose_ik(dm, target, q0, data, cdatas):
    """Test-local Newton on the 15 closures + 6 tool-pose equations (all 21 joints)."""
    q = q0.copy()
    for _ in range(30):
        r, K = constraint_jacobian(dm, data, cdatas, q)
        pin.updateFramePlacements(dm.model, data)
        M = data.oMf[dm.tool_frame]
        e = np.concatenate(
            (r, M.translation - target.translation, pin.log3(M.rotation @ target.rotation.T))
        )
        if np.abs(e).max() < 1e-14:
            return q
        Jt = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        q = q - np.linalg.solve(np.vstack((K, Jt)), e)
    raise AssertionError("pose IK did not converge")


def _fd_inverse(dm, q, ik, h=1e-6):
    data = dm.model.createData()
    pin.framesForwardKinematics(dm.model, data, q)
    M = data.oMf[dm.tool_frame].copy()
    out = np.empty((6, 6))
    for j in range(6):
        a = []
        for s in (1.0, -1.0):
            xi = np.zeros(6)
            xi[j] = s * h
            a.append(ik(pin.SE3(pin.exp3(xi[3:]) @ M.rotation, M.translation + xi[:3])))
        d = a[0] - a[1]
        d[5] = math.remainder(d[5], 2 * math.pi)
        out[:, j] = d / (2 * h)
    return out


@pytest.mark.parametrize("route", ["paper_ik", "pinocchio_ik"])
def test_jacobians_match_finite_differences_of_the_inverse_kinematics(dm, params, rng, route):
    data, cdatas = dm.create_data()
    worst_paper = worst_pin = 0.0
    for th, legs in _configs(params, rng, 15):
        q = dm.configuration(th, legs)
        if route == "paper_ik":

            def ik(pose):
                return pk.inverse_kinematics(params, pose, check_strokes=False).actuators

        else:

            def ik(pose, q=q):
                return _pinocchio_pose_ik(dm, pose, q, data, cdatas)[dm.actuated_idx]

        J_fd = _fd_inverse(dm, q, ik)
        worst_paper = max(worst_paper, _rel(paper_jacobian(params, th, legs).J, J_fd))
        worst_pin = max(worst_pin, _rel(closed_loop_jacobians(dm, q).J_inverse, J_fd))
    print(f"{route}: paper J vs FD {worst_paper:.3g}, Pinocchio vs FD {worst_pin:.3g}")
    assert worst_paper <= 1e-6 and worst_pin <= 1e-6


# ------------------------------------------------------------------------------------
# the pieces of the construction
# ------------------------------------------------------------------------------------


def test_pieces_have_the_paper_shapes_and_recompose_J(params, rng):
    th, legs = _configs(params, rng, 1)[0]
    pj = paper_jacobian(params, th, legs)
    assert pj.J_c.shape == (6, 6) and pj.B.shape == (22, 6) and pj.A.shape == (6, 22)
    assert [m.shape for m in pj.leg_jacobians] == [(3, 3)] * 3 + [(6, 6)] * 2
    assert [b.shape for b in pj.iJ_c] == [(3, 3)] * 3 + [(6, 2)] * 2
    np.testing.assert_allclose(pj.A @ pj.B @ np.linalg.inv(pj.J_c), pj.J, atol=1e-12)
    for Ji, Ji_inv in zip(pj.leg_jacobians, pj.leg_jacobians_inv, strict=True):
        np.testing.assert_allclose(Ji @ Ji_inv, np.eye(len(Ji)), atol=1e-10)
    # block structure of Eq. 27
    assert np.all(pj.B[:9, 3:] == 0) and np.all(pj.B[9:21, :3] == 0) and pj.B[21, 5] == 1
    assert np.all(pj.A[:3, 9:] == 0) and np.all(pj.A[3:5, :9] == 0) and pj.A[5, 21] == 1
    # rows of da/dt for theta1..3 only involve legs 1-3, theta4/5 only legs 4-5
    assert np.all(pj.AB[:3, 3:] == 0) and np.all(pj.AB[3:5, :3] == 0)
    assert np.allclose(pj.AB[5], [0, 0, 0, 0, 0, 1])
    m = to_motor_order(pj.J_c)
    np.testing.assert_array_equal(m[:3], pj.J_c[3:])
    np.testing.assert_array_equal(to_motor_order(m), pj.J_c)


def test_S3_rows_are_the_screws_reciprocal_to_the_passive_leg_joints(params, rng):
    """Independent check of A: iS_3 of legs 1-3 is the unit prismatic axis; of legs 4-5
    the unit force along the prismatic axis through the sphere centre B_i."""
    for th, legs in _configs(params, rng, 20):
        pj = paper_jacobian(params, th, legs)
        f = central_chain(params, th)
        R3, O2 = f["base_2"]
        R5, _ = f["platform_2"]
        for i in range(3):
            u1, u2, _ = legs[i]
            n = Rx(u1) @ Ry(u2) @ EZ
            np.testing.assert_allclose(pj.S3[i], n, atol=1e-12)
        for k in range(2):
            u1, u2, _ = legs[3 + k]
            n = -R5 @ Rx(u1) @ Ry(u2) @ EZ  # from the U-joint towards B_i
            b = O2 + R3 @ params.base2_anchors[k]
            _, O5 = f["platform_2"]
            P = O5 + R5 @ params.platform2_anchors[k]
            np.testing.assert_allclose(pj.S3[3 + k], np.r_[-n, np.cross(n, b - P)], atol=1e-12)


# ------------------------------------------------------------------------------------
# simplified Jacobian
# ------------------------------------------------------------------------------------


def test_simplified_jacobian_error_is_small_but_not_zero(params, rng):
    """|J_s e - J e| / |J e| over the unit twists. It comes from cp = 20 mm: the leg
    direction B_i -> P_i differs from the prismatic axis by ~cp / L ~ 2 %, and legs 4-5
    also miss the moment term; so the error is O(1e-2), far above round-off (1e-6) and
    far below 20 %."""
    errs = []
    for th, legs in _configs(params, rng, 300):
        J = paper_jacobian(params, th, legs).J
        Js = simplified_jacobian(params, th, legs).J
        errs.extend(np.linalg.norm(Js[:5] - J[:5], axis=0) / np.linalg.norm(J[:5], axis=0))
        np.testing.assert_array_equal(Js[5], J[5])  # theta6 row is exact
    med, mx = np.median(errs), np.max(errs)
    print(f"simplified Jacobian: median {med:.3g}, max {mx:.3g}")
    assert 1e-6 < med < mx < 0.2


def test_simplified_jacobian_is_exact_without_offsets(params, rng):
    p0 = params.replace(cp=0.0)
    for th in random_feasible_theta(params, rng, 20):
        legs = leg_joint_angles(p0, th)
        J = paper_jacobian(p0, th, legs).J
        np.testing.assert_allclose(simplified_jacobian(p0, th, legs).J, J, atol=1e-12)


def test_simplified_pieces(params, rng):
    th, legs = _configs(params, rng, 1)[0]
    sj = simplified_jacobian(params, th, legs)
    assert sj.A_s.shape == (6, 16) and sj.B_s.shape == (16, 6)
    np.testing.assert_allclose(np.linalg.norm(sj.directions, axis=1), 1.0)
    np.testing.assert_allclose(sj.A_s @ sj.B_s @ np.linalg.inv(sj.J_c), sj.J, atol=1e-12)


# ------------------------------------------------------------------------------------
# the steps of Table 1 and the closed-form control-loop path
# ------------------------------------------------------------------------------------


def test_step_functions_are_the_pieces_of_paper_and_simplified_jacobians(params, rng):
    for th, legs in _configs(params, rng, 30):
        pj = paper_jacobian(params, th, legs)
        sj = simplified_jacobian(params, th, legs)
        J_c, J_c_inv = central_jacobian_inverse(params, th)
        np.testing.assert_array_equal(J_c, pj.J_c)
        np.testing.assert_array_equal(J_c_inv, pj.J_c_inv)
        np.testing.assert_array_equal(J_c, sj.J_c)
        np.testing.assert_array_equal(matrix_A(params, th, legs), pj.A)
        np.testing.assert_array_equal(matrix_B(params, th), pj.B)
        np.testing.assert_array_equal(matrix_A_s(params, th), sj.A_s)
        np.testing.assert_array_equal(matrix_B_s(params, th), sj.B_s)
        assert matrix_A(params, th, legs).shape == (6, 22) and matrix_B(params, th).shape == (22, 6)
        assert matrix_A_s(params, th).shape == (6, 16) and matrix_B_s(params, th).shape == (16, 6)


def test_closed_form_central_inverse_is_the_inverse(dm, params, rng):
    data = dm.model.createData()
    worst = 0.0
    for th in random_feasible_theta(params, rng, 300):
        J_c, J_c_inv = central_jacobian_inverse(params, th)
        ref = np.linalg.inv(J_c)
        worst = max(worst, np.abs(J_c_inv - ref).max() / np.abs(ref).max())
        np.testing.assert_allclose(J_c_inv @ J_c, np.eye(6), atol=1e-12)
    q = dm.configuration(th, leg_joint_angles(params, th))
    pin.computeJointJacobians(dm.model, data, q)
    pin.updateFramePlacements(dm.model, data)
    Jt = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(J_c, Jt[:, dm.central_idx], atol=1e-12)
    print(f"closed-form J_c^-1 vs numpy.linalg.inv: {worst:.3g}")
    assert worst < 1e-12


def test_velocity_jacobian_equals_paper_and_simplified_jacobians(params, rng):
    worst_full = worst_simp = 0.0
    for th, legs in _configs(params, rng, 300):
        J = paper_jacobian(params, th, legs).J
        J_s = simplified_jacobian(params, th, legs).J
        V = velocity_jacobian(params, th)
        V_s = velocity_jacobian(params, th, kind="simplified")
        assert V.shape == (6, 6) and V.flags.c_contiguous
        worst_full = max(worst_full, _rel(V, J))
        worst_simp = max(worst_simp, _rel(V_s, J_s))
        np.testing.assert_array_equal(V[5], V_s[5])
        np.testing.assert_allclose(V[5], J[5], rtol=1e-13, atol=1e-15)
    print(f"velocity_jacobian vs paper J {worst_full:.3g}, vs simplified J {worst_simp:.3g}")
    assert worst_full < 1e-12 and worst_simp < 1e-12
    # without offsets the two kinds coincide (Eq. 29 is then exact)
    p0 = params.replace(cp=0.0)
    for th in random_feasible_theta(params, rng, 10):
        np.testing.assert_allclose(
            velocity_jacobian(p0, th, "simplified"), velocity_jacobian(p0, th), atol=1e-12
        )
        np.testing.assert_allclose(
            velocity_jacobian(p0, th),
            paper_jacobian(p0, th, leg_joint_angles(p0, th)).J,
            atol=1e-12,
        )


def test_velocity_jacobian_needs_only_the_central_joints(dm, params, rng):
    """It maps the tool twist to da/dt: J_closed (Pinocchio, da/dt -> twist) inverts it."""
    data, cdatas = dm.create_data()
    for th, legs in _configs(params, rng, 10):
        cl = closed_loop_jacobians(dm, dm.configuration(th, legs), data, cdatas)
        np.testing.assert_allclose(
            velocity_jacobian(params, th) @ cl.J_closed, np.eye(6), atol=1e-9
        )
        assert isinstance(velocity_jacobian(params, list(th)), np.ndarray)


def test_velocity_jacobian_errors(params, rng):
    th = _singular_configurations(params)["J_c"]
    for kind in ("full", "simplified"):
        with pytest.raises(SingularityError) as exc:
            velocity_jacobian(params, th, kind)
        assert exc.value.matrix == "J_c"
    with pytest.raises(SingularityError):
        central_jacobian_inverse(params, th)
    good = random_feasible_theta(params, rng, 1)[0]
    with pytest.raises(SingularityError) as exc:
        velocity_jacobian(params, good, threshold=1.0)
    assert exc.value.threshold == 1.0
    with pytest.raises(InputError) as exc:
        velocity_jacobian(params, good, kind="bogus")
    assert exc.value.what == "kind"
    for bad in (np.zeros(5), [0, 0, 0.9, 0, 0, float("nan")], "abcdef"):
        with pytest.raises(InputError) as exc:
            velocity_jacobian(params, bad)
        assert exc.value.what == "theta"
    with pytest.raises(InputError):
        velocity_jacobian({"cp": 0.02}, good)
    with pytest.raises(InputError):
        matrix_A(params, good, np.ones((5, 2)))


# ------------------------------------------------------------------------------------
# singularities
# ------------------------------------------------------------------------------------


def test_condition_numbers_are_moderate_over_the_workspace(dm, params, rng):
    c = [condition_numbers(dm, th, legs) for th, legs in _configs(params, rng, 100)]
    for name in ("J", "J_c", "mechanism_1", "mechanism_2", "K_p"):
        vals = [getattr(x, name) for x in c]
        print(f"cond({name}) in [{min(vals):.3g}, {max(vals):.3g}]")
        assert all(1.0 <= v < 1e4 for v in vals)


def _second_mechanism_singularity(params):
    """theta4 (theta5 = 0) where det of the 2x2 map vanishes: bisection on its sign."""

    def det(t4):
        th = np.array([0.0, 0.0, 0.93, t4, 0.0, 0.0])
        pj = paper_jacobian(params, th, leg_joint_angles(params, th), threshold=np.inf)
        return np.linalg.det(pj.mechanism_2)

    lo, hi = 1.0, 1.55
    assert det(lo) * det(hi) < 0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if det(mid) * det(lo) > 0 else (lo, mid)
    return np.array([0.0, 0.0, 0.93, lo, 0.0, 0.0])


def _singular_configurations(params):
    return {
        # legs 4-5 at their shortest along theta4: the 2x2 map has rank 1 (type II)
        "mechanism_2": _second_mechanism_singularity(params),
        # Platform-1 lowered into the base plane: legs 1-3 lie flat, theta3 is lost
        "mechanism_1": np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        # theta5 = 90 deg: the roll axis aligns with the theta2/theta4 axes (type I)
        "J_c": np.array([0.0, 0.0, 0.93, 0.0, math.pi / 2, 0.0]),
    }


@pytest.mark.parametrize("which", ["mechanism_2", "mechanism_1", "J_c"])
def test_singular_configurations_raise_singularity_errors(dm, params, which):
    th = _singular_configurations(params)[which]
    legs = leg_joint_angles(params, th)
    q = dm.configuration(th, legs)
    data, cdatas = dm.create_data()
    assert np.abs(closure_residual(dm, data, cdatas, q)).max() < 1e-12  # a real one
    with pytest.raises(SingularityError) as exc:
        condition_numbers(dm, th, legs)
    assert exc.value.matrix == which and exc.value.condition_number > 1e8
    with pytest.raises(SingularityError) as exc:
        closed_loop_jacobians(dm, q)
    assert exc.value.matrix == ("J_closed" if which == "J_c" else "K_p")
    if which == "J_c":
        with pytest.raises(SingularityError):
            paper_jacobian(params, th, legs)
        with pytest.raises(SingularityError):
            simplified_jacobian(params, th, legs)
    else:  # J itself is finite at a forward singularity, only rank-deficient
        J = paper_jacobian(params, th, legs).J
        assert np.all(np.isfinite(J)) and np.linalg.cond(J) > 1e12


def test_threshold_is_a_parameter(dm, params, rng):
    th, legs = _configs(params, rng, 1)[0]
    with pytest.raises(SingularityError) as exc:
        condition_numbers(dm, th, legs, threshold=1.5)
    assert exc.value.threshold == 1.5
    with pytest.raises(SingularityError):
        paper_jacobian(params, th, legs, threshold=1.0)


# ------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("theta", "legs", "what"),
    [
        (np.zeros(5), np.ones((5, 3)), "theta"),
        ([0, 0, 0.9, 0, 0, float("nan")], np.ones((5, 3)), "theta"),
        ("abcdef", np.ones((5, 3)), "theta"),
        ([0, 0, 0.9, 0, 0, 0], np.ones((5, 2)), "legs"),
        ([0, 0, 0.9, 0, 0, 0], np.full((5, 3), np.inf), "legs"),
        ([0, 0, 0.9, 0, 0, 0], [[1, 2, 3]] * 4, "legs"),
    ],
)
def test_bad_configuration_input(params, theta, legs, what):
    for f in (paper_jacobian, simplified_jacobian):
        with pytest.raises(InputError) as exc:
            f(params, theta, legs)
        assert exc.value.what == what


def test_bad_params_and_q(dm, params, rng):
    th, legs = _configs(params, rng, 1)[0]
    with pytest.raises(InputError):
        paper_jacobian({"cp": 0.02}, th, legs)
    with pytest.raises(InputError):
        closed_loop_jacobians(dm, np.zeros(20))
    with pytest.raises(InputError):
        closed_loop_jacobians(dm, np.full(21, np.nan))
    q = dm.configuration(th, legs)
    q[dm.actuated_idx[0]] += 0.01  # no longer closed
    with pytest.raises(InputError, match="close"):
        closed_loop_jacobians(dm, q)


def test_check_jacobians_reports_small_errors(dm):
    out = check_jacobians(dm, 10, np.random.default_rng(3))
    assert out["paper_vs_pinocchio"] < 1e-10
    assert out["paper_vs_fd"] < 1e-6
    assert out["Jc_vs_frame_jacobian"] < 1e-12
    assert 0 < out["simplified_median"] <= out["simplified_max"] < 0.2
    assert 1 < out["cond_min"] <= out["cond_max"] < 1e4
    assert out["n_samples"] == 10


# ------------------------------------------------------------------------------------
# CLI
# ------------------------------------------------------------------------------------


def test_condition_1_is_the_product_of_numpys_1_norms(rng):
    """condition_1 from columns and inverse rows equals numpy's 1-norms (a second method),
    for 6x6 and padded smaller matrices, and is inf for non-finite entries."""
    from dpra_pin.jacobians.common import condition_1

    for n in (6, 6, 6, 3, 2):
        M = rng.normal(size=(n, n))
        inv = np.linalg.inv(M)
        expected = np.linalg.norm(M, 1) * np.linalg.norm(inv, 1)
        got = condition_1(M.T.tolist(), inv.tolist())
        assert got == pytest.approx(expected, rel=1e-14)
    M = np.eye(6)
    M[2, 3] = np.inf
    assert condition_1(M.T.tolist(), np.eye(6).tolist()) == math.inf
