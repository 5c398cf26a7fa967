"""``dpra view --interactive``: serve the page that moves the robot, until Ctrl-C.

Part of the ``view`` subcommand (:mod:`.view` adds the options and calls
:func:`run_interactive`). The URL ``http://127.0.0.1:PORT/`` is the first line on
stdout; Ctrl-C ends the command with exit status 130 and one line on stderr (the CLI's
``dpra view: interrupted``).
"""

from __future__ import annotations

import argparse
import sys

from ..errors import InputError
from ._options import actuators_from_args, params_from_args

__all__ = ["INCOMPATIBLE", "run_interactive"]

#: Options of ``dpra view`` that ``--interactive`` does not take (attribute, option).
INCOMPATIBLE: tuple[tuple[str, str], ...] = (
    ("html", "--html"),
    ("screenshot", "--screenshot"),
    ("animate", "--animate"),
    ("dt", "--dt"),
    ("size", "--size"),
    ("collisions", "--collisions"),
)


def run_interactive(args: argparse.Namespace) -> int:
    """Build the session (first configuration: ``--actuators``, ``--pose`` or home),
    then serve it on 127.0.0.1 (``--no-wait``: bind the port, serve nothing, exit 0).

    Raises:
        InputError: ``--port`` without ``--interactive``, or an option it does not take.
        OutOfStrokeError, UnreachablePoseError, NoAssemblyError: A bad first
            configuration.
        ViewerError: The port cannot be bound.
    """
    from ..kinematics import inverse_kinematics, pose_from_xyzrpy
    from ..model import load
    from ..viewer.interactive import InteractiveSession
    from ..viewer.webapp import InteractiveServer

    if not args.interactive:
        raise InputError("--port", args.port, "is the port of --interactive: add --interactive")
    for attribute, option in INCOMPATIBLE:
        if getattr(args, attribute) not in (None, False):
            raise InputError("--interactive", option, f"does not take {option}")
    params = params_from_args(args)
    if args.pose is not None:
        first = inverse_kinematics(params, pose_from_xyzrpy(*args.pose)).actuators
    else:
        first = actuators_from_args(args, params)
    session = InteractiveSession(load(params), first, frames=args.frames, anchors=args.anchors)
    server = InteractiveServer(session, args.port or 0)
    try:
        if args.no_wait:
            return 0
        sys.stdout.write(f"{server.url}\n")
        sys.stdout.write("serving the interactive viewer; press Ctrl-C to stop\n")
        sys.stdout.flush()
        server.serve_forever()  # until Ctrl-C: KeyboardInterrupt, exit 130
        return 0
    finally:
        server.close()
