"""``dpra ik``: the inverse kinematics, tool pose to actuators (closed form)."""

from __future__ import annotations

import argparse
import math
import sys

from ...kinematics import (
    CENTRAL_JOINTS,
    inverse_kinematics,
    joint_values,
    leg_joints,
    pose_from_xyzrpy,
)
from ...params import ACTUATOR_NAMES
from ..options import add_numbers, add_params_options, get_numbers, params_from_args
from ..output import emit_json, joint_lines

DESCRIPTION = (
    "Actuators for a tool pose: position of O6 (m) and roll-pitch-yaw "
    "(rad, Pinocchio's rpy convention R = Rz(yaw) Ry(pitch) Rx(roll)), closed form. The "
    "roll actuator theta6 is given by its value inside its stroke (theta6 + 2 pi k); a "
    "stroke wider than one turn may hold two, and the other is named (other_roll)."
)
#: The pose positionals.
POSE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra ik``."""
    add_numbers(
        parser,
        POSE_NAMES,
        [f"tool point O6, {c} (m)" for c in "xyz"]
        + [f"{n} of the tool frame (rad)" for n in ("roll", "pitch", "yaw")],
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Print the actuators for the tool pose."""
    params = params_from_args(args)
    res = inverse_kinematics(params, pose_from_xyzrpy(*get_numbers(args, POSE_NAMES)))
    out = {
        "actuators": res.actuators.tolist(),
        "central_joints": res.central_joints.tolist(),
        "joints": joint_values(res.central_joints, leg_joints(params, res.central_joints)),
        "other_roll": res.other_roll,
        "units": {
            "actuators": "m (theta6: rad)",
            "central_joints": "rad (theta3: m)",
            "joints": "rad (prismatic joints: m)",
        },
    }
    if args.json:
        emit_json(out)
        return 0
    lines = [
        "actuators:",
        *joint_lines(ACTUATOR_NAMES, out["actuators"]),
        "central joints:",
        *joint_lines(CENTRAL_JOINTS, out["central_joints"]),
    ]
    if res.other_roll is not None:
        lines.append(
            f"theta6 = {res.other_roll:.9f} rad ({math.degrees(res.other_roll):.4f} deg) is "
            f"also inside its stroke [{params.theta6_min:.6g}, {params.theta6_max:.6g}] rad: "
            "the same tool pose"
        )
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
