"""dpra_pin: the Double Parallel Robot Arm of Lee and Park (1998) with Pinocchio."""

from __future__ import annotations

__version__ = "0.1.0"

from .checks import run_checks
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
    SchedulerError,
    SingularityError,
    UnreachablePoseError,
)
from .home import home_actuators, home_configuration
from .jacobians import (
    PaperJacobian,
    closed_loop_jacobians,
    paper_jacobian,
    simplified_jacobian,
    velocity_jacobian,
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
from .simulation import LinePath, simulate
from .statics import static_forces
from .sweep import run_sweep
from .workspace import orientational_workspace, positional_workspace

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
    "LinePath",
    "NoAssemblyError",
    "OutOfStrokeError",
    "PaperJacobian",
    "ParameterError",
    "Params",
    "SchedulerError",
    "SingularityError",
    "UnreachablePoseError",
    "__version__",
    "closed_loop_jacobians",
    "closure_distances",
    "direct_kinematics",
    "direct_kinematics_batch",
    "home_actuators",
    "home_configuration",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "kin_center",
    "load",
    "load_params",
    "orientational_workspace",
    "paper_jacobian",
    "pose_from_xyzrpy",
    "positional_workspace",
    "run_checks",
    "run_sweep",
    "simplified_jacobian",
    "simulate",
    "solve_closed_loop",
    "static_forces",
    "urdf_string",
    "velocity_jacobian",
    "write_urdf",
]
