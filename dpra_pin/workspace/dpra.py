"""The DPRA's workspaces (paper section 5): the positional workspace of Platform-1's
centre O3 (legs 1-3, Fig. 7, 11) and the orientational workspace of ``(theta4, theta5)``
(legs 4-5, Fig. 8, 12); definitions in :mod:`dpra_pin.workspace`."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..errors import InputError
from ..kinematics import leg_joints_batch
from ..kinematics.geometry import (
    constants,
    first_leg_joint_terms,
    first_leg_lengths,
    second_leg_joint_terms,
)
from ..kinematics.limits import compute_within_limits
from ..kinematics.xp import ARRAY
from ..model.collision import BatchCollision
from ..params import Params
from ..validation import as_matrix, as_vector, check_bool, check_params, check_real
from .budget import check_voxel_budget
from .grid import (
    CHUNK_POINTS,
    DEFAULT_ANGLE_STEP,
    DEFAULT_SECTION_STEP,
    DEFAULT_STEP,
    GROUP_PIXELS,
    GROUP_VOXELS,
    MAX_ANGLE_STEP,
    MAX_STEP,
    MIN_ANGLE_STEP,
    MIN_STEP,
    LevelCurves,
    angle_grid,
    cell_chunk,
    cell_groups,
    group_rows,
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
    "DEFAULT_THETA123",
    "GROUP_VOXELS",
    "central_from_platform1",
    "central_from_platform1_batch",
    "collision_model",
    "compute_orientational_workspaces",
    "compute_positional_masks",
    "compute_positional_workspace",
    "orientational_workspace",
    "orientational_workspaces",
    "positional_mask",
    "positional_section",
    "positional_workspace",
]

_HALF_PI = 0.5 * math.pi
#: Platform-1's central joints ``(theta1, theta2, theta3)`` (rad, rad, m) at which the
#: orientational workspace is computed by default: upright, 0.9 m up.
DEFAULT_THETA123 = (0.0, 0.0, 0.9)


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
    return central_from_platform1(params, as_matrix(points, 3, "points"))


def central_from_platform1(params: Params, points: np.ndarray):
    """:func:`central_from_platform1_batch` for checked points (N, 3)."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    n = np.hypot(y, z)
    e = n - params.cp
    theta = np.empty((points.shape[0], 3))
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
        limits: Also require every joint limit (:mod:`dpra_pin.kinematics.limits`, the second
            mechanism at ``theta4 = theta5 = theta6 = 0``).
        both: Return every mask: strokes only, strokes + limits and, with
            ``collision``, interference-free (limits and no collision), shape (N, 2|3).
        collision: The batch collision model (of a model built from ``params``); with it
            and without ``both``, the interference-free mask.

    Returns:
        Boolean mask (N,), or (N, 2) or (N, 3) with ``both``.
    """
    check_params(params)
    P = as_matrix(points, 3, "points")
    out = compute_positional_masks(params, P, collision)
    if both:
        return out
    if collision is not None:
        return out[:, 2]
    return out[:, 1] if limits else out[:, 0]


def _anchor_shells(params: Params, O3: np.ndarray, theta3: np.ndarray) -> np.ndarray:
    """A necessary condition for legs 1-3 in stroke, cheaper than their joint terms: the
    platform anchor ``P_i = O3 + Rx(t1) Ry(t2) p_i`` within ``L - cp .. L + cp`` of
    ``B_i`` (the offset joint: ``|d|^2 = L^2 + cp^2 + 2 cp L cos(u2)``) for a true length
    ``L`` (reading plus offset) in the stroke, 1 um of slack for the rounding. The sines
    and cosines of ``t1``, ``t2`` come from O3 without trigonometry
    (:func:`central_from_platform1`: ``t1 = atan2(-y, z)``, ``t2 = atan2(x, n - cp)``
    with ``n = hypot(y, z)``, ``t3 = hypot(x, n - cp) > 0``), a relative rounding of
    1e-16 that the slack covers."""
    x, y, z = O3[:, 0], O3[:, 1], O3[:, 2]
    n = np.hypot(y, z)
    s1, c1 = -y / n, z / n
    t3 = theta3[:, 2]
    s2, c2 = x / t3, (n - params.cp) / t3
    ok = np.ones(O3.shape[0], dtype=bool)
    for (px, py, pz), B, off in zip(
        params.platform1_anchors, params.base1_anchors, params.leg_offsets[:3], strict=True
    ):
        vx, vz = c2 * px + s2 * pz, c2 * pz - s2 * px
        dx = O3[:, 0] + vx - B[0]
        dy = O3[:, 1] + c1 * py - s1 * vz - B[1]
        dz = O3[:, 2] + s1 * py + c1 * vz - B[2]
        r2 = dx * dx + dy * dy + dz * dz
        lo = max(params.L13_min + off - params.cp - 1e-6, 0.0)
        hi = params.L13_max + off + params.cp + 1e-6
        ok &= (r2 >= lo * lo) & (r2 <= hi * hi)
    return ok


def _in_strokes(params: Params, L: np.ndarray, u2: np.ndarray) -> np.ndarray:
    """Legs 1-3 (readings ``L``, second U-joint angles ``u2``, (N, 3)) in stroke, with
    each ``u2`` inside (-90, 90) deg: the positive root. Shape (N,)."""
    return np.all((params.L13_min <= L) & (params.L13_max >= L) & (np.abs(u2) < _HALF_PI), axis=1)


def _legs_at_zero_second(params: Params, theta3: np.ndarray) -> np.ndarray:
    """:func:`~dpra_pin.kinematics.leg_joints_batch` (N, 5, 3) at ``(theta3, 0, 0, 0)``:
    legs 1-3 per point, legs 4-5 (which depend on ``theta4 = theta5 = 0`` only) once."""
    legs = np.empty((theta3.shape[0], 5, 3))
    t = np.ascontiguousarray(theta3.T)
    for i, leg in enumerate(first_leg_joint_terms(ARRAY, constants(params), *t)):
        for j in range(3):
            legs[:, i, j] = leg[j]
    legs[:, 3:] = leg_joints_batch(params, np.zeros((1, 6)))[:, 3:]
    return legs


def compute_positional_masks(
    params: Params,
    points: np.ndarray,
    collision: BatchCollision | None = None,
    cell: float | None = None,
    *,
    limits: bool = True,
) -> np.ndarray:
    """:func:`positional_mask` with ``both`` for checked points (N, 3): strokes only,
    with the limits and, with ``collision``, interference-free, shape (N, 2|3).

    With ``cell`` (m), the collision verdicts are those of the fast path of
    :meth:`~dpra_pin.model.collision.BatchCollision.compute_collision_free` over the
    cells of that edge (the same verdicts, less work). Without ``limits`` (and
    ``collision``) only the first column, strokes only, is computed (the others are
    false)."""
    P = points
    N = P.shape[0]
    out = np.zeros((N, 2 if collision is None else 3), dtype=bool)
    slack = prefilter_slack(params)
    idx = np.nonzero(ball_prefilter(params, P, params.base1_anchors, slack))[0]
    theta3, valid = central_from_platform1(params, P[idx])
    idx, theta3 = idx[valid], theta3[valid]
    near = _anchor_shells(params, P[idx], theta3)
    idx, theta3 = idx[near], theta3[near]
    theta = np.zeros((idx.size, 6))
    theta[:, :3] = theta3
    legs = _legs_at_zero_second(params, theta3)
    ok = _in_strokes(params, legs[:, :3, 2], legs[:, :3, 1])
    out[idx, 0] = ok
    if not limits:
        return out
    idx, theta, legs = idx[ok], theta[ok], legs[ok]
    lim = compute_within_limits(params, theta, legs)
    out[idx, 1] = lim
    if collision is not None:
        q = collision.dm.assemble(theta[lim], legs[lim])
        groups = None if cell is None else cell_groups(P[idx[lim]], cell)
        out[idx[lim], 2] = collision.compute_collision_free(q, 0.0, groups)
    return out


def positional_workspace(
    params: Params,
    step: float = DEFAULT_STEP,
    *,
    progress: Callable[[float], None] | None = None,
    interference: bool = False,
    allow_long: bool = False,
) -> tuple[PositionalWorkspace, ...]:
    """Volume and extents of the DPRA's positional workspace, by voxel counting.

    One sweep of :func:`positional_box` gives every mask: strokes only, strokes + every
    joint limit and, with ``interference``, the paper's "excluding the regions of
    interferences": limits and no collision among the links (:mod:`dpra_pin.model.collision`,
    the second mechanism at ``theta4 = theta5 = 0``). Height and width are the extents
    of the inside voxel centres plus one step (the voxels' own size).

    Returns:
        ``(strokes_only, with_limits)``, or ``(strokes_only, with_limits,
        interference_free)`` with ``interference``.

    Args:
        allow_long: Sweep more than :data:`~.budget.MAX_QUICK_VOXELS` voxels (a step
            below about 6 mm: many minutes, hours at 1 mm).

    Raises:
        InputError: A bad ``step``, or one that gives more voxels than
            :data:`~.budget.MAX_QUICK_VOXELS` without ``allow_long``.
    """
    check_params(params)
    step = check_real(step, "step", MIN_STEP, MAX_STEP)
    interference = check_bool(interference, "interference")
    check_voxel_budget(positional_box(params), step, check_bool(allow_long, "allow_long"))
    collision = collision_model(params) if interference else None
    return compute_positional_workspace(params, step, collision, progress)


def compute_positional_workspace(
    params: Params,
    step: float,
    collision: BatchCollision | None = None,
    progress: Callable[[float], None] | None = None,
) -> tuple[PositionalWorkspace, ...]:
    """:func:`positional_workspace` for a checked step; with ``collision`` (of a model of
    ``params``) the interference-free workspace third."""
    cell = GROUP_VOXELS * step
    box = positional_box(params)
    sweep = voxel_count(
        lambda p: compute_positional_masks(params, p, collision, cell),
        box,
        step,
        chunk_points=cell_chunk(box, step),
        progress=progress,
    )
    flags = (False, True, True) if collision is not None else (False, True)
    return tuple(positional_results(sweep, flags))


def collision_model(params: Params) -> BatchCollision:
    from ..model.robot import load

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
    limits = check_bool(limits, "limits")
    z, step, xs, ys, P = section_points(params, z, step, half_width)
    shape = (ys.size, xs.size)
    mask = np.zeros(P.shape[0], dtype=bool)
    lengths = np.full((3, P.shape[0]), np.nan)
    n = CHUNK_POINTS // 16
    k = constants(params)
    tol = 1e-9  # m: the lengths of the masks and of the curves agree far better
    for lo in range(0, P.shape[0], n):
        sl = slice(lo, min(P.shape[0], lo + n))
        theta3, valid = central_from_platform1(params, P[sl])
        L = np.array(first_leg_lengths(k, *np.ascontiguousarray(theta3.T)))  # as leg_lengths_batch
        L[:, ~valid] = np.nan
        lengths[:, sl] = L
        # only pixels with every length in its stroke can be inside
        near = valid & np.all((params.L13_min - tol <= L) & (L <= params.L13_max + tol), axis=0)
        cand = np.flatnonzero(near)
        if cand.size and limits:
            mask[cand + lo] = compute_positional_masks(params, P[cand + lo])[:, 1]
        elif cand.size:
            # strokes only: the candidates' legs 1-3 as compute_positional_masks has them
            # (its prefilters are necessary conditions, and valid holds)
            legs = first_leg_joint_terms(ARRAY, k, *np.ascontiguousarray(theta3[cand].T))
            L3 = np.stack([leg[2] for leg in legs], axis=1)
            u2 = np.stack([leg[1] for leg in legs], axis=1)
            mask[cand + lo] = _in_strokes(params, L3, u2)
    lengths = lengths.reshape(3, *shape)
    curves = LevelCurves(xs, ys, lengths, params.L13_min, params.L13_max)
    mask = mask.reshape(shape)
    return Section(z, step, xs, ys, mask, float(mask.sum()) * step * step, lengths, curves)


def _check_theta123(theta123: object) -> list[float]:
    t123 = as_vector(theta123, 3, "theta123").tolist()
    if not (all(abs(v) < _HALF_PI for v in t123[:2]) and 0.0 < t123[2] <= 100.0):
        raise InputError(
            "theta123", theta123, "needs |theta1|, |theta2| < 90 deg and 0 < theta3 <= 100 m"
        )
    return t123


def _orientational_masks(params: Params, t123, step: float, collision):
    """The grid, leg lengths and masks (strokes, limits, interference-free or ``None``)
    of the orientational workspace at ``t123`` (checked inputs), a block of rows of the
    grid at a time; the collision verdicts by cells of ``GROUP_PIXELS`` pixels."""
    step, c = angle_grid(step)
    shape = (c.size, c.size)
    n = c.size * c.size
    L = np.empty((2, n))
    masks = np.zeros((3, n), dtype=bool)
    rows = group_rows(c.size, CHUNK_POINTS // 16)
    k = constants(params)
    # legs 1-3 depend on t123 alone: their joints once (those of leg_joints_batch)
    first = leg_joints_batch(params, np.array([[*t123, 0.0, 0.0, 0.0]]))[:, :3]
    for r0 in range(0, c.size, rows):
        r1 = min(c.size, r0 + rows)
        sl = slice(r0 * c.size, r1 * c.size)
        ib, ia = np.divmod(np.arange(sl.start, sl.stop), c.size)  # theta5 row, theta4 column
        t4, t5 = c[ia], c[ib]
        second = second_leg_joint_terms(ARRAY, k, t4, t5)
        Lc = np.stack([leg[2] for leg in second])
        positive = np.abs(np.stack([leg[1] for leg in second])) < _HALF_PI  # as for legs 1-3
        Lc[~positive] = np.nan
        L[:, sl] = Lc
        strokes = np.all(positive & (params.L45_min <= Lc) & (params.L45_max >= Lc), axis=0)
        # the central joints and the five legs' joints (N, 5, 3) where the strokes hold
        theta = np.zeros((int(strokes.sum()), 6))
        theta[:, :3] = t123
        theta[:, 3], theta[:, 4] = t4[strokes], t5[strokes]
        legs = np.empty((theta.shape[0], 5, 3))
        legs[:, :3] = first
        for i, leg in enumerate(second):
            legs[:, 3 + i] = np.stack([v[strokes] for v in leg[:3]], axis=1)
        limits = strokes.copy()
        limits[strokes] = compute_within_limits(params, theta, legs)
        masks[0, sl], masks[1, sl] = strokes, limits
        if collision is not None and limits.any():
            inside = limits[strokes]
            q = collision.dm.assemble(theta[inside], legs[inside])
            cells = (ib[limits] // GROUP_PIXELS) * c.size + ia[limits] // GROUP_PIXELS
            free = limits.copy()
            free[limits] = collision.compute_collision_free(q, 0.0, cells)
            masks[2, sl] = free
    free = masks[2] if collision is not None else None
    return t123, step, c, shape, L, (masks[0], masks[1], free)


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
    theta123: Sequence[float] = DEFAULT_THETA123,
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
        limits: Also require every joint limit (:mod:`dpra_pin.kinematics.limits`).
        interference: Also require no collision among the links (implies ``limits``).

    Raises:
        InputError: A bad ``step`` or ``theta123``.
    """
    check_params(params)
    limits = check_bool(limits, "limits")
    interference = check_bool(interference, "interference")
    t123 = _check_theta123(theta123)
    step = check_real(step, "angle step", MIN_ANGLE_STEP, MAX_ANGLE_STEP)
    collision = collision_model(params) if interference else None
    t123, step, c, shape, L, (s, lim, free) = _orientational_masks(params, t123, step, collision)
    mask = free if interference else lim if limits else s
    return _orientational(params, t123, step, c, shape, L, mask)


def orientational_workspaces(
    params: Params,
    theta123: Sequence[float] = DEFAULT_THETA123,
    step: float = DEFAULT_ANGLE_STEP,
    *,
    interference: bool = True,
) -> tuple[OrientationalWorkspace, ...]:
    """The orientational workspaces of :func:`orientational_workspace` (strokes only,
    with limits and, with ``interference``, interference-free) from one computation of
    the grid."""
    check_params(params)
    t123 = _check_theta123(theta123)
    step = check_real(step, "angle step", MIN_ANGLE_STEP, MAX_ANGLE_STEP)
    collision = collision_model(params) if check_bool(interference, "interference") else None
    return compute_orientational_workspaces(params, t123, step, collision)


def compute_orientational_workspaces(
    params: Params,
    theta123: Sequence[float],
    step: float,
    collision: BatchCollision | None = None,
) -> tuple[OrientationalWorkspace, ...]:
    """The orientational workspaces (strokes only, with limits and, with ``collision``,
    interference-free) from one grid, for checked inputs."""
    t123, step, c, shape, L, masks = _orientational_masks(params, list(theta123), step, collision)
    return tuple(_orientational(params, t123, step, c, shape, L, m) for m in masks if m is not None)
