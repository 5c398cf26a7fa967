"""The shortcuts of the workspace grids give the masks of the direct evaluation: the
strokes-only masks and sections (no joint limits computed), the orientational grids
that compute legs 1-3 once (DPRA) or the legs' angles only where the strokes hold
(Stewart), the lengths of legs 1-3 alone and the in-place ball prefilter."""

import math

import numpy as np
import pytest
from helpers import first_legs_deviations, wide_limits

from dpra_pin import workspace as ws
from dpra_pin.kinematics import leg_joints, leg_joints_batch, leg_lengths_batch
from dpra_pin.kinematics.geometry import (
    central_frames_batch,
    constants,
    first_leg_lengths,
    second_leg_joint_terms,
)
from dpra_pin.kinematics.limits import compute_within_limits
from dpra_pin.kinematics.xp import ARRAY
from dpra_pin.model.collision import BatchCollision
from dpra_pin.model.robot import load
from dpra_pin.workspace.dpra import compute_orientational_workspaces, compute_positional_masks
from dpra_pin.workspace.regions import ball_prefilter
from dpra_pin.workspace.stewart_legs import stewart_leg_lengths, stewart_legs, yaw_pitch

STEP = math.radians(2.0)


def _theta(rng, n):
    th = np.zeros((n, 6))
    th[:, 0] = rng.uniform(-0.6, 0.6, n)
    th[:, 1] = rng.uniform(-0.6, 0.6, n)
    th[:, 2] = rng.uniform(0.6, 1.0, n)
    th[:, 3] = rng.uniform(-0.8, 0.8, n)
    th[:, 4] = rng.uniform(-0.8, 0.8, n)
    return th


def test_first_leg_lengths_are_the_anchor_geometry(params, rng):
    """``L1..L3`` alone: the values of the five-leg batch, and ``L(d)`` minus the offset
    of ``d = O3 + R3 p_i - B_i`` from the central chain's frames."""
    th = _theta(rng, 500)
    L = np.array(first_leg_lengths(constants(params), *th[:, :3].T))
    np.testing.assert_array_equal(L.T, leg_lengths_batch(params, th)[:, :3])
    f = central_frames_batch(params, th)
    for i in range(3):
        d = f["O3"] + f["R3"] @ params.platform1_anchors[i] - params.base1_anchors[i]
        e = np.hypot(d[:, 1], d[:, 2]) - params.cp
        ref = np.hypot(d[:, 0], e) - params.leg_offsets[i]
        np.testing.assert_allclose(L[i], ref, rtol=0, atol=1e-12)


def test_second_leg_joint_terms_are_those_of_the_five_legs(params, rng):
    """Legs 4-5 alone: the joints of the five-leg batch and of the scalar path."""
    th = _theta(rng, 300)
    second = second_leg_joint_terms(ARRAY, constants(params), th[:, 3], th[:, 4])
    got = np.stack([np.stack(leg[:3], axis=1) for leg in second], axis=1)
    np.testing.assert_array_equal(got, leg_joints_batch(params, th)[:, 3:])
    for n in range(0, 300, 37):
        np.testing.assert_allclose(got[n], leg_joints(params, th[n])[3:], rtol=0, atol=1e-12)


def test_strokes_only_masks_skip_nothing(params, rng):
    """Without the limits the first column is the full computation's, the others false;
    the strokes-only Stewart mask is the first column of every mask."""
    box = ws.positional_box(params)
    P = rng.uniform(box.lo, box.hi, (60_000, 3))
    full = compute_positional_masks(params, P)
    strokes = compute_positional_masks(params, P, limits=False)
    np.testing.assert_array_equal(strokes[:, 0], full[:, 0])
    assert not strokes[:, 1:].any() and full[:, 0].sum() > 1000
    layout = ws.StewartLayout()
    both = ws.stewart_positional_mask(params, layout, P, both=True)
    np.testing.assert_array_equal(ws.stewart_positional_mask(params, layout, P), both[:, 0])
    assert both[:, 0].sum() > 1000


def test_strokes_only_section_equals_the_masks(params, rng):
    """The default section (strokes only: the candidates' legs without the prefilters)
    equals the positional masks of every pixel, with calibration deviations and leg
    offsets as well."""
    changes = first_legs_deviations(rng)
    for d, z in ((params, 0.4), (params, 0.83), (params.replace(**changes), 0.83)):
        sec = ws.positional_section(d, z, 0.01)
        X, Y = np.meshgrid(sec.x, sec.y)
        P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)
        np.testing.assert_array_equal(sec.mask.ravel(), ws.positional_mask(d, P))
        L = leg_lengths_batch(d, _central(d, P))[:, :3].T.reshape(3, *sec.mask.shape)
        inside = np.isfinite(sec.lengths)
        np.testing.assert_array_equal(sec.lengths[inside], L[inside])
        assert sec.mask.any()


def _central(params, P):
    th = np.zeros((P.shape[0], 6))
    th[:, :3] = ws.central_from_platform1_batch(params, P)[0]
    return th


@pytest.mark.parametrize(
    "design",
    [
        pytest.param("default", marks=pytest.mark.slow),
        pytest.param("h2=0", marks=pytest.mark.slow),
        "89deg",
    ],
)
def test_dpra_orientational_masks_equal_the_direct_evaluation(params, design):
    """Every pixel's five legs from its full central joints, the limits everywhere and
    the interference by the exact path: the same strokes, limits and interference-free
    masks as the grid's (legs 1-3 once, limits where the strokes hold, grouped
    verdicts), on designs with and without collisions."""
    d = {"default": params, "h2=0": params.replace(h2=0.0), "89deg": wide_limits(params)}[design]
    bc = BatchCollision(load(d))
    t123 = (0.0, 0.0, 0.9)
    full, lim, free = compute_orientational_workspaces(d, t123, STEP, bc)
    A, B = np.meshgrid(full.a, full.b)
    th = np.zeros((A.size, 6))
    th[:, :3] = t123
    th[:, 3], th[:, 4] = A.ravel(), B.ravel()
    legs = leg_joints_batch(d, th)
    L, u2 = legs[:, 3:, 2], legs[:, 3:, 1]
    strokes = np.all((d.L45_min <= L) & (L <= d.L45_max) & (np.abs(u2) < 0.5 * math.pi), axis=1)
    limits = strokes & compute_within_limits(d, th, legs)
    q = bc.dm.assemble(th[limits], legs[limits])
    clear = np.zeros_like(limits)
    clear[limits] = bc.compute_link_distances(q).min(axis=1) > 0.0
    np.testing.assert_array_equal(full.mask.ravel(), strokes)
    np.testing.assert_array_equal(lim.mask.ravel(), limits)
    np.testing.assert_array_equal(free.mask.ravel(), clear)
    assert limits.any() and (~limits).any()
    if design == "h2=0":
        assert not clear.any()


def test_stewart_orientational_masks_equal_the_direct_evaluation(params):
    """Every pose's legs (lengths, limits, clearance of all four capsule pairs) give the
    grid's strokes, limits and interference-free masks."""
    layout = ws.StewartLayout()
    full, lim, free = ws.stewart_orientational_workspaces(params, layout, step=STEP)
    A, B = np.meshgrid(full.a, full.b)
    R = yaw_pitch(A.ravel(), B.ravel())
    P = np.broadcast_to(np.asarray(full.at), (A.size, 3))
    legs = stewart_legs(params, layout, P, R)
    L = legs.lengths
    strokes = np.all(legs.valid & (params.L13_min <= L) & (L <= params.L13_max), axis=1)
    limits = strokes & legs.within_limits(params)
    clear = limits & (legs.clearance(params) > 0.0)
    np.testing.assert_array_equal(full.mask.ravel(), strokes)
    np.testing.assert_array_equal(lim.mask.ravel(), limits)
    np.testing.assert_array_equal(free.mask.ravel(), clear)
    assert clear.any() and (~limits).any()


def test_stewart_leg_lengths_of_rotated_platforms(params, rng):
    """``L(d)`` of ``d = O3 + R p_k - B_k``, the rotation applied by a matrix product."""
    layout = ws.StewartLayout()
    n = 400
    O = rng.uniform([-0.3, -0.3, 0.6], [0.3, 0.3, 1.0], (n, 3))
    R = yaw_pitch(rng.uniform(-1.2, 1.2, n), rng.uniform(-1.2, 1.2, n))
    L, valid = stewart_leg_lengths(params, layout, O, R)
    base, plat = ws.stewart_anchors(params, layout)
    d = O[:, None, :] + np.einsum("nij,kj->nki", R, plat) - base
    e = np.hypot(d[..., 1], d[..., 2]) - params.cp
    np.testing.assert_allclose(L, np.hypot(d[..., 0], e), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(valid, e > 0.0)
    legs = stewart_legs(params, layout, O, R)
    np.testing.assert_array_equal(L, legs.lengths)


def test_ball_prefilter_is_the_distance_test(params, rng):
    box = ws.positional_box(params)
    P = rng.uniform(box.lo, box.hi, (50_000, 3))
    slack = 0.01
    lo = params.L13_min - params.cp - params.rP1 - slack
    hi = params.L13_max + params.cp + params.rP1 + slack
    r = np.linalg.norm(P[:, None, :] - params.base1_anchors[None], axis=2)
    ref = np.all((r >= max(lo, 0.0)) & (r <= hi), axis=1)
    got = ball_prefilter(params, P, params.base1_anchors, slack)
    np.testing.assert_array_equal(got, ref)
    assert ref.any() and (~ref).any()


def test_positional_masks_equal_the_direct_evaluation(params, rng):
    """Legs 4-5 computed once (``theta4 = theta5 = 0``) and the prefilters: the strokes
    and limits masks of every point's five legs from its full central joints."""
    for d in (params, wide_limits(params)):
        box = ws.positional_box(d)
        P = rng.uniform(box.lo, box.hi, (40_000, 3))
        got = compute_positional_masks(d, P)
        th, valid = ws.central_from_platform1_batch(d, P)
        th = np.concatenate([th, np.zeros((P.shape[0], 3))], axis=1)
        th[~valid] = [0.0, 0.0, 0.9, 0.0, 0.0, 0.0]  # any finite configuration
        legs = leg_joints_batch(d, th)
        L, u2 = legs[:, :3, 2], legs[:, :3, 1]
        ok = (d.L13_min <= L) & (L <= d.L13_max) & (np.abs(u2) < 0.5 * math.pi)
        strokes = valid & np.all(ok, axis=1)
        np.testing.assert_array_equal(got[:, 0], strokes)
        np.testing.assert_array_equal(got[:, 1], strokes & compute_within_limits(d, th, legs))
        assert got[:, 1].sum() > 1000


def test_stewart_strokes_only_section_equals_the_masks(params):
    """The Stewart section (strokes only: the section's own stroke test) equals the
    strokes mask of every pixel, in two layouts and at two heights."""
    for layout in (ws.StewartLayout(), ws.StewartLayout(beta_B=0.0, beta_P=math.radians(40))):
        for z in (0.3, 0.9):
            sec = ws.stewart_positional_section(params, layout, z, 0.01)
            X, Y = np.meshgrid(sec.x, sec.y)
            P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)
            ref = ws.stewart_positional_mask(params, layout, P, both=True)[:, 0]
            np.testing.assert_array_equal(sec.mask.ravel(), ref)
            assert ref.any()


def test_stewart_clear_by_capsule_pairs_equals_the_clearance(params, rng):
    """The bounds per capsule pair (cylinder and rod moves apart) in cells of a 1 cm grid
    with rotated platforms, at three margins: the verdicts of ``clearance > margin``."""
    from dpra_pin.workspace.grid import cell_groups

    layout = ws.StewartLayout()
    n = 4000
    O = rng.uniform([-0.25, -0.25, 0.7], [0.25, 0.25, 1.0], (n, 3))
    O = np.round(O / 0.01) * 0.01 + 0.005
    A = rng.uniform(-0.6, 0.6, (n, 2))
    legs = stewart_legs(params, layout, O, yaw_pitch(A[:, 0], A[:, 1]))
    groups = cell_groups(O, 0.04)
    d = legs.clearance(params)
    for margin in (0.0, 0.002, float(np.quantile(d, 0.5))):
        ref = d > margin
        np.testing.assert_array_equal(legs.clear(params, margin, groups), ref)
        assert ref.any() and (~ref).any()
