"""dpra_pin: the Double Parallel Robot Arm of Lee and Park (1998) with Pinocchio."""

from __future__ import annotations

__version__ = "0.1.0"

from .closed_loop import ClosedLoopSolution, closure_distances, solve_closed_loop
from .description import urdf_string, write_urdf
from .errors import (
    BrowserNotFoundError,
    ConvergenceError,
    DpraError,
    InputError,
    OutOfStrokeError,
    ParameterError,
    SingularityError,
    UnreachablePoseError,
)
from .model import DpraModel, load
from .params import ACTUATOR_NAMES, Params, load_params

__all__ = [
    "ACTUATOR_NAMES",
    "BrowserNotFoundError",
    "ClosedLoopSolution",
    "ConvergenceError",
    "DpraError",
    "DpraModel",
    "InputError",
    "OutOfStrokeError",
    "ParameterError",
    "Params",
    "SingularityError",
    "UnreachablePoseError",
    "__version__",
    "closure_distances",
    "load",
    "load_params",
    "solve_closed_loop",
    "urdf_string",
    "write_urdf",
]
