"""Plots of the tool-point workspace and of the conditioning map, and the 3D voxel
cloud that both positional workspaces (O3, O6) are drawn with; matplotlib, Agg backend.

Every ``plot_*`` function writes one figure as PNG and SVG next to ``stem`` (a path
without suffix) and returns the two paths. Axes in mm.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

from ..files import check_output_dir, save_figure
from ..params import Params
from .conditioning import ConditionSection
from .grid import cell_centres

__all__ = [
    "draw_voxel_cloud",
    "plot_conditioning_section",
    "plot_tool_cloud",
    "save_plot",
    "voxel_grid",
]


def save_plot(fig, stem: str | Path) -> list[Path]:
    """``stem.png`` and ``stem.svg``, written atomically; the figure is closed."""
    stem = Path(stem)
    check_output_dir(stem.parent, "plots")
    out = [
        save_figure(fig, stem.with_suffix(f".{ext}"), dpi=130, bbox_inches="tight")
        for ext in ("png", "svg")
    ]
    plt.close(fig)
    return out


def voxel_grid(box, step: float):
    """``(xs, ys, zs, P)``: the voxel centres of ``box`` at ``step`` (m) and all of them
    as points (N, 3) in ``indexing="ij"`` order."""
    xs, ys, zs = (cell_centres(a, b, step) for a, b in zip(box.lo, box.hi, strict=True))
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return xs, ys, zs, np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)


def draw_voxel_cloud(fig, ax, xs, ys, zs, inside: np.ndarray, step: float, title: str):
    """The boundary voxels of ``inside`` (nx, ny, nz) as a 3D scatter coloured by height,
    with a colour bar (mm), equal scales on the three axes and ``title`` followed by the
    true voxel edge. A boundary voxel is inside with an outside face neighbour."""
    pad = np.pad(inside, 1)
    interior = inside.copy()
    for axis in range(3):
        for s in (1, -1):
            interior &= np.roll(pad, s, axis=axis)[1:-1, 1:-1, 1:-1]
    shell = inside & ~interior
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    pts = np.stack([X[shell], Y[shell], Z[shell]], axis=1) * 1e3
    sc = ax.scatter(
        pts[:, 0], pts[:, 1], pts[:, 2], c=pts[:, 2], s=2, cmap="viridis", rasterized=True
    )
    fig.colorbar(sc, ax=ax, shrink=0.6, pad=0.12, label="height z (mm)")
    if pts.size:
        lo, hi = pts.min(axis=0) - step * 1e3, pts.max(axis=0) + step * 1e3
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(min(lo[2], 0.0), hi[2])
        ax.set_box_aspect((hi[0] - lo[0], hi[1] - lo[1], hi[2] - min(lo[2], 0.0)))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)", labelpad=8)
    ax.view_init(elev=22, azim=-60)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    edge = f"{step * 1e3:.4g} mm"
    ax.set_title(f"{title}\nboundary voxels of {edge}, {int(inside.sum())} voxels inside")
    return pts


def plot_tool_cloud(
    params: Params, rpy, stem: str | Path, step: float = 0.025, *, limits: bool = True
) -> list[Path]:
    """The tool-point workspace at ``rpy`` (rad) as a cloud of boundary voxels."""
    from .tool import check_rpy, compute_tool_masks, tool_box, tool_rotation

    rpy = check_rpy(rpy)
    R = tool_rotation(rpy)
    xs, ys, zs, P = voxel_grid(tool_box(params, R), step)
    inside = compute_tool_masks(params, P, R)[:, 1 if limits else 0]
    fig = plt.figure(figsize=(8.0, 6.4))
    ax = fig.add_subplot(projection="3d")
    deg = ", ".join(f"{math.degrees(a):.1f}" for a in rpy)
    what = "within the joint limits" if limits else "strokes only"
    draw_voxel_cloud(
        fig,
        ax,
        xs,
        ys,
        zs,
        inside.reshape(xs.size, ys.size, zs.size),
        step,
        f"DPRA tool-point workspace (O6), roll/pitch/yaw = ({deg}) deg, {what}",
    )
    B = params.base1_anchors * 1e3
    ax.scatter(B[:, 0], B[:, 1], B[:, 2], c="k", marker="^", s=30)
    return save_plot(fig, stem)


def plot_conditioning_section(sec: ConditionSection, stem: str | Path) -> list[Path]:
    """The condition number of ``J`` over a section plane (a log colour scale when it
    spans more than a factor 5), with the workspace's outline and the extremes marked."""
    from matplotlib.colors import LogNorm, Normalize

    fig, ax = plt.subplots(figsize=(8.4, 6.4))
    x, y = sec.x * 1e3, sec.y * 1e3
    h = 0.5 * sec.step * 1e3
    c = np.ma.masked_invalid(sec.condition)
    title = "O3 (θ4 = θ5 = θ6 = 0)" if sec.point == "o3" else "tool point O6"
    if sec.rpy is not None:
        title += (
            " at roll/pitch/yaw (" + ", ".join(f"{math.degrees(a):.1f}" for a in sec.rpy) + ") deg"
        )
    if c.count():
        lo, hi = float(c.min()), float(c.max())
        log = hi > 5.0 * lo  # a log scale only where the values span a wide range
        norm = LogNorm(lo, hi) if log else Normalize(lo, max(hi, lo * 1.0001))
        im = ax.imshow(
            c,
            origin="lower",
            extent=(x[0] - h, x[-1] + h, y[0] - h, y[-1] + h),
            cmap="magma_r",
            norm=norm,
            interpolation="nearest",
        )
        scale = "log scale" if log else "linear scale"
        fig.colorbar(im, ax=ax, label=f"condition number of J (2-norm, {scale})")
        ax.contour(x, y, sec.mask.astype(float), levels=[0.5], colors="k", linewidths=0.8)
        iy, ix = np.unravel_index(np.argmin(c.filled(np.inf)), c.shape)
        jy, jx = np.unravel_index(np.argmax(c.filled(-np.inf)), c.shape)
        ax.plot(x[ix], y[iy], "o", mfc="none", mec="tab:green", ms=9, label=f"min {lo:.2f}")
        ax.plot(x[jx], y[jy], "x", color="tab:blue", ms=9, label=f"max {hi:.2f}")
        ax.legend(loc="upper left", bbox_to_anchor=(1.25, 1.0), fontsize=8, frameon=False)
        med = float(np.ma.median(c))
        title += f"\nmedian {med:.2f} over {c.count()} pixels within the joint limits"
        pad = 4 * h
        rows, cols = np.nonzero(sec.mask)
        ax.set_xlim(x[cols.min()] - pad, x[cols.max()] + pad)
        ax.set_ylim(y[rows.min()] - pad, y[rows.max()] + pad)
    else:
        ax.text(0.5, 0.5, "no point within the limits", ha="center", transform=ax.transAxes)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"Conditioning of J, section z = {sec.z * 1e3:.0f} mm: {title}", fontsize=10)
    ax.grid(True, lw=0.3, alpha=0.5)
    return save_plot(fig, stem)
