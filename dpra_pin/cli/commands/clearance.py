"""``dpra clearance``: distances between the links and margins to every joint limit."""

from __future__ import annotations

import argparse
import math
import sys

from ..options import add_actuators, add_json_option, add_params_options, model_from_args
from ..output import emit_json

DESCRIPTION = (
    "Close the loops for the actuators (the paper's direct kinematics), "
    "then report the smallest distance between two links that may not touch "
    "(Pinocchio and coal; the SRDF's allowed contacts excluded) and every pair tied at it "
    "(within the tie tolerance it prints, sorted), the colliding pairs, and the margin "
    "of every passive joint to its limit (rad, or m for theta3), spherical-joint cones "
    "included. Negative margins are violations."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra clearance``."""
    add_actuators(parser)
    add_json_option(parser)
    add_params_options(parser)


def run(args: argparse.Namespace) -> int:
    """Print the clearance and the limit margins."""
    from ...kinematics import direct_kinematics
    from ...model.collision import TIE_TOLERANCE, clearance

    params, a, dm = model_from_args(args)
    dk = direct_kinematics(params, a)
    c = clearance(dm, dm.configuration(dk.central_joints, dk.leg_joints))
    margins = dk.limits.passive_margins()
    out = {
        "actuators": a.tolist(),
        "min_distance_m": c.min_distance,
        "closest_pair": list(c.closest_pair),
        "closest_pairs": [list(p) for p in c.closest_pairs],
        "tie_tolerance_m": TIE_TOLERANCE,
        "colliding_pairs": [list(p) for p in c.colliding_pairs],
        "within_limits": dk.within_limits,
        "limit_margins": margins,
        "units": {
            "min_distance_m": "m",
            "tie_tolerance_m": "m",
            "limit_margins": "rad (theta3: m)",
        },
    }
    if args.json:
        emit_json(out)
        return 0
    pair = ", ".join(" - ".join(p) for p in c.closest_pairs)
    tie = f"ties within {TIE_TOLERANCE * 1e3:g} mm"
    colliding = ", ".join(" - ".join(p) for p in c.colliding_pairs) or "none"
    held = "all held" if dk.within_limits else "VIOLATED: " + ", ".join(dk.limits.violations)
    lines = [
        f"smallest distance between links: {c.min_distance * 1e3:.2f} mm ({pair}; {tie})",
        f"colliding pairs: {colliding}",
        f"joint limits: {held}",
        "margins to the limits (angles smallest first):",
        f"  {'theta3':<16}{margins.pop('theta3') * 1e3:10.2f} mm",
    ]
    for name, m in sorted(margins.items(), key=lambda kv: kv[1]):
        lines.append(f"  {name:<16}{math.degrees(m):10.2f} deg")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
