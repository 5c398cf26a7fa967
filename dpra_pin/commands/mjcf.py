"""``dpra mjcf``: write the MuJoCo model (MJCF) of the closed-loop DPRA."""

from __future__ import annotations

import argparse
import sys

from ._options import add_params_options, params_from_args


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``mjcf`` subcommand."""
    parser = sub.add_parser(
        "mjcf",
        help="write the MuJoCo model (MJCF) with the five loops closed",
        description="MuJoCo's import of the generated URDF plus: sites at the leg tips, the "
        "anchors and the tool (O6); the five loop closures as connect equalities between "
        "them; the SRDF's allowed contacts as exclusions; the motors' rotor inertia as "
        "armature; one actuator per actuated joint (position servos, ctrl = actuator value "
        "in m or rad, or --actuators motor: ctrl = force in N or torque in N m); a keyframe "
        "'home'. Needs the mujoco extra (pip install 'dpra_pin[mujoco]').",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="output file (default: stdout)")
    parser.add_argument(
        "--actuators",
        choices=("position", "motor"),
        default="position",
        help="position servos (default) or force/torque motors limited to the drives' ratings",
    )
    parser.add_argument(
        "--payload", type=float, default=0.0, metavar="KG", help="point mass on the tool (kg)"
    )
    parser.add_argument(
        "--timestep", type=float, default=1e-3, metavar="S", help="time step (s, default 0.001)"
    )
    add_params_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the MJCF to ``--output`` (atomically; "wrote FILE" on stderr) or stdout."""
    from ..mjcf import MujocoSettings, mjcf_string, write_mjcf

    params = params_from_args(args)
    kwargs = {
        "actuators": args.actuators,
        "payload": args.payload,
        "settings": MujocoSettings(timestep=args.timestep),
    }
    if args.output:
        path = write_mjcf(args.output, params, **kwargs)
        sys.stderr.write(f"wrote {path}\n")
    else:
        sys.stdout.write(mjcf_string(params, **kwargs))
    return 0
