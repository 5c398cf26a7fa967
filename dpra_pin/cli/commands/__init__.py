"""The subcommands of ``dpra``, one module each, named for the command.

Each module has ``DESCRIPTION`` (the text of ``dpra COMMAND --help``), ``configure(parser)``
(its options) and ``run(args)`` (the work; returns the exit status). :data:`COMMANDS`
lists them with their one-line help, in the order ``dpra --help`` shows them; the parser
imports a command's module only when that command runs, so each command pays only for
the libraries it uses.
"""

from __future__ import annotations

__all__ = ["COMMANDS"]

#: ``{command: one-line help}``, in the order of ``dpra --help``.
COMMANDS: dict[str, str] = {
    "urdf": "write the open-tree URDF (SI units)",
    "dk": "direct kinematics: actuators -> tool pose",
    "ik": "inverse kinematics: tool pose -> actuators",
    "clearance": "smallest distance between links, colliding pairs, joint-limit margins",
    "jacobian": "the 6x6 Jacobian (tool twist -> actuator rates) at given actuators",
    "statics": "actuator forces and motor torques for a tool wrench and payload",
    "check": "run the closed-loop checks (exit 1 if any fails)",
    "view": "show the robot in a meshcat viewer; write HTML or a PNG",
    "simulate": "velocity-control simulation along the paper's straight path",
    "workspace": "workspace volume, section, orientation ranges; Stewart comparison",
    "sweep": "design sweep: workspace, conditioning, loads of many designs (local or Dask)",
    "torques": "static and dynamic actuator forces and motor torques along the path (Fig. 15)",
    "mjcf": "write the MuJoCo model (MJCF) with the five loops closed",
    "calibrate": "identify the anchors' and legs' deviations from measured tool poses",
    "codegen": "write the real-time kernel (DK, Jacobian, control cycle) as plain C",
    "bench": "time each step of the paper's Table 1, whole cycles and Pinocchio baselines",
}
