"""Subcommands of ``dpra``: each module has ``register(subparsers)``.

``register`` adds the subcommand's parser and sets ``func`` to a function taking the
parsed arguments and returning the exit status.
"""

from __future__ import annotations

from . import (
    bench,
    calibrate,
    check,
    clearance,
    jacobian,
    kinematics,
    mjcf,
    simulate,
    sweep,
    torques,
    urdf,
    view,
    workspace,
)

#: The registration functions, in the order ``dpra --help`` lists them.
REGISTRY = [
    urdf.register,
    kinematics.register,
    clearance.register,
    jacobian.register,
    check.register,
    view.register,
    simulate.register,
    workspace.register,
    sweep.register,
    torques.register,
    mjcf.register,
    calibrate.register,
    bench.register,
]
