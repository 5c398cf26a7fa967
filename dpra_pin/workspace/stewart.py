"""A Stewart platform with the DPRA's leg parameters, for the paper's comparison (Fig. 9,
10): six legs between Base-1 and Platform-1 with the same radii, offset and strokes and
no central axis, in the layout of :class:`StewartLayout`."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np

from ..errors import InputError
from ..kinematics.geometry import leg_length, leg_terms
from ..kinematics.xp import ARRAY
from ..model.collision import segment_distance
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
    MAX_STEP,
    MIN_STEP,
    angle_grid,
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
    section_points,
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


@dataclass(frozen=True)
class StewartLayout:
    """Where the six legs of the comparison Stewart platform attach (assumed).

    The paper says only that the SP's legs are "installed between Base-1 and Platform-1
    without a central axis" with the DPRA's leg parameters. This is the usual
    semi-regular hexagon layout: with ``phi_k = phi0 + k 120 deg`` (k = 0, 1, 2), base
    anchors on the circle of radius ``rB1`` at ``phi_k -+ beta_B`` and platform anchors on
    the circle of radius ``rP1`` at ``phi_k +- 60 deg -+ beta_P``; leg ``2k + 1`` joins
    ``phi_k + beta_B`` to ``phi_k + 60 deg - beta_P``, leg ``2k + 2`` joins
    ``phi_k - beta_B`` to ``phi_k - 60 deg + beta_P``. ``beta_B = beta_P = 0`` is the 3-3
    octahedral platform (anchors merged in pairs, platform rotated 60 deg); ``beta_B = 0``,
    ``beta_P = 60 deg`` doubles each of the DPRA's legs 1-3.

    Attributes:
        beta_B: Half angle between the two base anchors of a pair (rad), 15 deg.
        beta_P: Half angle between the two platform anchors of a pair (rad), 15 deg.
        phi0: Azimuth of the first base pair (rad), 0 (so the pairs sit at the DPRA's
            leg azimuths 0, 120, 240 deg).
    """

    beta_B: float = math.radians(15.0)
    beta_P: float = math.radians(15.0)
    phi0: float = 0.0

    def __post_init__(self) -> None:
        for name in ("beta_B", "beta_P", "phi0"):
            v = check_real(getattr(self, name), name)
            object.__setattr__(self, name, v)
        for name in ("beta_B", "beta_P"):
            if not 0.0 <= getattr(self, name) <= math.radians(60.0) + 1e-12:
                raise InputError(name, getattr(self, name), "must be in [0, 60] deg")

    def as_dict(self) -> dict[str, float]:
        return {
            "beta_B_rad": self.beta_B,
            "beta_P_rad": self.beta_P,
            "phi0_rad": self.phi0,
            "beta_B_deg": math.degrees(self.beta_B),
            "beta_P_deg": math.degrees(self.beta_P),
            "phi0_deg": math.degrees(self.phi0),
        }


def stewart_anchors(params: Params, layout: StewartLayout) -> tuple[np.ndarray, np.ndarray]:
    """Base anchors in {0} and platform anchors in the platform frame, each (6, 3)."""
    check_params(params)
    base, plat = [], []
    sixty = math.radians(60.0)
    for k in range(3):
        phi = layout.phi0 + k * 2.0 * math.pi / 3.0
        for sign in (1.0, -1.0):
            a = phi + sign * layout.beta_B
            b = phi + sign * (sixty - layout.beta_P)
            base.append((params.rB1 * math.cos(a), params.rB1 * math.sin(a), 0.0))
            plat.append((params.rP1 * math.cos(b), params.rP1 * math.sin(b), 0.0))
    return np.array(base), np.array(plat)


def yaw_pitch(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """``R = Rz(alpha) Ry(beta)`` (yaw about z, then pitch about the moving y), (N, 3, 3)."""
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    R = np.zeros((np.size(alpha), 3, 3))
    R[:, 0, 0] = ca * cb
    R[:, 0, 1] = -sa
    R[:, 0, 2] = ca * sb
    R[:, 1, 0] = sa * cb
    R[:, 1, 1] = ca
    R[:, 1, 2] = sa * sb
    R[:, 2, 0] = -sb
    R[:, 2, 2] = cb
    return R


@dataclass(frozen=True, eq=False)
class StewartLegs:
    """The six legs of the SP at N platform poses (see :func:`stewart_legs`).

    Attributes:
        lengths: ``L`` (N, 6), m.
        valid: The positive root holds, ``sqrt(d_y^2 + d_z^2) > cp`` (N, 6).
        u1, u2: Universal-joint angles (N, 6), rad.
        cone: Angle between each leg's axis and the platform normal ``R ez`` at its
            spherical joint (N, 6), rad.
        cross: The u2 axis point of each leg ``B + Rx(u1) cp ez`` (N, 6, 3), m.
        axis: Each leg's unit axis ``Rx(u1) Ry(u2) ez`` (N, 6, 3).
    """

    lengths: np.ndarray
    valid: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    cone: np.ndarray
    cross: np.ndarray
    axis: np.ndarray

    def within_limits(self, params: Params) -> np.ndarray:
        """Every leg with its universal joint within ``leg_u_limit`` and its spherical
        joint within ``sph13_cone_limit`` (the DPRA's legs 1-3 limits), (N,)."""
        ok = (np.abs(self.u1) <= params.leg_u_limit) & (np.abs(self.u2) <= params.leg_u_limit)
        ok &= self.cone <= params.sph13_cone_limit
        return np.all(ok & self.valid, axis=1)

    def clearance(self, params: Params) -> np.ndarray:
        """Smallest distance between two legs (N,), m: each leg is the DPRA's leg
        geometry, a cylinder capsule from its u2 axis point (radius
        ``visual_leg_radius``, length ``visual_cylinder_length``) and a rod capsule from
        the tip back by ``L13_min - visual_leg_radius - visual_rod_radius`` (radius
        ``visual_rod_radius``)."""
        rl, rr = params.visual_leg_radius, params.visual_rod_radius
        tip = self.cross + self.axis * self.lengths[..., None]
        segs = (
            (self.cross, self.cross + self.axis * params.visual_cylinder_length, rl),
            (tip - self.axis * (params.L13_min - rl - rr), tip, rr),
        )
        best = np.full(self.lengths.shape[0], np.inf)
        k, m = np.triu_indices(6, 1)
        for a0, a1, ra in segs:
            for b0, b1, rb in segs:
                d = segment_distance(a0[:, k], a1[:, k], b0[:, m], b1[:, m]) - ra - rb
                best = np.minimum(best, d.min(axis=1))
        return best

    def subset(self, sel) -> StewartLegs:
        """The legs at the poses ``sel`` (an index or a mask of the first axis)."""
        return StewartLegs(*(getattr(self, f.name)[sel] for f in fields(self)))

    def clear(self, params: Params, margin: float = 0.0) -> np.ndarray:
        """``clearance(params) > margin`` (N,), with less work: the two capsules of a leg
        lie on its axis, within the segment from ``cross + s_lo axis`` to
        ``cross + s_hi axis`` that spans both, so the distance between two legs' spans,
        less the larger radius twice, bounds all four capsule distances from below;
        only the pairs of legs that bound does not prove apart get them."""
        rl, rr = params.visual_leg_radius, params.visual_rod_radius
        L = self.lengths[..., None]
        rod = params.L13_min - rl - rr
        s_lo = np.minimum(0.0, L - rod)
        s_hi = np.maximum(params.visual_cylinder_length, L)
        lo, hi = self.cross + self.axis * s_lo, self.cross + self.axis * s_hi
        k, m = np.triu_indices(6, 1)
        span = segment_distance(lo[:, k], hi[:, k], lo[:, m], hi[:, m]) - 2.0 * max(rl, rr)
        n, p = np.nonzero(span <= margin)
        free = np.ones(self.lengths.shape[0], dtype=bool)
        if n.size:
            ka, kb = k[p], m[p]
            tip = self.cross[n] + self.axis[n] * L[n]
            cross, axis = self.cross[n], self.axis[n]
            segs = (
                (cross, cross + axis * params.visual_cylinder_length, rl),
                (tip - axis * rod, tip, rr),
            )
            rows = np.arange(n.size)
            best = np.full(n.size, np.inf)
            for a0, a1, ra in segs:
                for b0, b1, rb in segs:
                    d = segment_distance(a0[rows, ka], a1[rows, ka], b0[rows, kb], b1[rows, kb])
                    best = np.minimum(best, d - ra - rb)
            free[n[best <= margin]] = False
        return free


def stewart_legs(
    params: Params,
    layout: StewartLayout,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
) -> StewartLegs:
    """The SP's legs: ``d_k = O3 + R p_k - B_k`` in {0} and the DPRA's offset
    universal-joint model of legs 1-3, ``d = Rx(u1) (cp ez + Ry(u2) L ez)``
    (:func:`~dpra_pin.kinematics.geometry.leg_terms`; the positive root, valid while
    ``sqrt(d_y^2 + d_z^2) > cp``).

    Args:
        params: Design parameters (rB1, rP1, cp, the leg geometry).
        layout: Anchor layout.
        positions: Platform centres O3, (N, 3) (m).
        rotations: Platform orientations (N, 3, 3); ``None`` is the identity.
    """
    check_params(params)
    P = as_matrix(positions, 3, "points")
    base, plat = stewart_anchors(params, layout)
    if rotations is None:
        tips = P[:, None, :] + plat[None, :, :]
        normal = np.broadcast_to([0.0, 0.0, 1.0], (P.shape[0], 3))
    else:
        tips = P[:, None, :] + np.einsum("nij,kj->nki", rotations, plat)
        normal = rotations[:, :, 2]
    d = tips - base[None, :, :]
    u1, u2, L, e = leg_terms(ARRAY, params.cp, (d[..., 0], d[..., 1], d[..., 2]), True)
    s1, c1, s2, c2 = np.sin(u1), np.cos(u1), np.sin(u2), np.cos(u2)
    axis = np.stack([s2, -s1 * c2, c1 * c2], axis=-1)
    cross = base[None, :, :] + params.cp * np.stack([0.0 * s1, -s1, c1], axis=-1)
    cone = np.arccos(np.clip(np.einsum("nki,ni->nk", axis, normal), -1.0, 1.0))
    return StewartLegs(L, e > 0.0, u1, u2, cone, cross, axis)


def stewart_leg_lengths(
    params: Params,
    layout: StewartLayout,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
    *,
    u_limit: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Leg lengths of the SP and the mask of valid legs (see :func:`stewart_legs`).

    Args:
        params: Design parameters (rB1, rP1, cp).
        layout: Anchor layout.
        positions: Platform centres O3, (N, 3) (m).
        rotations: Platform orientations (N, 3, 3); ``None`` is the identity.
        u_limit: If given, a leg is valid only with ``|u1|, |u2| <= u_limit`` (rad).

    Returns:
        ``(L (N, 6), valid (N, 6))``.
    """
    check_params(params)
    if u_limit is None and rotations is None:  # the lengths alone, as stewart_legs has them
        P = as_matrix(positions, 3, "points")
        base, plat = stewart_anchors(params, layout)
        d = P[:, None, :] + plat[None, :, :] - base[None, :, :]
        L, e = leg_length(np, params.cp, (d[..., 0], d[..., 1], d[..., 2]))
        return L, e > 0.0
    legs = stewart_legs(params, layout, positions, rotations)
    valid = legs.valid.copy()
    if u_limit is not None:
        valid &= (np.abs(legs.u1) <= u_limit) & (np.abs(legs.u2) <= u_limit)
    return legs.lengths, valid


def stewart_positional_mask(
    params: Params,
    layout: StewartLayout,
    points: np.ndarray,
    *,
    limits: bool = False,
    both: bool = False,
    interference: bool = False,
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
    # leg by leg, the same lengths as stewart_legs: only points with every leg valid
    # and in stroke get all the legs' terms
    for k in range(6):
        d = P[idx] + plat[k] - base[k]
        L, e = leg_length(np, params.cp, (d[:, 0], d[:, 1], d[:, 2]))
        idx = idx[(e > 0.0) & (params.L13_min <= L) & (params.L13_max >= L)]
    legs = stewart_legs(params, layout, P[idx])
    inside = legs.valid & (params.L13_min <= legs.lengths) & (params.L13_max >= legs.lengths)
    ok = np.all(inside, axis=1)
    out[idx, 0] = ok
    lim = ok & legs.within_limits(params)
    out[idx, 1] = lim
    if interference:
        sel = np.flatnonzero(lim)
        if sel.size:
            out[idx[sel], 2] = legs.subset(sel).clear(params)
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
    check_voxel_budget(positional_box(params), step, check_bool(allow_long, "allow_long"))
    sweep = voxel_count(
        lambda p: stewart_positional_mask(params, layout, p, both=True, interference=interference),
        positional_box(params),
        step,
        chunk_points=CHUNK_POINTS // 4,  # smaller temporaries, faster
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
    for lo in range(0, P.shape[0], CHUNK_POINTS // 4):
        sl = slice(lo, min(P.shape[0], lo + CHUNK_POINTS // 4))
        L, valid = stewart_leg_lengths(params, layout, P[sl])
        # only pixels with every leg valid and in stroke can be inside (the same lengths)
        cand = np.flatnonzero(np.all(valid & (params.L13_min <= L) & (params.L13_max >= L), 1))
        L[~valid] = np.nan
        lengths[:, sl] = L.T
        if cand.size:
            cand += lo
            mask[cand] = stewart_positional_mask(params, layout, P[cand], limits=limits)
    mask = mask.reshape(shape)
    lengths = lengths.reshape(6, *shape)
    curves = level_curves(xs, ys, lengths, params.L13_min, params.L13_max)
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
    n = CHUNK_POINTS // 8
    for lo in range(0, al.size, n):
        sl = slice(lo, min(al.size, lo + n))
        P = np.broadcast_to(c0, (al[sl].size, 3))
        R = yaw_pitch(al[sl], be[sl])
        legs = stewart_legs(params, layout, P, R)
        L, valid = legs.lengths.copy(), legs.valid
        strokes = np.all(valid & (params.L13_min <= L) & (params.L13_max >= L), axis=1)
        limits = strokes & legs.within_limits(params)
        free = limits.copy()
        if interference and free.any():
            free[free] = legs.subset(free).clear(params)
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
