"""The sweep's request (:mod:`dpra_pin.sweep.request`): ranges, designs and base
parameters read once into a plan, then the job's files and engine."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from dpra_pin.errors import InputError, ParameterError
from dpra_pin.params import load_params
from dpra_pin.sweep import SweepSettings
from dpra_pin.sweep import request as rq
from dpra_pin.sweep import run as sweep_run

QUICK = SweepSettings(step=0.05, angle_step=math.radians(3.0), points=5, interference=False)


def test_plan_of_a_grid_and_its_base():
    plan = rq.read_sweep_plan(
        rq.SweepRequest(vary=("rB1=0.2:0.3:3", "cp=0:0.02:2"), overrides=("h2=0.1",))
    )
    assert plan.names == ("rB1", "cp")
    got = sorted((d["rB1"], d["cp"]) for d in plan.designs)
    want = sorted((a, c) for a in np.linspace(0.2, 0.3, 3) for c in np.linspace(0.0, 0.02, 2))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    assert plan.base == load_params(overrides={"h2": 0.1})


def test_plan_of_a_sample_follows_its_seed():
    def sample(seed):
        settings = SweepSettings(seed=seed)
        request = rq.SweepRequest(vary=("rB1=0.2:0.3",), samples=7, settings=settings)
        return [d["rB1"] for d in rq.read_sweep_plan(request).designs]

    a = sample(4)
    assert len(a) == 7 and all(0.2 <= v <= 0.3 for v in a) and len(set(a)) == 7
    assert sample(4) == a and sample(5) != a


def test_plan_refusals():
    with pytest.raises(InputError, match="give at least one"):
        rq.read_sweep_plan(rq.SweepRequest(vary=()))
    with pytest.raises(InputError):
        rq.read_sweep_plan(rq.SweepRequest(vary=("rB1=0.2:0.3",)))  # a grid needs COUNT
    with pytest.raises(ParameterError, match="nosuch"):
        rq.read_sweep_plan(rq.SweepRequest(vary=("rB1=0.2:0.3:2",), overrides=("nosuch=1",)))


def test_job_files_and_engine(monkeypatch):
    request = rq.SweepRequest(vary=("rB1=0.2:0.3:2",), settings=QUICK, output="out/t.csv")
    plan = rq.read_sweep_plan(request)
    job = rq.sweep_job(request, plan)
    assert job.output == Path("out/t.csv") and job.plots == Path("out/t_plots")
    assert list(job.names) == ["rB1"] and job.designs == plan.designs and job.workers is None
    bare = rq.SweepRequest(vary=request.vary, settings=QUICK, no_plots=True)
    assert rq.sweep_job(bare, plan).plots is None
    with pytest.raises(InputError, match="exclude each other"):
        rq.sweep_job(rq.SweepRequest(vary=request.vary, no_plots=True, plots="p"), plan)
    # a sweep long enough for a local cluster runs here when Dask is missing
    monkeypatch.setattr(sweep_run, "LOCAL_CLUSTER_MIN_SECONDS", 0.0)
    monkeypatch.setattr(rq, "LOCAL_CLUSTER_MIN_SECONDS", 0.0)
    monkeypatch.setattr(rq, "dask_available", lambda: False)
    assert rq.sweep_job(request, plan).workers == 0
    monkeypatch.setattr(rq, "dask_available", lambda: True)
    assert rq.sweep_job(request, plan).workers is None
    given = rq.SweepRequest(vary=request.vary, settings=QUICK, workers=3)
    monkeypatch.setattr(rq, "dask_available", lambda: False)
    assert rq.sweep_job(given, plan).workers == 3
