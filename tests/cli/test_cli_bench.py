"""``dpra bench --quick --json`` runs and returns every key (a smoke test: no timing
is asserted)."""

import json

import pytest

from dpra_pin.cli import main
from dpra_pin.paper import TABLE1_MS


@pytest.mark.slow
def test_bench_quick_json(capsys):
    assert main(["bench", "--quick", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "rows",
        "total_full_us",
        "total_simplified_us",
        "pinocchio_solve_us",
        "ratio_paper_vs_pinocchio",
        "batch_solves_per_s",
        "machine",
        "cycles",
    ):
        assert key in out, key
    names = [r["name"] for r in out["rows"]]
    assert names == list(TABLE1_MS)
    for r in out["rows"]:
        assert set(r) >= {"name", "median_us", "paper_ms", "speedup"}
        assert r["median_us"] > 0 and r["paper_ms"] == TABLE1_MS[r["name"]]
    steps = {r["name"]: r["median_us"] for r in out["rows"]}
    expected_full = sum(steps[n] for n in names[:7])
    assert abs(out["total_full_us"] - expected_full) < 1e-9 * expected_full
    assert out["batch_solves_per_s"] > 0 and out["pinocchio_solve_us"] > 0
    assert len(out["cycles"]) == 5
    for c in out["cycles"].values():
        assert c["p99_us"] >= c["median_us"] > 0
    assert out["ratio_paper_vs_pinocchio"] > 0
    # CPU time with the wall clock beside it; the ratios are of the CPU times
    pb = out["pinocchio"]
    assert out["ratio_paper_vs_pinocchio"] == pytest.approx(pb["solve_warm_us"] / pb["paper_dk_us"])
    wall_ratio = out["ratios"]["wall_pinocchio_warm_over_paper_dk"]
    assert wall_ratio == pytest.approx(pb["solve_warm_wall_us"] / pb["paper_dk_wall_us"])
    assert all(r["wall_us"] > 0 for r in out["rows"])
    assert all(c["wall_median_us"] > 0 for c in out["cycles"].values())
    assert out["batch_solves_per_s_wall"] > 0
    assert out["machine"]["clock"].startswith("thread CPU time")
