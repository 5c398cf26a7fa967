"""``dpra view``: the closed-loop DPRA in a meshcat viewer (browser), HTML or PNG."""

from __future__ import annotations

import argparse
import sys
import time

from ...errors import InputError
from ...files import atomic_write, check_distinct_outputs, check_output_file
from ...viewer.animation import DEFAULT_FPS, MAX_DT, MAX_FPS, MIN_DT, MIN_FPS
from ...viewer.screenshot import MAX_SIZE, MIN_SIZE
from ...viewer.webapp import MAX_PORT
from ..options import (
    actuators_from_args,
    add_actuators,
    add_count_option,
    add_file_option,
    add_flag,
    add_params_options,
    add_real_option,
    count,
    number,
    params_from_args,
)
from ..output import report_written
from ..progress import ProgressBar

#: Time step of ``--animate`` when neither ``--dt`` nor a ``t`` column gives one, s.
DEFAULT_DT = 0.05

#: Options of ``dpra view`` that ``--interactive`` does not take (attribute, option).
INCOMPATIBLE: tuple[tuple[str, str], ...] = (
    ("html", "--html"),
    ("screenshot", "--screenshot"),
    ("animate", "--animate"),
    ("dt", "--dt"),
    ("fps", "--fps"),
    ("size", "--size"),
    ("collisions", "--collisions"),
)


DESCRIPTION = (
    "Start a meshcat server on 127.0.0.1, display the DPRA in the "
    "closed-loop configuration of the given actuators (or pose; default: home), print "
    "the viewer URL and serve until Ctrl-C; links in collision are drawn red. With "
    "--html, --screenshot or --no-wait: write the files (wrote FILE on stderr) and "
    "exit, printing no URL (the server stops with the command). With --interactive: "
    "a page with actuator sliders, tool-pose fields and a readout, and its JSON API "
    "(docs/viewer.md). SI units (m, rad)."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra view``."""
    where = parser.add_mutually_exclusive_group()
    add_actuators(where, "--actuators")
    where.add_argument(
        "--pose",
        nargs=6,
        type=number,
        metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
        help="tool pose: position of O6 (m) and roll-pitch-yaw (rad), by inverse kinematics",
    )
    parser.add_argument(
        "--frames",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="draw the axes of base_1, platform_1, platform_2, tool (default: yes)",
    )
    parser.add_argument(
        "--anchors",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="draw the loop-closure anchors (default: yes)",
    )
    add_file_option(parser, "--html", "FILE", "write a self-contained HTML file")
    add_file_option(
        parser,
        "--screenshot",
        "FILE.png",
        "render a PNG with headless Chromium (DPRA_CHROMIUM=/path selects the browser)",
    )
    add_file_option(
        parser,
        "--animate",
        "FILE.csv|demo",
        "play an actuator trajectory: a CSV with columns [t,]L1,L2,L3,L4,L5,theta6 "
        "(header optional), or 'demo' for a built-in one; every row is closed and "
        "checked, and about --fps of them per second are recorded as keyframes",
    )
    add_real_option(
        parser,
        "--dt",
        MIN_DT,
        MAX_DT,
        unit="s",
        metavar="S",
        help=f"animation time step, s, {MIN_DT:g} to {MAX_DT:g} (default: from the t column, "
        f"else {DEFAULT_DT})",
    )
    add_real_option(
        parser,
        "--fps",
        MIN_FPS,
        MAX_FPS,
        unit="Hz",
        metavar="FPS",
        help=f"animation keyframes per second, {MIN_FPS:g} to {MAX_FPS:g}: every "
        "round(1/(FPS*dt))-th row and the last one are recorded, the browser "
        f"interpolates in between; {MAX_FPS:g} records every row (default "
        f"{DEFAULT_FPS:g}, about what a browser draws)",
    )
    parser.add_argument(
        "--size",
        nargs=2,
        type=count(MIN_SIZE, MAX_SIZE),
        metavar=("W", "H"),
        help=f"screenshot size in pixels, {MIN_SIZE} to {MAX_SIZE} each (default: 1024 768)",
    )
    add_flag(
        parser,
        "--collisions",
        "list the colliding link pairs of the displayed configuration (they are "
        "drawn red in any case) and the smallest distance between links",
    )
    add_flag(
        parser,
        "--interactive",
        "serve a page on 127.0.0.1 to move the robot: actuator sliders (direct "
        "kinematics), tool-pose fields (inverse kinematics), a readout of limits, "
        "clearance, conditioning and drive use, and a JSON API (GET /state, POST "
        "/actuators, POST /pose); prints the URL and serves until Ctrl-C",
    )
    add_count_option(
        parser,
        "--port",
        0,
        MAX_PORT,
        metavar="N",
        help=f"port of --interactive on 127.0.0.1, 0 to {MAX_PORT} (default 0: a free one)",
    )
    add_flag(
        parser,
        "--no-wait",
        "build the scene, write the files asked for and exit (no server is kept)",
    )
    add_params_options(parser)


def _pose_configuration(dm, pose_values):
    """The closed configuration of a tool pose (inverse kinematics, then Pinocchio)."""
    from ...kinematics import inverse_kinematics, leg_joints, pose_from_xyzrpy
    from ...model.closed_loop import solve_closed_loop

    ik = inverse_kinematics(dm.params, pose_from_xyzrpy(*pose_values), check_strokes=True)
    q0 = dm.configuration(ik.central_joints, leg_joints(dm.params, ik.central_joints))
    return solve_closed_loop(dm, ik.actuators, q0).q


def _trajectory(args: argparse.Namespace, params, home):
    import numpy as np

    from ...viewer import demo_trajectory, read_actuator_csv

    if args.animate == "demo":
        dt = args.dt if args.dt is not None else DEFAULT_DT
        return demo_trajectory(params, home, dt=dt), dt
    t, A = read_actuator_csv(args.animate, params)
    if args.dt is not None:
        dt = args.dt
    elif t is not None and t.size > 1:
        steps = np.diff(t)
        dt = float(np.mean(steps))
        if np.max(np.abs(steps - dt)) > 1e-6 * max(dt, 1e-9) + 1e-9:
            raise InputError(
                "--animate", args.animate, "the t column is not uniformly spaced; give --dt"
            )
    else:
        dt = DEFAULT_DT
    if not MIN_DT <= dt <= MAX_DT:  # from the t column: the bounds of --dt
        raise InputError(
            "--animate",
            args.animate,
            f"the t column's step {dt:.3g} s is outside [{MIN_DT:g}, {MAX_DT:g}] s; give --dt",
        )
    return A, dt


def run(args: argparse.Namespace) -> int:
    """Show the robot; write ``--html`` / ``--screenshot``; serve unless told not to."""
    if args.interactive or args.port is not None:
        return _run_interactive(args)
    from ...model.home import home_configuration
    from ...model.robot import load
    from ...viewer import find_chromium, show

    if args.html:
        check_output_file(args.html, "--html")
    if args.screenshot:
        check_output_file(args.screenshot, "--screenshot")
    check_distinct_outputs([("--html", args.html), ("--screenshot", args.screenshot)])
    params = params_from_args(args)
    if args.screenshot:
        find_chromium()  # fail before starting anything
    dm = load(params)
    home = home_configuration(dm).q
    animation = _trajectory(args, params, dm.actuators(home)) if args.animate else None
    if args.pose is not None:
        q = _pose_configuration(dm, args.pose)
        dv = show(dm, q, frames=args.frames, anchors=args.anchors)
    elif args.actuators is not None:
        a = actuators_from_args(args, params)
        dv = show(dm, actuators=a, frames=args.frames, anchors=args.anchors)
    else:
        dv = show(dm, home, frames=args.frames, anchors=args.anchors)
    serving = not (args.html or args.screenshot or args.no_wait)
    try:
        c = dv.collisions
        if args.collisions:
            pairs = ", ".join(" - ".join(p) for p in c.colliding_pairs) or "none"
            sys.stdout.write(
                f"colliding pairs (drawn red): {pairs}; smallest distance between links "
                f"{c.min_distance * 1e3:.2f} mm ({' - '.join(c.closest_pair)})\n"
            )
        elif c.colliding_pairs:
            sys.stderr.write(
                f"dpra view: warning: {len(c.colliding_pairs)} link pairs collide (drawn red; "
                "--collisions lists them)\n"
            )
        sys.stdout.flush()
        if animation is not None:
            traj, dt = animation
            with ProgressBar("dpra view: closing the loops of the animation") as bar:
                dv.animate(
                    traj,
                    dt,
                    fps=args.fps if args.fps is not None else DEFAULT_FPS,
                    repetitions=1000 if args.animate == "demo" else 1,
                    progress=bar,
                )
        if not serving:
            html = dv.static_html() if args.html or args.screenshot else None
            if args.html:
                report_written([atomic_write(args.html, html, "--html")])
            if args.screenshot:
                size = tuple(args.size or (1024, 768))
                path = dv.screenshot(args.screenshot, html=html, size=size)
                report_written([path])
            return 0
        sys.stdout.write(dv.url + "\n")
        sys.stdout.flush()
        sys.stderr.write("serving the viewer at the URL above; press Ctrl-C to stop\n")
        while dv.server is None or dv.server.process.poll() is None:
            time.sleep(0.5)  # until Ctrl-C: KeyboardInterrupt, exit 130
        sys.stderr.write("dpra view: the meshcat server stopped\n")
        return 1
    finally:
        dv.close()


def _run_interactive(args: argparse.Namespace) -> int:
    """Build the session (first configuration: ``--actuators``, ``--pose`` or home),
    then serve it on 127.0.0.1 (``--no-wait``: bind the port, serve nothing, exit 0).

    Raises:
        InputError: ``--port`` without ``--interactive``, or an option it does not take.
        OutOfStrokeError, UnreachablePoseError, NoAssemblyError: A bad first
            configuration.
        ViewerError: The port cannot be bound.
    """
    from ...kinematics import inverse_kinematics, pose_from_xyzrpy
    from ...model.robot import load
    from ...viewer.interactive import InteractiveSession
    from ...viewer.webapp import InteractiveServer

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
