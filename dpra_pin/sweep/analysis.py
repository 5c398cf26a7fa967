"""Analysis of a design sweep: the Pareto front and the main effects of the parameters.

Both take the :class:`~dpra_pin.sweep.evaluation.DesignResult` list of
:func:`~dpra_pin.sweep.evaluation.run_sweep`; failed designs and NaN metrics are left out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from .evaluation import METRICS, DesignResult

__all__ = ["dominating", "main_effects", "pareto_designs", "pareto_front", "pareto_objectives"]

_METRIC_KEYS = tuple(k for k, _ in METRICS)


def pareto_front(values: object, maximize: Sequence[bool]) -> np.ndarray:
    """The non-dominated rows of ``values`` (n, k): a boolean mask (n,).

    Row ``a`` dominates row ``b`` when it is at least as good in every column and
    better in one (larger where ``maximize[j]``, smaller otherwise). Rows with a NaN
    are never on the front and dominate nothing.

    Raises:
        InputError: ``values`` not 2D, or ``maximize`` of another length.
    """
    v = np.array(values, dtype=float, ndmin=2)
    if v.ndim != 2 or v.shape[1] != len(maximize):
        raise InputError("values", v.shape, f"must be (n, {len(maximize)})")
    sign = np.where(np.asarray(maximize, dtype=bool), 1.0, -1.0)
    g = v * sign  # larger is better in every column
    valid = ~np.isnan(g).any(axis=1)
    front = valid.copy()
    gv = g[valid]
    for i in np.flatnonzero(valid):
        ge = np.all(gv >= g[i], axis=1)
        gt = np.any(gv > g[i], axis=1)
        if np.any(ge & gt):
            front[i] = False
    return front


def pareto_objectives(results: Sequence[DesignResult]) -> list[tuple[str, bool]]:
    """The objectives of :func:`pareto_designs`: ``[(metric, maximize), ...]``.

    The largest positional volume and orientational area (interference-free when the
    sweep computed them, strokes only otherwise) and the smallest median condition
    number of ``J``.
    """

    def usable(free: str, strokes: str) -> str:
        ok = any(math.isfinite(r.metrics.get(free, math.nan)) for r in results)
        return free if ok else strokes

    return [
        (usable("positional_volume_interference_free_m3", "positional_volume_m3"), True),
        (usable("orientational_area_interference_free_rad2", "orientational_area_rad2"), True),
        ("jacobian_cond_median", False),
    ]


def pareto_designs(
    results: Sequence[DesignResult],
    objectives: Sequence[tuple[str, bool]] | None = None,
) -> np.ndarray:
    """Mask (n,) of the results on the Pareto front of ``objectives`` (default
    :func:`pareto_objectives`)."""
    if objectives is None:
        objectives = pareto_objectives(results)
    v = [[r.metrics.get(k, math.nan) for k, _ in objectives] for r in results]
    return pareto_front(
        np.array(v, dtype=float).reshape(len(results), len(objectives)),
        [m for _, m in objectives],
    )


def dominating(
    results: Sequence[DesignResult],
    index: int,
    objectives: Sequence[tuple[str, bool]] | None = None,
) -> list[int]:
    """Positions in ``results`` of the designs that dominate ``results[index]``."""
    if objectives is None:
        objectives = pareto_objectives(results)
    sign = np.array([1.0 if m else -1.0 for _, m in objectives])
    g = np.array([[r.metrics.get(k, math.nan) for k, _ in objectives] for r in results])
    g = g.reshape(len(results), len(objectives)) * sign
    me = g[index]
    if np.isnan(me).any():
        return []
    with np.errstate(invalid="ignore"):
        ge = np.all(g >= me, axis=1)
        gt = np.any(g > me, axis=1)
    return [int(i) for i in np.flatnonzero(ge & gt)]


def main_effects(
    results: Sequence[DesignResult], names: Sequence[str], bins: int = 5
) -> dict[str, dict[str, float]]:
    """How much each varied parameter moves each metric: ``{metric: {name: effect}}``.

    The effect of ``name`` on a metric is the range (max - min) of the metric's mean
    over the designs sharing a value of ``name`` (its main effect, averaged over the
    other parameters), divided by the metric's mean over all designs. Parameters with
    more than 25 distinct values (a random sample) are grouped into ``bins`` quantile
    bins. Failed designs and non-finite values are left out; NaN when fewer than two
    groups remain.
    """
    out: dict[str, dict[str, float]] = {}
    for key in _METRIC_KEYS:
        y = np.array([r.metrics.get(key, math.nan) for r in results], dtype=float)
        ok = np.isfinite(y)
        out[key] = {}
        for name in names:
            x = np.array([r.values[name] for r in results], dtype=float)[ok]
            yk = y[ok]
            if yk.size == 0 or np.mean(yk) == 0.0:
                out[key][name] = math.nan
                continue
            levels = np.unique(x)
            if levels.size > 25:
                edges = np.quantile(x, np.linspace(0.0, 1.0, bins + 1))
                group = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
            else:
                group = np.searchsorted(levels, x)
            means = [yk[group == g].mean() for g in np.unique(group)]
            out[key][name] = (
                float((max(means) - min(means)) / abs(np.mean(yk))) if len(means) > 1 else math.nan
            )
    return out
