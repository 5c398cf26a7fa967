"""Grids for the workspace sweeps, nothing DPRA-specific: voxel counting in a box
(:func:`voxel_count`, generic in the predicate), pixel and angle grids, level curves, the
largest centred square of a region, a progress bar and the checks of grid steps."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..validation import check_real

__all__ = [
    "CHUNK_POINTS",
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_SECTION_STEP",
    "DEFAULT_STEP",
    "GROUP_PIXELS",
    "GROUP_VOXELS",
    "MAX_ANGLE_STEP",
    "MAX_POINTS",
    "MAX_SECTION_PIXELS",
    "MAX_SECTION_STEP",
    "MAX_STEP",
    "MIN_ANGLE_STEP",
    "MIN_SECTION_STEP",
    "MIN_STEP",
    "Box",
    "LevelCurves",
    "VoxelCount",
    "angle_grid",
    "cell_centres",
    "cell_chunk",
    "cell_groups",
    "contours",
    "group_rows",
    "half_square",
    "level_curves",
    "pixel_grid",
    "voxel_count",
    "voxel_volume",
]

_HALF_PI = 0.5 * math.pi


#: Default voxel edge of the volume sweep (m).
DEFAULT_STEP = 0.01


#: Default pixel edge of a section (m).
DEFAULT_SECTION_STEP = 0.002


#: Default pixel edge of the orientational grids (rad): 0.25 deg.
DEFAULT_ANGLE_STEP = math.radians(0.25)


#: Smallest accepted voxel edge (m); below it a sweep of the DPRA's box takes hours.
MIN_STEP = 1e-3
#: Largest accepted voxel edge (m): a coarser grid has too few voxels across the
#: workspace (about 1.5 m wide) for a volume or an extent.
MAX_STEP = 0.25
#: Range of the pixel edge of a section (m).
MIN_SECTION_STEP, MAX_SECTION_STEP = 2e-4, 0.05
#: Largest number of pixels in a section (its arrays are held whole, ~130 bytes a pixel:
#: 1 mm pixels over the default half width, 4.7 M, take ~15 s and 0.6 GB).
MAX_SECTION_PIXELS = 5_000_000
#: Range of the pixel edge of the orientational grids (rad): 0.01 deg to 10 deg (at
#: least 18 pixels across the +-90 deg of an angle).
MIN_ANGLE_STEP, MAX_ANGLE_STEP = math.radians(0.01), math.radians(10.0)


#: Largest number of grid points a single sweep may have.
MAX_POINTS = 6_000_000_000


#: Points evaluated at once: bounds the temporaries to a few hundred MB.
CHUNK_POINTS = 1 << 19


#: Edge of the cells (in voxels) whose configurations share a representative in the
#: interference checks of the volume sweeps (:meth:`~dpra_pin.model.collision.
#: BatchCollision.compute_collision_free`, :meth:`~dpra_pin.workspace.StewartLegs.clear`).
GROUP_VOXELS = 4
#: The same in pixels for the orientational grids: 8 pixels (2 deg at the default 0.25
#: deg) turn the links by about a centimetre, well under the representatives' cutoff
#: (:data:`~dpra_pin.model.batch_collision.REPRESENTATIVE_CUTOFF`), so half as many
#: cells in each direction save three quarters of the representatives' exact distances
#: (the verdicts do not depend on the cells).
GROUP_PIXELS = 8


def group_rows(per_row: int, budget: int) -> int:
    """Rows of a grid with ``per_row`` points per row to evaluate at once: a whole number
    of rows of cells of :data:`GROUP_PIXELS` (at least one), about ``budget`` points."""
    return GROUP_PIXELS * max(1, round(budget / (GROUP_PIXELS * per_row)))


def cell_chunk(box: Box, step: float, cells: int = GROUP_VOXELS) -> int:
    """Points per chunk of :func:`voxel_count` that hold ``cells`` whole z layers of the
    grid of ``box`` at ``step``: the cells of :func:`cell_groups` (edge ``cells`` steps,
    from ``z = 0`` as the box) are never split."""
    nx, ny = (cell_centres(a, b, step).size for a, b in zip(box.lo[:2], box.hi[:2], strict=True))
    return cells * nx * ny


def cell_groups(points: np.ndarray, cell: float) -> np.ndarray:
    """Integer labels of the cubic cells of edge ``cell`` (m) that hold ``points`` (N, 3)."""
    k = np.floor(points / cell).astype(np.int64) + (1 << 20)
    return (k[:, 0] << 42) | (k[:, 1] << 21) | k[:, 2]


@dataclass(frozen=True)
class Box:
    """An axis-aligned box ``lo <= p <= hi`` (m)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def __post_init__(self) -> None:
        lo = tuple(check_real(v, "box.lo") for v in self.lo)
        hi = tuple(check_real(v, "box.hi") for v in self.hi)
        if len(lo) != 3 or len(hi) != 3 or not all(a < b for a, b in zip(lo, hi, strict=True)):
            raise InputError("box", (self.lo, self.hi), "needs 3 coordinates with lo < hi")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @property
    def volume(self) -> float:
        return math.prod(b - a for a, b in zip(self.lo, self.hi, strict=True))


def cell_centres(lo: float, hi: float, step: float) -> np.ndarray:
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
    points are generated and evaluated ``chunk_points`` at a time (whole z layers, or a
    block of a layer's rows), so memory stays bounded whatever the step.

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
    step = check_real(step, "step")
    if step <= 0.0:
        raise InputError("step", step, "must be > 0")
    xs, ys, zs = (cell_centres(a, b, step) for a, b in zip(box.lo, box.hi, strict=True))
    nx, ny, nz = xs.size, ys.size, zs.size
    n_total = nx * ny * nz
    if n_total > MAX_POINTS:
        raise InputError("step", step, f"gives {n_total:.3g} voxels (limit {MAX_POINTS:.3g})")
    rows = max(1, min(ny, chunk_points // nx))
    layers = max(1, chunk_points // (nx * ny)) if rows == ny else 1
    counts = None
    lo = hi = None
    done = 0
    t0 = time.perf_counter()
    pts = np.empty((rows * nx * layers, 3))
    for k0 in range(0, nz, layers):
        zk = zs[k0 : k0 + layers]
        for j0 in range(0, ny, rows):
            j1 = min(ny, j0 + rows)
            m = (j1 - j0) * nx * zk.size
            p = pts[:m]
            p[:, 0] = np.tile(xs, (j1 - j0) * zk.size)
            p[:, 1] = np.tile(np.repeat(ys[j0:j1], nx), zk.size)
            p[:, 2] = np.repeat(zk, (j1 - j0) * nx)
            mask = np.asarray(predicate(p), dtype=bool)
            if mask.ndim == 1:
                mask = mask[:, None]
            if counts is None:
                k = mask.shape[1]
                counts = np.zeros(k, dtype=np.int64)
                lo = np.full((k, 3), np.inf)
                hi = np.full((k, 3), -np.inf)
            for c in range(mask.shape[1]):
                col = np.ascontiguousarray(mask[:, c])
                n_in = np.count_nonzero(col)  # per column: far faster than along an axis
                counts[c] += n_in
                if n_in:
                    sel = p[col]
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


def pixel_grid(half_width: float, step: float):
    """Pixel centres symmetric about 0, covering ``[-half_width, half_width]``."""
    n = math.ceil(half_width / step - 1e-9)
    c = (np.arange(-n, n) + 0.5) * step
    return c, c


def angle_grid(step: float, half: float = _HALF_PI):
    step = check_real(step, "angle step", MIN_ANGLE_STEP, MAX_ANGLE_STEP)
    n = 2 * math.ceil(half / step)  # even: no pixel centre on +-half or at 0 exactly
    c = (np.arange(n) - 0.5 * (n - 1)) * step
    c = c[np.abs(c) < half]
    return step, c


def contours(x: np.ndarray, y: np.ndarray, values: np.ndarray, level: float) -> list:
    """Curves where ``values`` (ny, nx; NaN = undefined) equals ``level``: (M, 2) arrays."""
    import contourpy  # matplotlib's contouring engine

    z = np.ma.masked_invalid(values)
    gen = contourpy.contour_generator(x, y, z, line_type=contourpy.LineType.Separate)
    return [np.asarray(c) for c in gen.lines(level) if len(c) > 1]


class LevelCurves(Mapping):
    """The mapping of :func:`level_curves`, computed on first use (the figures that do
    not draw them never pay for the contours)."""

    def __init__(self, x, y, lengths, low, high, first: int = 1) -> None:
        self._args = (x, y, lengths, low, high, first)
        self._value: dict | None = None

    def _curves(self) -> dict:
        if self._value is None:
            self._value = level_curves(*self._args)
        return self._value

    def __getitem__(self, key):
        return self._curves()[key]

    def __iter__(self):
        return iter(self._curves())

    def __len__(self) -> int:
        return len(self._curves())


def level_curves(x, y, lengths, low, high, first: int = 1) -> dict:
    curves = {}
    for i in range(lengths.shape[0]):
        curves[(i + first, "min")] = contours(x, y, lengths[i], low)
        curves[(i + first, "max")] = contours(x, y, lengths[i], high)
    return curves


def half_square(A: np.ndarray, Bm: np.ndarray, mask: np.ndarray, step: float) -> float:
    """Largest h with every pixel of ``max(|a|, |b|) < h`` inside (to one step)."""
    cheb = np.maximum(np.abs(A), np.abs(Bm))
    outside = cheb[~mask]
    if outside.size == 0:
        return float(cheb.max() + 0.5 * step)
    return float(max(outside.min() - 0.5 * step, 0.0))
