"""``dpra dk`` and ``dpra ik``: the direct and inverse kinematics."""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pinocchio as pin

from ...params import ACTUATOR_NAMES
from ..options import (
    actuators_from_args,
    add_actuators,
    add_numbers,
    add_params_options,
    emit_json,
    get_numbers,
    params_from_args,
)

CENTRAL_NAMES = ("theta1", "theta2", "theta3", "theta4", "theta5", "theta6")
POSE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``dk`` and ``ik`` subcommands."""
    dk = sub.add_parser(
        "dk",
        help="direct kinematics: actuators -> tool pose",
        description="Tool pose (frame {6}: position of O6 in m, rotation, roll-pitch-yaw in "
        "rad with Pinocchio's convention R = Rz(yaw) Ry(pitch) Rx(roll)) from the "
        "actuators, by the paper's method (constant-Jacobian Newton on the GC equations, "
        "Eq. 18) or by Pinocchio's closed-loop solve, with the central joints and (in "
        "--json) all 21 joints by name. The residual is the largest leg-length (paper) or "
        "tip-to-anchor (Pinocchio) error, m; the iterations are those of both mechanisms. "
        "A warning on stderr when the solution breaks a joint limit.",
    )
    add_actuators(dk)
    dk.add_argument(
        "--method",
        choices=("paper", "pinocchio"),
        default="paper",
        help="the paper's direct kinematics or Pinocchio's closed-loop Newton",
    )
    dk.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(dk)
    dk.set_defaults(func=run_dk)

    ik = sub.add_parser(
        "ik",
        help="inverse kinematics: tool pose -> actuators",
        description="Actuators for a tool pose: position of O6 (m) and roll-pitch-yaw "
        "(rad, Pinocchio's rpy convention R = Rz(yaw) Ry(pitch) Rx(roll)), closed form.",
    )
    add_numbers(
        ik,
        POSE_NAMES,
        [f"tool point O6, {c} (m)" for c in "xyz"]
        + [f"{n} of the tool frame (rad)" for n in ("roll", "pitch", "yaw")],
    )
    ik.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(ik)
    ik.set_defaults(func=run_ik)


def solve_dk(dm, a: np.ndarray, method: str) -> dict:
    """The JSON-ready direct kinematics by either method."""
    from ...kinematics import direct_kinematics, leg_lengths
    from ...kinematics.limits import check_limits
    from ...model.closed_loop import solve_closed_loop

    if method == "paper":
        res = direct_kinematics(dm.params, a)
        pose, central, limits = res.pose, res.central_joints, res.limits
        q = dm.configuration(central, res.leg_joints)
        per_mechanism = list(res.iterations)
        iterations = int(sum(res.iterations))
        residual = float(np.abs(leg_lengths(dm.params, central) - res.actuators[:5]).max())
        label = f"paper ({res.method})"
    else:
        sol = solve_closed_loop(dm, a)
        data = dm.model.createData()
        pin.framesForwardKinematics(dm.model, data, sol.q)
        pose = data.oMf[dm.tool_frame]
        central = sol.q[dm.central_idx]
        limits = check_limits(dm.params, central, sol.q[dm.leg_idx])
        q, per_mechanism = sol.q, None
        iterations, residual, label = sol.iterations, sol.residual, "pinocchio"
    return {
        "position": pose.translation.tolist(),
        "rotation": pose.rotation.tolist(),
        "rpy": pin.rpy.matrixToRpy(pose.rotation).tolist(),
        "central_joints": central.tolist(),
        "actuators": np.asarray(a, dtype=float).tolist(),
        "iterations": iterations,
        "residual": residual,
        "method": label,
        "within_limits": limits.within_limits,
        "limit_violations": list(limits.violations),
        "iterations_per_mechanism": per_mechanism,
        "joints": dm.joint_values(q),
        "units": {
            "position": "m",
            "rpy": "rad, R = Rz(yaw) Ry(pitch) Rx(roll)",
            "central_joints": "rad (theta3: m)",
            "actuators": "m (theta6: rad)",
            "residual": "m",
            "joints": "rad (prismatic joints: m)",
            "iterations": "total; iterations_per_mechanism: legs 1-3, legs 4-5 (paper only)",
        },
    }


def _joint_lines(names, values) -> list[str]:
    out = []
    for name, v in zip(names, values, strict=True):
        if name in ("theta3",) or name.startswith("L"):
            out.append(f"  {name:<7} {v: .9f} m    ({v * 1e3: .3f} mm)")
        else:
            out.append(f"  {name:<7} {v: .9f} rad  ({np.degrees(v): .4f} deg)")
    return out


def run_dk(args: argparse.Namespace) -> int:
    """Print the tool pose for the actuators."""
    from ...model.robot import load

    params = params_from_args(args)
    a = actuators_from_args(args, params)
    out = solve_dk(load(params), a, args.method)
    if not out["within_limits"]:
        sys.stderr.write(
            "dpra dk: warning: the solution is outside the joint limits ("
            + ", ".join(out["limit_violations"])
            + "): another assembly mode, or actuators the robot cannot reach within them\n"
        )
    if args.json:
        emit_json(out)
        return 0
    x = np.array(out["position"])
    lines = [
        f"tool position (m):  {x[0]: .9f} {x[1]: .9f} {x[2]: .9f}",
        f"             (mm):  {x[0] * 1e3: .3f} {x[1] * 1e3: .3f} {x[2] * 1e3: .3f}",
        "tool rotation:",
        *(f"  {r[0]: .9f} {r[1]: .9f} {r[2]: .9f}" for r in out["rotation"]),
        "rpy (rad):  "
        + " ".join(f"{v: .9f}" for v in out["rpy"])
        + "   (deg: "
        + " ".join(f"{np.degrees(v):.4f}" for v in out["rpy"])
        + ")",
        "central joints:",
        *_joint_lines(CENTRAL_NAMES, out["central_joints"]),
        f"iterations: {out['iterations']}   residual: {out['residual']:.3g} m   "
        f"method: {out['method']}",
        f"within the joint limits: {'yes' if out['within_limits'] else 'NO'}",
    ]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


def run_ik(args: argparse.Namespace) -> int:
    """Print the actuators for the tool pose."""
    from ...errors import InputError
    from ...kinematics import inverse_kinematics, pose_from_xyzrpy

    pose = get_numbers(args, POSE_NAMES)
    if not np.all(np.isfinite(pose)):
        raise InputError("pose", pose, "X Y Z ROLL PITCH YAW must be finite")
    params = params_from_args(args)
    from ...kinematics import leg_joints
    from ...model.robot import CENTRAL_JOINTS, LEG_JOINTS

    res = inverse_kinematics(params, pose_from_xyzrpy(*pose))
    legs = leg_joints(params, res.central_joints)
    joints = dict(zip(CENTRAL_JOINTS, res.central_joints.tolist(), strict=True))
    for names, values in zip(LEG_JOINTS, legs.tolist(), strict=True):
        joints |= dict(zip(names, values, strict=True))
    out = {
        "actuators": res.actuators.tolist(),
        "central_joints": res.central_joints.tolist(),
        "joints": joints,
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
        *_joint_lines(ACTUATOR_NAMES, out["actuators"]),
        "central joints:",
        *_joint_lines(CENTRAL_NAMES, out["central_joints"]),
    ]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
