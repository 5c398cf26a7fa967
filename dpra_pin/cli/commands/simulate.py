"""``dpra simulate``: the velocity-control simulation (paper Fig. 5, 13, 14)."""

from __future__ import annotations

import argparse
import sys

from ...control.velocity_control import MAX_PERIOD, MIN_PERIOD
from ...files import check_output_dir, check_output_file
from ..options import (
    add_file_option,
    add_flag,
    add_json_option,
    add_params_options,
    add_path_options,
    add_plots_option,
    params_from_args,
    path_from_args,
    real,
)
from ..output import emit_json, margin_text, report_written
from ..progress import ProgressBar

_period_number = real(MIN_PERIOD, MAX_PERIOD, low_open=True, unit="s")


def _period(text: str) -> float | str:
    if text == "measured":
        return text
    try:
        float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"invalid period {text!r}: a number of seconds or 'measured'"
        ) from None
    try:
        return _period_number(text)
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (a number of seconds, or 'measured')") from None


DESCRIPTION = (
    "The control loop of the paper's Fig. 5 (direct kinematics, "
    "Jacobian, actuator velocity commands, ideal velocity tracking) along a straight "
    "line at R = I, by default the paper's experiment moved into this model's workspace "
    "(-0.6, 0, 1.7) -> (0.6, 0, 1.7) m, 200 mm/s with 0.1 s trapezoidal ramps; --start, "
    "--end, --speed, --accel-time and --profile set it as in `dpra torques`. Reports the "
    "path deviation (distance of O6 from the line)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra simulate``."""
    parser.add_argument(
        "--jacobian",
        choices=("full", "simplified"),
        default="full",
        help="the control loop's Jacobian: the paper's full (Eq. 28) or simplified (Eq. 28')",
    )
    parser.add_argument(
        "--period",
        type=_period,
        default=1e-3,
        metavar="S",
        help="control period (s), or 'measured': this machine's median cycle time",
    )
    add_flag(parser, "--delay", "apply each command one period late")
    add_flag(
        parser,
        "--table",
        "also run every Jacobian x period (paper's 7.64 and 4.3 ms, measured) x delay",
    )
    add_plots_option(parser, "write Fig. 13/14-like PNGs to DIR")
    add_file_option(
        parser,
        "--csv",
        "FILE",
        "write the trajectory (CSV): t, L1..L5, theta6, the tool pose x y z roll pitch "
        "yaw and the other 20 joints by name (s, m, rad; the roll joint is the actuator "
        "theta6: each name once); 'dpra view --animate FILE' plays it",
    )
    add_path_options(parser)
    add_json_option(parser)
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Simulate, print the deviation, write plots and CSV on request."""
    from ...benchmark.table1 import measure_cycle
    from ...control.plots import plot_simulation
    from ...control.velocity_control import deviation_table, simulate, write_csv

    if args.csv:
        check_output_file(args.csv, "--csv")
    if args.plots:
        check_output_dir(args.plots, "--plots")
    params = params_from_args(args)
    line = path_from_args(args)
    period = args.period
    if period == "measured":
        period = measure_cycle(params, args.jacobian).median_s
    with ProgressBar("dpra simulate", enabled=not args.json) as bar:
        result = simulate(
            params, line, jacobian=args.jacobian, period=period, delay=args.delay, progress=bar
        )
    out = result.summary()
    written = []
    if args.csv:
        written.append(write_csv(result, args.csv))
        out["csv"] = args.csv
    if args.plots:
        plots = plot_simulation(result, args.plots)
        written += plots
        out["plots"] = [str(p) for p in plots]
    if args.table:
        with ProgressBar("dpra simulate --table", enabled=not args.json) as bar:
            own = {k: measure_cycle(params, k).median_s for k in ("full", "simplified")}
            bar(0.02)
            out["table"] = deviation_table(params, own, line, progress=bar.part(0.02, 1.0))
    report_written(written)
    problems = []
    if out["over_speed_limit"]:
        problems.append("over the drive speed limit: " + ", ".join(out["over_speed_limit"]))
    if not out["within_limits"]:
        problems.append(f"joint limit {out['min_limit_margin_joint']} violated")
    if problems:
        sys.stderr.write("dpra simulate: warning: " + "; ".join(problems) + "\n")
    if args.json:
        emit_json(out)
        return 0
    p = out["path"]
    lines = [
        f"velocity control, {out['jacobian']} Jacobian, period {out['period_s'] * 1e3:.4g} ms"
        f"{', one-period delay' if out['delay'] else ''}: {out['cycles']} cycles",
        "path ("
        + " ".join(f"{v:.4g}" for v in p["start_m"])
        + ") m -> ("
        + " ".join(f"{v:.4g}" for v in p["end_m"])
        + f") m, {p['speed_mps']:.4g} m/s, {p['profile']} profile with "
        f"{p['accel_time_s']:.4g} s ramps, {p['duration_s']:.4g} s",
        f"path deviation: max {out['max_deviation_m'] * 1e3:.4f} mm, "
        f"RMS {out['rms_deviation_m'] * 1e3:.4f} mm",
        f"tracking error (vs the timed profile): max {out['max_tracking_error_m'] * 1e3:.4f} "
        f"mm; orientation error max {out['max_orientation_error_rad']:.3g} rad",
        "largest commanded speed / drive speed limit: "
        + ", ".join(f"{u * 100:.0f} %" for u in out["speed_use"])
        + " (L1..L5, theta6)",
        f"joint limits: {'all held' if out['within_limits'] else 'VIOLATED'}, smallest "
        f"margin {margin_text(out['min_limit_margin_joint'], out['min_limit_margin'])} "
        f"({out['min_limit_margin_joint']})",
    ]
    if "table" in out:
        table = [
            (
                row["jacobian"],
                f"{row['period_label']}, {row['period_s'] * 1e3:.3g} ms",
                "yes" if row["delay"] else "no",
                f"{row['max_deviation_m'] * 1e3:.4f}",
                f"{row['rms_deviation_m'] * 1e3:.4f}",
            )
            for row in out["table"]
        ]
        head = ("jacobian", "period", "delay", "max (mm)", "RMS (mm)")
        widths = [max(len(r[k]) for r in [head, *table]) for k in range(5)]
        lines.append("")
        for r in [head, *table]:
            lines.append(
                "  ".join(
                    v.ljust(w) if k < 3 else v.rjust(w)
                    for k, (v, w) in enumerate(zip(r, widths, strict=True))
                )
            )
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
