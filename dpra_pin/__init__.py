"""dpra_pin: the Double Parallel Robot Arm of Lee and Park (1998) with Pinocchio.

The curated public API; each name is imported from its module on first use (PEP 562), so
``import dpra_pin`` and the ``dpra`` command start without loading Pinocchio, meshcat or
matplotlib until they are needed. The modules, in the order the data flows:

* :mod:`.params` (design parameters), :mod:`.paper` (the paper's figures),
  :mod:`.validation` (every argument check), :mod:`.errors`, :mod:`.files`;
* :mod:`.kinematics` (the paper's direct and inverse kinematics, joint limits);
* :mod:`.model` (xacro description, Pinocchio model, closed loops, collisions, home);
* :mod:`.jacobians` (the paper's and Pinocchio's Jacobians);
* :mod:`.mechanics` (statics, dynamics, forward integration, motor torques);
* :mod:`.control` (velocity-control simulation, trajectories), :mod:`.workspace`,
  :mod:`.sweep` (design sweeps, Dask), :mod:`.viewer` (meshcat), :mod:`.mjcf` (MuJoCo),
  :mod:`.checks` (with :mod:`.verification`, the Jacobians against finite differences) and
  :mod:`.benchmark`;
* :mod:`.cli` (the ``dpra`` command).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: Public name -> the module that defines it.
_EXPORTS: dict[str, str] = {
    "run_checks": "checks",
    "LinePath": "control.velocity_control",
    "simulate": "control.velocity_control",
    "BrowserNotFoundError": "errors",
    "ConvergenceError": "errors",
    "DpraError": "errors",
    "DpraWarning": "errors",
    "DriveSpeedError": "errors",
    "IllConditionedWarning": "errors",
    "InputError": "errors",
    "InputTypeError": "errors",
    "NoAssemblyError": "errors",
    "NumericalError": "errors",
    "OutOfStrokeError": "errors",
    "OutputError": "errors",
    "ParameterError": "errors",
    "SchedulerError": "errors",
    "SingularityError": "errors",
    "UnreachablePoseError": "errors",
    "PaperJacobian": "jacobians",
    "closed_loop_jacobians": "jacobians",
    "paper_jacobian": "jacobians",
    "simplified_jacobian": "jacobians",
    "velocity_jacobian": "jacobians",
    "DirectKinematicsResult": "kinematics",
    "InverseKinematicsResult": "kinematics",
    "direct_kinematics": "kinematics",
    "direct_kinematics_batch": "kinematics",
    "inverse_kinematics": "kinematics",
    "inverse_kinematics_batch": "kinematics",
    "kin_center": "kinematics",
    "pose_from_xyzrpy": "kinematics",
    "ClosedLoopDynamics": "mechanics.dynamic_model",
    "closed_loop_dynamics": "mechanics.dynamic_model",
    "inverse_dynamics": "mechanics.dynamics",
    "forward_dynamics": "mechanics.integration",
    "simulate_dynamics": "mechanics.integration",
    "closed_loop_state": "mechanics.motion",
    "tool_state": "mechanics.motion",
    "static_forces": "mechanics.statics",
    "torques_along_path": "mechanics.torques",
    "torques_along_trajectory": "mechanics.torques",
    "mjcf_string": "mjcf",
    "write_mjcf": "mjcf",
    "ClosedLoopSolution": "model.closed_loop",
    "closure_distances": "model.closed_loop",
    "solve_closed_loop": "model.closed_loop",
    "urdf_string": "model.description",
    "write_urdf": "model.description",
    "home_actuators": "model.home",
    "home_configuration": "model.home",
    "DpraModel": "model.robot",
    "load": "model.robot",
    "ACTUATOR_NAMES": "params",
    "Params": "params",
    "load_params": "params",
    "run_sweep": "sweep.run",
    "orientational_workspace": "workspace",
    "positional_workspace": "workspace",
}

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

if TYPE_CHECKING:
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


def __getattr__(name: str) -> object:
    if name == "__version__":  # read on first use: the dpra executable starts sooner
        from importlib.metadata import version

        globals()[name] = value = version("dpra_pin")
        return value
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'dpra_pin' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
