"""Workspaces of the DPRA (paper, section 5, Fig. 7-12) and of a comparable Stewart platform.

* Positional workspace (Fig. 7, 11): the set of Platform-1 centres ``O3`` that legs 1-3
  reach with ``L1..L3`` inside their strokes. ``O3 -> (theta1, theta2, theta3)`` is closed
  form (:func:`central_from_platform1_batch`); the leg lengths are those of
  :func:`~dpra_pin.paper_kinematics.leg_lengths_batch`. Its volume is counted on voxels
  (:func:`voxel_count`, generic in the predicate), its sections at a height ``z`` on
  pixels (:func:`positional_section`), with the curves ``S_i min`` / ``S_i max`` where
  ``L_i`` equals a stroke end.
* Orientational workspace (Fig. 8, 12): the ``(theta4, theta5)`` region that legs 4-5
  reach with ``L4, L5`` in their strokes (:func:`orientational_workspace`). Legs 4-5
  live in {2} and {5}, so the region does not depend on where Platform-1 is.
* A Stewart platform (Fig. 9, 10): six legs between Base-1 and Platform-1 with the same
  radii, offset and strokes and no central axis, in the layout of :class:`StewartLayout`.

Definitions (also in ``docs/workspace.md``):

* A point ``O3`` is *inside* the DPRA's positional workspace when ``O3_z > 0`` (so
  ``|theta1| < 90 deg``), ``sqrt(O3_y^2 + O3_z^2) > cp`` (``|theta2| < 90 deg``), every leg
  1-3 has its second universal-joint angle inside ``(-90, 90) deg`` (the positive root of
  ``L(d)``, as in :func:`~dpra_pin.paper_kinematics.inverse_kinematics`) and
  ``L13_min <= L_i <= L13_max``. With ``limits=True`` the passive joint limits of
  :class:`~dpra_pin.params.Params` are required as well: ``|theta1|, |theta2| <=
  theta12_limit``, ``theta3_min <= theta3 <= theta3_max``, ``|leg{i}_u1|, |leg{i}_u2| <=
  leg_u_limit``.
* The orientational workspace is the set of ``(theta4, theta5)`` with ``|theta4|,
  |theta5| < 90 deg``, the second universal-joint angle of legs 4-5 inside ``(-90, 90)
  deg`` and ``L45_min <= L4, L5 <= L45_max``; with ``limits=True`` also ``|theta4|,
  |theta5| <= theta45_limit`` and ``|leg{i}_u1|, |leg{i}_u2| <= leg_u_limit``.
* The Stewart platform's orientation is ``R = Rz(alpha) Ry(beta)``: yaw ``alpha`` about
  the base z axis, then pitch ``beta`` about the rotated y axis.

All lengths are in m, angles in rad, volumes in m^3, areas in m^2 or rad^2.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .collision import BatchCollision, segment_distance
from .errors import InputError
from .limits import within_limits
from .paper_kinematics import (
    leg_joints_batch,
    leg_lengths_batch,
)
from .params import Params

__all__ = [
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_SECTION_STEP",
    "DEFAULT_STEP",
    "MAX_POINTS",
    "MIN_STEP",
    "Box",
    "OrientationalWorkspace",
    "PositionalWorkspace",
    "Progress",
    "Section",
    "StewartLayout",
    "StewartLegs",
    "VoxelCount",
    "central_from_platform1_batch",
    "check_step",
    "orientational_workspace",
    "positional_box",
    "positional_mask",
    "positional_section",
    "positional_workspace",
    "stewart_anchors",
    "stewart_centre",
    "stewart_leg_lengths",
    "stewart_legs",
    "stewart_orientational_workspace",
    "stewart_positional_mask",
    "stewart_positional_section",
    "stewart_positional_workspace",
    "voxel_count",
    "voxel_volume",
    "yaw_pitch",
]

#: Default voxel edge of the volume sweep (m).
DEFAULT_STEP = 0.01
#: Default pixel edge of a section (m).
DEFAULT_SECTION_STEP = 0.002
#: Default pixel edge of the orientational grids (rad): 0.25 deg.
DEFAULT_ANGLE_STEP = math.radians(0.25)
#: Smallest accepted voxel or pixel edge (m); below it a sweep of the DPRA's box takes
#: hours.
MIN_STEP = 1e-3
#: Largest number of grid points a single sweep may have.
MAX_POINTS = 6_000_000_000
#: Points evaluated at once: bounds the temporaries to a few hundred MB.
CHUNK_POINTS = 1 << 19

_HALF_PI = 0.5 * math.pi


# ------------------------------------------------------------------------------------
# progress bar and input checks
# ------------------------------------------------------------------------------------


class Progress:
    """A one-line progress bar on stderr, shown only once a sweep has run ``delay`` s.

    Call it with the fraction done (0..1); :meth:`close` ends the line if one was drawn.
    """

    def __init__(self, label: str, *, delay: float = 1.0, stream=None, width: int = 30):
        self.label = label
        self.delay = delay
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.start = time.perf_counter()
        self.shown = False
        self._last = -1.0

    def __call__(self, fraction: float) -> None:
        now = time.perf_counter()
        elapsed = now - self.start
        if elapsed < self.delay or (now - self._last < 0.1 and fraction < 1.0):
            return
        self._last = now
        n = round(self.width * min(max(fraction, 0.0), 1.0))
        eta = elapsed * (1.0 - fraction) / fraction if fraction > 0 else float("nan")
        self.stream.write(
            f"\r{self.label} [{'#' * n}{'.' * (self.width - n)}] {100 * fraction:5.1f}% "
            f"{elapsed:6.1f} s, eta {eta:6.1f} s"
        )
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def check_step(step: float, what: str = "step", minimum: float = MIN_STEP) -> float:
    """Validate a grid step: finite, positive and not absurdly small.

    Raises:
        InputError: The step is not a finite number >= ``minimum``.
    """
    try:
        value = float(step)
    except (TypeError, ValueError):
        raise InputError(what, step, "must be a number") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(what, step, "must be a finite number > 0")
    if value < minimum:
        raise InputError(what, step, f"is absurdly small (must be >= {minimum:g})")
    return value


def _finite(value: float, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(what, value, "must be a number") from None
    if not math.isfinite(v):
        raise InputError(what, value, "must be finite")
    return v


def _points(points: object) -> np.ndarray:
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3:
        raise InputError("points", points, f"must have shape (N, 3), got {P.shape}")
    return P


# ------------------------------------------------------------------------------------
# generic voxel counting
# ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Box:
    """An axis-aligned box ``lo <= p <= hi`` (m)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def __post_init__(self) -> None:
        lo = tuple(_finite(v, "box.lo") for v in self.lo)
        hi = tuple(_finite(v, "box.hi") for v in self.hi)
        if len(lo) != 3 or len(hi) != 3 or not all(a < b for a, b in zip(lo, hi, strict=True)):
            raise InputError("box", (self.lo, self.hi), "needs 3 coordinates with lo < hi")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @property
    def volume(self) -> float:
        return math.prod(b - a for a, b in zip(self.lo, self.hi, strict=True))


def _centres(lo: float, hi: float, step: float) -> np.ndarray:
    """Cell centres ``lo + (i + 1/2) step`` of a grid covering ``[lo, hi]``.

    The cells start at ``lo``, so a face of the set on the box's lower face (the
    ``z = 0`` plane of the workspaces) is counted exactly.
    """
    n = max(1, math.ceil((hi - lo) / step - 1e-9))
    return lo + (np.arange(n) + 0.5) * step


@dataclass(frozen=True, eq=False)
class VoxelCount:
    """Result of :func:`voxel_count`.

    Attributes:
        step: Voxel edge (m).
        shape: Grid shape ``(nx, ny, nz)``.
        n_points: Voxels evaluated.
        counts: Voxels inside, one per mask the predicate returns.
        volumes: ``counts * step^3`` (m^3).
        lo, hi: Per mask, the smallest and largest coordinates of the inside voxel
            centres, shape (k, 3) (NaN for an empty mask).
        elapsed: Wall time of the sweep (s).
    """

    step: float
    shape: tuple[int, int, int]
    n_points: int
    counts: np.ndarray
    volumes: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    elapsed: float

    @property
    def volume(self) -> float:
        """Volume of the first mask (m^3)."""
        return float(self.volumes[0])

    @property
    def points_per_second(self) -> float:
        return self.n_points / self.elapsed if self.elapsed > 0 else float("inf")


def voxel_count(
    predicate: Callable[[np.ndarray], np.ndarray],
    box: Box,
    step: float,
    *,
    chunk_points: int = CHUNK_POINTS,
    progress: Callable[[float], None] | None = None,
) -> VoxelCount:
    """Count the voxels of a box whose centres satisfy ``predicate``.

    The grid has cells of edge ``step`` covering ``box`` (rounded up, centred on it). The
    points are generated and evaluated ``chunk_points`` at a time (one z layer, or a
    block of its rows), so memory stays bounded whatever the step.

    Args:
        predicate: Maps points (M, 3) to a boolean mask (M,) or several masks (M, k).
        box: The box to sweep; it must contain the set.
        step: Voxel edge (m), > 0.
        chunk_points: Points per evaluation.
        progress: Called with the fraction done after each chunk.

    Returns:
        Counts, volumes and extents per mask, time and size of the sweep.

    Raises:
        InputError: ``step`` not finite and > 0, or a grid beyond :data:`MAX_POINTS`.
    """
    step = _finite(step, "step")
    if step <= 0.0:
        raise InputError("step", step, "must be > 0")
    xs, ys, zs = (_centres(a, b, step) for a, b in zip(box.lo, box.hi, strict=True))
    nx, ny, nz = xs.size, ys.size, zs.size
    n_total = nx * ny * nz
    if n_total > MAX_POINTS:
        raise InputError("step", step, f"gives {n_total:.3g} voxels (limit {MAX_POINTS:.3g})")
    rows = max(1, min(ny, chunk_points // nx))
    counts = None
    lo = hi = None
    done = 0
    t0 = time.perf_counter()
    pts = np.empty((rows * nx, 3))
    for z in zs:
        for j0 in range(0, ny, rows):
            j1 = min(ny, j0 + rows)
            m = (j1 - j0) * nx
            p = pts[:m]
            p[:, 0] = np.tile(xs, j1 - j0)
            p[:, 1] = np.repeat(ys[j0:j1], nx)
            p[:, 2] = z
            mask = np.asarray(predicate(p), dtype=bool)
            if mask.ndim == 1:
                mask = mask[:, None]
            if counts is None:
                k = mask.shape[1]
                counts = np.zeros(k, dtype=np.int64)
                lo = np.full((k, 3), np.inf)
                hi = np.full((k, 3), -np.inf)
            counts += np.count_nonzero(mask, axis=0)
            for c in range(mask.shape[1]):
                if mask[:, c].any():
                    sel = p[mask[:, c]]
                    lo[c] = np.minimum(lo[c], sel.min(axis=0))
                    hi[c] = np.maximum(hi[c], sel.max(axis=0))
            done += m
            if progress is not None:
                progress(done / n_total)
    elapsed = time.perf_counter() - t0
    empty = counts == 0
    lo[empty] = np.nan
    hi[empty] = np.nan
    return VoxelCount(
        step, (nx, ny, nz), n_total, counts, counts * step**3, lo, hi, max(elapsed, 1e-12)
    )


def voxel_volume(
    predicate: Callable[[np.ndarray], np.ndarray], box: Box, step: float, **kwargs
) -> float:
    """Volume (m^3) of ``{p in box : predicate(p)}`` by voxel counting (first mask)."""
    return voxel_count(predicate, box, step, **kwargs).volume


def _pixel_grid(half_width: float, step: float):
    """Pixel centres symmetric about 0, covering ``[-half_width, half_width]``."""
    n = math.ceil(half_width / step - 1e-9)
    c = (np.arange(-n, n) + 0.5) * step
    return c, c


def _contours(x: np.ndarray, y: np.ndarray, values: np.ndarray, level: float) -> list:
    """Curves where ``values`` (ny, nx; NaN = undefined) equals ``level``: (M, 2) arrays."""
    import contourpy  # matplotlib's contouring engine

    z = np.ma.masked_invalid(values)
    gen = contourpy.contour_generator(x, y, z, line_type=contourpy.LineType.Separate)
    return [np.asarray(c) for c in gen.lines(level) if len(c) > 1]


# ------------------------------------------------------------------------------------
# DPRA: positional workspace (legs 1-3)
# ------------------------------------------------------------------------------------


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
    P = _points(points)
    x, y, z = P[:, 0], P[:, 1], P[:, 2]
    n = np.hypot(y, z)
    e = n - params.cp
    theta = np.empty((P.shape[0], 3))
    theta[:, 0] = np.arctan2(-y, z)
    theta[:, 1] = np.arctan2(x, e)
    theta[:, 2] = np.hypot(x, e)
    return theta, (z > 0.0) & (e > 0.0)


def positional_box(params: Params) -> Box:
    """A box that contains the DPRA's positional workspace (and the Stewart one's).

    Every leg has ``|P_i - B_i| <= L_i + cp`` and ``|P_i - O3| = rP1``, so O3 lies in the
    three balls of radius ``rho = L13_max + cp + rP1`` about ``B_i``. For a point at
    horizontal distance ``s`` from the axis and height ``z`` the farthest ``B_i`` is at
    least 120 deg away in azimuth, so ``z^2 + s^2 + s rB1 + rB1^2 <= rho^2``: hence
    ``s <= (-rB1 + sqrt(4 rho^2 - 3 rB1^2)) / 2`` and ``z <= sqrt(rho^2 - rB1^2)``.
    """
    rho = params.L13_max + params.cp + params.rP1
    r = params.rB1
    s = 0.5 * (-r + math.sqrt(4.0 * rho * rho - 3.0 * r * r))
    zmax = math.sqrt(rho * rho - r * r)
    return Box((-s, -s, 0.0), (s, s, zmax))


def _ball_prefilter(params: Params, P: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """Necessary condition ``L13_min - cp - r <= |O3 - B| <= L13_max + cp + r`` per anchor.

    Because ``L - cp <= |d| <= L + cp`` for the offset universal joint and the platform
    anchor is at distance ``rP1`` from O3.
    """
    lo = max(params.L13_min - params.cp - params.rP1, 0.0) ** 2
    hi = (params.L13_max + params.cp + params.rP1) ** 2
    ok = np.ones(P.shape[0], dtype=bool)
    for B in anchors:
        d2 = (P[:, 0] - B[0]) ** 2 + (P[:, 1] - B[1]) ** 2 + (P[:, 2] - B[2]) ** 2
        ok &= (d2 >= lo) & (d2 <= hi)
    return ok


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
    P = _points(points)
    N = P.shape[0]
    out = np.zeros((N, 2 if collision is None else 3), dtype=bool)
    idx = np.nonzero(_ball_prefilter(params, P, params.base1_anchors))[0]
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


@dataclass(frozen=True, eq=False)
class PositionalWorkspace:
    """The positional workspace's volume and extents (one mask of a voxel sweep).

    Attributes:
        volume: m^3.
        height: z extent of the inside voxel centres (m).
        width: Largest horizontal extent, ``max(x_max - x_min, y_max - y_min)`` (m).
        lo, hi: Smallest and largest inside voxel-centre coordinates (m), shape (3,).
        limits: Whether the passive joint limits were required.
        sweep: The :class:`VoxelCount` (time, points, grid).
    """

    volume: float
    height: float
    width: float
    lo: np.ndarray
    hi: np.ndarray
    limits: bool
    sweep: VoxelCount = field(repr=False)


def _workspaces(sweep: VoxelCount, flags: Sequence[bool]) -> list[PositionalWorkspace]:
    out = []
    for c, flag in enumerate(flags):
        lo, hi = sweep.lo[c], sweep.hi[c]
        ext = hi - lo
        out.append(
            PositionalWorkspace(
                float(sweep.volumes[c]),
                float(ext[2]) + sweep.step if sweep.counts[c] else 0.0,
                float(max(ext[0], ext[1])) + sweep.step if sweep.counts[c] else 0.0,
                lo,
                hi,
                flag,
                sweep,
            )
        )
    return out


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
    step = check_step(step)
    collision = _collision_model(params) if interference else None
    sweep = voxel_count(
        lambda p: positional_mask(params, p, both=True, collision=collision),
        positional_box(params),
        step,
        progress=progress,
    )
    flags = (False, True, True) if interference else (False, True)
    return tuple(_workspaces(sweep, flags))


def _collision_model(params: Params) -> BatchCollision:
    from .model import load

    return BatchCollision(load(params))


@dataclass(frozen=True, eq=False)
class Section:
    """A horizontal section of a positional workspace at height ``z`` (Fig. 7, 9).

    Attributes:
        z: Height (m).
        step: Pixel edge (m).
        x, y: Pixel-centre coordinates (m), shapes (nx,), (ny,).
        mask: Inside pixels, shape (ny, nx).
        area: ``count * step^2`` (m^2).
        lengths: Leg lengths over the grid, shape (n_legs, ny, nx), NaN where undefined.
        curves: ``{(leg, "min" | "max"): [curve (M, 2), ...]}``: the curves S_i min /
            S_i max where ``L_i`` equals the stroke's minimum or maximum (legs from 1).
        label: Which mechanism.
    """

    z: float
    step: float
    x: np.ndarray
    y: np.ndarray
    mask: np.ndarray
    area: float
    lengths: np.ndarray = field(repr=False)
    curves: dict = field(repr=False)
    label: str = "DPRA"


def _section_curves(x, y, lengths, low, high, first: int = 1) -> dict:
    curves = {}
    for i in range(lengths.shape[0]):
        curves[(i + first, "min")] = _contours(x, y, lengths[i], low)
        curves[(i + first, "max")] = _contours(x, y, lengths[i], high)
    return curves


def _section_grid(params: Params, z: float, step: float, half_width: float | None):
    z = _finite(z, "z")
    step = check_step(step, "section step", minimum=2e-4)
    if half_width is None:
        half_width = positional_box(params).hi[0]
    xs, ys = _pixel_grid(half_width, step)
    X, Y = np.meshgrid(xs, ys)
    P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)
    return z, step, xs, ys, P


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
    z, step, xs, ys, P = _section_grid(params, z, step, half_width)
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
    curves = _section_curves(xs, ys, lengths, params.L13_min, params.L13_max)
    mask = mask.reshape(shape)
    return Section(z, step, xs, ys, mask, float(mask.sum()) * step * step, lengths, curves)


# ------------------------------------------------------------------------------------
# DPRA: orientational workspace (legs 4-5)
# ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class OrientationalWorkspace:
    """A 2D angular workspace on a pixel grid (Fig. 8 for the DPRA, Fig. 10 for the SP).

    Attributes:
        names: Names of the two angles, e.g. ``("theta4", "theta5")``.
        step: Pixel edge (rad).
        a, b: Pixel-centre angles (rad), shapes (na,), (nb,); the mask is (nb, na).
        mask: Inside pixels.
        area: ``count * step^2`` (rad^2).
        a_range, b_range: Smallest and largest inside angle of each (rad).
        half_square: Half width of the largest centred square ``[-h, h]^2`` inside (rad),
            to within one step.
        lengths: Leg lengths over the grid, (n_legs, nb, na), NaN where undefined.
        curves: ``{(leg, "min" | "max"): [curve (M, 2)]}`` in (a, b) coordinates (legs 4,
            5 for the DPRA, 1..6 for the SP).
        at: Where it was computed (theta1..3 for the DPRA, the platform centre for the SP).
        label: Which mechanism.
    """

    names: tuple[str, str]
    step: float
    a: np.ndarray
    b: np.ndarray
    mask: np.ndarray
    area: float
    a_range: tuple[float, float]
    b_range: tuple[float, float]
    half_square: float
    lengths: np.ndarray = field(repr=False)
    curves: dict = field(repr=False)
    at: tuple[float, ...] = ()
    label: str = "DPRA"


def _half_square(A: np.ndarray, Bm: np.ndarray, mask: np.ndarray, step: float) -> float:
    """Largest h with every pixel of ``max(|a|, |b|) < h`` inside (to one step)."""
    cheb = np.maximum(np.abs(A), np.abs(Bm))
    outside = cheb[~mask]
    if outside.size == 0:
        return float(cheb.max() + 0.5 * step)
    return float(max(outside.min() - 0.5 * step, 0.0))


def _orientational_result(names, step, a, b, mask, lengths, low, high, at, label, first=1):
    A, Bm = np.meshgrid(a, b)
    if mask.any():
        a_range = (float(A[mask].min()), float(A[mask].max()))
        b_range = (float(Bm[mask].min()), float(Bm[mask].max()))
    else:
        a_range = b_range = (math.nan, math.nan)
    curves = _section_curves(a, b, lengths, low, high, first)
    return OrientationalWorkspace(
        names,
        step,
        a,
        b,
        mask,
        float(mask.sum()) * step * step,
        a_range,
        b_range,
        _half_square(A, Bm, mask, step),
        lengths,
        curves,
        tuple(float(v) for v in at),
        label,
    )


def _angle_grid(step: float, half: float = _HALF_PI):
    step = check_step(step, "angle step", minimum=math.radians(0.01))
    n = 2 * math.ceil(half / step)  # even: no pixel centre on +-half or at 0 exactly
    c = (np.arange(n) - 0.5 * (n - 1)) * step
    c = c[np.abs(c) < half]
    return step, c


def orientational_workspace(
    params: Params,
    theta123: Sequence[float] = (0.0, 0.0, 0.9),
    step: float = DEFAULT_ANGLE_STEP,
    *,
    limits: bool = False,
    interference: bool = False,
) -> OrientationalWorkspace:
    """The ``(theta4, theta5)`` region of the DPRA (Fig. 8) with Platform-1 at ``theta123``.

    The leg joints are :func:`~dpra_pin.paper_kinematics.leg_joints_batch` of the full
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
    t123 = [_finite(v, "theta123") for v in theta123]
    if len(t123) != 3:
        raise InputError("theta123", theta123, "must be 3 numbers")
    step, c = _angle_grid(step)
    A, Bm = np.meshgrid(c, c)
    theta = np.zeros((A.size, 6))
    theta[:, :3] = t123
    theta[:, 3] = A.ravel()
    theta[:, 4] = Bm.ravel()
    legs = leg_joints_batch(params, theta)
    L = legs[:, 3:, 2].T.copy()
    positive = np.abs(legs[:, 3:, 1]).T < _HALF_PI  # the positive root, as for legs 1-3
    L[~positive] = np.nan
    ok = np.all(positive & (params.L45_min <= L) & (params.L45_max >= L), axis=0)
    if limits or interference:
        ok &= within_limits(params, theta, legs)
    if interference and ok.any():
        dm = _collision_model(params)
        ok[ok] = dm.collision_free(dm.dm.configuration(theta[ok], legs[ok]))
    shape = A.shape
    return _orientational_result(
        ("theta4", "theta5"),
        step,
        c,
        c,
        ok.reshape(shape),
        L.reshape(2, *shape),
        params.L45_min,
        params.L45_max,
        t123,
        "DPRA",
        first=4,
    )


# ------------------------------------------------------------------------------------
# Stewart platform with the DPRA's leg parameters
# ------------------------------------------------------------------------------------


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
            v = _finite(getattr(self, name), name)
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


def stewart_legs(
    params: Params,
    layout: StewartLayout,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
) -> StewartLegs:
    """The SP's legs: ``d_k = O3 + R p_k - B_k`` in {0} and the DPRA's offset
    universal-joint model ``d = Rx(u1) (cp ez + Ry(u2) L ez)``, so with
    ``r = sqrt(d_y^2 + d_z^2)``: ``u1 = atan2(-d_y, d_z)``, ``u2 = atan2(d_x, r - cp)``,
    ``L = hypot(d_x, r - cp)`` (the positive root, valid while ``r > cp``).

    Args:
        params: Design parameters (rB1, rP1, cp, the leg geometry).
        layout: Anchor layout.
        positions: Platform centres O3, (N, 3) (m).
        rotations: Platform orientations (N, 3, 3); ``None`` is the identity.
    """
    P = _points(positions)
    base, plat = stewart_anchors(params, layout)
    if rotations is None:
        tips = P[:, None, :] + plat[None, :, :]
        normal = np.broadcast_to([0.0, 0.0, 1.0], (P.shape[0], 3))
    else:
        tips = P[:, None, :] + np.einsum("nij,kj->nki", rotations, plat)
        normal = rotations[:, :, 2]
    d = tips - base[None, :, :]
    r = np.hypot(d[..., 1], d[..., 2])
    e = r - params.cp
    u1 = np.arctan2(-d[..., 1], d[..., 2])
    u2 = np.arctan2(d[..., 0], e)
    s1, c1, s2, c2 = np.sin(u1), np.cos(u1), np.sin(u2), np.cos(u2)
    axis = np.stack([s2, -s1 * c2, c1 * c2], axis=-1)
    cross = base[None, :, :] + params.cp * np.stack([0.0 * s1, -s1, c1], axis=-1)
    cone = np.arccos(np.clip(np.einsum("nki,ni->nk", axis, normal), -1.0, 1.0))
    return StewartLegs(np.hypot(d[..., 0], e), e > 0.0, u1, u2, cone, cross, axis)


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
    P = _points(points)
    out = np.zeros((P.shape[0], 3 if interference else 2), dtype=bool)
    base = stewart_anchors(params, layout)[0]
    idx = np.nonzero((P[:, 2] > 0.0) & _ball_prefilter(params, P, base))[0]
    legs = stewart_legs(params, layout, P[idx])
    inside = legs.valid & (params.L13_min <= legs.lengths) & (params.L13_max >= legs.lengths)
    ok = np.all(inside, axis=1)
    out[idx, 0] = ok
    lim = ok & legs.within_limits(params)
    out[idx, 1] = lim
    if interference:
        sel = np.flatnonzero(lim)
        if sel.size:
            out[idx[sel], 2] = stewart_legs(params, layout, P[idx[sel]]).clearance(params) > 0.0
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
) -> tuple[PositionalWorkspace, ...]:
    """Volume and extents of the SP's positional workspace (zero orientation).

    Returns:
        ``(strokes_only, with_leg_limits)`` from one sweep of :func:`positional_box`,
        and ``interference_free`` (no two legs touching) third with ``interference``.
    """
    layout = StewartLayout() if layout is None else layout
    step = check_step(step)
    sweep = voxel_count(
        lambda p: stewart_positional_mask(params, layout, p, both=True, interference=interference),
        positional_box(params),
        step,
        progress=progress,
    )
    return tuple(_workspaces(sweep, (False, True, True)[: 3 if interference else 2]))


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
    layout = StewartLayout() if layout is None else layout
    z, step, xs, ys, P = _section_grid(params, z, step, half_width)
    shape = (ys.size, xs.size)
    lengths = np.empty((6, P.shape[0]))
    mask = np.zeros(P.shape[0], dtype=bool)
    for lo in range(0, P.shape[0], CHUNK_POINTS // 4):
        sl = slice(lo, min(P.shape[0], lo + CHUNK_POINTS // 4))
        L, valid = stewart_leg_lengths(params, layout, P[sl])
        L[~valid] = np.nan
        lengths[:, sl] = L.T
        mask[sl] = stewart_positional_mask(params, layout, P[sl], limits=limits)
    mask = mask.reshape(shape)
    lengths = lengths.reshape(6, *shape)
    curves = _section_curves(xs, ys, lengths, params.L13_min, params.L13_max)
    return Section(
        z, step, xs, ys, mask, float(mask.sum()) * step * step, lengths, curves, "Stewart"
    )


def stewart_centre(params: Params, layout: StewartLayout | None = None, step: float = 1e-4):
    """A central position of the SP: on the z axis, midway along its reachable segment.

    Returns:
        ``(0, 0, z_c)`` (m), ``z_c`` the middle of the inside part of the z axis (zero
        orientation), scanned at ``step``.
    """
    layout = StewartLayout() if layout is None else layout
    zs = np.arange(step, positional_box(params).hi[2], step)
    P = np.stack([np.zeros_like(zs), np.zeros_like(zs), zs], axis=1)
    m = stewart_positional_mask(params, layout, P)
    if not m.any():
        raise InputError("layout", layout, "the SP reaches no point of the z axis")
    return np.array([0.0, 0.0, 0.5 * (zs[m].min() + zs[m].max())])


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
    layout = StewartLayout() if layout is None else layout
    c0 = stewart_centre(params, layout) if centre is None else np.asarray(centre, float)
    if c0.shape != (3,) or not np.all(np.isfinite(c0)):
        raise InputError("centre", centre, "must be 3 finite numbers")
    step, c = _angle_grid(step)
    A, Bm = np.meshgrid(c, c)
    al, be = A.ravel(), Bm.ravel()
    lengths = np.empty((6, al.size))
    ok = np.zeros(al.size, dtype=bool)
    n = CHUNK_POINTS // 8
    for lo in range(0, al.size, n):
        sl = slice(lo, min(al.size, lo + n))
        P = np.broadcast_to(c0, (al[sl].size, 3))
        R = yaw_pitch(al[sl], be[sl])
        legs = stewart_legs(params, layout, P, R)
        L, valid = legs.lengths.copy(), legs.valid
        good = np.all(valid & (params.L13_min <= L) & (params.L13_max >= L), axis=1)
        if limits or interference:
            good &= legs.within_limits(params)
        if interference and good.any():
            good[good] = stewart_legs(params, layout, P[good], R[good]).clearance(params) > 0
        ok[sl] = good
        L[~valid] = np.nan
        lengths[:, sl] = L.T
    shape = A.shape
    return _orientational_result(
        ("alpha", "beta"),
        step,
        c,
        c,
        ok.reshape(shape),
        lengths.reshape(6, *shape),
        params.L13_min,
        params.L13_max,
        tuple(c0),
        "Stewart",
    )
