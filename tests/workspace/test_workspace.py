"""Workspaces: voxel counting, the positional and orientational workspaces, the Stewart SP.

The references are independent of :mod:`dpra_pin.workspace`: analytic volumes, the
step-by-step chain of ``reference.py`` and the paper's closed-form inverse kinematics.
"""

import math

import numpy as np
import pytest
from reference import Ry, Rz, central_chain, leg_joint_angles, leg_length, leg_vectors

from dpra_pin import workspace as ws
from dpra_pin.errors import InputError, OutOfStrokeError
from dpra_pin.kinematics import inverse_kinematics, leg_joints_batch, leg_lengths_batch
from dpra_pin.model.collision import BatchCollision, clearance
from dpra_pin.model.robot import load


def _reference_inside(p, O3, theta123, limits=False):
    """Inside by the reference chain: the joints must put O3 there, legs in stroke."""
    th = [*theta123, 0.0, 0.0, 0.0]
    _, O = central_chain(p, th)["platform_1"]
    assert np.allclose(O, O3, atol=1e-12)
    ok = True
    for i, d in enumerate(leg_vectors(p, th)[:3]):
        ok &= math.hypot(d[1], d[2]) > p.cp
        ok &= p.L13_min <= leg_length(p, d) <= p.L13_max
        if limits:
            u1, u2, _ = leg_joint_angles(p, th)[i]
            ok &= abs(u1) <= p.leg_u_limit and abs(u2) <= p.leg_u_limit
    if limits:
        t1, t2, t3 = theta123
        ok &= abs(t1) <= p.theta12_limit and abs(t2) <= p.theta12_limit
        ok &= p.theta3_min <= t3 <= p.theta3_max
    return bool(ok)


# --- generic voxel counting ------------------------------------------------------------


@pytest.mark.slow
def test_voxel_volume_of_a_leg_half_shell(params):
    """|O - B| in [Lmin, Lmax], z > 0: (2/3) pi (Lmax^3 - Lmin^3)."""
    B = params.base1_anchors[0]
    lo, hi = params.L13_min, params.L13_max

    def shell(P):
        r = np.linalg.norm(P - B, axis=1)
        return (r >= lo) & (r <= hi) & (P[:, 2] > 0.0)

    box = ws.Box((*(B[:2] - hi), 0.0), (*(B[:2] + hi), hi))
    exact = 2.0 / 3.0 * math.pi * (hi**3 - lo**3)
    for step, rel in ((0.02, 2e-3), (0.01, 5e-4)):
        v = ws.voxel_volume(shell, box, step)
        assert abs(v - exact) < rel * exact, (step, v, exact)


def test_voxel_count_of_an_off_grid_ball_and_extents():
    c, R = np.array([0.0123, -0.0377, 0.0411]), 0.3

    def ball(P):
        return np.linalg.norm(P - c, axis=1) <= R

    res = ws.voxel_count(ball, ws.Box((-0.4, -0.4, -0.4), (0.4, 0.4, 0.4)), 0.01, chunk_points=999)
    exact = 4.0 / 3.0 * math.pi * R**3
    assert abs(res.volume - exact) < 2e-3 * exact
    np.testing.assert_allclose(res.lo[0], c - R, atol=0.01)
    np.testing.assert_allclose(res.hi[0], c + R, atol=0.01)
    assert res.n_points == 80**3 and res.points_per_second > 0


# --- positional workspace -----------------------------------------------------------


@pytest.mark.slow
def test_positional_mask_matches_the_reference_chain(params, rng):
    box = ws.positional_box(params)
    P = rng.uniform(box.lo, box.hi, size=(4000, 3))
    both = ws.positional_mask(params, P, both=True)
    theta, valid = ws.central_from_platform1_batch(params, P)
    assert both[:, 0].sum() > 200  # the sample does hit the workspace
    assert not np.any(both[:, 1] & ~both[:, 0])
    for i in range(P.shape[0]):
        if not valid[i]:
            assert not both[i, 0]
            continue
        assert both[i, 0] == _reference_inside(params, P[i], theta[i])
        if both[i, 0]:
            assert both[i, 1] == _reference_inside(params, P[i], theta[i], limits=True)


def _inverse(params, O3, theta123):
    """Paper IK of the tool pose whose Platform-1 centre is O3 (t4 = t5 = t6 = 0)."""
    R6, O6 = central_chain(params, [*theta123, 0.0, 0.0, 0.0])["tool"]
    res = inverse_kinematics(params, (O6, R6))
    _, O = central_chain(params, res.central_joints)["platform_1"]
    np.testing.assert_allclose(O, O3, atol=1e-9)
    return res


@pytest.mark.slow
def test_inside_points_pass_the_inverse_kinematics_and_just_outside_fail(params, rng):
    box = ws.positional_box(params)
    P = rng.uniform(box.lo, box.hi, size=(20000, 3))
    inside = P[ws.positional_mask(params, P)][:300]
    assert inside.shape[0] == 300
    theta, _ = ws.central_from_platform1_batch(params, inside)
    for O3, th in zip(inside, theta, strict=True):
        res = _inverse(params, O3, th)
        assert np.all(res.actuators[:3] >= params.L13_min)
        assert np.all(res.actuators[:3] <= params.L13_max)
    # bisect to the boundary along rays from the workspace's middle; just outside the
    # inverse kinematics reports a leg out of stroke, just inside it does not
    centre = np.array([0.0, 0.0, 0.9])
    assert ws.positional_mask(params, centre[None])[0]
    n_out = 0
    for u in rng.normal(size=(40, 3)):
        u /= np.linalg.norm(u)
        a, b = 0.0, 2.0
        for _ in range(60):
            m = 0.5 * (a + b)
            a, b = (m, b) if ws.positional_mask(params, (centre + m * u)[None])[0] else (a, m)
        if b - a > 1e-9:  # a non-convex boundary crossed between samples: skip
            continue
        for s, ok in ((a - 1e-7, True), (b + 1e-7, False)):
            O3 = centre + s * u
            th = ws.central_from_platform1_batch(params, O3[None])[0][0]
            if ok:
                _inverse(params, O3, th)
            elif ws.central_from_platform1_batch(params, O3[None])[1][0]:
                with pytest.raises(OutOfStrokeError):
                    _inverse(params, O3, th)
                n_out += 1
    assert n_out >= 20


@pytest.mark.slow
def test_volume_converges_and_limits_shrink_it(params):
    """The error against the 1 cm sweep decreases with the step (lattice noise ~0.1 %)."""
    ref, lim = ws.positional_workspace(params, 0.01)
    assert 0.0 < lim.volume < ref.volume
    errors = [
        abs(ws.positional_workspace(params, s)[0].volume - ref.volume) for s in (0.08, 0.04, 0.02)
    ]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.005 * ref.volume
    assert 0.9 < ref.height < 1.3 and 1.5 < ref.width < 2.2


@pytest.mark.slow
def test_section_area_and_boundary_curves(params):
    sec = ws.positional_section(params, 0.83, 0.004)
    coarse = ws.positional_section(params, 0.83, 0.008)
    assert abs(sec.area - coarse.area) < 0.01 * sec.area
    # at z = 0.83 every leg is longer than L13_min: the section is bounded by S_i max
    for i in (1, 2, 3):
        assert sec.curves[(i, "max")] and not sec.curves[(i, "min")]
        for curve in sec.curves[(i, "max")]:
            P = np.column_stack([curve, np.full(len(curve), 0.83)])
            theta, _ = ws.central_from_platform1_batch(params, P)
            th = np.zeros((len(P), 6))
            th[:, :3] = theta
            L = leg_lengths_batch(params, th)[:, i - 1]
            np.testing.assert_allclose(L, params.L13_max, atol=2e-5)
    # each pixel centre is inside iff the mask says so
    X, Y = np.meshgrid(sec.x, sec.y)
    pts = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, 0.83)])
    np.testing.assert_array_equal(ws.positional_mask(params, pts), sec.mask.ravel())


# --- orientational workspace ----------------------------------------------------------


def test_orientational_region_is_the_same_at_several_positions(params, rng):
    step = math.radians(1.0)
    positions = [(0.0, 0.0, 0.9), (0.35, -0.2, 0.8), (-0.3, 0.4, 1.05), (0.1, 0.5, 0.7)]
    regions = [ws.orientational_workspace(params, t, step) for t in positions]
    for r in regions[1:]:
        np.testing.assert_array_equal(r.mask, regions[0].mask)
    ref = regions[0]
    assert ref.mask.sum() > 1000
    # the mask against the reference chain (which composes the whole arm in {0})
    A, B = np.meshgrid(ref.a, ref.b)
    for j in rng.choice(A.size, size=300, replace=False):
        t123 = positions[j % len(positions)]
        th = [*t123, A.flat[j], B.flat[j], 0.0]
        L = [leg_length(params, d) for d in leg_vectors(params, th)[3:]]
        ok = all(params.L45_min <= x <= params.L45_max for x in L)
        assert ok == ref.mask.flat[j]
    # the square [-h, h]^2 is inside, a slightly larger one is not
    h = ref.half_square
    sq = np.maximum(np.abs(A), np.abs(B))
    assert np.all(ref.mask[sq < h]) and not np.all(ref.mask[sq < h + 2 * step])


# --- Stewart platform ----------------------------------------------------------------


def test_stewart_legs_with_doubled_dpra_legs_equal_legs_1_to_3(params, rng):
    layout = ws.StewartLayout(beta_B=0.0, beta_P=math.radians(60.0))
    th = np.zeros((50, 6))
    th[:, 0] = rng.uniform(-0.5, 0.5, 50)
    th[:, 1] = rng.uniform(-0.5, 0.5, 50)
    th[:, 2] = rng.uniform(0.7, 1.1, 50)
    frames = [central_chain(params, t)["platform_1"] for t in th]
    R = np.array([f[0] for f in frames])
    O = np.array([f[1] for f in frames])
    L, valid = ws.stewart_leg_lengths(params, layout, O, R)
    assert valid.all()
    dpra = leg_lengths_batch(params, th)[:, :3]
    # SP legs (1, 2) sit at 0 deg (DPRA leg 3), (3, 4) at 120 (leg 1), (5, 6) at 240 (leg 2)
    for k, leg in enumerate((2, 0, 1)):
        np.testing.assert_allclose(L[:, 2 * k], dpra[:, leg], atol=1e-12)
        np.testing.assert_allclose(L[:, 2 * k + 1], dpra[:, leg], atol=1e-12)


def test_stewart_yaw_pitch_and_workspaces(params):
    a, b = np.array([0.3, -1.1]), np.array([-0.7, 0.2])
    R = ws.yaw_pitch(a, b)
    for i in range(2):
        np.testing.assert_allclose(R[i], Rz(a[i]) @ Ry(b[i]), atol=1e-15)
    layout = ws.StewartLayout()
    base, plat = ws.stewart_anchors(params, layout)
    np.testing.assert_allclose(np.linalg.norm(base, axis=1), params.rB1)
    np.testing.assert_allclose(np.linalg.norm(plat, axis=1), params.rP1)
    full, lim = ws.stewart_positional_workspace(params, layout, 0.04)
    assert 0.0 < lim.volume < full.volume
    centre = ws.stewart_centre(params, layout)
    assert ws.stewart_positional_mask(params, layout, centre[None])[0]
    o = ws.stewart_orientational_workspace(params, layout, step=math.radians(2.0))
    assert o.area > 0 and o.names == ("alpha", "beta")
    with pytest.raises(InputError):
        ws.StewartLayout(beta_B=math.radians(70.0))


# --- input checks and CLI -------------------------------------------------------------


@pytest.mark.parametrize("step", [0.0, -0.01, float("nan"), float("inf"), 1e-6])
def test_bad_steps_are_input_errors(params, step):
    with pytest.raises(InputError):
        ws.positional_workspace(params, step)


# --- joint limits and interference ----------------------------------------------------


@pytest.mark.slow
def test_interference_free_volumes_nest_and_see_collisions(params):
    full, lim, free = ws.positional_workspace(params, 0.05, interference=True)
    assert free.volume <= lim.volume < full.volume
    # Base-2 in Platform-1's plane: the joint housings of legs 3 and 4-5 collide everywhere
    _, lim0, free0 = ws.positional_workspace(params.replace(h2=0.0), 0.05, interference=True)
    assert lim0.volume > 0.2 and free0.volume == 0.0


@pytest.mark.slow
def test_interference_mask_agrees_with_coal(params):
    """With the joint limits opened up to nearly 90 deg, the leg cylinders hit the central
    guide at the rim of the workspace: the batch verdicts of the positional mask match
    coal's there and at free points."""
    wide = params.replace(
        theta12_limit=1.55,
        leg_u_limit=1.55,
        sph13_cone_limit=1.55,
        sph45_cone_limit=1.55,
        theta3_min=0.66,
        central_guide_length=0.6,
    )
    dm = load(wide)
    box = ws.positional_box(wide)
    P = np.random.default_rng(0).uniform(box.lo, box.hi, size=(40000, 3))
    masks = ws.positional_mask(wide, P, both=True, collision=BatchCollision(dm))
    hit = np.flatnonzero(masks[:, 1] & ~masks[:, 2])
    free = np.flatnonzero(masks[:, 2])[:40]
    assert hit.size >= 1 and free.size == 40
    sel = np.concatenate([hit, free])
    th = np.zeros((sel.size, 6))
    th[:, :3] = ws.central_from_platform1_batch(wide, P[sel])[0]
    legs = leg_joints_batch(wide, th)
    for k in range(sel.size):
        c = clearance(dm, dm.configuration(th[k], legs[k]))
        assert masks[sel[k], 2] == (c.min_distance > 0)
        if not masks[sel[k], 2]:
            assert any("central_guide" in pair for pair in c.colliding_pairs)


def test_orientational_interference_and_limits_nest(params):
    step = math.radians(2.0)
    o = ws.orientational_workspace(params, step=step)
    lim = ws.orientational_workspace(params, step=step, limits=True)
    free = ws.orientational_workspace(params, step=step, interference=True)
    assert not np.any(free.mask & ~lim.mask) and not np.any(lim.mask & ~o.mask)
    fat = ws.orientational_workspace(
        params.replace(visual_post_radius=0.09), step=step, interference=True
    )
    assert fat.area < free.area  # a fat post hits Platform-2 when it tilts


@pytest.mark.slow
def test_stewart_legs_geometry_and_clearance(params, rng):
    layout = ws.StewartLayout()
    base, plat = ws.stewart_anchors(params, layout)
    O = rng.uniform([-0.2, -0.2, 0.8], [0.2, 0.2, 1.0], size=(20, 3))
    R = ws.yaw_pitch(rng.uniform(-0.5, 0.5, 20), rng.uniform(-0.3, 0.3, 20))
    legs = ws.stewart_legs(params, layout, O, R)
    tips = O[:, None] + np.einsum("nij,kj->nki", R, plat)
    np.testing.assert_allclose(legs.cross + legs.axis * legs.lengths[..., None], tips, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(legs.cross - base, axis=-1), params.cp, atol=1e-15)
    cos = np.einsum("nki,ni->nk", legs.axis, R[:, :, 2])
    np.testing.assert_allclose(np.cos(legs.cone), cos, atol=1e-12)
    got = legs.clearance(params)
    rl, rr, lr = params.visual_leg_radius, params.visual_rod_radius, params.L13_min
    s = np.linspace(0, 1, 301)[:, None]
    for n in range(3):  # brute force on sampled segment points
        pts = []
        for k in range(6):
            c, a, L = legs.cross[n, k], legs.axis[n, k], legs.lengths[n, k]
            cyl = c + s * a * params.visual_cylinder_length
            tip = c + a * L
            rod = tip - a * (lr - rl - rr) + s * a * (lr - rl - rr)
            pts.append([(cyl, rl), (rod, rr)])
        best = np.inf
        for k in range(6):
            for m in range(k + 1, 6):
                for pa, ra in pts[k]:
                    for pb, rb in pts[m]:
                        d = np.min(np.linalg.norm(pa[:, None] - pb[None], axis=-1)) - ra - rb
                        best = min(best, d)
        assert best - 2e-3 <= got[n] <= best + 1e-12


def test_stewart_cone_limit_is_what_cuts_its_workspace(params):
    layout = ws.StewartLayout()
    _, u_only = ws.stewart_positional_workspace(
        params.replace(sph13_cone_limit=math.radians(89.9)), layout, 0.05
    )
    _, lim, free = ws.stewart_positional_workspace(params, layout, 0.05, interference=True)
    assert free.volume <= lim.volume < u_only.volume
    o = ws.stewart_orientational_workspace(params, layout, step=math.radians(2), limits=True)
    assert max(abs(v) for v in o.b_range) < math.radians(50)


def test_the_three_orientational_workspaces_at_once(params):
    step = math.radians(3.0)
    for many, one in (
        (ws.orientational_workspaces(params, step=step), ws.orientational_workspace),
        (ws.stewart_orientational_workspaces(params, step=step), None),
    ):
        for o, kw in zip(many, ({}, {"limits": True}, {"interference": True}), strict=True):
            ref = (
                one(params, step=step, **kw)
                if one
                else ws.stewart_orientational_workspace(params, step=step, **kw)
            )
            np.testing.assert_array_equal(o.mask, ref.mask)
