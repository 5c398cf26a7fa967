"""``dpra jacobian``: the 6x6 Jacobian (tool twist to actuator rates) at the
configuration reached by given actuator values."""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ...jacobians import (
    closed_loop_jacobians,
    configuration_from_actuators,
    paper_jacobian,
    simplified_jacobian,
)
from ...validation import warn_condition
from ..options import add_actuators, add_json_option, add_params_options, model_from_args
from ..output import emit_json

_ROWS = ("dL1", "dL2", "dL3", "dL4", "dL5", "dtheta6")
_COLS = ("vx", "vy", "vz", "wx", "wy", "wz")

DESCRIPTION = (
    "Solve the direct kinematics for the actuators, then print the Jacobian "
    "of the paper (full, Eq. 27-28, or simplified, Eq. 29-30) or Pinocchio's inverse "
    "closed-loop Jacobian. The Jacobian maps the tool twist (vx, vy, vz, wx, wy, wz) -- "
    "velocity of the tool point O6 (m/s) and angular velocity (rad/s), world axes "
    "(Pinocchio LOCAL_WORLD_ALIGNED at 'tool'), linear first -- to the actuator rates "
    "da/dt = (dL1..dL5 in m/s, dtheta6 in rad/s)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra jacobian``."""
    add_actuators(parser)
    parser.add_argument(
        "--kind",
        choices=("full", "simplified", "pinocchio"),
        default="full",
        help="full: paper Eq. 28; simplified: paper Eq. 28' (offsets neglected); "
        "pinocchio: inv(J_tool G) from the constraint Jacobian",
    )
    add_json_option(parser)
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Print the Jacobian."""
    _, a, dm = model_from_args(args)
    theta, legs = configuration_from_actuators(dm, a)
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
