"""``dpra dk``: the direct kinematics, actuators to tool pose."""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pinocchio as pin

from ...errors import InputError
from ...kinematics import CENTRAL_JOINTS, direct_kinematics, joint_values, leg_lengths
from ...params import ACTUATOR_NAMES
from ..options import (
    actuators_from_args,
    add_actuators,
    add_json_option,
    add_params_options,
    add_table_options,
    check_table_args,
    params_from_args,
)
from ..output import emit_json, finish_table, joint_lines
from ..progress import ProgressBar

DESCRIPTION = (
    "Tool pose (frame {6}: position of O6 in m, rotation, roll-pitch-yaw in "
    "rad with Pinocchio's convention R = Rz(yaw) Ry(pitch) Rx(roll)) from the "
    "actuators, by the paper's method (constant-Jacobian Newton on the GC equations, "
    "Eq. 18), full Newton on the same equations, or Pinocchio's closed-loop solve, with "
    "the central joints and (in --json) all 21 joints by name. The result's method is "
    "the --method value; its solver the path taken (e.g. constant-jacobian, newton "
    "(warm), newton-line-search). The residual is the largest leg-length (paper, newton) "
    "or tip-to-anchor (pinocchio) error, m; the iterations are those of both mechanisms. "
    "A warning on stderr when the solution breaks a joint limit. With --csv IN -o OUT: "
    "one row per line of IN (columns L1..L5,theta6, m and rad), solved in a batch; OUT "
    "holds the inputs and x,y,z,roll,pitch,yaw (m, rad), within_limits (1/0), "
    "iterations."
)

#: The ``--method`` values; the result's ``method`` is one of them.
METHODS = ("paper", "newton", "pinocchio")


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra dk``."""
    add_actuators(parser, optional=True)
    parser.add_argument(
        "--method",
        choices=METHODS,
        default="paper",
        help="paper: the paper's constant-Jacobian Newton (Eq. 18); newton: full Newton "
        "on the same equations; pinocchio: Pinocchio's closed-loop solve",
    )
    add_table_options(parser, "L1..L5,theta6")
    add_json_option(parser)
    add_params_options(parser)


def _gc(params, a: np.ndarray, method: str) -> tuple:
    res = direct_kinematics(params, a, method=method)
    central = res.central_joints
    residual = float(np.abs(leg_lengths(params, central) - res.actuators[:5]).max())
    joints = joint_values(central, res.leg_joints)
    per_mechanism = list(res.iterations)
    return res.pose, central, res.limits, joints, per_mechanism, residual, res.method


def _pinocchio(params, a: np.ndarray) -> tuple:
    from ...kinematics.limits import check_limits
    from ...model.closed_loop import solve_closed_loop
    from ...model.robot import load

    dm = load(params)
    sol = solve_closed_loop(dm, a)
    data = dm.model.createData()
    pin.framesForwardKinematics(dm.model, data, sol.q)
    central, legs = sol.q[dm.central_idx], sol.q[dm.leg_idx]
    limits = check_limits(params, central, legs)
    joints = joint_values(central, legs)
    pose = data.oMf[dm.tool_frame]
    return pose, central, limits, joints, sol.iterations, sol.residual, "pinocchio"


def solve_dk(params, a: np.ndarray, method: str) -> dict:
    """The JSON-ready direct kinematics by one of :data:`METHODS`."""
    solved = _pinocchio(params, a) if method == "pinocchio" else _gc(params, a, method)
    pose, central, limits, joints, iterations, residual, solver = solved
    per_mechanism = iterations if isinstance(iterations, list) else None
    return {
        "position": pose.translation.tolist(),
        "rotation": pose.rotation.tolist(),
        "rpy": pin.rpy.matrixToRpy(pose.rotation).tolist(),
        "central_joints": central.tolist(),
        "actuators": np.asarray(a, dtype=float).tolist(),
        "iterations": int(sum(per_mechanism)) if per_mechanism else int(iterations),
        "residual": residual,
        "method": method,
        "solver": solver,
        "within_limits": limits.within_limits,
        "limit_violations": list(limits.violations),
        "iterations_per_mechanism": per_mechanism,
        "joints": joints,
        "units": {
            "position": "m",
            "rpy": "rad, R = Rz(yaw) Ry(pitch) Rx(roll)",
            "central_joints": "rad (theta3: m)",
            "actuators": "m (theta6: rad)",
            "residual": "m",
            "joints": "rad (prismatic joints: m)",
            "iterations": "total; iterations_per_mechanism: legs 1-3, legs 4-5 (paper, newton)",
        },
    }


def _run_table(args: argparse.Namespace) -> int:
    """``--csv IN -o OUT``: the direct kinematics of every row, written to OUT."""
    from ...kinematics.tables import read_table, solve_dk_table

    if args.method == "pinocchio":
        raise InputError("--method", args.method, "--csv takes --method paper or newton")
    params = params_from_args(args)
    what = f"CSV {args.csv}"
    A, lines = read_table(args.csv, ACTUATOR_NAMES)
    with ProgressBar("dpra dk --csv", enabled=not args.json) as bar:
        table = solve_dk_table(params, A, lines, method=args.method, what=what, progress=bar)
    return finish_table(args, table, "iterations")


def run(args: argparse.Namespace) -> int:
    """Print the tool pose for the actuators."""
    if check_table_args(args, ACTUATOR_NAMES):
        return _run_table(args)
    params = params_from_args(args)
    out = solve_dk(params, actuators_from_args(args, params), args.method)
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
        *joint_lines(CENTRAL_JOINTS, out["central_joints"]),
        f"iterations: {out['iterations']}   residual: {out['residual']:.3g} m   "
        f"method: {out['method']} ({out['solver']})",
        f"within the joint limits: {'yes' if out['within_limits'] else 'NO'}",
    ]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
