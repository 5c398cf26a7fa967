"""The DPRA's workspaces (paper section 5): the positional workspace of Platform-1's
centre O3 (legs 1-3, Fig. 7, 11) and the orientational workspace of ``(theta4, theta5)``
(legs 4-5, Fig. 8, 12); definitions in :mod:`dpra_pin.workspace`."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..collision import BatchCollision
from ..errors import InputError
from ..kinematics import leg_joints_batch, leg_lengths_batch
from ..kinematics.inputs import as_vector
from ..limits import within_limits
from ..params import Params, check_params
from ..validation import check_bool
from .grid import (
    CHUNK_POINTS,
    DEFAULT_ANGLE_STEP,
    DEFAULT_SECTION_STEP,
    DEFAULT_STEP,
    angle_grid,
    as_points,
    check_step,
    level_curves,
    voxel_count,
)
from .regions import (
    OrientationalWorkspace,
    PositionalWorkspace,
    Section,
    ball_prefilter,
    orientational_result,
    positional_box,
    positional_results,
    prefilter_slack,
    section_points,
)

__all__ = [
    "central_from_platform1_batch",
    "collision_model",
    "orientational_workspace",
    "orientational_workspaces",
    "positional_mask",
    "positional_section",
    "positional_workspace",
]

_HALF_PI = 0.5 * math.pi


def central_from_platform1_batch(params: Params, points: np.ndarray):
    """Central joints ``(theta1, theta2, theta3)`` that put Platform-1's centre at O3.

    From ``O3 = Rx(t1) (cp ez + Ry(t2) t3 ez)`` (Eq. 7): the bracket has no y component,
    so ``t1 = atan2(-O3_y, O3_z)`` and ``Rx(-t1) O3 = (t3 sin t2, 0, cp + t3 cos t2)``
    with ``Rx(-t1) O3 = (O3_x, 0, n)``, ``n = hypot(O3_y, O3_z)``:
    ``t2 = atan2(O3_x, n - cp)``, ``t3 = hypot(O3_x, n - cp)``.

    Args:
        params: Design parameters.
        points: O3 in {0}, shape (N, 3) (m).

    Returns:
        ``(theta, valid)``: ``theta`` (N, 3) and the mask where the solution has
        ``|t1| < 90 deg`` (``O3_z > 0``) and ``|t2| < 90 deg`` (``n > cp``), which also
        gives ``t3 > 0``.
    """
    check_params(params)
    P = as_points(points)
    x, y, z = P[:, 0], P[:, 1], P[:, 2]
    n = np.hypot(y, z)
    e = n - params.cp
    theta = np.empty((P.shape[0], 3))
    theta[:, 0] = np.arctan2(-y, z)
    theta[:, 1] = np.arctan2(x, e)
    theta[:, 2] = np.hypot(x, e)
    return theta, (z > 0.0) & (e > 0.0)


def positional_mask(
    params: Params,
    points: np.ndarray,
    *,
    limits: bool = False,
    both: bool = False,
    collision: BatchCollision | None = None,
) -> np.ndarray:
    """Which O3 are inside the DPRA's positional workspace (module docstring).

    Args:
        params: Design parameters.
        points: O3 in {0}, shape (N, 3) (m).
        limits: Also require every joint limit (:mod:`dpra_pin.limits`, the second
            mechanism at ``theta4 = theta5 = theta6 = 0``).
        both: Return every mask: strokes only, strokes + limits and, with
            ``collision``, interference-free (limits and no collision), shape (N, 2|3).
        collision: The batch collision model (of a model built from ``params``); with it
            and without ``both``, the interference-free mask.

    Returns:
        Boolean mask (N,), or (N, 2) or (N, 3) with ``both``.
    """
    check_params(params)
    P = as_points(points)
    N = P.shape[0]
    out = np.zeros((N, 2 if collision is None else 3), dtype=bool)
    slack = prefilter_slack(params)
    idx = np.nonzero(ball_prefilter(params, P, params.base1_anchors, slack))[0]
    theta3, valid = central_from_platform1_batch(params, P[idx])
    idx, theta3 = idx[valid], theta3[valid]
    theta = np.zeros((idx.size, 6))
    theta[:, :3] = theta3
    legs = leg_joints_batch(params, theta)
    L, u2 = legs[:, :3, 2], legs[:, :3, 1]
    # in stroke, with each second U-joint angle inside (-90, 90) deg: the positive root
    ok = np.all((params.L13_min <= L) & (params.L13_max >= L) & (np.abs(u2) < _HALF_PI), axis=1)
    out[idx, 0] = ok
    idx, theta, legs = idx[ok], theta[ok], legs[ok]
    lim = within_limits(params, theta, legs)
    out[idx, 1] = lim
    if collision is not None:
        q = collision.dm.configuration(theta[lim], legs[lim])
        out[idx[lim], 2] = collision.collision_free(q) if q.shape[0] else False
    if both:
        return out
    if collision is not None:
        return out[:, 2]
    return out[:, 1] if limits else out[:, 0]


def positional_workspace(
    params: Params,
    step: float = DEFAULT_STEP,
    *,
    progress: Callable[[float], None] | None = None,
    interference: bool = False,
) -> tuple[PositionalWorkspace, ...]:
    """Volume and extents of the DPRA's positional workspace, by voxel counting.

    One sweep of :func:`positional_box` gives every mask: strokes only, strokes + every
    joint limit and, with ``interference``, the paper's "excluding the regions of
    interferences": limits and no collision among the links (:mod:`dpra_pin.collision`,
    the second mechanism at ``theta4 = theta5 = 0``). Height and width are the extents
    of the inside voxel centres plus one step (the voxels' own size).

    Returns:
        ``(strokes_only, with_limits)``, or ``(strokes_only, with_limits,
        interference_free)`` with ``interference``.

    Raises:
        InputError: A bad ``step``.
    """
    check_params(params)
    step = check_step(step)
    interference = check_bool(interference, "interference")
    collision = collision_model(params) if interference else None
    sweep = voxel_count(
        lambda p: positional_mask(params, p, both=True, collision=collision),
        positional_box(params),
        step,
        progress=progress,
    )
    flags = (False, True, True) if interference else (False, True)
    return tuple(positional_results(sweep, flags))


def collision_model(params: Params) -> BatchCollision:
    from ..model import load

    return BatchCollision(load(params))


def positional_section(
    params: Params,
    z: float,
    step: float = DEFAULT_SECTION_STEP,
    *,
    limits: bool = False,
    half_width: float | None = None,
) -> Section:
    """The section of the DPRA's positional workspace at height ``z`` (Fig. 7).

    Args:
        params: Design parameters.
        z: Height of the plane (m).
        step: Pixel edge (m).
        limits: Also require the passive joint limits.
        half_width: Half width of the square grid (m); default that of
            :func:`positional_box`.

    Raises:
        InputError: Non-finite ``z`` or a bad ``step``.
    """
    check_params(params)
    z, step, xs, ys, P = section_points(params, z, step, half_width)
    shape = (ys.size, xs.size)
    mask = np.zeros(P.shape[0], dtype=bool)
    lengths = np.full((3, P.shape[0]), np.nan)
    for lo in range(0, P.shape[0], CHUNK_POINTS):
        sl = slice(lo, min(P.shape[0], lo + CHUNK_POINTS))
        mask[sl] = positional_mask(params, P[sl], limits=limits)
        theta3, valid = central_from_platform1_batch(params, P[sl])
        theta = np.zeros((theta3.shape[0], 6))
        theta[:, :3] = theta3
        L = leg_lengths_batch(params, theta)[:, :3].T
        L[:, ~valid] = np.nan
        lengths[:, sl] = L
    lengths = lengths.reshape(3, *shape)
    curves = level_curves(xs, ys, lengths, params.L13_min, params.L13_max)
    mask = mask.reshape(shape)
    return Section(z, step, xs, ys, mask, float(mask.sum()) * step * step, lengths, curves)


def _orientational_masks(params: Params, theta123, step: float, interference: bool):
    """The grid, leg lengths and masks (strokes, limits, interference-free or ``None``)
    of the orientational workspace at ``theta123``."""
    check_params(params)
    t123 = as_vector(theta123, 3, "theta123").tolist()
    if not (all(abs(v) < _HALF_PI for v in t123[:2]) and 0.0 < t123[2] <= 100.0):
        raise InputError(
            "theta123", theta123, "needs |theta1|, |theta2| < 90 deg and 0 < theta3 <= 100 m"
        )
    step, c = angle_grid(step)
    A, Bm = np.meshgrid(c, c)
    theta = np.zeros((A.size, 6))
    theta[:, :3] = t123
    theta[:, 3] = A.ravel()
    theta[:, 4] = Bm.ravel()
    legs = leg_joints_batch(params, theta)
    L = legs[:, 3:, 2].T.copy()
    positive = np.abs(legs[:, 3:, 1]).T < _HALF_PI  # the positive root, as for legs 1-3
    L[~positive] = np.nan
    strokes = np.all(positive & (params.L45_min <= L) & (params.L45_max >= L), axis=0)
    limits = strokes.copy()
    limits[strokes] = within_limits(params, theta[strokes], legs[strokes])
    free = None
    if interference:
        free = limits.copy()
        if free.any():
            bc = collision_model(params)
            free[free] = bc.collision_free(bc.dm.configuration(theta[free], legs[free]))
    return t123, step, c, A.shape, L, (strokes, limits, free)


def _orientational(params, t123, step, c, shape, L, mask) -> OrientationalWorkspace:
    return orientational_result(
        ("theta4", "theta5"),
        step,
        c,
        c,
        mask.reshape(shape),
        L.reshape(2, *shape),
        params.L45_min,
        params.L45_max,
        t123,
        "DPRA",
        first=4,
    )


def orientational_workspace(
    params: Params,
    theta123: Sequence[float] = (0.0, 0.0, 0.9),
    step: float = DEFAULT_ANGLE_STEP,
    *,
    limits: bool = False,
    interference: bool = False,
) -> OrientationalWorkspace:
    """The ``(theta4, theta5)`` region of the DPRA (Fig. 8) with Platform-1 at ``theta123``.

    The leg joints are :func:`~dpra_pin.kinematics.leg_joints_batch` of the full
    central joints ``(theta1, theta2, theta3, theta4, theta5, 0)``.

    Args:
        params: Design parameters.
        theta123: ``(theta1, theta2, theta3)`` of the central axis (rad, rad, m).
        step: Pixel edge (rad).
        limits: Also require every joint limit (:mod:`dpra_pin.limits`).
        interference: Also require no collision among the links (implies ``limits``).

    Raises:
        InputError: A bad ``step`` or ``theta123``.
    """
    check_params(params)
    limits = check_bool(limits, "limits")
    interference = check_bool(interference, "interference")
    t123, step, c, shape, L, (s, lim, free) = _orientational_masks(
        params, theta123, step, interference
    )
    mask = free if interference else lim if limits else s
    return _orientational(params, t123, step, c, shape, L, mask)


def orientational_workspaces(
    params: Params,
    theta123: Sequence[float] = (0.0, 0.0, 0.9),
    step: float = DEFAULT_ANGLE_STEP,
) -> tuple[OrientationalWorkspace, OrientationalWorkspace, OrientationalWorkspace]:
    """The three orientational workspaces of :func:`orientational_workspace` (strokes
    only, with limits, interference-free) from one computation of the grid."""
    t123, step, c, shape, L, masks = _orientational_masks(params, theta123, step, True)
    return tuple(_orientational(params, t123, step, c, shape, L, m) for m in masks)
