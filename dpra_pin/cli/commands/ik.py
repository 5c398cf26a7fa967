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
from ...kinematics.limits import check_limits
from ...params import ACTUATOR_NAMES
from ..options import (
    add_json_option,
    add_numbers,
    add_params_options,
    add_table_options,
    check_table_args,
    get_numbers,
    params_from_args,
)
from ..output import emit_json, finish_table, joint_lines
from ..progress import ProgressBar

DESCRIPTION = (
    "Actuators for a tool pose: position of O6 (m) and roll-pitch-yaw "
    "(rad, Pinocchio's rpy convention R = Rz(yaw) Ry(pitch) Rx(roll)), closed form. The "
    "roll actuator theta6 is given by its value inside its stroke (theta6 + 2 pi k); a "
    "stroke wider than one turn may hold two, and the other is named (other_roll). "
    "within_limits says whether every passive joint limit holds too (the violated ones "
    "are named). With --csv IN -o OUT: one pose per line of IN (columns "
    "x,y,z,roll,pitch,yaw), solved in a batch; OUT holds the inputs and L1..L5,theta6 "
    "(m, rad), within_limits (1/0)."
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
        optional=True,
    )
    add_table_options(parser, "x,y,z,roll,pitch,yaw")
    add_json_option(parser)
    add_params_options(parser)


def _run_table(args: argparse.Namespace) -> int:
    """``--csv IN -o OUT``: the inverse kinematics of every row, written to OUT."""
    from ...kinematics.tables import read_table, solve_ik_table

    params = params_from_args(args)
    P, lines = read_table(args.csv, POSE_NAMES)
    with ProgressBar("dpra ik --csv", enabled=not args.json) as bar:
        table = solve_ik_table(params, P, lines, what=f"CSV {args.csv}", progress=bar)
    return finish_table(args, table)


def run(args: argparse.Namespace) -> int:
    """Print the actuators for the tool pose."""
    if check_table_args(args, POSE_NAMES):
        return _run_table(args)
    params = params_from_args(args)
    res = inverse_kinematics(params, pose_from_xyzrpy(*get_numbers(args, POSE_NAMES)))
    legs = leg_joints(params, res.central_joints)
    limits = check_limits(params, res.central_joints, legs)
    out = {
        "actuators": res.actuators.tolist(),
        "central_joints": res.central_joints.tolist(),
        "joints": joint_values(res.central_joints, legs),
        "within_limits": limits.within_limits,
        "limit_violations": list(limits.violations),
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
        "within the joint limits: "
        + ("yes" if out["within_limits"] else "NO (" + ", ".join(out["limit_violations"]) + ")"),
    ]
    if res.other_roll is not None:
        lines.append(
            f"theta6 = {res.other_roll:.9f} rad ({math.degrees(res.other_roll):.4f} deg) is "
            f"also inside its stroke [{params.theta6_min:.6g}, {params.theta6_max:.6g}] rad: "
            "the same tool pose"
        )
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
