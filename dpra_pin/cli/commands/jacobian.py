"""``dpra jacobian`` and ``dpra statics``: the Jacobian and the static actuator loads at
the configuration reached by given actuator values."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ...errors import InputError
from ...jacobians import (
    closed_loop_jacobians,
    configuration_from_actuators,
    paper_jacobian,
    simplified_jacobian,
)
from ...mechanics.statics import static_forces
from ...model.robot import load
from ...params import ACTUATOR_NAMES
from ...validation import warn_condition
from ..options import (
    actuators_from_args,
    add_actuators,
    add_load_options,
    add_params_options,
    emit_json,
    params_from_args,
)

_ROWS = ("dL1", "dL2", "dL3", "dL4", "dL5", "dtheta6")
_COLS = ("vx", "vy", "vz", "wx", "wy", "wz")

_TWIST_NOTE = (
    "The Jacobian maps the tool twist (vx, vy, vz, wx, wy, wz) -- velocity of the tool "
    "point O6 (m/s) and angular velocity (rad/s), world axes (Pinocchio "
    "LOCAL_WORLD_ALIGNED at 'tool'), linear first -- to the actuator rates "
    "da/dt = (dL1..dL5 in m/s, dtheta6 in rad/s)."
)

_STATICS_NOTE = (
    "Sign convention: the force and moment are applied BY THE ENVIRONMENT ON THE TOOL at "
    "the tool point O6, world axes (N, N m). The payload is a point mass at O6 weighing "
    "payload*g. A positive actuator force PUSHES THE LEG LONGER; the roll "
    "torque is about +z5. Motor torques: ball screws F*lead/(2*pi*eta_screw), roll "
    "tau/(worm_ratio*eta_worm), with the sign of the load."
)


def register(sub: argparse._SubParsersAction) -> None:
    """Add both subcommands."""
    register_jacobian(sub)
    register_statics(sub)


def register_jacobian(sub: argparse._SubParsersAction) -> None:
    """Add the ``jacobian`` subcommand."""
    parser = sub.add_parser(
        "jacobian",
        help="the 6x6 Jacobian (tool twist -> actuator rates) at given actuators",
        description="Solve the direct kinematics for the actuators, then print the Jacobian "
        "of the paper (full, Eq. 27-28, or simplified, Eq. 29-30) or Pinocchio's inverse "
        "closed-loop Jacobian. " + _TWIST_NOTE,
    )
    add_actuators(parser)
    parser.add_argument(
        "--kind",
        choices=("full", "simplified", "pinocchio"),
        default="full",
        help="full: paper Eq. 28; simplified: paper Eq. 28' (offsets neglected); "
        "pinocchio: inv(J_tool G) from the constraint Jacobian (default: full)",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run_jacobian)


def register_statics(sub: argparse._SubParsersAction) -> None:
    """Add the ``statics`` subcommand."""
    parser = sub.add_parser(
        "statics",
        help="actuator forces and motor torques for a tool wrench and payload",
        description="Solve the direct kinematics for the actuators, then the static "
        "equilibrium with Pinocchio (S^T tau_a + K^T lambda = g(q) - J_tool^T w). " + _STATICS_NOTE,
    )
    add_actuators(parser)
    add_load_options(parser, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0)
    parser.add_argument(
        "--no-gravity",
        action="store_true",
        help="no gravity: map the tool wrench alone (no link weights, no --payload)",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run_statics)


def _configuration(args: argparse.Namespace):
    params = params_from_args(args)
    a = actuators_from_args(args, params)
    dm = load(params)
    theta, legs = configuration_from_actuators(dm, a)
    return dm, a, theta, legs


def run_jacobian(args: argparse.Namespace) -> int:
    """Print the Jacobian."""
    dm, a, theta, legs = _configuration(args)
    if args.kind == "full":
        J = paper_jacobian(dm.params, theta, legs).J
    elif args.kind == "simplified":
        J = simplified_jacobian(dm.params, theta, legs).J
    else:
        J = closed_loop_jacobians(dm, dm.configuration(theta, legs)).J_inverse
    cond = float(np.linalg.cond(J))
    warn_condition("the Jacobian", cond)
    if args.json:
        emit_json(
            {
                "kind": args.kind,
                "actuators": a.tolist(),
                "central_joints": theta.tolist(),
                "jacobian": J.tolist(),
                "condition_number": cond,
                "rows": list(_ROWS),
                "columns": list(_COLS),
            }
        )
        return 0
    out = [f"Jacobian ({args.kind}): tool twist (v m/s, w rad/s; world axes) -> da/dt"]
    out.append(" " * 9 + "".join(f"{c:>12}" for c in _COLS))
    for name, row in zip(_ROWS, J, strict=True):
        out.append(f"{name:<9}" + "".join(f"{x:12.6f}" for x in row))
    out.append(f"condition number (2-norm): {cond:.6g}")
    sys.stdout.write("\n".join(out) + "\n")
    return 0


def run_statics(args: argparse.Namespace) -> int:
    """Print the actuator forces and motor torques."""
    if args.no_gravity and args.payload != 0.0:
        raise InputError(
            "--payload",
            args.payload,
            "--no-gravity maps the tool wrench alone: a payload weighs nothing without "
            "gravity (give the payload's weight as --force instead)",
        )
    dm, a, theta, legs = _configuration(args)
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
