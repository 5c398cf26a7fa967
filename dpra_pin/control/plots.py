"""Plots of a velocity-control run like the paper's Fig. 13 (velocity profiles) and
Fig. 14 (path), PNG, written atomically."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..files import check_output_dir, save_figure
from ..params import ACTUATOR_NAMES
from .velocity_control import SimulationResult

__all__ = ["coincident_styles", "plot_simulation", "plot_tag"]

#: The pairs of legs (0-based) whose values coincide on a path in the plane of symmetry.
LEG_PAIRS = ((0, 1), (3, 4))


def coincident_styles(values: np.ndarray, names: list[str]) -> list[dict]:
    """Matplotlib line styles for the columns of ``values`` (one per name), so that curves
    that coincide stay visible: of a pair of :data:`LEG_PAIRS` equal to 1e-6 of the
    largest value, the first is drawn wide and light, the second thin with crosses over
    it and labelled as equal to the first."""
    styles = [{"lw": 1.5, "label": name} for name in names]
    scale = max(float(np.abs(values).max()), 1e-12)
    for a, b in LEG_PAIRS:
        if b < values.shape[1] and np.allclose(values[:, a], values[:, b], atol=1e-6 * scale):
            styles[a] |= {"lw": 4.0, "alpha": 0.35}
            styles[b] |= {
                "lw": 1.0,
                "marker": "x",
                "markersize": 4,
                "markevery": max(1, len(values) // 25),
                "label": f"{names[b]} (= {names[a]})",
            }
    return styles


def plot_tag(result: SimulationResult) -> str:
    """The part of the file names that tells the run: Jacobian, period, delay, profile."""
    tag = f"{result.jacobian}_{result.period * 1e3:.3g}ms" + ("_delay" if result.delay else "")
    return tag + ("" if result.path.profile == "trapezoid" else f"_{result.path.profile}")


def plot_simulation(result: SimulationResult, directory: str | Path) -> list[Path]:
    """Plots like the paper's Fig. 13 (velocity profiles) and Fig. 14 (paths), PNG.

    Fig. 13: the desired speed and the tool's velocity components; the actuator velocity
    commands. Fig. 14: the offset of O6 from the straight line in y and in z, and its
    distance from it, on one scale (the largest deviation, so that a component that
    stays on the line shows as flat on the scale of the others, its largest value
    written beside). The legends sit outside the axes; no axis offsets.

    Returns:
        The paths of the files written (atomically; the folder is created).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory = check_output_dir(directory, "plots")
    tag = plot_tag(result)
    path = result.path
    t = result.times
    tc = t[:-1]
    tool_v = np.diff(result.positions, axis=0) / result.period

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ax1.plot(t, path.speed_at(t) * 1e3, "k--", lw=1, label="desired |v|")
    for i, name in enumerate("xyz"):
        ax1.plot(tc, tool_v[:, i] * 1e3, label=f"v_{name}")
    ax1.set_ylabel("tool velocity (mm/s)")
    ax1.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax1.set_title(
        f"Velocity profiles (Fig. 13): {result.jacobian} Jacobian, "
        f"T = {result.period * 1e3:.3g} ms{', delayed' if result.delay else ''}, "
        f"{path.profile} speed profile"
    )
    legs = result.commands[:, :5] * 1e3
    for i, style in enumerate(coincident_styles(legs, list(ACTUATOR_NAMES[:5]))):
        ax2.plot(tc, legs[:, i], **style)
    ax2.set_ylabel("actuator velocity (mm/s)")
    ax2.set_xlabel("time (s)")
    ax2.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    f1 = save_figure(fig, directory / f"velocity_{tag}.png", dpi=110)
    plt.close(fig)

    rel = result.positions - np.asarray(path.start)
    along = rel @ path.direction
    offset = (rel - np.outer(along, path.direction)) * 1e3  # from the line, mm
    deviation = result.deviation * 1e3
    if abs(path.direction[0]) > 0.9:
        xs, xlabel = result.positions[:, 0] * 1e3, "x (mm)"
    else:
        xs, xlabel = along * 1e3, "distance along the path (mm)"
    span = 1.25 * max(float(deviation.max()), 1e-6)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    panels = (
        (offset[:, 1], "y offset (mm)", (-span, span)),
        (offset[:, 2], "z offset (mm)", (-span, span)),
        (deviation, "path deviation (mm)", (0.0, span)),
    )
    for ax, (values, label, limits) in zip(axes, panels, strict=True):
        ax.plot(xs, values)
        ax.axhline(0.0, color="k", lw=0.6, ls=":")
        ax.set_ylim(*limits)
        ax.set_ylabel(label)
        ax.text(
            0.99,
            0.92,
            f"max |{label.split(' (')[0]}| = {np.abs(values).max():.3g} mm",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8,
            bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8},
        )
        ax.grid(alpha=0.3)
        ax.ticklabel_format(axis="y", useOffset=False)
    axes[0].set_title(
        "Position profiles (Fig. 14): O6's offset from the straight line (y, z) and its "
        "distance from it, on one scale",
        fontsize=9,
    )
    axes[2].set_xlabel(xlabel)
    fig.tight_layout()
    f2 = save_figure(fig, directory / f"path_{tag}.png", dpi=110)
    plt.close(fig)
    return [f1, f2]
