"""``dpra mjcf``: write the MuJoCo model (MJCF) of the closed-loop DPRA."""

from __future__ import annotations

import argparse
import sys

from ...files import check_output_file
from ...mjcf import MAX_TIMESTEP, MIN_TIMESTEP
from ...validation import MAX_PAYLOAD
from ..options import (
    add_output_option,
    add_params_options,
    add_payload_option,
    add_real_option,
    params_from_args,
)
from ..output import report_written

DESCRIPTION = (
    "MuJoCo's import of the generated URDF plus: sites at the leg tips, the "
    "anchors and the tool (O6); the five loop closures as connect equalities between "
    "them; the SRDF's allowed contacts as exclusions; the motors' rotor inertia as "
    "armature; one actuator per actuated joint (position servos, ctrl = actuator value "
    "in m or rad, or --actuators motor: ctrl = force in N or torque in N m); a keyframe "
    "'home'. Needs the mujoco extra (pip install 'dpra_pin[mujoco]')."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra mjcf``."""
    add_output_option(parser, "output file (default: stdout)")
    parser.add_argument(
        "--actuators",
        choices=("position", "motor"),
        default="position",
        help="position servos (default) or force/torque motors limited to the drives' ratings",
    )
    add_payload_option(parser, 0.0, f"point mass on the tool (kg, 0 to {MAX_PAYLOAD:g})")
    add_real_option(
        parser,
        "--timestep",
        MIN_TIMESTEP,
        MAX_TIMESTEP,
        unit="s",
        default=1e-3,
        metavar="S",
        help=f"time step (s, {MIN_TIMESTEP:g} to {MAX_TIMESTEP:g}, default 0.001)",
    )
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Write the MJCF to ``--output`` (atomically; "wrote FILE" on stderr) or stdout."""
    from ...mjcf import MujocoSettings, mjcf_string, write_mjcf

    if args.output:
        check_output_file(args.output, "-o")
    params = params_from_args(args)
    kwargs = {
        "actuators": args.actuators,
        "payload": args.payload,
        "settings": MujocoSettings(timestep=args.timestep),
    }
    if args.output:
        path = write_mjcf(args.output, params, **kwargs)
        report_written([path])
    else:
        sys.stdout.write(mjcf_string(params, **kwargs))
    return 0
