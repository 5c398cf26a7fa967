"""``dpra statics``: the static actuator loads and motor torques at the configuration
reached by given actuator values, for a tool wrench and a payload."""

from __future__ import annotations

import argparse
import sys

from ...errors import InputError
from ...jacobians import configuration_from_actuators
from ...mechanics.statics import static_forces
from ...params import ACTUATOR_NAMES
from ..options import (
    add_actuators,
    add_flag,
    add_json_option,
    add_load_options,
    add_params_options,
    model_from_args,
)
from ..output import emit_json

DESCRIPTION = (
    "Solve the direct kinematics for the actuators, then the static "
    "equilibrium with Pinocchio (S^T tau_a + K^T lambda = g(q) - J_tool^T w). "
    "Sign convention: the force and moment are applied BY THE ENVIRONMENT ON THE TOOL at "
    "the tool point O6, world axes (N, N m). The payload is a point mass at O6 weighing "
    "payload*g. A positive actuator force PUSHES THE LEG LONGER; the roll "
    "torque is about +z5. Motor torques: ball screws F*lead/(2*pi*eta_screw), roll "
    "tau/(worm_ratio*eta_worm), with the sign of the load."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra statics``."""
    add_actuators(parser)
    add_load_options(parser, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0)
    add_flag(
        parser,
        "--no-gravity",
        "no gravity: map the tool wrench alone (no link weights, no --payload)",
    )
    add_json_option(parser)
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Print the actuator forces and motor torques."""
    if args.no_gravity and args.payload != 0.0:
        raise InputError(
            "--payload",
            args.payload,
            "--no-gravity maps the tool wrench alone: a payload weighs nothing without "
            "gravity (give the payload's weight as --force instead)",
        )
    _, a, dm = model_from_args(args)
    theta, legs = configuration_from_actuators(dm, a)
    res = static_forces(
        dm,
        dm.configuration(theta, legs),
        force=args.force,
        moment=args.moment,
        payload=args.payload,
        gravity=not args.no_gravity,
    )
    if res.over_limit:
        sys.stderr.write(
            "dpra statics: warning: over the drive limit: " + ", ".join(res.over_limit) + "\n"
        )
    if args.json:
        emit_json(
            {
                "actuators": a.tolist(),
                "actuator_forces": res.actuator_forces.tolist(),
                "roll_torque": res.roll_torque,
                "motor_torques": res.motor_torques.tolist(),
                "wrench": res.wrench.tolist(),
                "gravity": not args.no_gravity,
                "drive_limits": dm.params.actuator_force_limits.tolist(),
                "drive_use": res.drive_use.tolist(),
                "over_limit": list(res.over_limit),
                "units": {
                    "actuator_forces": "N (positive extends the leg)",
                    "roll_torque": "N m",
                    "motor_torques": "N m",
                    "drive_limits": "N (legs), N m (roll), at the rated motor torque",
                    "drive_use": "load / drive limit",
                },
            }
        )
        return 0
    out = ["static loads (positive actuator force extends the leg)"]
    out.append(f"{'actuator':<9}{'load':>14}{'motor torque':>16}{'drive use':>12}")
    limits = dm.params.actuator_force_limits
    for k, name in enumerate(ACTUATOR_NAMES):
        unit = "N m" if k == 5 else "N"
        flag = "  over the drive limit" if res.drive_use[k] > 1.0 else ""
        out.append(
            f"{name:<9}{res.tau_a[k]:12.3f} {unit:<3}{res.motor_torques[k]:12.4f} N m"
            f"{res.drive_use[k] * 100:10.1f} %{flag}"
        )
    out.append(
        f"drive limits at the rated motor torque: {limits[0]:.1f} N (legs), "
        f"{limits[5]:.1f} N m (roll)"
    )
    sys.stdout.write("\n".join(out) + "\n")
    return 0
