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
    NoAssemblyError,
    OutOfStrokeError,
    ParameterError,
    SingularityError,
    UnreachablePoseError,
)
from .model import DpraModel, load
from .paper_kinematics import (
    DirectKinematicsResult,
    InverseKinematicsResult,
    direct_kinematics,
    direct_kinematics_batch,
    inverse_kinematics,
    inverse_kinematics_batch,
    kin_center,
    pose_from_xyzrpy,
)
from .params import ACTUATOR_NAMES, Params, load_params

__all__ = [
    "ACTUATOR_NAMES",
    "BrowserNotFoundError",
    "ClosedLoopSolution",
    "ConvergenceError",
    "DirectKinematicsResult",
    "DpraError",
    "DpraModel",
    "InputError",
    "InverseKinematicsResult",
    "NoAssemblyError",
    "OutOfStrokeError",
    "ParameterError",
    "Params",
    "SingularityError",
    "UnreachablePoseError",
    "__version__",
    "closure_distances",
    "direct_kinematics",
    "direct_kinematics_batch",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "kin_center",
    "load",
    "load_params",
    "pose_from_xyzrpy",
    "solve_closed_loop",
    "urdf_string",
    "write_urdf",
]
