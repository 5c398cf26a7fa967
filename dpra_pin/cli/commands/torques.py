"""``dpra torques``: static and dynamic motor torques along the velocity-control path
(the paper's Fig. 15)."""

from __future__ import annotations

import argparse
import json
import sys

from ...errors import InputError
from ...mechanics.torque_request import TorqueRequest, compute_torques, read_torque_request
from ...mechanics.torques import DEFAULT_POINTS, MAX_POINTS, MIN_POINTS
from ...paper import LOAD_CASE
from ...params import ACTUATOR_NAMES
from ..options import (
    add_count_option,
    add_file_option,
    add_json_option,
    add_load_options,
    add_params_options,
    add_path_options,
    add_plots_option,
    path_from_args,
    path_options_given,
)
from ..output import emit_json, report_written

DESCRIPTION = (
    "Along the velocity-control path (straight line, R = I, trapezoidal or "
    "jerk-limited s-curve speed profile; or an actuator trajectory from `dpra simulate "
    "--csv`), at a fixed "
    "number of instants: the static loads (statics) and the dynamic ones (closed-loop "
    "inverse dynamics with the payload's and the motors' rotor inertia), as actuator "
    "forces and motor torques. Default load case: the paper's "
    f"{LOAD_CASE.force:g} N, {LOAD_CASE.moment:g} N m, {LOAD_CASE.payload:g} kg."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra torques``."""

    add_count_option(
        parser,
        "--points",
        MIN_POINTS,
        MAX_POINTS,
        default=DEFAULT_POINTS,
        metavar="N",
        help=f"instants evaluated along the motion (default {DEFAULT_POINTS})",
    )
    add_file_option(parser, "--csv", "FILE", "actuator trajectory t,L1..theta6 (s, m, rad)")
    add_path_options(
        parser, "; with --csv the trajectory's time is rescaled to this peak tool speed"
    )
    add_load_options(parser, LOAD_CASE.force_vector, LOAD_CASE.moment_vector, LOAD_CASE.payload)
    add_plots_option(parser, "write a Fig. 15-like PNG to DIR (atomically; 'wrote FILE' on stderr)")
    add_json_option(parser)
    add_params_options(parser)


def _request(args: argparse.Namespace) -> TorqueRequest:
    """The request of the command line: the options read once, the files through
    :func:`read_torque_request` (every number already checked by the parser)."""
    given = path_options_given(args) if args.csv else []
    if given:
        raise InputError("--csv", args.csv, f"takes no {', '.join(given)}: the CSV is the path")
    path = None if args.csv else path_from_args(args)
    return read_torque_request(
        args.params,
        args.overrides,
        points=args.points,
        force=args.force,
        moment=args.moment,
        payload=args.payload,
        path=path,
        csv=args.csv,
        speed=args.speed if args.csv else None,
        plots=args.plots,
    )


def run(args: argparse.Namespace) -> int:
    """Compute the profile, print the maxima, write the plot on request."""
    request = _request(args)
    profile = compute_torques(request)
    out = profile.summary()
    written = []
    if args.plots:
        from ...mechanics.torque_plots import plot_torques  # matplotlib: only when asked

        written = [str(p) for p in plot_torques(profile, args.plots)]
    if written:
        out["plots"] = written
    if args.json:
        emit_json(out)
    else:
        sys.stdout.write(_table(out) + "\n")
    report_written(written)
    return 0


def _table(out: dict) -> str:
    load = out["load"]
    lines = [
        f"static and dynamic loads along {out['source']}: {out['speed_mps']:.4g} m/s, "
        f"{out['points']} points over {out['duration_s']:.4g} s",
    ]
    p = out["path"]
    if p is not None:
        lines.append(
            f"{p['profile']} speed profile, {p['accel_time_s']:.4g} s ramps: peak acceleration "
            f"{p['peak_acceleration_mps2']:.4g} m/s^2"
            + (f", peak jerk {p['peak_jerk_mps3']:.4g} m/s^3" if p["peak_jerk_mps3"] else "")
        )
    lines += [
        f"load case: force {json.dumps(load['force_n'])} N, moment {json.dumps(load['moment_nm'])} "
        f"N m (on the tool at O6, world axes), payload {load['payload_kg']:g} kg",
        "",
        f"{'actuator':<9}{'static max |F|':>16}{'dynamic max |F|':>17}"
        f"{'static max |T|':>16}{'dynamic max |T|':>17}{'rated |T|':>14}",
    ]
    s, d = out["static"], out["dynamic"]
    for k, name in enumerate(ACTUATOR_NAMES):
        unit = "N m" if k == 5 else "N"
        lines.append(
            f"{name:<9}{s['max_actuator_forces_n'][k]:12.1f} {unit:<3}"
            f"{d['max_actuator_forces_n'][k]:13.1f} {unit:<3}"
            f"{s['max_motor_torques_nm'][k]:12.4f} N m{d['max_motor_torques_nm'][k]:13.4f} N m"
            f"{out['rated_motor_torques_nm'][k]:10.3f} N m"
            + (
                " (dynamic above rating)"
                if d["max_motor_torques_nm"][k] > out["rated_motor_torques_nm"][k]
                else ""
            )
        )
    lines.append(
        f"paper (Fig. 15): leg motor torques < {out['paper_max_motor_torque_nm']:g} N m "
        "(computed and measured)"
    )
    return "\n".join(lines)
