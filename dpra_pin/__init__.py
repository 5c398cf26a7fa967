"""dpra_pin: the Double Parallel Robot Arm of Lee and Park (1998) with Pinocchio."""

from __future__ import annotations

__version__ = "0.1.0"

from .checks import run_checks
from .control.velocity_control import LinePath, simulate
from .errors import (
    BrowserNotFoundError,
    ConvergenceError,
    DpraError,
    DpraWarning,
    DriveSpeedError,
    IllConditionedWarning,
    InputError,
    InputTypeError,
    NoAssemblyError,
    NumericalError,
    OutOfStrokeError,
    OutputError,
    ParameterError,
    SchedulerError,
    SingularityError,
    UnreachablePoseError,
)
from .jacobians import (
    PaperJacobian,
    closed_loop_jacobians,
    paper_jacobian,
    simplified_jacobian,
    velocity_jacobian,
)
from .kinematics import (
    DirectKinematicsResult,
    InverseKinematicsResult,
    direct_kinematics,
    direct_kinematics_batch,
    inverse_kinematics,
    inverse_kinematics_batch,
    kin_center,
    pose_from_xyzrpy,
)
from .mechanics.dynamic_model import ClosedLoopDynamics, closed_loop_dynamics
from .mechanics.dynamics import inverse_dynamics
from .mechanics.integration import forward_dynamics, simulate_dynamics
from .mechanics.motion import closed_loop_state, tool_state
from .mechanics.statics import static_forces
from .mechanics.torques import torques_along_path, torques_along_trajectory
from .mjcf import mjcf_string, write_mjcf
from .model.closed_loop import ClosedLoopSolution, closure_distances, solve_closed_loop
from .model.description import urdf_string, write_urdf
from .model.home import home_actuators, home_configuration
from .model.robot import DpraModel, load
from .params import ACTUATOR_NAMES, Params, load_params
from .sweep.run import run_sweep
from .workspace import orientational_workspace, positional_workspace

__all__ = [
    "ACTUATOR_NAMES",
    "BrowserNotFoundError",
    "ClosedLoopDynamics",
    "ClosedLoopSolution",
    "ConvergenceError",
    "DirectKinematicsResult",
    "DpraError",
    "DpraModel",
    "DpraWarning",
    "DriveSpeedError",
    "IllConditionedWarning",
    "InputError",
    "InputTypeError",
    "InverseKinematicsResult",
    "LinePath",
    "NoAssemblyError",
    "NumericalError",
    "OutOfStrokeError",
    "OutputError",
    "PaperJacobian",
    "ParameterError",
    "Params",
    "SchedulerError",
    "SingularityError",
    "UnreachablePoseError",
    "__version__",
    "closed_loop_dynamics",
    "closed_loop_jacobians",
    "closed_loop_state",
    "closure_distances",
    "direct_kinematics",
    "direct_kinematics_batch",
    "forward_dynamics",
    "home_actuators",
    "home_configuration",
    "inverse_dynamics",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "kin_center",
    "load",
    "load_params",
    "mjcf_string",
    "orientational_workspace",
    "paper_jacobian",
    "pose_from_xyzrpy",
    "positional_workspace",
    "run_checks",
    "run_sweep",
    "simplified_jacobian",
    "simulate",
    "simulate_dynamics",
    "solve_closed_loop",
    "static_forces",
    "tool_state",
    "torques_along_path",
    "torques_along_trajectory",
    "urdf_string",
    "velocity_jacobian",
    "write_mjcf",
    "write_urdf",
]
