"""dpra_pin: the Double Parallel Robot Arm of Lee and Park (1998) with Pinocchio."""

from __future__ import annotations

__version__ = "0.1.0"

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
from .params import ACTUATOR_NAMES, Params, load_params

__all__ = [
    "ACTUATOR_NAMES",
    "BrowserNotFoundError",
    "ConvergenceError",
    "DpraError",
    "InputError",
    "OutOfStrokeError",
    "ParameterError",
    "Params",
    "SingularityError",
    "UnreachablePoseError",
    "__version__",
    "load_params",
]
