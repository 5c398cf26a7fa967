"""What a workspace sweep returns (volumes and extents, sections, angular regions) and
what the DPRA and the Stewart platform share: the box that contains both positional
workspaces, the ball test of legs from Base-1, and the pixel grid of a section."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..params import Params
from ..validation import check_real
from .grid import (
    MAX_SECTION_PIXELS,
    MAX_SECTION_STEP,
    MIN_SECTION_STEP,
    Box,
    LevelCurves,
    VoxelCount,
    half_square,
    pixel_grid,
)

__all__ = [
    "OrientationalWorkspace",
    "PositionalWorkspace",
    "Section",
    "ball_prefilter",
    "deviation_reach",
    "orientational_result",
    "positional_box",
    "positional_results",
    "prefilter_slack",
    "section_points",
]


def deviation_reach(params: Params) -> float:
    """How much farther the calibration deviations can move Platform-1's centre O3 from
    a base anchor of the drawing than its legs 1-3 reach there (m): the largest
    ``|leg{i}_base_d| + |leg{i}_platform_d| + max(leg{i}_offset, 0)`` over legs 1-3 (0
    for the drawing)."""
    dev = (
        np.linalg.norm(params.base_deviations[:3], axis=1)
        + np.linalg.norm(params.platform_deviations[:3], axis=1)
        + np.maximum(params.leg_offsets[:3], 0.0)
    )
    return float(dev.max())


def prefilter_slack(params: Params) -> float:
    """The ``slack`` of :func:`ball_prefilter` for the DPRA's own anchors (m): the largest
    ``|leg{i}_platform_d| + |leg{i}_offset|`` of legs 1-3 (0 for the drawing)."""
    dev = np.linalg.norm(params.platform_deviations[:3], axis=1) + np.abs(params.leg_offsets[:3])
    return float(dev.max())


def positional_box(params: Params) -> Box:
    """A box that contains the DPRA's positional workspace (and the Stewart one's).

    Every leg has ``|P_i - B_i| <= L_i + cp`` and ``|P_i - O3| = rP1``, so O3 lies in the
    three balls of radius ``rho = L13_max + cp + rP1`` about ``B_i``; with calibration
    deviations, in the balls of radius ``rho`` plus :func:`deviation_reach` about the
    drawing's anchors. For a point at horizontal distance ``s`` from the axis and height
    ``z`` the farthest ``B_i`` is at least 120 deg away in azimuth, so
    ``z^2 + s^2 + s rB1 + rB1^2 <= rho^2``: hence
    ``s <= (-rB1 + sqrt(4 rho^2 - 3 rB1^2)) / 2`` and ``z <= sqrt(rho^2 - rB1^2)``.
    """
    rho = params.L13_max + params.cp + params.rP1 + deviation_reach(params)
    r = params.rB1
    s = 0.5 * (-r + math.sqrt(4.0 * rho * rho - 3.0 * r * r))
    zmax = math.sqrt(rho * rho - r * r)
    return Box((-s, -s, 0.0), (s, s, zmax))


def ball_prefilter(
    params: Params, P: np.ndarray, anchors: np.ndarray, slack: float = 0.0
) -> np.ndarray:
    """Necessary condition ``L13_min - cp - r - slack <= |O3 - B| <= L13_max + cp + r +
    slack`` per anchor.

    Because ``L - cp <= |d| <= L + cp`` for the offset universal joint and the platform
    anchor is at distance ``rP1`` from O3. ``slack`` (m) widens both bounds: for the
    DPRA's own anchors with calibration deviations, :func:`prefilter_slack`.
    """
    lo = max(params.L13_min - params.cp - params.rP1 - slack, 0.0) ** 2
    hi = (params.L13_max + params.cp + params.rP1 + slack) ** 2
    ok = np.ones(P.shape[0], dtype=bool)
    xyz = P.T.copy()  # contiguous coordinates
    d2, t = np.empty(P.shape[0]), np.empty(P.shape[0])
    for B in anchors:
        # (x - Bx)^2 + (y - By)^2 + (z - Bz)^2, in place
        np.subtract(xyz[0], B[0], out=d2)
        np.square(d2, out=d2)
        for i in (1, 2):
            np.subtract(xyz[i], B[i], out=t)
            np.square(t, out=t)
            d2 += t
        ok &= d2 >= lo
        ok &= d2 <= hi
    return ok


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


def positional_results(sweep: VoxelCount, flags: Sequence[bool]) -> list[PositionalWorkspace]:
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
    curves: Mapping = field(repr=False)
    label: str = "DPRA"


def section_points(params: Params, z: float, step: float, half_width: float | None):
    z = check_real(z, "z")
    step = check_real(step, "section step", MIN_SECTION_STEP, MAX_SECTION_STEP)
    if half_width is None:
        half_width = positional_box(params).hi[0]
    half_width = check_real(half_width, "half_width", step, 100.0, unit="m")
    pixels = (2 * math.ceil(half_width / step)) ** 2
    if pixels > MAX_SECTION_PIXELS:
        raise InputError(
            "section step",
            step,
            f"gives {pixels:.3g} pixels over the half width {half_width:.4g} m (limit "
            f"{MAX_SECTION_PIXELS:.3g}): use a step of at least "
            f"{2 * half_width / math.sqrt(MAX_SECTION_PIXELS):.2g} m",
        )
    xs, ys = pixel_grid(half_width, step)
    X, Y = np.meshgrid(xs, ys)
    P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)
    return z, step, xs, ys, P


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
    curves: Mapping = field(repr=False)
    at: tuple[float, ...] = ()
    label: str = "DPRA"


def orientational_result(names, step, a, b, mask, lengths, low, high, at, label, first=1):
    A, Bm = np.meshgrid(a, b)
    if mask.any():
        a_range = (float(A[mask].min()), float(A[mask].max()))
        b_range = (float(Bm[mask].min()), float(Bm[mask].max()))
    else:
        a_range = b_range = (math.nan, math.nan)
    curves = LevelCurves(a, b, lengths, low, high, first)
    return OrientationalWorkspace(
        names,
        step,
        a,
        b,
        mask,
        float(mask.sum()) * step * step,
        a_range,
        b_range,
        half_square(A, Bm, mask, step),
        lengths,
        curves,
        tuple(float(v) for v in at),
        label,
    )
