"""Plots of a design sweep (matplotlib, Agg): each metric against each varied parameter,
the Pareto front, and the main effects.

Every ``plot_*`` function writes a PNG file atomically (temporary file, then rename)
and returns its path in a list. Lengths are drawn in mm, angles in degrees, volumes in
m^3, the orientational area in deg^2.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..files import save_figure
from ..params import Params
from .analysis import main_effects, pareto_designs, pareto_objectives
from .evaluation import METRICS, DesignResult

__all__ = ["effect_bars", "plot_effects", "plot_metrics", "plot_pareto", "plot_sweep"]

_DEG = 180.0 / math.pi
# display scale and unit of a metric
_METRIC_DISPLAY: dict[str, tuple[float, str, str]] = {
    "positional_volume_m3": (1.0, "m^3", "positional volume"),
    "positional_volume_limits_m3": (1.0, "m^3", "positional volume, joint limits"),
    "positional_volume_interference_free_m3": (1.0, "m^3", "positional volume, no interference"),
    "orientational_area_rad2": (_DEG**2, "deg^2", "orientational area"),
    "orientational_half_square_rad": (_DEG, "deg", "largest centred square, half width"),
    "orientational_area_limits_rad2": (_DEG**2, "deg^2", "orientational area, joint limits"),
    "orientational_half_square_limits_rad": (_DEG, "deg", "centred square, joint limits"),
    "orientational_area_interference_free_rad2": (
        _DEG**2,
        "deg^2",
        "orientational area, no interference",
    ),
    "orientational_half_square_interference_free_rad": (
        _DEG,
        "deg",
        "centred square, no interference",
    ),
    "jacobian_cond_median": (1.0, "", "cond(J), median"),
    "jacobian_cond_max": (1.0, "", "cond(J), worst"),
    "motor_torque_median_Nm": (1.0, "N m", "leg motor torque, median"),
    "motor_torque_max_Nm": (1.0, "N m", "leg motor torque, worst"),
}
_ANGLES = {
    "zeta1",
    "zeta2",
    "theta6_min",
    "theta6_max",
    "theta12_limit",
    "theta45_limit",
    "leg_u_limit",
    "sph13_cone_limit",
    "sph45_cone_limit",
}
_NOT_LENGTHS = {
    "screw_efficiency",
    "worm_ratio",
    "worm_efficiency",
    "leg_motor_rated_torque",
    "leg_motor_rated_speed",
    "leg_motor_rotor_inertia",
    "roll_motor_rated_torque",
    "roll_motor_rated_speed",
    "roll_motor_rotor_inertia",
}


def _param_display(name: str) -> tuple[float, str]:
    if name in _ANGLES:
        return _DEG, f"{name} (deg)"
    if name.startswith("mass_"):
        return 1.0, f"{name} (kg)"
    if name in _NOT_LENGTHS:
        return 1.0, f"{name} (SI)"
    return 1e3, f"{name} (mm)"


def _metric_label(key: str) -> str:
    _, unit, text = _METRIC_DISPLAY.get(key, (1.0, "", key))
    return f"{text} ({unit})" if unit else text


def _metric(results: Sequence[DesignResult], key: str) -> np.ndarray:
    scale = _METRIC_DISPLAY.get(key, (1.0, "", key))[0]
    return np.array([r.metrics.get(key, math.nan) for r in results], dtype=float) * scale


def _save(fig, stem: str | Path) -> list[Path]:
    try:
        return [save_figure(fig, Path(stem).with_suffix(".png"), dpi=110)]
    finally:
        plt.close(fig)


def _is_base(results: Sequence[DesignResult], base: Params | None) -> np.ndarray:
    """Mask of the results whose varied values are those of ``base`` (the paper's)."""
    if base is None or not results:
        return np.zeros(len(results), dtype=bool)
    b = base.as_dict()
    return np.array(
        [
            all(math.isclose(v, b[n], rel_tol=1e-9, abs_tol=1e-12) for n, v in r.values.items())
            for r in results
        ]
    )


def plot_metrics(
    results: Sequence[DesignResult],
    name: str,
    stem: str | Path,
    *,
    base: Params | None = None,
    metrics: Sequence[str] | None = None,
) -> list[Path]:
    """Every metric against the varied parameter ``name``, one panel per metric.

    Designs that share the values of the other varied parameters are joined by a line,
    coloured by the first other parameter; the design with ``base``'s values (the
    paper's) is a red star.
    """
    if metrics is None:  # those the sweep computed
        metrics = [k for k, _ in METRICS if np.isfinite(_metric(results, k)).any()]
    keys = list(metrics) or [METRICS[0][0]]
    names = list(results[0].values) if results else [name]
    others = [n for n in names if n != name]
    xs, xlabel = _param_display(name)
    x = np.array([r.values[name] for r in results], dtype=float) * xs
    groups: dict[tuple, list[int]] = {}
    for i, r in enumerate(results):
        groups.setdefault(tuple(r.values[n] for n in others), []).append(i)
    colour_of = {}
    if others:
        cs, clabel = _param_display(others[0])
        c_values = sorted({g[0] for g in groups})
        cmap = plt.get_cmap("viridis")
        for g in groups:
            t = c_values.index(g[0]) / max(len(c_values) - 1, 1)
            colour_of[g] = cmap(t)
    is_base = _is_base(results, base)
    ncols = 4 if len(keys) > 4 else len(keys)
    nrows = math.ceil(len(keys) / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(4.2 * ncols, 3.4 * nrows), squeeze=False, layout="constrained"
    )
    for ax, key in zip(axes.flat, keys, strict=False):
        y = _metric(results, key)
        for g, idx in groups.items():
            idx = sorted(idx, key=lambda i: x[i])
            ax.plot(x[idx], y[idx], "o-", ms=3, lw=1, color=colour_of.get(g, "tab:blue"))
        if is_base.any():
            ax.plot(x[is_base], y[is_base], "r*", ms=12, zorder=5)
        ax.set_xlabel(xlabel)
        ax.set_title(_metric_label(key), fontsize=9)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys) :]:
        ax.set_visible(False)
    if others:
        sm = plt.cm.ScalarMappable(
            cmap="viridis",
            norm=plt.Normalize(min(c_values) * cs, max(c_values) * cs),
        )
        fig.colorbar(sm, ax=axes, shrink=0.8, label=clabel)
    handles = [Line2D([], [], marker="*", color="r", ls="", ms=10, label="paper's design")]
    if is_base.any():
        axes.flat[0].legend(handles=handles, loc="best", fontsize=8)
    fig.suptitle(f"DPRA design sweep: metrics against {name}", fontsize=11)
    return _save(fig, stem)


def plot_pareto(
    results: Sequence[DesignResult], stem: str | Path, *, base: Params | None = None
) -> list[Path]:
    """The Pareto front of positional volume, orientational area (interference-free when
    computed) and median cond(J) (:func:`~dpra_pin.sweep.analysis.pareto_objectives`).

    Three panels (each pair of objectives); the designs on the three-objective front
    are ringed in black, the paper's design is a red star; colour = the third objective.
    """
    objectives = pareto_objectives(results)
    keys = [k for k, _ in objectives]
    front = pareto_designs(results, objectives)
    is_base = _is_base(results, base)
    vals = {k: _metric(results, k) for k in keys}
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6), layout="constrained")
    for ax, (a, b, c) in zip(axes, [(0, 1, 2), (0, 2, 1), (1, 2, 0)], strict=True):
        ka, kb, kc = keys[a], keys[b], keys[c]
        sc = ax.scatter(vals[ka], vals[kb], c=vals[kc], cmap="viridis", s=22, zorder=2)
        ax.scatter(
            vals[ka][front],
            vals[kb][front],
            s=70,
            facecolors="none",
            edgecolors="k",
            lw=1.2,
            zorder=3,
        )
        if is_base.any():
            ax.plot(vals[ka][is_base], vals[kb][is_base], "r*", ms=14, zorder=4)
        ax.set_xlabel(_metric_label(ka))
        ax.set_ylabel(_metric_label(kb))
        fig.colorbar(sc, ax=ax, label=_metric_label(kc))
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], marker="o", mfc="none", mec="k", ls="", ms=9, label="Pareto front")]
    if is_base.any():
        handles.append(Line2D([], [], marker="*", color="r", ls="", ms=11, label="paper's design"))
    axes[0].legend(handles=handles, loc="best", fontsize=8)
    fig.suptitle(
        f"Pareto front ({int(front.sum())} of {len(results)} designs): volume and "
        "orientational area up, cond(J) down",
        fontsize=11,
    )
    return _save(fig, stem)


def effect_bars(effects: Mapping[str, Mapping[str, float]]) -> tuple[list, list, np.ndarray]:
    """``(metrics, parameters, heights)`` of :func:`plot_effects`: the heights (%) per
    metric and parameter, NaN where the effect is absent (a metric the sweep did not
    compute, or one with fewer than two groups of designs)."""
    keys = list(effects)
    names = list(next(iter(effects.values()))) if keys else []
    h = np.array([[100.0 * effects[k].get(n, math.nan) for n in names] for k in keys])
    return keys, names, h.reshape(len(keys), len(names))


def plot_effects(effects: Mapping[str, Mapping[str, float]], stem: str | Path) -> list[Path]:
    """The main effects of :func:`~dpra_pin.sweep.analysis.main_effects` as bars: for
    each metric, the range of its mean over each parameter's values relative to its
    overall mean. An absent effect (NaN: the metric was not computed, or too few groups)
    is drawn as a hatched grey bar marked "n/a", never as an empty bar that reads as
    0 %; a metric with no effect at all says so in its tick label; a computed effect
    too small to see (under 1 % of the axis) is written out."""
    keys, names, h = effect_bars(effects)
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(keys) + 2), 4.2), layout="constrained")
    width = 0.8 / max(len(names), 1)
    pos = np.arange(len(keys))
    finite = h[np.isfinite(h)]
    top = max(float(finite.max()) if finite.size else 0.0, 1.0) * 1.08
    absent = False
    for j, n in enumerate(names):
        x = pos + (j - (len(names) - 1) / 2) * width
        ok = np.isfinite(h[:, j])
        ax.bar(x[ok], h[ok, j], width, label=n, color=f"C{j}")
        for xi, v in zip(x[ok], h[ok, j], strict=True):
            if v < 0.01 * top:  # a computed effect too small to see: its value, not a gap
                ax.text(
                    xi,
                    0.01 * top,
                    f"{v:.2g} %",
                    rotation=90,
                    ha="center",
                    va="bottom",
                    fontsize=6,
                    color=f"C{j}",
                )
        if (~ok).any():
            absent = True
            ax.bar(x[~ok], top, width, fill=False, hatch="///", edgecolor="0.65", linewidth=0.0)
            for xi in x[~ok]:
                ax.text(
                    xi,
                    0.5 * top,
                    "n/a",
                    rotation=90,
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="0.35",
                )
    handles = ax.get_legend_handles_labels()[0]
    if absent:
        handles.append(Patch(fill=False, hatch="///", edgecolor="0.65", label="n/a (not computed)"))
    labels = []
    for r, k in enumerate(keys):
        text = _METRIC_DISPLAY.get(k, (1, "", k))[2]
        labels.append(text + ("\n(not computed)" if not np.isfinite(h[r]).any() else ""))
    ax.set_xticks(pos, labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylim(0.0, top)
    ax.set_ylabel("main effect (% of the mean)")
    ax.legend(
        handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False
    )
    ax.grid(axis="y", alpha=0.3)
    ax.set_title("Which parameter moves which metric", fontsize=11)
    return _save(fig, stem)


def plot_sweep(
    results: Sequence[DesignResult], folder: str | Path, *, base: Params | None = None
) -> list[Path]:
    """All plots of a sweep into ``folder``: ``metrics_<name>`` per varied parameter,
    ``pareto`` and ``effects``. Failed designs are left out (their metrics are NaN)."""
    folder = Path(folder)
    if not results:
        return []
    names = list(results[0].values)
    out: list[Path] = []
    for n in names:
        out += plot_metrics(results, n, folder / f"metrics_{n}", base=base)
    out += plot_pareto(results, folder / "pareto", base=base)
    out += plot_effects(main_effects(results, names), folder / "effects")
    return out
