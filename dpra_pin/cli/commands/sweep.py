"""``dpra sweep``: workspace, conditioning and loads of many designs, locally or on Dask."""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import time
from pathlib import Path

from ...errors import InputError
from ...files import check_output_dir, check_output_file
from ...sweep.designs import MAX_DESIGNS
from ...sweep.evaluation import MAX_POINTS
from ...workspace.grid import MIN_STEP
from ..options import add_params_options, count, params_from_args, real, seed
from ..output import emit_json, report_written

DESCRIPTION = (
    "Evaluate a grid (--vary NAME=START:STOP:COUNT, repeatable) or a seeded "
    "random sample (--samples N within the --vary ranges) of designs: positional "
    "volume and orientational area and largest centred square (strokes only, with "
    "joint limits, interference-free), median and worst condition number of J and "
    "the median and worst leg motor torque for the paper's load case (300 N, 60 N m, "
    "50 kg) at seeded workspace points. Writes a table (CSV, and Parquet with "
    "pyarrow) as results arrive, and PNG plots. Runs on local worker processes (all "
    "cores) or a Dask scheduler. SI units; 'wrote FILE' on stderr for each file."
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
    parser.add_argument(
        "--samples",
        type=count(1, MAX_DESIGNS),
        metavar="N",
        help="N random designs within the ranges",
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="seed of the sample and of the points (0)"
    )
    parser.add_argument(
        "--step",
        type=real(MIN_STEP, 0.25, unit="m"),
        default=0.02,
        metavar="M",
        help="voxel edge (m), default 0.02",
    )
    parser.add_argument(
        "--angle-step",
        type=real(math.radians(0.01), math.radians(10.0), unit="rad"),
        default=math.radians(0.5),
        metavar="RAD",
        help="pixel edge of the orientational grid (rad), 0.5 deg",
    )
    parser.add_argument(
        "--no-interference",
        action="store_true",
        help="skip the interference-free metrics (about 20x faster a design)",
    )
    parser.add_argument(
        "--points",
        type=count(1, MAX_POINTS),
        default=200,
        metavar="N",
        help="workspace points per design for cond(J) and the torques (200)",
    )
    parser.add_argument(
        "-o", "--output", default="sweep.csv", metavar="FILE", help="the table (sweep.csv)"
    )
    parser.add_argument(
        "--plots",
        metavar="DIR",
        help="folder of the plots (default: the table's name with _plots)",
    )
    parser.add_argument("--no-plots", action="store_true", help="write no plots")
    parser.add_argument(
        "--resume", action="store_true", help="keep the designs already in the table"
    )
    parser.add_argument(
        "--workers",
        type=count(0, 1024),
        metavar="N",
        help="local worker processes (default: all cores; 0: in this process)",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://host:8786"
    )
    parser.add_argument(
        "--timeout",
        type=real(0.0, 3600.0, low_open=True, unit="s"),
        default=10.0,
        metavar="S",
        help="seconds to wait for the scheduler and its first worker (10)",
    )
    parser.add_argument(
        "--bench",
        action="store_true",
        help="measure designs/s in this process, on 1 and 2 local workers (and on "
        "--scheduler) and the per-task overhead; writes no table",
    )
    parser.add_argument(
        "--repeats",
        type=count(1, 1000),
        default=3,
        metavar="N",
        help="--bench: runs per figure (3)",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)


def _designs(args: argparse.Namespace):
    from ...sweep.designs import VaryRange, design_grid, design_samples

    if not args.vary:
        raise InputError("--vary", None, "give at least one NAME=START:STOP:COUNT")
    sample = args.samples is not None
    ranges = [VaryRange.parse(v, need_count=not sample) for v in args.vary]
    if sample:
        return ranges, design_samples(ranges, args.samples, args.seed)
    return ranges, design_grid(ranges)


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


def run(args: argparse.Namespace) -> int:
    """Run the sweep (or its benchmark) and report."""
    from ... import sweep as sw
    from ...sweep import table as tb

    t0 = time.perf_counter()
    settings = sw.SweepSettings(
        step=args.step,
        angle_step=args.angle_step,
        points=args.points,
        seed=args.seed,
        interference=not args.no_interference,
    )
    ranges, designs = _designs(args)
    names = [r.name for r in ranges]
    base = params_from_args(args)
    if args.repeats < 1:
        raise InputError("--repeats", args.repeats, "must be >= 1")
    if args.bench:
        return _bench(args, base, settings, designs)
    workers = args.workers
    quiet = args.json or not sys.stderr.isatty()
    if args.scheduler is None and workers is None and not sw.dask_available():
        workers = 0
        if not args.json:
            sys.stderr.write(
                "dpra sweep: Dask distributed is not installed: running in this process "
                "(pip install 'dpra_pin[dask]' for parallel sweeps)\n"
            )
    config = sw.config_fingerprint(base, names, settings)
    columns = tb.table_columns(names)
    output = check_output_file(args.output, "--output")
    folder = None
    if not args.no_plots:  # bad paths fail now, not after the sweep
        folder = Path(args.plots) if args.plots else output.with_name(output.stem + "_plots")
        check_output_dir(folder, "--plots")
    done = tb.resumed_results(output, designs, names, config) if args.resume else {}
    with contextlib.ExitStack() as stack:
        client = None  # the engine first: a scheduler that does not answer writes no file
        if args.scheduler is not None or workers != 0:
            client = stack.enter_context(sw.dask_client(workers, args.scheduler, args.timeout))
        writer = stack.enter_context(tb.TableWriter(output, columns, append=args.resume))

        def record(result) -> None:
            writer.append(tb.result_row(result, settings, config))

        new = sw.run_sweep(
            designs,
            base,
            settings,
            workers=0,
            client=client,
            skip=done,
            on_result=record,
            progress=not quiet,
        )
    results = sorted([*done.values(), *new], key=lambda r: r.index)
    rows = [tb.result_row(r, settings, config) for r in results]
    files = [tb.write_csv(output, columns, rows)]
    if tb.parquet_available():
        files.append(tb.write_parquet(output.with_suffix(".parquet"), columns, rows))
    if folder is not None:
        from ...sweep.plots import plot_sweep

        files += plot_sweep(results, folder, base=base)
    return _report(args, results, names, base, len(done), files, time.perf_counter() - t0)


def _base_index(results, base) -> int | None:
    b = base.as_dict()
    for i, r in enumerate(results):
        if all(math.isclose(v, b[n], rel_tol=1e-9, abs_tol=1e-12) for n, v in r.values.items()):
            return i
    return None


def _values(r) -> str:
    return ", ".join(f"{k}={v:.6g}" for k, v in r.values.items())


def _report(args, results, names, base, n_resumed, files, seconds) -> int:
    from ...sweep.analysis import dominating, main_effects, pareto_designs, pareto_objectives

    objectives = pareto_objectives(results)
    front = pareto_designs(results, objectives)
    effects = main_effects(results, names)
    failed = [r for r in results if not r.ok]
    ib = _base_index(results, base)
    beaten = dominating(results, ib, objectives) if ib is not None else []
    if args.json:
        emit_json(
            {
                "designs": [_design_json(r) for r in results],
                "seconds": seconds,
                "varied": names,
                "failed": len(failed),
                "resumed": n_resumed,
                "pareto_objectives": [{"metric": k, "maximize": m} for k, m in objectives],
                "pareto": [r.index for r, f in zip(results, front, strict=True) if f],
                "base_design": None if ib is None else results[ib].index,
                "base_dominated_by": [results[i].index for i in beaten],
                "effects": {
                    k: {n: _finite_or_none(v) for n, v in e.items()} for k, e in effects.items()
                },
                "files": [str(f) for f in files],
            }
        )
        report_written(files)
        return 0
    n = len(results)
    lines = [f"{n} designs ({n_resumed} from the table, {len(failed)} failed) in {seconds:.1f} s"]
    for r in failed[:5]:
        lines.append(f"  failed: {_values(r)}: {r.error}")
    if len(failed) > 5:
        lines.append(f"  ... and {len(failed) - 5} more (see the table)")
    (kv, _), (ka, _), (kc, _) = objectives
    lines.append(f"Pareto front ({kv}, {ka} up; {kc} down): {int(front.sum())} of {n} designs")
    shown = [r for r, f in zip(results, front, strict=True) if f]
    for r in shown[:10]:
        m = r.metrics
        lines.append(f"  {_values(r)}: {m[kv]:.4f} m^3, {m[ka]:.4f} rad^2, cond {m[kc]:.2f}")
    if len(shown) > 10:
        lines.append(f"  ... and {len(shown) - 10} more (see the plots)")
    if ib is not None:
        verdict = (
            "on the front"
            if front[ib]
            else f"dominated by {len(beaten)} designs, e.g. {_values(results[beaten[0]])}"
        )
        lines.append(f"the parameters' own design ({_values(results[ib])}): {verdict}")
    lines.append("main effects (range of the mean over each parameter / mean):")
    for k, e in effects.items():
        lines.append(f"  {k:48s} " + "  ".join(f"{name} {_percent(v)}" for name, v in e.items()))
    sys.stdout.write("\n".join(lines) + "\n")
    report_written(files)
    return 0


def _percent(v: float) -> str:
    """``v`` as a percentage, or ``n/a`` (no successful design to compare)."""
    return f"{100 * v:6.1f} %" if math.isfinite(v) else "   n/a  "


def _bench(args, base, settings, designs) -> int:
    from ...benchmark.throughput import benchmark_sweep, format_benchmark

    report = benchmark_sweep(
        designs,
        base,
        settings,
        scheduler=args.scheduler,
        timeout=args.timeout,
        repeats=args.repeats,
    )
    if args.json:
        emit_json(report)
    else:
        sys.stdout.write(format_benchmark(report) + "\n")
    return 0
