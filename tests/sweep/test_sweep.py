"""Design sweeps in this process: designs, metrics against independent computations,
failures as rows, the table (append, resume, Parquet), analysis, plots and the CLI."""

from __future__ import annotations

import math

import numpy as np
import pytest

import dpra_pin
from dpra_pin import sweep as sw
from dpra_pin.errors import DpraError, InputError, ParameterError, SamplingError
from dpra_pin.jacobians import condition_numbers
from dpra_pin.kinematics import leg_joints_batch
from dpra_pin.kinematics.limits import within_limits
from dpra_pin.mechanics.drives import motor_torques
from dpra_pin.mechanics.statics import static_forces
from dpra_pin.model.collision import clearance
from dpra_pin.model.robot import load
from dpra_pin.params import load_params
from dpra_pin.sweep import table as tb
from dpra_pin.sweep.analysis import (
    dominating,
    main_effects,
    pareto_designs,
    pareto_front,
    pareto_objectives,
)
from dpra_pin.workspace import orientational_workspace, positional_workspace

FAST = sw.SweepSettings(step=0.05, angle_step=math.radians(3.0), points=12, seed=3)


# --- designs ---------------------------------------------------------------------------


def test_vary_parse_and_grid():
    a = sw.VaryRange.parse("rB1=0.2:0.3:11")
    b = sw.VaryRange.parse(" cp = 0.0:0.04:5".replace(" ", ""))
    assert (a.name, a.start, a.stop, a.count) == ("rB1", 0.2, 0.3, 11)
    grid = sw.design_grid([a, b])
    assert len(grid) == 55
    assert grid[0] == {"rB1": 0.2, "cp": 0.0} and grid[-1] == {"rB1": 0.3, "cp": 0.04}
    assert grid[1] == {"rB1": 0.2, "cp": 0.01}  # the last range varies fastest
    assert sorted({d["rB1"] for d in grid}) == pytest.approx(np.arange(11) * 0.01 + 0.2)
    assert sw.design_grid([sw.VaryRange("l2", 0.7, 0.7, 1)]) == [{"l2": 0.7}]


def test_samples_seeded_within_ranges():
    ranges = [sw.VaryRange.parse("rB1=0.2:0.3", need_count=False), sw.VaryRange("cp", 0, 0.04)]
    a = sw.design_samples(ranges, 200, seed=7)
    assert a == sw.design_samples(ranges, 200, seed=7)
    assert a != sw.design_samples(ranges, 200, seed=8)
    x = np.array([[d["rB1"], d["cp"]] for d in a])
    assert np.all((x >= [0.2, 0.0]) & (x <= [0.3, 0.04]))
    assert x[:, 0].std() > 0.02  # spread over the range, not one point


@pytest.mark.parametrize(
    ("text", "error", "words"),
    [
        ("rBX=0.2:0.3:3", ParameterError, "unknown parameter"),
        ("rB1=0.2:0.3:0", InputError, "COUNT"),
        ("rB1=0.3:0.2:3", InputError, "must not exceed"),
        ("rB1=0.2:0.3", InputError, "COUNT missing"),
        ("rB1=0.2:x:3", InputError, "not a number"),
        ("rB1=0.2:0.3:2.5", InputError, "COUNT"),
        ("rB1=0.2:nan:3", InputError, "finite"),
        ("rB1", InputError, "NAME=START:STOP:COUNT"),
        ("rB1=0.2:0.2:3", InputError, "COUNT must be 1"),
    ],
)
def test_vary_bad_input(text, error, words):
    with pytest.raises(error, match=words) as info:
        sw.VaryRange.parse(text)
    assert isinstance(info.value, DpraError)


def test_bad_designs_and_settings():
    r = sw.VaryRange("rB1", 0.2, 0.3, 2)
    with pytest.raises(InputError, match="twice"):
        sw.design_grid([r, r])
    with pytest.raises(InputError):
        sw.design_grid([])
    with pytest.raises(InputError, match="limit"):
        sw.design_grid([sw.VaryRange("rB1", 0, 1, 1001), sw.VaryRange("cp", 0, 1, 1001)])
    for bad in ({"step": 0}, {"step": 1.0}, {"points": 0}, {"seed": -1}, {"payload": -1}):
        with pytest.raises(InputError):
            sw.SweepSettings(**bad)


# --- metrics -------------------------------------------------------------------------


@pytest.mark.slow
def test_metrics_match_independent_computations():
    """Volumes by the workspace functions on Params built the CLI's way; cond(J) by
    Pinocchio's condition_numbers (paper_jacobian + SVD); the worst motor torque by
    solving the equilibrium with the explicit worst wrench of each leg."""
    base = load_params()
    r = sw.evaluate_design(4, {"rB1": 0.27, "cp": 0.03}, base, FAST)
    assert r.ok and r.index == 4 and r.seconds > 0
    p = load_params(overrides={"rB1": 0.27, "cp": 0.03})
    full, lim, free = positional_workspace(p, FAST.step, interference=True)
    assert r.metrics["positional_volume_m3"] == full.volume
    assert r.metrics["positional_volume_limits_m3"] == lim.volume
    assert r.metrics["positional_volume_interference_free_m3"] == free.volume
    assert (
        r.metrics["positional_volume_m3"]
        != sw.evaluate_design(0, {}, base, FAST).metrics["positional_volume_m3"]
    )
    o = orientational_workspace(p, step=FAST.angle_step)
    assert r.metrics["orientational_area_rad2"] == o.area
    assert r.metrics["orientational_half_square_rad"] == o.half_square
    o = orientational_workspace(p, step=FAST.angle_step, limits=True)
    assert r.metrics["orientational_area_limits_rad2"] == o.area
    assert r.metrics["orientational_half_square_limits_rad"] == o.half_square
    o = orientational_workspace(p, step=FAST.angle_step, interference=True)
    assert r.metrics["orientational_area_interference_free_rad2"] == o.area
    assert r.metrics["orientational_half_square_interference_free_rad"] == o.half_square

    theta = sw.design_points(p, FAST)
    legs = leg_joints_batch(p, theta)
    assert theta.shape == (FAST.points, 6) and np.all(within_limits(p, theta, legs))
    dm = load(p)
    # the points collide nowhere, by coal (not the batch distances that chose them)
    assert all(
        clearance(dm, dm.configuration(t, lg)).min_distance > 0
        for t, lg in zip(theta, legs, strict=True)
    )
    conds = [
        condition_numbers(dm, t, lg, threshold=np.inf).J for t, lg in zip(theta, legs, strict=True)
    ]
    assert r.metrics["jacobian_cond_median"] == pytest.approx(np.median(conds), rel=1e-9)
    assert r.metrics["jacobian_cond_max"] == pytest.approx(max(conds), rel=1e-9)

    worst = []
    for t, lg in zip(theta, legs, strict=True):
        q = dm.configuration(t, lg)
        s0 = static_forces(dm, q, payload=50.0)
        per_leg = []
        for i in range(5):  # force and moment of the given size against leg i's load
            col = s0.J_closed[:, i]
            sgn = -np.sign(s0.tau_a[i])
            f = sgn * 300.0 * col[:3] / np.linalg.norm(col[:3])
            m = sgn * 60.0 * col[3:] / np.linalg.norm(col[3:])
            s = static_forces(dm, q, force=f, moment=m, payload=50.0)
            per_leg.append(abs(motor_torques(p, s.tau_a)[i]))
        worst.append(max(per_leg))
    assert r.metrics["motor_torque_max_Nm"] == pytest.approx(max(worst), rel=1e-9)
    assert r.metrics["motor_torque_median_Nm"] == pytest.approx(np.median(worst), rel=1e-9)


def test_without_interference():
    quick = sw.SweepSettings(
        step=0.05, angle_step=math.radians(3.0), points=12, seed=3, interference=False
    )
    r = sw.evaluate_design(0, {"cp": 0.03}, None, quick)
    full = sw.evaluate_design(0, {"cp": 0.03}, None, FAST)
    assert r.ok and math.isnan(r.metrics["positional_volume_interference_free_m3"])
    assert math.isnan(r.metrics["orientational_area_interference_free_rad2"])
    assert r.metrics["positional_volume_limits_m3"] == full.metrics["positional_volume_limits_m3"]
    assert sw.config_fingerprint(load_params(), ["cp"], quick) != sw.config_fingerprint(
        load_params(), ["cp"], FAST
    )


def test_the_fingerprint_changes_with_the_version(monkeypatch):
    before = sw.config_fingerprint(load_params(), ["cp"], FAST)
    monkeypatch.setattr(
        "dpra_pin.sweep.evaluation.version", lambda name: dpra_pin.__version__ + ".post1"
    )
    assert sw.config_fingerprint(load_params(), ["cp"], FAST) != before


def test_failing_designs_are_rows():
    bad = sw.evaluate_design(0, {"rB1": -0.1}, None, FAST)
    assert bad.error_kind == "design" and "rB1" in bad.error and not bad.ok
    assert all(math.isnan(v) for v in bad.metrics.values())
    # strokes that leave almost no workspace: the volumes are there, the sampling fails
    empty = sw.evaluate_design(1, {"L13_min": 1.1}, None, FAST)
    assert empty.error_kind == "design" and "SamplingError" in empty.error
    assert 0 <= empty.metrics["positional_volume_m3"] < 1e-3
    assert math.isnan(empty.metrics["jacobian_cond_median"])
    with pytest.raises(SamplingError):
        sw.design_points(load_params(overrides={"L13_min": 1.1}), FAST)


@pytest.mark.slow
def test_run_sweep_serial_order_skip_and_callback():
    designs = sw.design_grid([sw.VaryRange("cp", 0.0, 0.04, 3)])
    seen = []
    out = sw.run_sweep(designs, settings=FAST, workers=0, skip={1}, on_result=seen.append)
    assert [r.index for r in out] == [0, 2] and seen == out
    assert out[1].values == {"cp": 0.04}
    with pytest.raises(InputError, match="every design"):
        sw.run_sweep([{"cp": 0.0}, {"rB1": 0.2}], settings=FAST, workers=0)
    with pytest.raises(InputError):
        sw.run_sweep(designs, settings=FAST, workers=-1)


def test_small_sweeps_run_in_this_process_by_default(monkeypatch, tmp_path):
    from dpra_pin.cli import main
    from dpra_pin.sweep import job as sweep_job
    from dpra_pin.sweep import run as sweep_run

    default = sw.SweepSettings()
    one = sweep_run.estimated_seconds(default, 1)
    assert sweep_run.estimated_seconds(default, 7) == pytest.approx(7 * one)
    # the voxel count of a halved step is 8 times, the pixel count of a halved angle 4 times
    fine = sw.SweepSettings(step=0.01)
    coarse = sw.SweepSettings(step=0.04)
    assert sweep_run.estimated_seconds(fine, 1) - one == pytest.approx(
        8 * (one - sweep_run.estimated_seconds(coarse, 1))
    )
    limit = sweep_run.LOCAL_CLUSTER_MIN_SECONDS
    small = math.floor(limit / one - 1e-9)  # the largest sweep below the limit
    monkeypatch.setattr(sweep_run, "dask_available", lambda: True)
    assert sweep_run.choose_workers(None, default, small, cores=4) == 0
    assert sweep_run.choose_workers(None, default, small + 1, cores=4) == 4
    assert sweep_run.choose_workers(None, default, 10**6, cores=1) == 0
    assert sweep_run.choose_workers(3, default, 1, cores=4) == 3  # asked for: always
    assert sweep_run.choose_workers(0, default, 10**6, cores=4) == 0
    monkeypatch.setattr(sweep_run, "dask_available", lambda: False)
    assert sweep_run.choose_workers(None, default, 10**6, cores=4) == 0
    with pytest.raises(InputError):
        sweep_run.choose_workers(-1, default, 1)

    def no_cluster(*args, **kwargs):
        raise AssertionError("a local cluster was started")

    monkeypatch.setattr(sweep_run, "dask_client", no_cluster)
    monkeypatch.setattr(sweep_job, "dask_client", no_cluster)
    cheap = sw.SweepSettings(step=0.1, angle_step=math.radians(5.0), points=4, interference=False)
    out = sw.run_sweep([{"cp": 0.02}], settings=cheap)
    assert len(out) == 1 and out[0].ok
    args = ["sweep", "--vary", "cp=0.01:0.03:2", "--no-plots", "-o", str(tmp_path / "s.csv")]
    args += ["--step", "0.1", "--angle-step", str(math.radians(5.0)), "--points", "4"]
    assert main([*args, "--no-interference"]) == 0  # no --workers: in this process


# --- analysis ------------------------------------------------------------------------


def test_pareto_front_against_brute_force(rng):
    v = rng.normal(size=(60, 3))
    v[5] = np.nan
    v[7] = v[8]  # equal rows do not dominate each other
    maximize = [True, False, True]
    front = pareto_front(v, maximize)
    g = v * np.array([1, -1, 1])
    for i in range(60):
        dominated = any(
            np.all(g[j] >= g[i]) and np.any(g[j] > g[i]) for j in range(60) if j != i and j != 5
        )
        assert front[i] == (not dominated and i != 5)
    assert front[7] == front[8]
    with pytest.raises(InputError):
        pareto_front(v, [True, False])


def _result(i, values, **metrics):
    m = dict.fromkeys((k for k, _ in sw.METRICS), 1.0)
    m.update(metrics)
    return sw.DesignResult(i, values, m, 0.1)


def test_main_effects_and_pareto_designs():
    nan = {
        "positional_volume_interference_free_m3": math.nan,
        "orientational_area_interference_free_rad2": math.nan,
    }
    res = [
        _result(
            i, {"a": a, "b": b}, positional_volume_m3=1.0 + a, orientational_area_rad2=2.0, **nan
        )
        for i, (a, b) in enumerate((a, b) for a in (0.0, 1.0) for b in (5.0, 6.0, 7.0))
    ]
    # no interference-free metrics: the strokes-only ones are the objectives
    assert [k for k, _ in pareto_objectives(res)] == [
        "positional_volume_m3",
        "orientational_area_rad2",
        "jacobian_cond_median",
    ]
    e = main_effects(res, ["a", "b"])
    assert e["positional_volume_m3"]["a"] == pytest.approx(1.0 / 1.5)
    assert e["positional_volume_m3"]["b"] == 0.0
    assert e["orientational_area_rad2"] == {"a": 0.0, "b": 0.0}
    # volume grows with a, everything else equal: only a = 1 is on the front
    assert pareto_designs(res).tolist() == [False] * 3 + [True] * 3
    assert dominating(res, 0) == [3, 4, 5] and dominating(res, 4) == []
    free = [
        _result(i, r.values, positional_volume_interference_free_m3=2.0 - r.values["a"])
        for i, r in enumerate(res)
    ]
    assert pareto_objectives(free)[0] == ("positional_volume_interference_free_m3", True)
    assert pareto_designs(free).tolist() == [True] * 3 + [False] * 3


# --- table and files -----------------------------------------------------------------


def test_table_round_trip_and_resume_checks(tmp_path):
    designs = [{"cp": 0.01}, {"cp": 0.02}, {"cp": 0.03}]
    cfg = sw.config_fingerprint(load_params(), ["cp"], FAST)
    m = {k: 0.1 * j + 1.0 / 3.0 for j, (k, _) in enumerate(sw.METRICS)}
    m["jacobian_cond_max"] = math.inf
    ok = sw.DesignResult(0, designs[0], m, 0.5)
    failed = sw.DesignResult(1, designs[1], dict.fromkeys(m, math.nan), 0.2, "boom", "design")
    lost = sw.DesignResult(2, designs[2], dict.fromkeys(m, math.nan), math.nan, "gone", "worker")
    cols = tb.table_columns(["cp"])
    path = tmp_path / "t.csv"
    with tb.TableWriter(path, cols) as w:
        for r in (ok, failed, lost):
            w.append(tb.result_row(r, FAST, cfg))
    with path.open("a") as f:
        f.write("3,0.04,0.5")  # a row cut short by a crash
    done = tb.resumed_results(path, designs, ["cp"], cfg)
    assert sorted(done) == [0, 1]  # the lost one is evaluated again
    assert done[0].metrics == m and done[0].seconds == 0.5
    assert done[1].error == "boom" and math.isnan(done[1].metrics["positional_volume_m3"])
    with pytest.raises(InputError, match="other settings"):
        tb.resumed_results(path, designs, ["cp"], "another")
    with pytest.raises(InputError, match="not in this sweep"):
        tb.resumed_results(path, designs[1:], ["cp"], cfg)
    with pytest.raises(InputError, match="other columns"):
        tb.resumed_results(path, [{"rB1": 0.2}], ["rB1"], cfg)
    assert tb.resumed_results(tmp_path / "none.csv", designs, ["cp"], cfg) == {}


def test_progress_bar_counts_failures(capsys):
    designs = [{"rB1": 0.25}, {"rB1": -1.0}]
    sw.run_sweep(designs, settings=FAST, workers=0, progress=True)
    err = capsys.readouterr().err
    assert "2/2" in err and "failed 1" in err


class _Scheduler:
    """A scheduler's rpc stand-in: ``identity`` lists workers and their heartbeat times."""

    address = "tcp://fake:8786"

    def __init__(self, beats):
        self.beats = beats  # callable: look number -> {worker: last_seen}
        self.looks = 0

    def identity(self, n_workers=-1):
        self.looks += 1
        return {"workers": {w: {"last_seen": t} for w, t in self.beats(self.looks).items()}}


class _Client:
    status = "running"

    def __init__(self, beats):
        self.scheduler = _Scheduler(beats)

    def sync(self, func, *args, callback_timeout=None, **kwargs):
        return func(*args, **kwargs)


def _watch_for(beats, seconds, monkeypatch):
    """Run the sweep's worker watch on a fake clock for ``seconds``: the error it raises
    (``None`` if none), and the fake time it took."""
    from dpra_pin.errors import SchedulerError
    from dpra_pin.sweep import run as sweep_run

    clock = [0.0]
    monkeypatch.setattr(sweep_run.time, "monotonic", lambda: clock[0])
    watch = sweep_run._WorkerWatch(_Client(beats), 3.0, 10)
    while clock[0] < seconds:
        clock[0] += 0.5
        try:
            watch.check(7)
        except SchedulerError as exc:
            return exc, clock[0]
    return None, clock[0]


def test_a_worker_whose_heartbeat_stops_counts_as_gone(monkeypatch):
    """A worker killed with kill -9 stays listed by the scheduler (until its time-to-live,
    minutes) but its heartbeat stops: the sweep ends within the grace and --timeout."""
    from dpra_pin.sweep.run import HEARTBEAT_GRACE

    exc, t = _watch_for(lambda look: {"w1": 100.0, "w2": 100.0}, 60.0, monkeypatch)
    assert exc is not None and "every worker left mid-sweep" in exc.reason
    assert HEARTBEAT_GRACE + 3.0 <= t <= HEARTBEAT_GRACE + 3.0 + 2.0


def test_workers_that_beat_keep_the_sweep_waiting(monkeypatch):
    exc, _ = _watch_for(lambda look: {"w1": 100.0 + look, "w2": 50.0}, 60.0, monkeypatch)
    assert exc is None  # w1 beats: a slow design is waited for
