"""The tool-point workspace (O6 at a fixed orientation) against independent computations:
the scalar inverse kinematics point by point, Pinocchio's distances, and the volume of the
forward map ``(theta1, theta2, theta3) -> O6`` (the reference chain) integrated with its
Jacobian determinant."""

import math

import numpy as np
import pinocchio as pin
import pytest
from reference import Rx, Ry, central_chain

from dpra_pin.errors import InputError, OutOfStrokeError, UnreachablePoseError
from dpra_pin.kinematics import inverse_kinematics, leg_joints
from dpra_pin.kinematics.limits import within_limits
from dpra_pin.model.collision import BatchCollision, clearance
from dpra_pin.workspace import tool

RPYS = [(0.0, 0.0, 0.0), (0.0, -0.3, 0.0), (0.2, 0.1, 0.5)]


def _scalar_inside(params, p, R):
    """(strokes, limits) of one O6 by the scalar inverse kinematics."""
    try:
        ik = inverse_kinematics(params, (p, R))
    except (UnreachablePoseError, OutOfStrokeError):
        return False, False
    th = ik.central_joints
    return True, bool(within_limits(params, th, leg_joints(params, th)))


def _near_workspace_points(params, rpy, rng, n):
    """Points spread over (and around) the with-limits tool workspace at ``rpy``."""
    w = tool.tool_workspace(params, rpy, 0.05)
    lo, hi = w.strokes_only.lo - 0.1, w.strokes_only.hi + 0.1
    return rng.uniform(lo, hi, size=(n, 3))


@pytest.mark.parametrize("rpy", RPYS)
def test_tool_masks_equal_the_scalar_inverse_kinematics(params, rng, rpy):
    P = _near_workspace_points(params, rpy, rng, 600)
    R = pin.rpy.rpyToMatrix(*rpy)
    strokes = tool.tool_mask(params, P, rpy)
    limits = tool.tool_mask(params, P, rpy, limits=True)
    ref = np.array([_scalar_inside(params, p, R) for p in P])
    assert 25 < ref[:, 1].sum() < 575  # both kinds of point are tested
    assert np.array_equal(strokes, ref[:, 0])
    assert np.array_equal(limits, ref[:, 1])


@pytest.mark.slow
def test_interference_free_mask_agrees_with_pinocchio_distances(params, dm, rng):
    rpy = (0.0, -0.3, 0.0)
    R = pin.rpy.rpyToMatrix(*rpy)
    P = _near_workspace_points(params, rpy, rng, 300)
    limits = tool.tool_mask(params, P, rpy, limits=True)
    P = P[limits][:40]
    free = tool.tool_mask(params, P, rpy, collision=BatchCollision(dm))
    for p, f in zip(P, free, strict=True):
        th = inverse_kinematics(params, (p, R)).central_joints
        q = dm.configuration(th, leg_joints(params, th))
        assert f == (clearance(dm, q).min_distance > 0.0)


def _forward_o6(params, t1, t2, t3, R):
    """O6 of central joints (t1, t2, t3) with the tool at R: theta4..6 from
    ``R3^T R = Ry(t4) Rx(t5) Rz(t6)``, the position from the reference chain."""
    R3 = Rx(t1) @ Ry(t2)
    M = R3.T @ R
    t4 = math.atan2(M[0, 2], M[2, 2])
    t5 = math.atan2(-M[1, 2], math.hypot(M[0, 2], M[2, 2]))
    t6 = math.atan2(M[1, 0], M[1, 1])
    th = [t1, t2, t3, t4, t5, t6]
    return th, central_chain(params, th)["tool"][1]


@pytest.mark.slow
@pytest.mark.parametrize("rpy", [(0.0, 0.0, 0.0), (0.0, -0.3, 0.0)])
def test_volume_with_limits_equals_the_integral_over_central_joints(params, rpy):
    """Vol = integral of |det dO6/d(t1, t2, t3)| over the central joints within every
    limit (the map is one-to-one there: the closed form has one solution), by the
    midpoint rule on a grid of the limits' box; the voxel count must agree."""
    R = pin.rpy.rpyToMatrix(*rpy)
    lim = params.theta12_limit
    n12, n3 = 40, 12
    h12, h3 = 2 * lim / n12, (params.theta3_max - params.theta3_min) / n3
    a = -lim + (np.arange(n12) + 0.5) * h12
    c = params.theta3_min + (np.arange(n3) + 0.5) * h3
    total, eps = 0.0, 1e-6
    for t1 in a:
        for t2 in a:
            for t3 in c:
                th, _ = _forward_o6(params, t1, t2, t3, R)
                if not within_limits(params, th, leg_joints(params, th)):
                    continue
                cols = []
                for k in range(3):
                    d = np.zeros(3)
                    d[k] = eps
                    cols.append(
                        (
                            _forward_o6(params, *(np.array([t1, t2, t3]) + d), R)[1]
                            - _forward_o6(params, *(np.array([t1, t2, t3]) - d), R)[1]
                        )
                        / (2 * eps)
                    )
                total += abs(np.linalg.det(np.column_stack(cols))) * h12 * h12 * h3
    vox = tool.tool_workspace(params, rpy, 0.02).with_limits.volume
    assert total > 0.1
    assert abs(vox - total) < 0.02 * total, (vox, total)


def test_every_tool_point_maps_into_the_o3_workspace(params, rng):
    """Consistency with O3's workspace: the O3 of every inside O6 is inside O3's
    strokes-only positional workspace (legs 1-3 are checked in both)."""
    from dpra_pin.workspace import positional_mask

    rpy = (0.0, -0.3, 0.0)
    R = pin.rpy.rpyToMatrix(*rpy)
    P = _near_workspace_points(params, rpy, rng, 300)
    inside = tool.tool_mask(params, P, rpy)
    O3 = []
    for p in P[inside]:
        th = inverse_kinematics(params, (p, R)).central_joints
        O3.append(central_chain(params, th)["platform_1"][1])
    assert len(O3) > 20
    assert positional_mask(params, np.array(O3)).all()


def test_section_area_is_its_pixel_count(params):
    rpy = (0.0, -0.3, 0.0)
    sec = tool.tool_section(params, 1.6, rpy, 0.02)
    X, Y = np.meshgrid(sec.x, sec.y)
    P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, 1.6)], axis=1)
    ref = tool.tool_mask(params, P, rpy).reshape(X.shape)
    assert np.array_equal(sec.mask, ref) and sec.mask.any()
    assert sec.area == pytest.approx(ref.sum() * 0.02**2)
    assert {k[0] for k in sec.curves} == {1, 2, 3, 4, 5}


def test_tool_box_contains_the_workspace(params):
    for rpy in RPYS:
        w = tool.tool_workspace(params, rpy, 0.05)
        box = tool.tool_box(params, tool.tool_rotation(rpy))
        s = w.strokes_only
        assert np.all(s.lo - 0.05 > np.array(box.lo)) and np.all(s.hi + 0.05 < np.array(box.hi))


@pytest.mark.parametrize(
    "kwargs",
    [
        {"rpy": (0.0, 0.0)},
        {"rpy": (0.0, math.nan, 0.0)},
        {"rpy": (0.0, 2000.0, 0.0)},
        {"step": 0.0},
        {"step": 1.0},
        {"step": 0.002},
        {"interference": "yes"},
    ],
)
def test_bad_arguments_raise_input_error(params, kwargs):
    with pytest.raises(InputError):
        tool.tool_workspace(params, **{"rpy": (0.0, 0.0, 0.0), "step": 0.05, **kwargs})


@pytest.mark.parametrize("h2", [0.0, pytest.param(None, marks=pytest.mark.slow)])
def test_grouped_tool_verdicts_equal_the_exact_path(params, h2):
    """The tool sweep's grouped collision verdicts (cells of O6 points) equal the exact
    path (every pair's distance, no grouping) point by point, on a design whose housings
    collide everywhere (h2 = 0) and on the default design."""
    from dpra_pin.model.robot import load
    from dpra_pin.workspace.grid import GROUP_VOXELS, cell_centres

    d = params if h2 is None else params.replace(h2=h2)
    bc = BatchCollision(load(d))
    R = tool.tool_rotation((0.0, -0.3, 0.0))
    box = tool.tool_box(d, R)
    axes = [cell_centres(a, b, 0.05) for a, b in zip(box.lo, box.hi, strict=True)]
    P = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    step = 0.05
    fast = tool.compute_tool_masks(d, P, R, bc, cell=GROUP_VOXELS * step)
    slow = tool.compute_tool_masks(d, P, R, bc)
    np.testing.assert_array_equal(fast, slow)
    assert fast[:, 1].any()
    assert fast[:, 2].any() == (h2 is None)
