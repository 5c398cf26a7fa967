"""``dpra simulate``: the velocity-control simulation (paper Fig. 5, 13, 14)."""

from __future__ import annotations

import argparse
import sys

from ..cli import add_params_options, emit_json, params_from_args
from ..errors import InputError


def _period(text: str) -> float | str:
    if text == "measured":
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"invalid period {text!r}: a number of seconds or 'measured'"
        ) from None


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` subcommand."""
    parser = sub.add_parser(
        "simulate",
        help="velocity-control simulation along the paper's straight path",
        description="The control loop of the paper's Fig. 5 (direct kinematics, "
        "Jacobian, actuator velocity commands, ideal velocity tracking) along the line "
        "(-0.6, 0, 1.7) -> (0.6, 0, 1.7) m, R = I, 200 mm/s with 0.1 s ramps. Reports the "
        "path deviation (distance of O6 from the line).",
    )
    parser.add_argument("--jacobian", choices=("full", "simplified"), default="full")
    parser.add_argument(
        "--period",
        type=_period,
        default=1e-3,
        metavar="S",
        help="control period in s (default 0.001), or 'measured': this machine's median cycle time",
    )
    parser.add_argument("--delay", action="store_true", help="apply each command one period late")
    parser.add_argument(
        "--table",
        action="store_true",
        help="also run every Jacobian x period (paper's 7.64 and 4.3 ms, measured) x delay",
    )
    parser.add_argument("--plots", metavar="DIR", help="write Fig. 13/14-like PNGs to DIR")
    parser.add_argument("--csv", metavar="FILE", help="write the actuator trajectory (CSV)")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Simulate, print the deviation, write plots and CSV on request."""
    from ..benchmark import measure_cycle
    from ..simulation import deviation_table, plot_simulation, simulate, write_csv

    params = params_from_args(args)
    period = args.period
    if period == "measured":
        period = measure_cycle(params, args.jacobian).median_s
    result = simulate(params, jacobian=args.jacobian, period=period, delay=args.delay)
    out = result.summary()
    if args.csv:
        try:
            write_csv(result, args.csv)
        except OSError as exc:
            raise InputError("--csv", args.csv, f"cannot write: {exc.strerror}") from None
        out["csv"] = args.csv
    if args.plots:
        out["plots"] = [str(p) for p in plot_simulation(result, args.plots)]
    if args.table:
        own = {k: measure_cycle(params, k).median_s for k in ("full", "simplified")}
        out["table"] = deviation_table(params, own)
    if out["over_speed_limit"] or not out["within_limits"]:
        sys.stderr.write(
            "dpra simulate: warning: "
            + (
                "over the drive speed limit: " + ", ".join(out["over_speed_limit"]) + "; "
                if out["over_speed_limit"]
                else ""
            )
            + (
                ""
                if out["within_limits"]
                else f"joint limit {out['min_limit_margin_joint']} violated"
            )
            + "\n"
        )
    if args.json:
        emit_json(out)
        return 0
    lines = [
        f"velocity control, {out['jacobian']} Jacobian, period {out['period_s'] * 1e3:.4g} ms"
        f"{', one-period delay' if out['delay'] else ''}: {out['cycles']} cycles",
        f"path deviation: max {out['max_deviation_mm']:.4f} mm, "
        f"RMS {out['rms_deviation_mm']:.4f} mm",
        f"tracking error (vs the timed profile): max {out['max_tracking_error_mm']:.4f} mm; "
        f"orientation error max {out['max_orientation_error_rad']:.3g} rad",
        "largest commanded speed / drive speed limit: "
        + ", ".join(f"{u * 100:.0f} %" for u in out["speed_use"])
        + " (L1..L5, theta6)",
        f"joint limits: {'all held' if out['within_limits'] else 'VIOLATED'}, smallest "
        f"margin {out['min_limit_margin']:.4g} ({out['min_limit_margin_joint']})",
    ]
    if "table" in out:
        lines.append("")
        lines.append(f"{'jacobian':<11}{'period':<28}{'delay':<7}{'max mm':>9}{'RMS mm':>9}")
        for row in out["table"]:
            label = f"{row['period_label']} {row['period_s'] * 1e3:.3g} ms"
            lines.append(
                f"{row['jacobian']:<11}{label:<28}"
                f"{'yes' if row['delay'] else 'no':<7}{row['max_deviation_mm']:>9.4f}"
                f"{row['rms_deviation_mm']:>9.4f}"
            )
    for key in ("csv", "plots"):
        if key in out:
            lines.append(f"{key}: {out[key]}")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
