"""Tests of dpra_pin.kinematics against independent computations.

The reference chain (tests/reference.py) is written out from docs/geometry.md with explicit
elementary rotation matrices; it shares no code with the module under test.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest
from reference import EZ, Rx, Ry, Rz, anchors, central_chain, leg_length, leg_vectors

from dpra_pin import kinematics as pk
from dpra_pin.errors import (
    ConvergenceError,
    InputError,
    NoAssemblyError,
    OutOfStrokeError,
    UnreachablePoseError,
)
from dpra_pin.params import load_params

# --- independent reference (docs/geometry.md, tests/reference.py) -------------------------

rot_x, rot_y, rot_z = Rx, Ry, Rz


def ref_chain(p, th):
    f = central_chain(p, th)
    return {
        "O2": f["base_2"][1],
        "O3": f["platform_1"][1],
        "O4": f["post_top"][1],
        "O5": f["platform_2"][1],
        "O6": f["tool"][1],
        "R3": f["platform_1"][0],
        "R5": f["platform_2"][0],
        "R6": f["tool"][0],
    }


ref_anchors = anchors
ref_leg_vectors = leg_vectors


def ref_lengths(p, th):
    return np.array([leg_length(p, d) for d in leg_vectors(p, th)])


def random_theta(p, rng, n, spread=1.0):
    """n central-joint vectors whose reference leg lengths lie inside the strokes."""
    out = []
    while len(out) < n:
        th = np.array(
            [
                rng.uniform(-0.5, 0.5) * spread,
                rng.uniform(-0.5, 0.5) * spread,
                rng.uniform(0.7, 1.15),
                rng.uniform(-0.7, 0.7) * spread,
                rng.uniform(-0.7, 0.7) * spread,
                rng.uniform(-3.1, 3.1),
            ]
        )
        L = ref_lengths(p, th)
        ok13 = np.all(L[:3] > p.L13_min) and np.all(L[:3] < p.L13_max)
        if ok13 and np.all(L[3:] > p.L45_min) and np.all(L[3:] < p.L45_max):
            out.append(th)
    return np.array(out)


@pytest.fixture(scope="module")
def params():
    return load_params()


@pytest.fixture(scope="module")
def samples(params):
    return random_theta(params, np.random.default_rng(1998), 1200)


# --- central axis --------------------------------------------------------------------


def test_kin_center_matches_reference_chain(params):
    rng = np.random.default_rng(1)
    for _ in range(50):
        th = rng.uniform([-1, -1, 0.5, -1, -1, -3], [1, 1, 1.3, 1, 1, 3])
        f = pk.kin_center(params, th)
        ref = ref_chain(params, th)
        for name in ("O2", "O3", "O4", "O5", "O6", "R3", "R5", "R6"):
            np.testing.assert_allclose(getattr(f, name), ref[name], atol=1e-14, err_msg=name)
        np.testing.assert_array_equal(f.O0, np.zeros(3))
        np.testing.assert_allclose(f.tool.homogeneous[:3, :3], ref["R6"], atol=1e-14)
        np.testing.assert_allclose(f.tool.translation, ref["O6"], atol=1e-14)
        # Eq. 7 written out
        t1, t2, t3 = th[:3]
        eq7 = [t3 * math.sin(t2), -math.sin(t1) * (params.cp + t3 * math.cos(t2))]
        eq7.append(math.cos(t1) * (params.cp + t3 * math.cos(t2)))
        np.testing.assert_allclose(f.O3, eq7, atol=1e-14)


def test_home_configuration(params):
    # bisection on the reference leg length: theta3 with L1 = 0.941
    lo, hi = 0.5, 1.3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ref_lengths(params, [0, 0, mid, 0, 0, 0])[0] < 0.941 else (lo, mid)
    t3 = 0.5 * (lo + hi)
    assert t3 == pytest.approx(0.925763, abs=5e-7)
    th = [0.0, 0.0, t3, 0.0, 0.0, 0.0]
    L = pk.leg_lengths(params, th)
    np.testing.assert_allclose(L[:2], 0.941, atol=1e-12)
    assert L[2] == pytest.approx(0.941242, abs=5e-7)
    np.testing.assert_allclose(L[3:], 0.714898, atol=5e-7)
    O6 = pk.kin_center(params, th).O6
    # docs/geometry.md gives O6_z = 1775.763 mm for h2 = 0; Base-2 lifts the tool by h2
    np.testing.assert_allclose(O6, [0.0, 0.0, 1.775763 + params.h2], atol=5e-7)
    # the DK of the home actuators returns home
    res = pk.direct_kinematics(params, [0.941, 0.941, L[2], L[3], L[4], 0.0])
    np.testing.assert_allclose(res.central_joints, th, atol=1e-12)


@pytest.mark.slow
def test_leg_lengths_and_joints_match_reference(params, samples):
    for th in samples[:200]:
        np.testing.assert_allclose(pk.leg_lengths(params, th), ref_lengths(params, th), atol=1e-14)
        a = pk.actuators_from_central(params, th)
        np.testing.assert_allclose(a[:5], ref_lengths(params, th), atol=1e-14)
        assert a[5] == th[5]
        q = pk.leg_joints(params, th)
        assert q.shape == (5, 3)
        # rebuild each leg chain from its joints (docs/geometry.md) and compare with d
        for i, d in enumerate(ref_leg_vectors(params, th)):
            u1, u2, L = q[i]
            if i < 3:
                rebuilt = rot_x(u1) @ (params.cp * EZ + rot_y(u2) @ (L * EZ))
            else:
                rebuilt = rot_x(u1) @ (-params.cp * EZ + rot_y(u2) @ (-L * EZ))
            np.testing.assert_allclose(rebuilt, d, atol=1e-14)
    np.testing.assert_allclose(
        pk.leg_lengths_batch(params, samples),
        np.array([ref_lengths(params, th) for th in samples]),
        atol=1e-14,
    )


# --- GC equations ----------------------------------------------------------------------


def _central_fd(fun, x, h):
    cols = []
    for j in range(len(x)):
        e = np.zeros(len(x))
        e[j] = h
        cols.append((fun(x + e) - fun(x - e)) / (2 * h))
    return np.array(cols).T


def test_gc_residual_zero_at_true_joints(params, samples):
    for th in samples[:200]:
        L = ref_lengths(params, th)
        F1, _ = pk.gc_first(params, th[:3], L[:3])
        F2, _ = pk.gc_second(params, th[3:5], L[3:])
        assert np.max(np.abs(F1)) < 1e-14
        assert np.max(np.abs(F2)) < 1e-14
        # and the residual is the difference of squared lengths elsewhere
        moved = th[:3] + np.array([0.01, -0.02, 0.03])
        F1b, _ = pk.gc_first(params, moved, L[:3])
        Lb = ref_lengths(params, np.r_[moved, th[3:]])
        np.testing.assert_allclose(F1b, Lb[:3] ** 2 - L[:3] ** 2, atol=1e-14)


def test_gc_second_independent_of_first_mechanism(params):
    rng = np.random.default_rng(5)
    th = np.array([0.0, 0.0, 0.9, 0.2, -0.3, 0.0])
    L = ref_lengths(params, th)
    for _ in range(10):
        other = th.copy()
        other[:3] = [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(0.6, 1.2)]
        np.testing.assert_allclose(ref_lengths(params, other)[3:], L[3:], atol=1e-14)
    p2 = params.replace(h2=0.05)
    np.testing.assert_allclose(ref_lengths(p2, th)[3:], pk.leg_lengths(p2, th)[3:], atol=1e-14)
    F, _ = pk.gc_second(p2, th[3:5], L[3:])
    assert np.max(np.abs(F)) < 1e-14


def test_gc_jacobians_vs_finite_differences(params, samples):
    for th in samples[:100]:
        L = ref_lengths(params, th) * 1.01  # away from the solution too
        x1 = th[:3]
        _, J1 = pk.gc_first(params, x1, L[:3])
        fd1 = _central_fd(lambda x, L=L: pk.gc_first(params, x, L[:3])[0], x1, 1e-6)
        np.testing.assert_allclose(J1, fd1, atol=1e-8)
        x2 = th[3:5]
        _, J2 = pk.gc_second(params, x2, L[3:])
        fd2 = _central_fd(lambda x, L=L: pk.gc_second(params, x, L[3:])[0], x2, 1e-6)
        np.testing.assert_allclose(J2, fd2, atol=1e-8)


# --- initial values ---------------------------------------------------------------------


def test_initial_values_exact_for_simplified_dpra(params):
    simple = params.replace(cp=0.0, rP1=0.0, rB2=0.0)
    th_all = random_theta(simple, np.random.default_rng(7), 300)
    for th in th_all:
        L = ref_lengths(simple, th)
        np.testing.assert_allclose(pk.initial_first(simple, L[:3]), th[:3], atol=1e-11)
        np.testing.assert_allclose(pk.initial_second(simple, L[3:]), th[3:5], atol=1e-11)
        # the paper's Eq. 17' with signs + (leg 4), - (leg 5), written out
        t4, t5 = th[3:5]
        z2, l2, r = simple.zeta2, simple.l2, simple.rP2
        for sign, Li in ((1, L[3]), (-1, L[4])):
            m = -math.sin(t4) * math.cos(z2) + sign * math.cos(t4) * math.sin(t5) * math.sin(z2)
            assert Li**2 == pytest.approx(l2**2 + r**2 + 2 * l2 * r * m, abs=1e-14)
        F, _ = pk.gc_second(simple, th[3:5], L[3:])
        assert np.max(np.abs(F)) < 1e-14
        # DK of the simplified robot converges at once
        res = pk.direct_kinematics(simple, np.r_[L, th[5]])
        assert res.iterations[0] <= 2 and res.iterations[1] <= 2


def test_initial_values_close_for_real_dpra(params, samples):
    e1, e2 = [], []
    for th in samples[:300]:
        L = ref_lengths(params, th)
        e1.append(np.abs(pk.initial_first(params, L[:3]) - th[:3]).max())
        e2.append(np.abs(pk.initial_second(params, L[3:]) - th[3:5]).max())
    assert max(e1) < 0.1
    assert max(e2) < 0.3
    assert min(max(e1), max(e2)) > 1e-6  # not exact: the offsets matter


# --- direct kinematics --------------------------------------------------------------------


@pytest.mark.slow
def test_dk_recovers_random_central_joints(params, samples):
    assert len(samples) >= 1000
    for th in samples:
        a = np.r_[ref_lengths(params, th), th[5]]
        res = pk.direct_kinematics(params, a)
        np.testing.assert_allclose(res.central_joints, th, atol=1e-10)
        ref = ref_chain(params, th)
        np.testing.assert_allclose(res.pose.translation, ref["O6"], atol=1e-10)
        np.testing.assert_allclose(res.pose.rotation, ref["R6"], atol=1e-10)
        np.testing.assert_array_equal(res.actuators, a)
        assert res.residual <= pk.DEFAULT_FTOL
        F1, _ = pk.gc_first(params, res.central_joints[:3], a[:3])
        F2, _ = pk.gc_second(params, res.central_joints[3:5], a[3:5])
        assert max(np.abs(F1).max(), np.abs(F2).max()) <= 1e-12


def test_dk_interior_uses_constant_jacobian(params):
    interior = random_theta(params, np.random.default_rng(3), 300, spread=0.5)
    for th in interior:
        res = pk.direct_kinematics(params, np.r_[ref_lengths(params, th), th[5]])
        assert res.method == "constant-jacobian"
        assert res.methods == ("constant-jacobian", "constant-jacobian")
        assert 1 <= res.iterations[0] <= 20 and 1 <= res.iterations[1] <= 20


def test_dk_leg_joints_complete_configuration(params, samples):
    th = samples[0]
    res = pk.direct_kinematics(params, np.r_[ref_lengths(params, th), th[5]])
    q = res.leg_joints
    assert q.shape == (5, 3)
    np.testing.assert_allclose(q[:, 2], res.actuators[:5], atol=1e-12)
    np.testing.assert_allclose(q, pk.leg_joints(params, th), atol=1e-10)


def test_dk_fallback_and_failure(params):
    th = np.array([0.3, -0.2, 1.0, 0.4, 0.3, 0.0])
    a = np.r_[ref_lengths(params, th), th[5]]
    # a single constant-Jacobian iteration cannot meet the tolerance: fallback
    res = pk.direct_kinematics(params, a, max_iter=1)
    assert res.method == "newton-line-search"
    np.testing.assert_allclose(res.central_joints, th, atol=1e-10)
    # leg lengths in stroke that no configuration realises
    with pytest.raises(ConvergenceError):
        pk.direct_kinematics(params, [0.754, 0.754, 1.128, 0.7, 0.7, 0.0])


def test_dk_warm_start_tracks_a_trajectory(params, samples):
    """initial = the previous cycle's joints: same solution, fewer iterations."""
    rng = np.random.default_rng(8)
    cold_it = warm_it = 0
    for th in samples[:200]:
        step = rng.normal(size=6) * 2e-4  # one 1 ms cycle at ~0.2 m/s
        nxt = th + step
        a = np.r_[ref_lengths(params, nxt), nxt[5]]
        if not (np.all(a >= params.stroke_low) and np.all(a <= params.stroke_high)):
            continue
        cold = pk.direct_kinematics(params, a)
        for initial in (th, th[:5], list(th)):
            warm = pk.direct_kinematics(params, a, initial=initial)
            assert warm.methods == ("constant-jacobian (warm)",) * 2
            assert warm.method == "constant-jacobian (warm)"
            np.testing.assert_allclose(warm.central_joints, cold.central_joints, atol=1e-12)
            np.testing.assert_allclose(warm.central_joints, nxt, atol=1e-10)
            np.testing.assert_allclose(warm.pose.translation, cold.pose.translation, atol=1e-12)
            np.testing.assert_allclose(warm.pose.rotation, cold.pose.rotation, atol=1e-12)
            assert warm.residual <= pk.DEFAULT_FTOL
        cold_it += sum(cold.iterations)
        warm_it += sum(warm.iterations)
        assert max(warm.iterations) <= 6
    print(f"iterations per solve: cold {cold_it / 200:.2f}, warm {warm_it / 200:.2f}")
    assert warm_it < 0.7 * cold_it


def test_dk_warm_start_falls_back_to_the_cold_start(params, samples):
    th = samples[1]
    a = np.r_[ref_lengths(params, th), th[5]]
    cold = pk.direct_kinematics(params, a)
    # a useless initial value: the warm iteration diverges or leaves the joint ranges
    for bad in ([1.5, -1.5, 5.0, 1.5, -1.5], [0.0, 0.0, -1.0, 3.0, 3.0, 0.0]):
        res = pk.direct_kinematics(params, a, initial=bad)
        assert "constant-jacobian (warm)" not in res.methods
        np.testing.assert_allclose(res.central_joints, cold.central_joints, atol=1e-12)
    # one mechanism warm, the other cold: the result names the worse path
    mixed = np.r_[th[:3], 3.0, 3.0]
    res = pk.direct_kinematics(params, a, initial=mixed)
    assert res.methods == ("constant-jacobian (warm)", "constant-jacobian")
    # the cold mechanism is the cold solve's, to the last bit (nothing of the failed warm
    # iteration is left over in the stop record the two share)
    assert res.iterations[1] == cold.iterations[1]
    assert res.central_joints[3:5].tolist() == cold.central_joints[3:5].tolist()
    first_cold = pk.direct_kinematics(params, a, initial=np.r_[1.5, -1.5, 5.0, th[3:5]])
    assert first_cold.methods == ("constant-jacobian", "constant-jacobian (warm)")
    assert first_cold.iterations[0] == cold.iterations[0]
    assert first_cold.central_joints[:3].tolist() == cold.central_joints[:3].tolist()
    assert res.method == "constant-jacobian"
    np.testing.assert_allclose(res.central_joints, th, atol=1e-10)
    assert pk.direct_kinematics(params, a, initial=th).iterations == (1, 1)  # exact already
    res = pk.direct_kinematics(params, a, initial=th + 1e-3, max_iter=1)
    assert res.method == "newton-line-search"
    np.testing.assert_allclose(res.central_joints, th, atol=1e-10)
    for bad in ([0.0] * 4, [0.0] * 7, [[0.0] * 6], "abcdef", [0, 0, 0.9, float("nan"), 0]):
        with pytest.raises(InputError) as exc:
            pk.direct_kinematics(params, a, initial=bad)
        assert exc.value.what == "initial"


def test_dk_result_is_lazy_and_read_only(params, samples):
    th = samples[2]
    a = np.r_[ref_lengths(params, th), th[5]]
    res = pk.direct_kinematics(params, a)
    assert res.central_joints is res.central_joints  # cached
    assert res.pose is res.pose and isinstance(res.pose, pin.SE3)
    assert res.actuators is res.actuators and res.leg_joints is res.leg_joints
    assert res.params is params and isinstance(res.residual, float)
    assert isinstance(res.iterations, tuple) and len(res.methods) == 2
    for name in ("pose", "central_joints", "actuators", "iterations", "residual", "methods"):
        with pytest.raises(AttributeError):
            setattr(res, name, None)
    text = repr(res)
    assert text.startswith("DirectKinematicsResult(pose=") and "methods=" in text
    # the public constructor still takes the former dataclass fields
    other = pk.DirectKinematicsResult(
        res.pose, res.central_joints, res.actuators, (1, 1), 0.0, ("constant-jacobian",) * 2, params
    )
    assert other.pose is res.pose and other.method == "constant-jacobian"
    np.testing.assert_array_equal(other.leg_joints, res.leg_joints)


# --- inverse kinematics ------------------------------------------------------------------


def test_ik_then_dk_round_trip(params, samples):
    for th in samples[:500]:
        ref = ref_chain(params, th)
        ik = pk.inverse_kinematics(params, (ref["O6"], ref["R6"]))
        np.testing.assert_allclose(ik.central_joints, th, atol=1e-9)
        np.testing.assert_allclose(ik.actuators[:5], ref_lengths(params, th), atol=1e-9)
        dk = pk.direct_kinematics(params, ik.actuators)
        np.testing.assert_allclose(dk.pose.translation, ref["O6"], atol=1e-9)
        np.testing.assert_allclose(dk.pose.rotation, ref["R6"], atol=1e-9)


def test_dk_then_ik_round_trip(params):
    rng = np.random.default_rng(11)
    n = 0
    while n < 300:
        a = rng.uniform(params.stroke_low, params.stroke_high)
        try:
            dk = pk.direct_kinematics(params, a)
        except ConvergenceError:
            continue
        n += 1
        ik = pk.inverse_kinematics(params, dk.pose)
        np.testing.assert_allclose(ik.actuators, a, atol=1e-9)
        np.testing.assert_allclose(ik.central_joints, dk.central_joints, atol=1e-9)


def test_pose_from_xyzrpy(params):
    pose = pk.pose_from_xyzrpy(0.1, -0.2, 1.7, 0.1, 0.2, 0.3)
    R = rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1)
    np.testing.assert_allclose(pose.rotation, R, atol=1e-15)
    np.testing.assert_allclose(pose.translation, [0.1, -0.2, 1.7])
    ik = pk.inverse_kinematics(params, pose, check_strokes=False)
    f = ref_chain(params, ik.central_joints)
    np.testing.assert_allclose(f["O6"], [0.1, -0.2, 1.7], atol=1e-12)
    np.testing.assert_allclose(f["R6"], R, atol=1e-12)


# --- batch == scalar -----------------------------------------------------------------------


def test_batch_dk_equals_scalar(params, samples):
    th = samples[:300]
    A = np.column_stack([np.array([ref_lengths(params, t) for t in th]), th[:, 5]])
    batch = pk.direct_kinematics_batch(params, A, method="paper")
    assert batch.positions.shape == (300, 3) and batch.rotations.shape == (300, 3, 3)
    assert batch.converged.all()
    same_iters = 0
    for i in range(len(A)):
        s = pk.direct_kinematics(params, A[i])
        np.testing.assert_allclose(batch.central_joints[i], s.central_joints, atol=1e-12)
        np.testing.assert_allclose(batch.positions[i], s.pose.translation, atol=1e-12)
        np.testing.assert_allclose(batch.rotations[i], s.pose.rotation, atol=1e-12)
        assert batch.fallback[i] == (s.method != "constant-jacobian")
        assert batch.residual[i] <= pk.DEFAULT_FTOL
        same_iters += tuple(batch.iterations[i]) == s.iterations
    assert same_iters >= 0.95 * len(A)  # last-bit differences of np.sin may shift one
    np.testing.assert_allclose(batch.central_joints, th, atol=1e-10)


@pytest.mark.slow  # 800 scalar solves, many through the line search
def test_batch_dk_with_fallback_and_failure_equals_scalar(params, samples):
    """Several blocks, samples sent to the fallback (few iterations allowed) and one with
    no assembly: each method's batch equals its scalar solve."""
    th = samples[:400]
    A = np.column_stack([np.array([ref_lengths(params, t) for t in th]), th[:, 5]])
    A[7] = [0.754, 0.754, 1.128, 0.7, 0.7, 0.0]  # no assembly
    for method, max_iter in (("paper", 9), ("newton", 3)):
        batch = pk.direct_kinematics_batch(params, A, max_iter=max_iter, method=method)
        assert batch.method == method
        assert not batch.converged[7] and np.isnan(batch.central_joints[7, :5]).all()
        assert batch.fallback.sum() > 1  # the slow samples went to the fallback
        for i in range(len(A)):
            if i == 7:
                continue
            s = pk.direct_kinematics(params, A[i], max_iter=max_iter, method=method)
            np.testing.assert_allclose(batch.central_joints[i], s.central_joints, atol=1e-12)
            np.testing.assert_allclose(batch.positions[i], s.pose.translation, atol=1e-12)
            assert batch.fallback[i] == (s.method == "newton-line-search")
    with pytest.raises(InputError):
        pk.direct_kinematics_batch(params, A, method="chord")


@pytest.mark.slow  # the scalar line searches of the grid points that do not assemble
def test_batch_fallback_on_the_stroke_grid_equals_scalar(params):
    """The corners of the strokes: many samples with no assembly, whose line searches the
    batch runs together; its verdicts, solutions and iteration counts are the scalar
    solver's, sample by sample."""
    import itertools

    axes = [np.linspace(params.stroke_low[j], params.stroke_high[j], 3) for j in range(5)]
    A = np.array([[*c, 0.0] for c in itertools.product(*axes)])
    batch = pk.direct_kinematics_batch(params, A, method="paper")
    assert batch.fallback.sum() > 10 and (~batch.converged).sum() > 10
    same_iters = 0
    for i in np.flatnonzero(batch.fallback):
        try:
            s = pk.direct_kinematics(params, A[i])
        except NoAssemblyError:
            assert not batch.converged[i] and np.isnan(batch.central_joints[i, :5]).all()
            continue
        assert batch.converged[i]
        np.testing.assert_allclose(batch.central_joints[i], s.central_joints, atol=1e-12)
        same_iters += tuple(batch.iterations[i]) == s.iterations
    assert same_iters >= 0.9 * batch.converged[batch.fallback].sum()


# --- full Newton (method="newton") ----------------------------------------------------


def test_newton_agrees_with_the_paper_method_and_the_reference(params, samples):
    its_paper, its_newton = [], []
    for th in samples[:500]:
        a = np.r_[ref_lengths(params, th), th[5]]
        paper = pk.direct_kinematics(params, a)
        newton = pk.direct_kinematics(params, a, method="newton")
        assert newton.methods == ("newton", "newton") and newton.method == "newton"
        np.testing.assert_allclose(newton.central_joints, paper.central_joints, atol=1e-12)
        np.testing.assert_allclose(newton.central_joints, th, atol=1e-10)
        np.testing.assert_allclose(newton.pose.rotation, ref_chain(params, th)["R6"], atol=1e-10)
        assert newton.residual <= pk.DEFAULT_FTOL
        its_paper.append(paper.iterations)
        its_newton.append(newton.iterations)
    its_paper, its_newton = np.array(its_paper), np.array(its_newton)
    # quadratic convergence: fewer iterations, both mechanisms
    assert np.all(its_newton <= its_paper)
    assert np.all(np.median(its_newton, axis=0) < 0.7 * np.median(its_paper, axis=0))
    assert its_newton.max() <= 8


def test_gc_jacobians_give_quadratic_convergence(params, samples):
    """Plain Newton steps on the public GC equations, from the simplified initial value:
    the error obeys e_(k+1) <= C e_k^2, which needs the analytic Jacobians exact."""
    for th in samples[:50]:
        L = ref_lengths(params, th)
        for gc, x, truth, legs in (
            (pk.gc_first, pk.initial_first(params, L[:3]), th[:3], L[:3]),
            (pk.gc_second, pk.initial_second(params, L[3:]), th[3:5], L[3:]),
        ):
            errors = []
            for _ in range(6):
                F, J = gc(params, x, legs)
                x = x - np.linalg.solve(J, F)
                errors.append(np.abs(x - truth).max())
            assert errors[-1] < 1e-13
            e = [v for v in errors if v > 1e-11]
            for e0, e1 in itertools.pairwise(e):
                assert e1 <= 20.0 * e0**2


def test_newton_agrees_with_pinocchio(dm, params):
    from dpra_pin.model.closed_loop import solve_closed_loop
    from dpra_pin.workspace.sampling import sample_actuators

    data, cdatas = dm.create_data()
    for a in sample_actuators(params, 30, np.random.default_rng(12)):
        res = pk.direct_kinematics(params, a, method="newton")
        sol = solve_closed_loop(dm, a, data=data, cdatas=cdatas)
        pin.framesForwardKinematics(dm.model, data, sol.q)
        tool = data.oMf[dm.tool_frame]
        np.testing.assert_allclose(res.pose.translation, tool.translation, atol=1e-10)
        np.testing.assert_allclose(res.pose.rotation, tool.rotation, atol=1e-10)
        np.testing.assert_allclose(res.central_joints, sol.q[dm.central_idx], atol=1e-10)


def test_newton_warm_start_and_bad_method(params, samples):
    th = samples[3]
    a = np.r_[ref_lengths(params, th), th[5]]
    warm = pk.direct_kinematics(params, a, initial=th + 1e-4, method="newton")
    assert warm.methods == ("newton (warm)",) * 2 and warm.method == "newton (warm)"
    np.testing.assert_allclose(warm.central_joints, th, atol=1e-10)
    assert max(warm.iterations) <= 3
    with pytest.raises(InputError) as exc:
        pk.direct_kinematics(params, a, method="chord")
    assert exc.value.what == "method"


def test_batch_ik_equals_scalar(params, samples):
    th = samples[:300]
    frames = [ref_chain(params, t) for t in th]
    P = np.array([f["O6"] for f in frames])
    R = np.array([f["R6"] for f in frames])
    # a few unreachable poses mixed in: the tool below the base, and too close to it
    P[5] = [0.0, 0.0, -0.5]
    R[5] = np.eye(3)
    P[6] = [0.0, 0.0, 0.5]
    R[6] = np.eye(3)
    batch = pk.inverse_kinematics_batch(params, P, R)
    assert not batch.reachable[5] and not batch.reachable[6]
    assert np.isnan(batch.actuators[5]).all()
    for i in range(len(P)):
        if i in (5, 6):
            with pytest.raises(UnreachablePoseError):
                pk.inverse_kinematics(params, (P[i], R[i]))
            continue
        assert batch.reachable[i] and batch.in_stroke[i]
        s = pk.inverse_kinematics(params, (P[i], R[i]))
        np.testing.assert_allclose(batch.actuators[i], s.actuators, atol=1e-12)
        np.testing.assert_allclose(batch.central_joints[i], s.central_joints, atol=1e-12)
    # an out-of-stroke but reachable pose
    low = ref_chain(params, [0.0, 0.0, 0.6, 0.0, 0.0, 0.0])
    b2 = pk.inverse_kinematics_batch(params, low["O6"][None], low["R6"][None])
    assert b2.reachable[0] and not b2.in_stroke[0]


# --- bad input -------------------------------------------------------------------------------


def test_bad_input(params):
    good = [0.941, 0.941, 0.941, 0.715, 0.715, 0.0]
    with pytest.raises(InputError):
        pk.direct_kinematics(params, good[:5])
    with pytest.raises(InputError):
        pk.direct_kinematics(params, [*good[:5], float("nan")])
    with pytest.raises(InputError):
        pk.direct_kinematics(params, np.array([[*good]]))
    with pytest.raises(InputError):
        pk.direct_kinematics(params, "abc")
    with pytest.raises(InputError):
        pk.direct_kinematics_batch(params, np.array(good))
    with pytest.raises(InputError):
        pk.kin_center(params, [0, 0, 1, 0, 0, float("inf")])
    with pytest.raises(InputError):
        pk.inverse_kinematics(params, (np.zeros(3), np.ones((3, 3))))
    with pytest.raises(InputError):
        pk.inverse_kinematics(params, "pose")
    with pytest.raises(InputError):
        pk.inverse_kinematics_batch(params, np.zeros((2, 3)), np.zeros((3, 3, 3)))


def test_out_of_stroke_names_actuators(params):
    a = [0.941, 0.700, 0.941, 0.715, 0.900, 0.0]
    with pytest.raises(OutOfStrokeError) as exc:
        pk.direct_kinematics(params, a)
    names = [v[0] for v in exc.value.violations]
    assert names == ["L2", "L5"]
    assert exc.value.violations[0][1:] == (0.700, params.L13_min, params.L13_max)
    assert "L2" in str(exc.value) and "L5" in str(exc.value)
    with pytest.raises(OutOfStrokeError) as exc:
        pk.direct_kinematics(params, [0.941, 0.941, 0.941, 0.715, 0.715, 4.0])
    assert [v[0] for v in exc.value.violations] == ["theta6"]
    A = np.array([[0.941, 0.941, 0.941, 0.715, 0.715, 0.0], a])
    with pytest.raises(OutOfStrokeError) as exc:
        pk.direct_kinematics_batch(params, A)
    assert exc.value.sample == 1
    # IK: reachable pose whose actuators are out of stroke
    low = ref_chain(params, [0.0, 0.0, 0.6, 0.0, 0.0, 0.0])
    with pytest.raises(OutOfStrokeError) as exc:
        pk.inverse_kinematics(params, pin.SE3(low["R6"], low["O6"]))
    assert {v[0] for v in exc.value.violations} == {"L1", "L2", "L3"}
    ik = pk.inverse_kinematics(params, pin.SE3(low["R6"], low["O6"]), check_strokes=False)
    np.testing.assert_allclose(ik.central_joints, [0, 0, 0.6, 0, 0, 0], atol=1e-12)


def test_unreachable_poses(params):
    with pytest.raises(UnreachablePoseError, match="O5_z"):
        pk.inverse_kinematics(params, (np.array([0.0, 0.0, -0.3]), np.eye(3)))
    with pytest.raises(UnreachablePoseError, match="theta3"):
        pk.inverse_kinematics(params, (np.array([0.0, 0.0, 0.5]), np.eye(3)))
    gimbal = ref_chain(params, [0.1, 0.0, 0.9, 0.0, math.pi / 2, 0.0])
    with pytest.raises(UnreachablePoseError, match="theta5"):
        pk.inverse_kinematics(params, (gimbal["O6"], gimbal["R6"]))
    # tool pointing down: Platform-2 flipped, theta4 beyond 90 deg
    with pytest.raises(UnreachablePoseError):
        pk.inverse_kinematics(params, (np.array([0.0, 0.0, 1.5]), rot_y(math.pi)))
