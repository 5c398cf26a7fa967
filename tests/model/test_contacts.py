"""The SRDF lists only contacts that happen: every disabled pair touches somewhere within
the joint limits, by coal through Pinocchio (``pin.computeDistances`` on every pair of
links) and by the batch distances; the bodies behind the universal joints are checked."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from dpra_pin.errors import InputError
from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.model.collision import GJK_TOLERANCE, BatchCollision, link_pairs
from dpra_pin.model.description import srdf_string
from dpra_pin.workspace.sampling import sample_central_joints


def _disabled():
    root = ET.fromstring(srdf_string())
    return sorted(
        tuple(sorted((e.get("link1"), e.get("link2")))) for e in root.iter("disable_collisions")
    )


def _coal_all_pairs(dm, q, links=None):
    """Per link pair (every pair, the disabled ones too; only those of ``links``, a set of
    sorted name pairs, when given), the distance at each of ``q``: the smallest over
    every pair of their geometries."""
    gm = dm.collision_model.copy()
    gm.removeAllCollisionPairs()
    objs = gm.geometryObjects
    names = [dm.model.frames[o.parentFrame].name for o in objs]
    # every pair of geometries on two links, rigidly joined ones too (base_2, platform_1)
    for i in range(len(objs)):
        for j in range(i + 1, len(objs)):
            if objs[i].parentFrame == objs[j].parentFrame:
                continue
            if links is None or tuple(sorted((names[i], names[j]))) in links:
                gm.addCollisionPair(pin.CollisionPair(i, j))
    gd = pin.GeometryData(gm)
    for request in gd.distanceRequests:
        request.gjk_tolerance = GJK_TOLERANCE
    data = dm.model.createData()
    keys = [tuple(sorted((names[cp.first], names[cp.second]))) for cp in gm.collisionPairs]
    out = {k: np.full(len(q), math.inf) for k in keys}
    for n in range(len(q)):
        pin.computeDistances(dm.model, data, gm, gd, q[n])
        for k, r in zip(keys, gd.distanceResults, strict=True):
            out[k][n] = min(out[k][n], r.min_distance)
    return out


#: The bodies behind the universal joints: enabled pairs, apart from their plates.
BEHIND = [("base_1", "central_guide"), ("base_2", "platform_2")]
BEHIND += [("base_1", f"leg{i}_cylinder") for i in (1, 2, 3)]
BEHIND += [(f"leg{i}_cylinder", "platform_2") for i in (4, 5)]


def _survey(dm, params, n, seed):
    """The disabled pairs, their batch distances and coal's distances of the pairs that
    :func:`_check` reads (the disabled ones and :data:`BEHIND`) at ``n`` samples."""
    theta = sample_central_joints(params, n, np.random.default_rng(seed))
    q = dm.configuration(theta, leg_joints_batch(params, theta))
    disabled = _disabled()
    batch = BatchCollision(dm, disabled).link_distances(q)
    return disabled, batch, _coal_all_pairs(dm, q, {*disabled, *BEHIND})


def _check(disabled, batch, coal):
    for k, pair in enumerate(disabled):
        assert coal[pair].min() <= 0.0, pair  # it touches somewhere (coal)
        assert batch[:, k].min() <= 0.0, pair  # and the batch path agrees
    # the bodies behind the universal joints are enabled and apart from their plates
    for pair in BEHIND:
        assert pair not in disabled
        assert coal[pair].min() > 0.0, pair


def test_disabled_pairs_touch_quick(dm, params):
    _check(*_survey(dm, params, 300, 5))


@pytest.mark.slow
def test_disabled_pairs_touch_5000(dm, params):
    _check(*_survey(dm, params, 5000, 0))


def test_batch_on_disabled_pairs_matches_coal(dm, params):
    """The batch distances of the disabled pairs: equal to coal's where apart, same sign
    where they overlap (plate pairs: a lower bound)."""
    disabled, batch, coal = _survey(dm, params, 40, 7)
    b = BatchCollision(dm, disabled)
    for k, pair in enumerate(disabled):
        ref = coal[pair]
        if b.exact[k]:
            apart = ref > 0
            np.testing.assert_allclose(batch[apart, k], ref[apart], atol=1e-8)
            np.testing.assert_array_equal(batch[:, k] <= 0, ref <= 0)
        else:
            assert np.all(batch[:, k] <= ref + 1e-9)


def test_batch_default_pairs_are_the_enabled_ones(dm):
    assert BatchCollision(dm).pairs == link_pairs(dm)
    assert not set(link_pairs(dm)) & set(_disabled())


@pytest.mark.parametrize(
    "pairs", [[("base_1", "base_1")], [("base_1", "nowhere")], [], 3, [("base_1",)]]
)
def test_batch_pairs_refused(dm, pairs):
    with pytest.raises(InputError):
        BatchCollision(dm, pairs)


def test_housing_gaps_are_the_formulas(dm, params):
    """On the open tree (no loop to close), coal's distances at the housing: a leg
    cylinder overlaps its housing by ujoint_housing_radius + visual_leg_radius -
    leg_cylinder_start, the central guide U1's by 2 visual_post_radius -
    central_guide_start, and a rod at L_min stops visual_leg_radius -
    ujoint_housing_radius short of its housing, whatever the universal-joint angles."""
    p = params
    rng = np.random.default_rng(11)
    lim = 0.9 * p.leg_u_limit
    for _ in range(5):
        q = np.zeros(dm.model.nq)
        q[dm.central_idx[:2]] = rng.uniform(-lim, lim, 2)
        q[dm.central_idx[2]] = p.theta3_min
        for i, (u1, u2, s) in enumerate(dm.leg_idx):
            q[u1], q[u2] = rng.uniform(-lim, lim, 2)
            q[s] = p.L13_min if i < 3 else p.L45_min
        d = {k: v[0] for k, v in _coal_all_pairs(dm, q[None]).items()}
        r_h, r_leg, r_post = p.ujoint_housing_radius, p.visual_leg_radius, p.visual_post_radius
        for i in range(1, 6):
            overlap = r_h + r_leg - p.leg_cylinder_start
            assert d[(f"leg{i}_cross", f"leg{i}_cylinder")] == pytest.approx(-overlap, abs=1e-7)
            assert d[(f"leg{i}_cross", f"leg{i}_rod")] == pytest.approx(r_leg - r_h, abs=1e-7)
        overlap = 2 * r_post - p.central_guide_start
        assert d[("central_guide", "central_u1_cross")] == pytest.approx(-overlap, abs=1e-7)
