"""Plots of the workspaces (paper, Fig. 7-12), matplotlib with the Agg backend.

Every ``plot_*`` function writes one figure as PNG and SVG next to ``stem`` (a path
without suffix) and returns the two paths. Axes are in mm and degrees.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from .. import workspace as ws
from ..params import Params
from .plots_maps import draw_voxel_cloud, save_plot, voxel_grid

__all__ = [
    "plot_all",
    "plot_decoupling",
    "plot_orientational",
    "plot_positional_cloud",
    "plot_section",
    "plot_stewart_comparison",
]

_LEG_COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown"]
_FILL = ListedColormap(["white", "#c9e4f6"])


_save = save_plot


def _legend_outside(ax, handles) -> None:
    """The legend to the right of the axes, where it covers no data."""
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False
    )


def _extent(a: np.ndarray, b: np.ndarray, scale: float, step: float):
    h = 0.5 * step
    return ((a[0] - h) * scale, (a[-1] + h) * scale, (b[0] - h) * scale, (b[-1] + h) * scale)


def _draw_region(ax, x, y, mask, curves, scale, step):
    ax.imshow(
        mask.astype(float),
        origin="lower",
        extent=_extent(x, y, scale, step),
        cmap=_FILL,
        vmin=0,
        vmax=1,
        interpolation="nearest",
    )
    handles = [Patch(facecolor=_FILL(1.0), edgecolor="none", label="workspace")]
    legs = sorted({leg for leg, _ in curves})
    for k, i in enumerate(legs):
        colour = _LEG_COLOURS[k % len(_LEG_COLOURS)]
        for kind, style in (("max", "-"), ("min", "--")):
            for c in curves.get((i, kind), []):
                ax.plot(c[:, 0] * scale, c[:, 1] * scale, style, color=colour, lw=1.2)
        shown = [kind for kind in ("max", "min") if curves.get((i, kind))]
        if shown:  # a legend entry only for curves that are drawn
            label = " and ".join(
                f"S{i} {kind}" + (" (--)" if kind == "min" else "") for kind in shown
            )
            handles.append(Line2D([], [], color=colour, label=label))
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3, alpha=0.5)
    return handles


def _section_axes(ax, sec: ws.Section, anchors: np.ndarray | None, what: str = ""):
    handles = _draw_region(ax, sec.x, sec.y, sec.mask, sec.curves, 1e3, sec.step)
    if anchors is not None:
        ax.plot(anchors[:, 0] * 1e3, anchors[:, 1] * 1e3, "k^", ms=5)
        handles.append(Line2D([], [], color="k", marker="^", ls="", label="base anchors"))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    what = f"\n({what})" if what else ""
    ax.set_title(f"{sec.label}: section z = {sec.z * 1e3:.0f} mm, area {sec.area:.3f} m²{what}")
    lim = 1e3 * max(np.abs(sec.x).max(), np.abs(sec.y).max())
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    return handles


def plot_section(
    sec: ws.Section, stem: str | Path, anchors: np.ndarray | None = None, what: str = ""
) -> list[Path]:
    """A positional-workspace section with its S_i min / S_i max curves (Fig. 7, 9);
    ``what`` (e.g. "strokes only") goes under the title."""
    fig, ax = plt.subplots(figsize=(8.4, 6.4))
    _legend_outside(ax, _section_axes(ax, sec, anchors, what))
    return _save(fig, stem)


def _orient_axes(ax, o: ws.OrientationalWorkspace, what: str = ""):
    handles = _draw_region(ax, o.a, o.b, o.mask, o.curves, 180.0 / math.pi, o.step)
    h = math.degrees(o.half_square)
    ax.add_patch(Rectangle((-h, -h), 2 * h, 2 * h, fill=False, ls=":", lw=1.5, color="k"))
    handles.append(Line2D([], [], color="k", ls=":", label=f"centred square ±{h:.1f}°"))
    sym = {"theta4": "θ4", "theta5": "θ5", "alpha": "α (yaw)", "beta": "β (pitch)"}
    ax.set_xlabel(f"{sym.get(o.names[0], o.names[0])} (deg)")
    ax.set_ylabel(f"{sym.get(o.names[1], o.names[1])} (deg)")
    what = f"\n({what})" if what else ""
    ax.set_title(f"{o.label}: orientational workspace, area {o.area:.3f} rad²{what}")
    ax.set_xlim(-90, 90)
    ax.set_ylim(-90, 90)
    ax.set_xticks(range(-90, 91, 30))
    ax.set_yticks(range(-90, 91, 30))
    return handles


def plot_orientational(
    o: ws.OrientationalWorkspace, stem: str | Path, what: str = ""
) -> list[Path]:
    """The (theta4, theta5) or (alpha, beta) region with its curves (Fig. 8, 10);
    ``what`` (which constraints) goes under the title."""
    fig, ax = plt.subplots(figsize=(8.4, 6.4))
    _legend_outside(ax, _orient_axes(ax, o, what))
    return _save(fig, stem)


def plot_positional_cloud(params: Params, stem: str | Path, step: float = 0.025) -> list[Path]:
    """The positional workspace within the joint limits as a cloud of its boundary
    voxels (colour bar: height; equal scales), and its y = 0 section (Fig. 11).

    The boundary voxels are the inside ones with an outside face neighbour. Within the
    limits the workspace has no thin rim near the base.
    """
    box = ws.positional_box(params)
    xs, ys, zs, P = voxel_grid(box, step)
    inside = ws.positional_mask(params, P, limits=True).reshape(xs.size, ys.size, zs.size)
    fig = plt.figure(figsize=(15.0, 5.8))
    grid = fig.add_gridspec(1, 2, wspace=0.25, width_ratios=(1.1, 1.0))
    ax = fig.add_subplot(grid[0, 0], projection="3d")
    draw_voxel_cloud(
        fig, ax, xs, ys, zs, inside, step, "DPRA positional workspace (O3) within the joint limits"
    )
    B = params.base1_anchors * 1e3
    ax.scatter(B[:, 0], B[:, 1], B[:, 2], c="k", marker="^", s=30)
    ax2 = fig.add_subplot(grid[0, 1])
    fine = 0.004
    xv = np.arange(box.lo[0] + fine / 2, box.hi[0], fine)
    zv = np.arange(fine / 2, box.hi[2], fine)
    XX, ZZ = np.meshgrid(xv, zv)
    for yc, colour, label in ((0.0, "#3b8bc2", "y = 0"),):
        Q = np.stack([XX.ravel(), np.full(XX.size, yc), ZZ.ravel()], axis=1)
        m = ws.positional_mask(params, Q, limits=True).reshape(XX.shape)
        ax2.contourf(XX * 1e3, ZZ * 1e3, m.astype(float), levels=[0.5, 1.5], colors=[colour])
        ax2.contour(XX * 1e3, ZZ * 1e3, m.astype(float), levels=[0.5], colors="k", linewidths=0.8)
        ax2.plot([], [], color=colour, lw=6, label=label)
    ax2.axhline(830, color="tab:red", ls="--", lw=1, label="z = 830 mm")
    ax2.plot(B[:, 0], B[:, 2], "k^", label="base anchors (projected)")
    ax2.set_aspect("equal")
    ax2.set_xlabel("x (mm)")
    ax2.set_ylabel("z (mm)")
    ax2.set_title("section y = 0, within the joint limits")
    ax2.grid(True, lw=0.3, alpha=0.5)
    ax2.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    return _save(fig, stem)


def plot_decoupling(orients: Sequence[ws.OrientationalWorkspace], stem: str | Path) -> list[Path]:
    """The (theta4, theta5) region computed at several Platform-1 positions (Fig. 12)."""
    fig, ax = plt.subplots(figsize=(6.8, 6.4))
    styles = ["-", "--", ":", "-."]
    for k, o in enumerate(orients):
        deg = 180.0 / math.pi
        ax.contour(
            o.a * deg,
            o.b * deg,
            o.mask.astype(float),
            levels=[0.5],
            colors=[_LEG_COLOURS[k % len(_LEG_COLOURS)]],
            linestyles=styles[k % len(styles)],
            linewidths=2.0 - 0.3 * k,
        )
        t1, t2, t3 = o.at
        ax.plot(
            [],
            [],
            color=_LEG_COLOURS[k % len(_LEG_COLOURS)],
            ls=styles[k % len(styles)],
            label=f"θ1 = {math.degrees(t1):.0f}°, θ2 = {math.degrees(t2):.0f}°, "
            f"θ3 = {t3 * 1e3:.0f} mm",
        )
    same = all(np.array_equal(o.mask, orients[0].mask) for o in orients)
    ax.set_title(
        "DPRA orientational workspace at several positions\n"
        + ("identical masks (decoupled)" if same else "masks differ")
    )
    ax.set_xlabel("θ4 (deg)")
    ax.set_ylabel("θ5 (deg)")
    ax.set_xlim(-90, 90)
    ax.set_ylim(-90, 90)
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    return _save(fig, stem)


def plot_stewart_comparison(
    dpra_sec: ws.Section,
    sp_sec: ws.Section,
    dpra_or: ws.OrientationalWorkspace,
    sp_or: ws.OrientationalWorkspace,
    stem: str | Path,
    *,
    dpra_anchors: np.ndarray | None = None,
    sp_anchors: np.ndarray | None = None,
    section_what: str = "",
    orient_what: str = "",
) -> list[Path]:
    """DPRA and Stewart platform side by side: sections (Fig. 7, 9), orientations (8, 10).

    Like is compared with like: the two sections must have been computed under the same
    constraints, and so must the two orientational workspaces; ``section_what`` and
    ``orient_what`` name them under every title and in the figure's heading.
    """
    fig, axes = plt.subplots(2, 2, figsize=(16.0, 12.8))
    for ax, sec, anchors in (
        (axes[0, 0], dpra_sec, dpra_anchors),
        (axes[0, 1], sp_sec, sp_anchors),
    ):
        _legend_outside(ax, _section_axes(ax, sec, anchors, section_what))
    for ax, o in ((axes[1, 0], dpra_or), (axes[1, 1], sp_or)):
        _legend_outside(ax, _orient_axes(ax, o, orient_what))
    heading = "DPRA against a Stewart platform with the same legs"
    if section_what or orient_what:
        heading += f": sections {section_what or 'as computed'}, orientations {orient_what}"
    fig.suptitle(heading, fontsize=13)
    fig.tight_layout()
    return _save(fig, stem)


#: What each workspace figure of :func:`plot_all` requires.
STROKES = "strokes only"
LIMITS = "strokes and every joint limit"
FREE = "joint limits, no interference"


def plot_all(
    params: Params,
    out_dir: str | Path,
    *,
    layout: ws.StewartLayout | None = None,
    z: float = 0.83,
    section_step: float = ws.DEFAULT_SECTION_STEP,
    angle_step: float = ws.DEFAULT_ANGLE_STEP,
    cloud_step: float = 0.025,
    progress: Callable[[float], None] | None = None,
) -> list[Path]:
    """Every workspace figure into ``out_dir``; returns the written paths.

    The single-mechanism figures are the paper's (strokes only, with the S_i curves);
    the Stewart platform's orientations with strokes alone fill the whole +-90 deg square,
    so its figure and the comparison show both mechanisms within the joint limits and
    interference-free, and the comparison's sections both within the joint limits.
    ``progress`` is called with the fraction of the figures written.
    """
    layout = ws.StewartLayout() if layout is None else layout
    out_dir = Path(out_dir)
    sec = ws.positional_section(params, z, section_step)
    sp_sec = ws.stewart_positional_section(params, layout, z, section_step)
    sec_lim = ws.positional_section(params, z, section_step, limits=True)
    sp_sec_lim = ws.stewart_positional_section(params, layout, z, section_step, limits=True)
    orient = ws.orientational_workspace(params, step=angle_step)
    orient_free = ws.orientational_workspace(params, step=angle_step, interference=True)
    sp_or = ws.stewart_orientational_workspace(params, layout, step=angle_step, interference=True)
    base_sp = ws.stewart_anchors(params, layout)[0]
    positions = [(0.0, 0.0, 0.9), (0.35, -0.2, 0.8), (-0.3, 0.4, 1.05)]
    orients = [ws.orientational_workspace(params, t, angle_step) for t in positions]
    jobs = [
        lambda: plot_section(sec, out_dir / "dpra_section", params.base1_anchors, STROKES),
        lambda: plot_orientational(orient, out_dir / "dpra_orientational", STROKES),
        lambda: plot_positional_cloud(params, out_dir / "dpra_positional_3d", cloud_step),
        lambda: plot_decoupling(orients, out_dir / "dpra_decoupling"),
        lambda: plot_section(sp_sec, out_dir / "stewart_section", base_sp, STROKES),
        lambda: plot_orientational(sp_or, out_dir / "stewart_orientational", FREE),
        lambda: plot_stewart_comparison(
            sec_lim,
            sp_sec_lim,
            orient_free,
            sp_or,
            out_dir / "dpra_vs_stewart",
            dpra_anchors=params.base1_anchors,
            sp_anchors=base_sp,
            section_what=LIMITS,
            orient_what=FREE,
        ),
    ]
    paths = []
    for k, job in enumerate(jobs):
        paths += job()
        if progress is not None:
            progress((k + 1) / len(jobs))
    return paths
