"""``dpra sweep``: workspace, conditioning and loads of many designs, locally or on Dask."""

from __future__ import annotations

import argparse
import math
import sys

from ...benchmark.throughput import benchmark_sweep, format_benchmark
from ...paper import LOAD_CASE
from ...sweep import MAX_DESIGNS, MAX_POINTS, SweepSettings
from ...sweep.job import run_job
from ...sweep.request import SweepRequest, read_sweep_plan, sweep_job
from ...workspace.grid import MIN_STEP
from ..options import (
    add_count_option,
    add_flag,
    add_json_option,
    add_output_option,
    add_params_options,
    add_plots_option,
    add_real_option,
    seed,
)
from ..output import emit_json, report_written

DESCRIPTION = (
    "Evaluate a grid (--vary NAME=START:STOP:COUNT, repeatable) or a seeded "
    "random sample (--samples N within the --vary ranges) of designs: positional "
    "volume and orientational area and largest centred square (strokes only, with "
    "joint limits, interference-free), median and worst condition number of J and "
    "the median and worst leg motor torque for the paper's load case "
    f"({LOAD_CASE.force:g} N, {LOAD_CASE.moment:g} N m, {LOAD_CASE.payload:g} kg) at seeded "
    "workspace points. Writes a table (CSV, and Parquet with pyarrow) as results arrive, "
    "and PNG plots. Runs in this process, on local Dask worker processes (--workers N; by "
    "default for a long sweep) or on a Dask scheduler (--scheduler). SI units; 'wrote "
    "FILE' on stderr for each file."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra sweep``."""
    parser.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="NAME=START:STOP:COUNT",
        help="a parameter and its grid (repeatable); with --samples COUNT may be left out",
    )
    add_count_option(
        parser, "--samples", 1, MAX_DESIGNS, metavar="N", help="N random designs within the ranges"
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of the sample and of the points")
    add_real_option(
        parser, "--step", MIN_STEP, 0.25, unit="m", default=0.02, metavar="M", help="voxel edge (m)"
    )
    add_real_option(
        parser,
        "--angle-step",
        math.radians(0.01),
        math.radians(10.0),
        unit="rad",
        default=math.radians(0.5),
        metavar="RAD",
        help="pixel edge of the orientational grid (rad)",
    )
    add_flag(
        parser,
        "--no-interference",
        "skip the interference-free metrics (the costliest part of a design)",
    )
    add_count_option(
        parser,
        "--points",
        1,
        MAX_POINTS,
        default=200,
        metavar="N",
        help="workspace points per design for cond(J) and the torques",
    )
    add_output_option(parser, "the table (CSV)", default="sweep.csv")
    add_plots_option(parser, "folder of the plots (default: the table's name with _plots)")
    add_flag(parser, "--no-plots", "write no plots (not with --plots)")
    add_flag(
        parser,
        "--resume",
        "keep the designs already in the table (computed with the same settings) and "
        "evaluate the rest",
    )
    add_flag(
        parser,
        "--overwrite",
        "replace a table that holds rows (without --resume or --overwrite such a table "
        "is refused: no result is lost unasked)",
    )
    add_count_option(
        parser,
        "--workers",
        0,
        1024,
        metavar="N",
        help="local Dask worker processes (0: in this process; default: in this process "
        "unless the sweep is long enough to pay for a local cluster of all cores)",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://host:8786"
    )
    add_real_option(
        parser,
        "--timeout",
        0.0,
        3600.0,
        low_open=True,
        unit="s",
        default=10.0,
        metavar="S",
        help="seconds to wait for the scheduler and its first worker",
    )
    add_flag(
        parser,
        "--bench",
        "measure designs/s in this process, on 1 and 2 local workers (and on "
        "--scheduler) and the per-task overhead; writes no table",
    )
    add_count_option(
        parser, "--repeats", 1, 1000, default=3, metavar="N", help="--bench: runs per figure"
    )
    add_json_option(parser)
    add_params_options(parser)


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _design_json(r) -> dict:
    d: dict = {"design": r.index, **r.values}
    d.update({k: _finite_or_none(v) for k, v in r.metrics.items()})
    d["time_s"] = _finite_or_none(r.seconds)
    if r.error:
        d["error"] = r.error
        d["error_kind"] = r.error_kind
    return d


def _request(args: argparse.Namespace) -> SweepRequest:
    """The request of the command line (every number checked by the parser)."""
    settings = SweepSettings(
        step=args.step,
        angle_step=args.angle_step,
        points=args.points,
        seed=args.seed,
        interference=not args.no_interference,
    )
    return SweepRequest(
        vary=tuple(args.vary),
        samples=args.samples,
        settings=settings,
        params_file=args.params,
        overrides=tuple(args.overrides),
        output=args.output,
        plots=args.plots,
        no_plots=args.no_plots,
        resume=args.resume,
        overwrite=args.overwrite,
        workers=args.workers,
        scheduler=args.scheduler,
        timeout=args.timeout,
        progress=not (args.json or not sys.stderr.isatty()),
    )


def run(args: argparse.Namespace) -> int:
    """Run the sweep (or its benchmark) and report."""
    request = _request(args)
    plan = read_sweep_plan(request)
    if args.bench:  # designs/s on each engine; writes no table
        report = benchmark_sweep(
            plan.designs,
            plan.base,
            request.settings,
            scheduler=args.scheduler,
            timeout=args.timeout,
            repeats=args.repeats,
        )
        if args.json:
            emit_json(report)
        else:
            sys.stdout.write(format_benchmark(report) + "\n")
        return 0
    job = sweep_job(request, plan)
    if job.workers == 0 and request.workers is None and not args.json:
        sys.stderr.write(
            "dpra sweep: Dask distributed is not installed: running in this process "
            "(pip install 'dpra_pin[dask]' for parallel sweeps)\n"
        )
    outcome = run_job(job)
    if args.json:
        emit_json(_json(outcome, job.names))
    else:
        sys.stdout.write(_table(outcome) + "\n")
    report_written(outcome.files)
    return 0


def _values(r) -> str:
    return ", ".join(f"{k}={v:.6g}" for k, v in r.values.items())


def _json(o, names) -> dict:
    results, ib = o.results, o.base_index
    return {
        "designs": [_design_json(r) for r in results],
        "seconds": o.seconds,
        "varied": list(names),
        "failed": len(o.failed),
        "resumed": o.resumed,
        "pareto_objectives": [{"metric": k, "maximize": m} for k, m in o.objectives],
        "pareto": [r.index for r, f in zip(results, o.front, strict=True) if f],
        "base_design": None if ib is None else results[ib].index,
        "base_dominated_by": [results[i].index for i in o.dominated_by],
        "effects": {k: {n: _finite_or_none(v) for n, v in e.items()} for k, e in o.effects.items()},
        "files": [str(f) for f in o.files],
    }


def _table(o) -> str:
    results, failed, front, ib = o.results, o.failed, o.front, o.base_index
    n = len(results)
    lines = [f"{n} designs ({o.resumed} from the table, {len(failed)} failed) in {o.seconds:.1f} s"]
    for r in failed[:5]:
        lines.append(f"  failed: {_values(r)}: {r.error}")
    if len(failed) > 5:
        lines.append(f"  ... and {len(failed) - 5} more (see the table)")
    (kv, _), (ka, _), (kc, _) = o.objectives
    lines.append(f"Pareto front ({kv}, {ka} up; {kc} down): {int(front.sum())} of {n} designs")
    shown = [r for r, f in zip(results, front, strict=True) if f]
    for r in shown[:10]:
        m = r.metrics
        lines.append(f"  {_values(r)}: {m[kv]:.4f} m^3, {m[ka]:.4f} rad^2, cond {m[kc]:.2f}")
    if len(shown) > 10:
        lines.append(f"  ... and {len(shown) - 10} more (see the plots)")
    if ib is not None:
        beaten = o.dominated_by
        verdict = (
            "on the front"
            if front[ib]
            else f"dominated by {len(beaten)} designs, e.g. {_values(results[beaten[0]])}"
        )
        lines.append(f"the parameters' own design ({_values(results[ib])}): {verdict}")
    lines.append("main effects (range of the mean over each parameter / mean):")
    for k, e in o.effects.items():
        lines.append(f"  {k:48s} " + "  ".join(f"{name} {_percent(v)}" for name, v in e.items()))
    return "\n".join(lines)


def _percent(v: float) -> str:
    """``v`` as a percentage, or ``n/a`` (no successful design to compare)."""
    return f"{100 * v:6.1f} %" if math.isfinite(v) else "   n/a  "
