"""The tool-point workspace: the set of tool points O6 that the DPRA reaches with the tool
frame {6} at one fixed orientation ``R6 = Rz(yaw) Ry(pitch) Rx(roll)``.

A point ``O6`` is inside (for that orientation) when the closed-form inverse kinematics
(:func:`~dpra_pin.kinematics.inverse_kinematics_batch`) has a solution (``O5_z > 0``,
``|theta2|, |theta4| < 90 deg``, ``theta3 > 0``, ``|theta5| < 90 deg``, every leg on its
positive root) with every actuator ``L1..L5, theta6`` in its stroke (*strokes only*);
*with limits* every joint limit of :mod:`dpra_pin.kinematics.limits` holds as well;
*interference-free* adds no collision among the links (:mod:`dpra_pin.model.collision`).
This is the region a user plans a task in (a grinding tool held at one attitude),
unlike the positional workspace of Platform-1's centre O3 (:mod:`.dpra`), where the
second mechanism stays at ``theta4 = theta5 = 0`` and the tool's orientation varies.

The swept box (:func:`tool_box`) follows from that of O3: ``O4 - O3 = (h2 + l2) z3`` with
``z3`` in the upper half space (``|theta1|, |theta2| < 90 deg``), ``|O5 - O4| = cp`` and
``O6 - O5 = d6 R6 ez``, fixed. Each point's O3 is first found by the cheap first steps
of the closed form and put to the ball test of legs 1-3 (:func:`o3_prefilter`); only
the points that pass are solved.
Lengths in m, angles in rad, volumes in m^3.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..kinematics import inverse_kinematics_batch, leg_joints_batch
from ..kinematics.limits import compute_within_limits
from ..model.collision import BatchCollision
from ..params import Params
from ..validation import as_matrix, as_vector, check_bool, check_params, check_real, reduce_angle
from .budget import check_voxel_budget
from .grid import (
    CHUNK_POINTS,
    DEFAULT_SECTION_STEP,
    DEFAULT_STEP,
    GROUP_VOXELS,
    MAX_STEP,
    MIN_STEP,
    Box,
    cell_chunk,
    cell_groups,
    level_curves,
    voxel_count,
)
from .regions import (
    PositionalWorkspace,
    Section,
    ball_prefilter,
    positional_box,
    positional_results,
    prefilter_slack,
    section_points,
)

__all__ = [
    "ToolWorkspace",
    "check_rpy",
    "compute_tool_masks",
    "compute_tool_workspace",
    "o3_prefilter",
    "tool_box",
    "tool_mask",
    "tool_rotation",
    "tool_section",
    "tool_workspace",
]


def check_rpy(rpy: object) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` (rad), each finite, reduced to ``(-pi, pi]``.

    Raises:
        InputError: Not three finite numbers, or an angle beyond 1000 rad.
    """
    v = as_vector(rpy, 3, "rpy").tolist()
    return tuple(reduce_angle(a, n) for a, n in zip(v, ("roll", "pitch", "yaw"), strict=True))


def tool_rotation(rpy: object) -> np.ndarray:
    """The tool orientation ``R6 = Rz(yaw) Ry(pitch) Rx(roll)`` (3, 3) of ``rpy`` (rad),
    as :func:`~dpra_pin.kinematics.pose_from_xyzrpy`."""
    return np.asarray(pin.rpy.rpyToMatrix(*check_rpy(rpy)), dtype=float)


def tool_box(params: Params, rotation: np.ndarray) -> Box:
    """A box that contains every O6 of the tool workspace at ``rotation`` (module
    docstring): that of O3 (:func:`~.regions.positional_box`) grown by ``h2 + l2 + cp``
    (upwards only for ``h2 + l2``, since ``z3`` points up), shifted by ``d6 R6 ez``."""
    base = positional_box(params)
    post, cp = params.h2 + params.l2, params.cp
    c = params.d6 * np.asarray(rotation, dtype=float)[:, 2]
    r = post + cp
    lo = (base.lo[0] - r + c[0], base.lo[1] - r + c[1], base.lo[2] - cp + c[2])
    hi = (base.hi[0] + r + c[0], base.hi[1] + r + c[1], base.hi[2] + r + c[2])
    return Box(lo, hi)


def compute_tool_masks(
    params: Params,
    points: np.ndarray,
    rotation: np.ndarray,
    collision: BatchCollision | None = None,
    *,
    want_theta: bool = False,
    cell: float | None = None,
):
    """The masks of O6 points (N, 3) at a checked ``rotation``: strokes only, with every
    limit and, with ``collision``, interference-free, shape (N, 2|3); with
    ``want_theta`` also the central joints (N, 6), NaN outside the strokes-only mask.
    With ``cell`` (m), the collision verdicts are those of the fast path of
    :meth:`~dpra_pin.model.collision.BatchCollision.compute_collision_free` over the
    cubic cells of that edge around the O6 points (the same verdicts, less work: the
    bounds use the configurations' own moves, whatever the grouping).
    """
    P = points
    N = P.shape[0]
    out = np.zeros((N, 2 if collision is None else 3), dtype=bool)
    theta_all = np.full((N, 6), np.nan) if want_theta else None
    idx = np.nonzero(o3_prefilter(params, P, rotation))[0]
    if idx.size:
        R = np.broadcast_to(rotation, (idx.size, 3, 3))
        ik = inverse_kinematics_batch(params, P[idx], R)
        ok = ik.in_stroke
        idx, theta = idx[ok], ik.central_joints[ok]
        out[idx, 0] = True
        if want_theta:
            theta_all[idx] = theta
        legs = leg_joints_batch(params, theta)
        lim = compute_within_limits(params, theta, legs)
        out[idx, 1] = lim
        if collision is not None and lim.any():
            q = collision.dm.assemble(theta[lim], legs[lim])
            groups = None if cell is None else cell_groups(P[idx[lim]], cell)
            out[idx[lim], 2] = collision.compute_collision_free(q, 0.0, groups)
    return (out, theta_all) if want_theta else out


def o3_prefilter(params: Params, points: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """A necessary condition for O6 points (N, 3) at ``rotation``, cheaper than the
    inverse kinematics: Platform-1's centre O3 that the first steps of the closed form
    give passes the ball test of legs 1-3 (:func:`~.regions.ball_prefilter`).

    With ``O5 = O6 - d6 R6 ez``, ``t1 = atan2(-O5_y, O5_z)`` and ``alpha = theta2 +
    theta4`` from ``Rx(t1)^T R6``: ``O4 = O5 - cp Rx(t1) Ry(alpha) ez`` and O3 lies on the
    ray from ``A1 = Rx(t1) cp ez`` through O4, ``h2 + l2`` short of O4 (module docstring
    of :mod:`dpra_pin.kinematics.inverse`).
    """
    R = rotation
    o5 = points - params.d6 * R[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        # sin, cos of t1 and of alpha = atan2(R02, c1 R22 - s1 R12) without trigonometry
        r = np.hypot(o5[:, 1], o5[:, 2])
        s1, c1 = -o5[:, 1] / r, o5[:, 2] / r
        m22 = c1 * R[2, 2] - s1 * R[1, 2]
        h = np.hypot(R[0, 2], m22)
        sa, ca = R[0, 2] / h, m22 / h
        cp = params.cp
        v = o5 - cp * np.stack([sa, -s1 * (ca + 1.0), c1 * (ca + 1.0)], axis=1)  # O4 - A1
        n = np.linalg.norm(v, axis=1)
        theta3 = n - params.h2 - params.l2  # |O3 - A1|
        o3 = v * (theta3 / n)[:, None]
        o3[:, 1] -= cp * s1
        o3[:, 2] += cp * c1
    ok = (o5[:, 2] > 0.0) & (theta3 > 0.0)
    ok[ok] = ball_prefilter(params, o3[ok], params.base1_anchors, prefilter_slack(params))
    return ok


def tool_mask(
    params: Params,
    points: object,
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
    *,
    limits: bool = False,
    collision: BatchCollision | None = None,
) -> np.ndarray:
    """Which tool points O6 (N, 3) (m) are inside the tool workspace at ``rpy`` (rad).

    Args:
        params: Design parameters.
        points: O6 in {0}, shape (N, 3) (m).
        rpy: The tool orientation (roll, pitch, yaw) (rad).
        limits: Also require every joint limit.
        collision: The batch collision model of ``params``: the interference-free mask.

    Raises:
        InputError: Malformed points or angles.
    """
    check_params(params)
    P = as_matrix(points, 3, "points")
    limits = check_bool(limits, "limits")
    out = compute_tool_masks(params, P, tool_rotation(rpy), collision)
    if collision is not None:
        return out[:, 2]
    return out[:, 1] if limits else out[:, 0]


@dataclass(frozen=True, eq=False)
class ToolWorkspace:
    """The tool-point workspace at one orientation.

    Attributes:
        rpy: ``(roll, pitch, yaw)`` of ``R6`` (rad).
        rotation: ``R6`` (3, 3).
        strokes_only, with_limits: Volume and extents of O6 (:class:`PositionalWorkspace`).
        interference_free: With limits and no collision, or ``None`` if not asked.
    """

    rpy: tuple[float, float, float]
    rotation: np.ndarray = field(repr=False)
    strokes_only: PositionalWorkspace
    with_limits: PositionalWorkspace
    interference_free: PositionalWorkspace | None = None


def tool_workspace(
    params: Params,
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
    step: float = DEFAULT_STEP,
    *,
    interference: bool = False,
    progress: Callable[[float], None] | None = None,
    allow_long: bool = False,
) -> ToolWorkspace:
    """Volume and extents of the tool-point workspace at ``rpy``, by voxel counting.

    Args:
        params: Design parameters.
        rpy: The tool orientation (roll, pitch, yaw) (rad).
        step: Voxel edge (m).
        interference: Also the interference-free workspace (slower).
        progress: Called with the fraction done.
        allow_long: Sweep more than :data:`~.budget.MAX_QUICK_VOXELS` voxels.

    Raises:
        InputError: Bad angles, a bad ``step`` or one beyond the voxel budget.
    """
    check_params(params)
    R = tool_rotation(rpy)
    step = check_real(step, "step", MIN_STEP, MAX_STEP)
    interference = check_bool(interference, "interference")
    check_voxel_budget(tool_box(params, R), step, check_bool(allow_long, "allow_long"))
    collision = None
    if interference:
        from .dpra import collision_model

        collision = collision_model(params)
    return compute_tool_workspace(params, check_rpy(rpy), step, collision, progress)


def compute_tool_workspace(
    params: Params,
    rpy: tuple[float, float, float],
    step: float,
    collision: BatchCollision | None = None,
    progress: Callable[[float], None] | None = None,
) -> ToolWorkspace:
    """:func:`tool_workspace` for checked arguments."""
    R = tool_rotation(rpy)
    box = tool_box(params, R)
    sweep = voxel_count(
        lambda p: compute_tool_masks(params, p, R, collision, cell=GROUP_VOXELS * step),
        box,
        step,
        chunk_points=cell_chunk(box, step),
        progress=progress,
    )
    flags = (False, True, True) if collision is not None else (False, True)
    res = positional_results(sweep, flags)
    return ToolWorkspace(rpy, R, res[0], res[1], res[2] if len(res) > 2 else None)


def tool_section(
    params: Params,
    z: float,
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
    step: float = DEFAULT_SECTION_STEP,
    *,
    limits: bool = False,
    half_width: float | None = None,
) -> Section:
    """The section of the tool workspace at height ``z`` of O6, with the curves where a
    leg length reaches a stroke end (legs 1-5).

    Raises:
        InputError: Bad ``z``, ``step``, ``half_width`` or angles.
    """
    check_params(params)
    limits = check_bool(limits, "limits")
    rpy = check_rpy(rpy)
    R = tool_rotation(rpy)
    if half_width is None:
        half_width = max(abs(tool_box(params, R).lo[0]), tool_box(params, R).hi[0])
    z, step, xs, ys, P = section_points(params, z, step, half_width)
    shape = (ys.size, xs.size)
    mask = np.zeros(P.shape[0], dtype=bool)
    lengths = np.full((5, P.shape[0]), np.nan)
    for lo in range(0, P.shape[0], CHUNK_POINTS):
        sl = slice(lo, min(P.shape[0], lo + CHUNK_POINTS))
        mask[sl] = compute_tool_masks(params, P[sl], R)[:, 1 if limits else 0]
        ik = inverse_kinematics_batch(params, P[sl], np.broadcast_to(R, (P[sl].shape[0], 3, 3)))
        lengths[:, sl] = ik.actuators[:, :5].T
    lengths = lengths.reshape(5, *shape)
    curves = level_curves(xs, ys, lengths[:3], params.L13_min, params.L13_max)
    curves.update(level_curves(xs, ys, lengths[3:], params.L45_min, params.L45_max, first=4))
    mask = mask.reshape(shape)
    area = float(mask.sum()) * step * step
    label = "DPRA tool O6 at rpy (" + ", ".join(f"{math.degrees(a):.0f}" for a in rpy) + ") deg"
    return Section(z, step, xs, ys, mask, area, lengths, curves, label)
