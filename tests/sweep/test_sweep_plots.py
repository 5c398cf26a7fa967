"""The sweep's effects plot draws absent effects (NaN) as hatched "n/a" bars, never as
empty bars that read as 0 %."""

import math

import numpy as np

from dpra_pin.sweep import plots


def test_absent_effects_are_hatched_and_labelled(tmp_path, monkeypatch):
    effects = {
        "positional_volume_m3": {"a": 0.2, "b": 0.05},
        "orientational_area_rad2": {"a": math.nan, "b": 0.1},
        "cond_J_median": {"a": math.nan, "b": math.nan},  # not computed by this sweep
    }
    keys, names, h = plots.effect_bars(effects)
    assert keys == list(effects) and names == ["a", "b"]
    assert np.array_equal(np.isnan(h), [[False, False], [True, False], [True, True]])
    assert h[0, 0] == 20.0

    figures = []
    real_save = plots._save

    def capture(fig, stem):
        figures.append(fig)
        return real_save(fig, stem)

    monkeypatch.setattr(plots, "_save", capture)
    written = plots.plot_effects(effects, tmp_path / "effects")
    assert written and all(p.exists() and p.suffix == ".png" for p in written)
    (ax,) = figures[0].axes
    hatched = [p for p in ax.patches if p.get_hatch()]
    filled = [p for p in ax.patches if not p.get_hatch()]
    assert len(hatched) == 3  # one per NaN, each the full height of the axes
    assert all(math.isclose(p.get_height(), ax.get_ylim()[1]) for p in hatched)
    assert sorted(round(p.get_height(), 9) for p in filled) == [5.0, 10.0, 20.0]
    assert sum(t.get_text() == "n/a" for t in ax.texts) == 3
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert sum("(not computed)" in t for t in ticks) == 1
    assert "n/a (not computed)" in [t.get_text() for t in ax.get_legend().get_texts()]
