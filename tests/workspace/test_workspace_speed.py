"""The fast paths of the workspace sweeps give the same answers as the exact ones: the
grouped collision verdicts (colliding designs included), the Stewart legs' bounded
clearance verdicts, the multi-layer chunks of the voxel count, and the sections that
evaluate the masks only where the lengths allow."""

import numpy as np
import pytest
from helpers import first_legs_deviations, wide_limits

from dpra_pin import workspace as ws
from dpra_pin.model.collision import BatchCollision
from dpra_pin.model.robot import load
from dpra_pin.workspace.dpra import compute_positional_masks
from dpra_pin.workspace.grid import GROUP_VOXELS, cell_centres, cell_groups
from dpra_pin.workspace.stewart import stewart_legs


def _grid(params, step):
    box = ws.positional_box(params)
    xs, ys, zs = (cell_centres(a, b, step) for a, b in zip(box.lo, box.hi, strict=True))
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)


@pytest.mark.parametrize("design", [pytest.param("h2=0", marks=pytest.mark.slow), "89deg"])
def test_grouped_interference_masks_equal_the_exact_path(params, design):
    """At 5 cm, the interference-free mask with the grouped verdicts equals the one with
    every pair computed exactly (cutoff inf), voxel by voxel, on designs that collide."""
    d = params.replace(h2=0.0) if design == "h2=0" else wide_limits(params)
    bc = BatchCollision(load(d))
    P = _grid(d, 0.05)
    fast = compute_positional_masks(d, P, bc, GROUP_VOXELS * 0.05)
    lim = fast[:, 1]
    th = np.zeros((lim.sum(), 6))
    th[:, :3] = ws.central_from_platform1_batch(d, P[lim])[0]
    from dpra_pin.kinematics import leg_joints_batch

    q = bc.dm.assemble(th, leg_joints_batch(d, th))
    exact = bc.compute_link_distances(q).min(axis=1) > 0.0
    np.testing.assert_array_equal(fast[lim, 2], exact)
    assert not np.any(fast[~lim, 2])
    if design == "h2=0":
        assert not exact.any()
    else:
        assert exact.any() and (~exact).any()


def test_voxel_count_does_not_depend_on_the_chunks():
    box = ws.Box((-1.0, -1.0, 0.0), (1.0, 1.0, 1.0))

    def ball(p):
        r = np.linalg.norm(p - [0.1, -0.2, 0.4], axis=1)
        return np.stack([r < 0.5, r < 0.3], axis=1)

    counts = [ws.voxel_count(ball, box, 0.04, chunk_points=n) for n in (700, 2500, 1 << 19)]
    for c in counts[1:]:
        np.testing.assert_array_equal(c.counts, counts[0].counts)
        np.testing.assert_array_equal(c.lo, counts[0].lo)
        np.testing.assert_array_equal(c.hi, counts[0].hi)
    assert counts[0].counts[0] > counts[0].counts[1] > 0


def test_stewart_clear_equals_the_clearance(params, rng):
    """Poses with and without touching legs: the bounded verdicts (spans, and groups of
    nearby poses) equal ``clearance > margin``."""
    layout = ws.StewartLayout()
    n = 60
    centre = rng.uniform([-0.3, -0.3, 0.75], [0.3, 0.3, 1.05], (n, 3))
    ang = rng.uniform(-1.2, 1.2, (n, 2))
    O = np.repeat(centre, 8, axis=0) + rng.normal(0, 0.01, (8 * n, 3))
    A = np.repeat(ang, 8, axis=0) + rng.normal(0, 0.01, (8 * n, 2))
    legs = stewart_legs(params, layout, O, ws.yaw_pitch(A[:, 0], A[:, 1]))
    groups = np.repeat(np.arange(n), 8)
    d = legs.clearance(params)
    for margin in (0.0, float(np.median(d[d > 0])) if (d > 0).any() else 0.0):
        ref = d > margin
        np.testing.assert_array_equal(legs.clear(params, margin), ref)
        np.testing.assert_array_equal(legs.clear(params, margin, groups), ref)
        assert ref.any() and (~ref).any()


def test_cell_groups_label_cells():
    P = np.array([[0.01, 0.01, 0.01], [0.03, 0.035, 0.039], [0.041, 0.0, 0.0], [-0.01, 0, 0]])
    g = cell_groups(P, 0.04)
    assert g[0] == g[1] and len(set(g.tolist())) == 3


def test_sections_equal_the_masks_everywhere(params):
    """The section's mask (evaluated only where the lengths are in stroke) equals the
    positional masks of every pixel."""
    layout = ws.StewartLayout()
    for z in (0.4, 0.83):
        sec = ws.positional_section(params, z, 0.01, limits=True)
        X, Y = np.meshgrid(sec.x, sec.y)
        P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)
        np.testing.assert_array_equal(sec.mask.ravel(), ws.positional_mask(params, P, limits=True))
        sp = ws.stewart_positional_section(params, layout, z, 0.01)
        ref = ws.stewart_positional_mask(params, layout, P)
        np.testing.assert_array_equal(sp.mask.ravel(), ref)
        assert sec.mask.any() and sp.mask.any()


def test_anchor_shells_only_skip_points_outside(params, rng, monkeypatch):
    """The necessary condition on the platform anchors' distances drops no point that the
    joint terms keep: the masks with and without it agree, with calibration deviations
    and leg offsets as well."""
    import dpra_pin.workspace.dpra as dpra_module

    changes = first_legs_deviations(rng)
    for d in (params, params.replace(**changes)):
        box = ws.positional_box(d)
        P = rng.uniform(box.lo, box.hi, (100_000, 3))
        fast = compute_positional_masks(d, P)
        with monkeypatch.context() as m:
            m.setattr(dpra_module, "_anchor_shells", lambda p, O, t: np.ones(O.shape[0], bool))
            slow = compute_positional_masks(d, P)
        np.testing.assert_array_equal(fast, slow)
        assert fast[:, 1].sum() > 1000
