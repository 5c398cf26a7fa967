"""A Stewart platform with the DPRA's leg parameters, for the paper's comparison (Fig. 9,
10): six legs between Base-1 and Platform-1 with the same radii, offset and strokes and
no central axis, in the layout of :class:`StewartLayout`."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..errors import InputError
from ..kinematics.geometry import leg_length, leg_terms
from ..params import Params
from ..validation import (
    as_matrix,
    as_vector,
    check_bool,
    check_instance,
    check_params,
    check_real,
)
from .budget import check_voxel_budget
from .grid import (
    CHUNK_POINTS,
    DEFAULT_ANGLE_STEP,
    DEFAULT_SECTION_STEP,
    DEFAULT_STEP,
    GROUP_PIXELS,
    GROUP_VOXELS,
    MAX_STEP,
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
    section_points,
)
from .stewart_legs import (
    StewartLayout,
    StewartLegs,
    stewart_anchors,
    stewart_leg_lengths,
    stewart_legs,
    yaw_pitch,
)

__all__ = [
    "StewartLayout",
    "StewartLegs",
    "stewart_anchors",
    "stewart_centre",
    "stewart_leg_lengths",
    "stewart_legs",
    "stewart_orientational_workspace",
    "stewart_orientational_workspaces",
    "stewart_positional_mask",
    "stewart_positional_section",
    "stewart_positional_workspace",
    "yaw_pitch",
]


def stewart_positional_mask(
    params: Params,
    layout: StewartLayout,
    points: np.ndarray,
    *,
    limits: bool = False,
    both: bool = False,
    interference: bool = False,
    cell: float | None = None,
) -> np.ndarray:
    """O3 (zero orientation) with all six legs valid and in the stroke ``L13``.

    With ``limits`` the legs' universal joints must also be within ``leg_u_limit`` and
    their spherical joints within ``sph13_cone_limit`` (the DPRA's leg limits); with
    ``interference`` no two legs may touch as well (:meth:`StewartLegs.clearance`).
    ``both`` returns every mask: strokes, limits and (with ``interference``)
    interference-free, (N, 2) or (N, 3).
    """
    check_params(params)
    P = as_matrix(points, 3, "points")
    out = np.zeros((P.shape[0], 3 if interference else 2), dtype=bool)
    base, plat = stewart_anchors(params, layout)
    idx = np.nonzero((P[:, 2] > 0.0) & ball_prefilter(params, P, base))[0]
    # leg by leg, the same lengths as stewart_legs (d = (O3 + p_k) - B_k per coordinate):
    # only points with every leg valid and in stroke get all the legs' terms
    xyz = P[idx].T
    for k in range(6):
        d = tuple(xyz[i] + plat[k, i] - base[k, i] for i in range(3))
        L, e = leg_length(np, params.cp, d)
        ok = (e > 0.0) & (params.L13_min <= L) & (params.L13_max >= L)
        idx, xyz = idx[ok], xyz[:, ok]
    out[idx, 0] = True
    if not (both or limits or interference):
        return out[:, 0]
    # the limits leg by leg too, as StewartLegs.within_limits has them (the platform
    # level: the cone is the angle of the leg's axis to ez, whose cosine is c1 c2)
    for k in range(6):
        d = tuple(xyz[i] + plat[k, i] - base[k, i] for i in range(3))
        u1, u2, _, e = leg_terms(np, params.cp, d, True)
        cone = np.arccos(np.clip(np.cos(u1) * np.cos(u2), -1.0, 1.0))
        ok = (np.abs(u1) <= params.leg_u_limit) & (np.abs(u2) <= params.leg_u_limit)
        ok &= (cone <= params.sph13_cone_limit) & (e > 0.0)
        idx, xyz = idx[ok], xyz[:, ok]
    out[idx, 1] = True
    if interference and idx.size:
        legs = stewart_legs(params, layout, P[idx])
        groups = None if cell is None else cell_groups(P[idx], cell)
        out[idx, 2] = legs.clear(params, 0.0, groups)
    if both:
        return out
    return out[:, 2] if interference else out[:, 1] if limits else out[:, 0]


def stewart_positional_workspace(
    params: Params,
    layout: StewartLayout | None = None,
    step: float = DEFAULT_STEP,
    *,
    progress: Callable[[float], None] | None = None,
    interference: bool = False,
    allow_long: bool = False,
) -> tuple[PositionalWorkspace, ...]:
    """Volume and extents of the SP's positional workspace (zero orientation).

    Returns:
        ``(strokes_only, with_leg_limits)`` from one sweep of :func:`positional_box`,
        and ``interference_free`` (no two legs touching) third with ``interference``.

    Raises:
        InputError: A bad ``step``, or one that gives more voxels than
            :data:`~.budget.MAX_QUICK_VOXELS` without ``allow_long``.
    """
    check_params(params)
    layout = StewartLayout() if layout is None else layout
    step = check_real(step, "step", MIN_STEP, MAX_STEP)
    box = positional_box(params)
    check_voxel_budget(box, step, check_bool(allow_long, "allow_long"))
    sweep = voxel_count(
        lambda p: stewart_positional_mask(
            params, layout, p, both=True, interference=interference, cell=GROUP_VOXELS * step
        ),
        box,
        step,
        chunk_points=cell_chunk(box, step),  # whole cells; small temporaries, faster
        progress=progress,
    )
    return tuple(positional_results(sweep, (False, True, True)[: 3 if interference else 2]))


def stewart_positional_section(
    params: Params,
    layout: StewartLayout | None,
    z: float,
    step: float = DEFAULT_SECTION_STEP,
    *,
    limits: bool = False,
    half_width: float | None = None,
) -> Section:
    """The section of the SP's positional workspace at height ``z`` (Fig. 9).

    With ``limits`` the leg universal-joint angles must be within ``leg_u_limit``; the
    curves S_i min / S_i max are those of the strokes in either case.
    """
    check_params(params)
    layout = StewartLayout() if layout is None else layout
    z, step, xs, ys, P = section_points(params, z, step, half_width)
    shape = (ys.size, xs.size)
    lengths = np.empty((6, P.shape[0]))
    mask = np.zeros(P.shape[0], dtype=bool)
    for lo in range(0, P.shape[0], CHUNK_POINTS // 16):
        sl = slice(lo, min(P.shape[0], lo + CHUNK_POINTS // 16))
        L, valid = stewart_leg_lengths(params, layout, P[sl])
        # only pixels with every leg valid and in stroke can be inside (the same lengths)
        cand = np.flatnonzero(np.all(valid & (params.L13_min <= L) & (params.L13_max >= L), 1))
        L[~valid] = np.nan
        lengths[:, sl] = L.T
        cand += lo
        if cand.size and limits:
            mask[cand] = stewart_positional_mask(params, layout, P[cand], limits=True)
        elif cand.size:
            # strokes only: the mask's stroke test is the one above (its ball prefilter a
            # necessary condition), with the platform above the base
            mask[cand] = P[cand, 2] > 0.0
    mask = mask.reshape(shape)
    lengths = lengths.reshape(6, *shape)
    curves = LevelCurves(xs, ys, lengths, params.L13_min, params.L13_max)
    return Section(
        z, step, xs, ys, mask, float(mask.sum()) * step * step, lengths, curves, "Stewart"
    )


def stewart_centre(params: Params, layout: StewartLayout | None = None, step: float = 1e-4):
    """A central position of the SP: on the z axis, midway along its reachable segment.

    Returns:
        ``(0, 0, z_c)`` (m), ``z_c`` the middle of the inside part of the z axis (zero
        orientation), scanned at ``step``.
    """
    check_params(params)
    layout = StewartLayout() if layout is None else layout
    zs = np.arange(step, positional_box(params).hi[2], step)
    P = np.stack([np.zeros_like(zs), np.zeros_like(zs), zs], axis=1)
    m = stewart_positional_mask(params, layout, P)
    if not m.any():
        raise InputError("layout", layout, "the SP reaches no point of the z axis")
    return np.array([0.0, 0.0, 0.5 * (zs[m].min() + zs[m].max())])


def _stewart_orientational_masks(params, layout, centre, step, interference: bool):
    check_params(params)
    layout = StewartLayout() if layout is None else layout
    check_instance(layout, StewartLayout, "layout", "a StewartLayout")
    c0 = stewart_centre(params, layout) if centre is None else as_vector(centre, 3, "centre")
    if np.max(np.abs(c0)) > 100.0:
        raise InputError("centre", centre, "coordinates must be within +-100 m")
    step, c = angle_grid(step)
    A, Bm = np.meshgrid(c, c)
    al, be = A.ravel(), Bm.ravel()
    lengths = np.empty((6, al.size))
    masks = np.zeros((3, al.size), dtype=bool)
    n = group_rows(c.size, CHUNK_POINTS // 32) * c.size  # whole rows of cells
    for lo in range(0, al.size, n):
        sl = slice(lo, min(al.size, lo + n))
        P = np.broadcast_to(c0, (al[sl].size, 3))
        R = yaw_pitch(al[sl], be[sl])
        # the lengths everywhere, the legs' other terms only where the strokes hold
        L, valid = stewart_leg_lengths(params, layout, P, R)
        strokes = np.all(valid & (params.L13_min <= L) & (params.L13_max >= L), axis=1)
        sel = np.flatnonzero(strokes)
        legs = stewart_legs(params, layout, P[sel], R[sel])
        inside = legs.within_limits(params)
        limits = np.zeros_like(strokes)
        limits[sel[inside]] = True
        free = limits.copy()
        if interference and inside.any():
            row, col = np.divmod(sel[inside] + lo, c.size)
            cells = (row // GROUP_PIXELS) * c.size + col // GROUP_PIXELS
            free[sel[inside]] = legs.subset(inside).clear(params, 0.0, cells)
        masks[:, sl] = strokes, limits, free
        L[~valid] = np.nan
        lengths[:, sl] = L.T
    return c0, step, c, A.shape, lengths, masks


def _stewart_orientational(params, c0, step, c, shape, lengths, mask) -> OrientationalWorkspace:
    return orientational_result(
        ("alpha", "beta"),
        step,
        c,
        c,
        mask.reshape(shape),
        lengths.reshape(6, *shape),
        params.L13_min,
        params.L13_max,
        tuple(c0),
        "Stewart",
    )


def stewart_orientational_workspace(
    params: Params,
    layout: StewartLayout | None = None,
    centre: Sequence[float] | None = None,
    step: float = DEFAULT_ANGLE_STEP,
    *,
    limits: bool = False,
    interference: bool = False,
) -> OrientationalWorkspace:
    """The SP's yaw-pitch ``(alpha, beta)`` region at a fixed platform centre (Fig. 10).

    ``R = Rz(alpha) Ry(beta)``, ``|alpha|, |beta| < 90 deg``; the legs as in
    :func:`stewart_legs`.

    Args:
        params: Design parameters.
        layout: Anchor layout.
        centre: O3 (m); default :func:`stewart_centre`.
        step: Pixel edge (rad).
        limits: Also require the legs' universal joints within ``leg_u_limit`` and their
            spherical joints within ``sph13_cone_limit``.
        interference: Also require that no two legs touch (implies ``limits``).
    """
    check_params(params)
    c0, step, c, shape, lengths, masks = _stewart_orientational_masks(
        params, layout, centre, step, interference
    )
    mask = masks[2] if interference else masks[1] if limits else masks[0]
    return _stewart_orientational(params, c0, step, c, shape, lengths, mask)


def stewart_orientational_workspaces(
    params: Params,
    layout: StewartLayout | None = None,
    centre: Sequence[float] | None = None,
    step: float = DEFAULT_ANGLE_STEP,
    *,
    interference: bool = True,
) -> tuple[OrientationalWorkspace, ...]:
    """The yaw-pitch workspaces (strokes only, with limits and, with ``interference``,
    interference-free) of :func:`stewart_orientational_workspace` from one computation
    of the grid."""
    interference = check_bool(interference, "interference")
    c0, step, c, shape, lengths, masks = _stewart_orientational_masks(
        params, layout, centre, step, interference
    )
    masks = masks if interference else masks[:2]
    return tuple(_stewart_orientational(params, c0, step, c, shape, lengths, m) for m in masks)
