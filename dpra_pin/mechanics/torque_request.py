"""One torque computation as a request: its inputs read and checked in one place, then
computed by one entry point (``dpra torques``).

:func:`read_torque_request` reads what a computation needs from outside (the design
parameters' YAML and ``--set`` overrides, an actuator trajectory's CSV; it checks the
folder of the plots first) and returns a :class:`TorqueRequest`; :func:`compute_torques`
loads the model and gives the :class:`~dpra_pin.mechanics.torques.TorqueProfile` (the
paper's Fig. 15) along its straight path or its trajectory.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..control.trajectory import read_actuator_csv
from ..control.velocity_control import LinePath
from ..errors import InputError
from ..files import check_output_dir
from ..model.robot import load
from ..paper import LOAD_CASE
from ..params import Params, load_params, parse_overrides
from ..validation import as_wrench, check_instance, check_int, check_payload
from .torques import (
    DEFAULT_POINTS,
    MAX_POINTS,
    MIN_POINTS,
    TorqueProfile,
    check_trajectory,
    compute_torques_along_path,
    compute_torques_along_trajectory,
)

__all__ = ["TorqueRequest", "compute_torques", "read_torque_request"]


@dataclass(frozen=True, eq=False)
class TorqueRequest:
    """What to compute, checked: the design, the motion and the load case.

    The motion is ``path`` or, when ``times`` is given, the actuator trajectory
    ``(times, actuators)``.

    Attributes:
        params: The design parameters.
        points: Instants evaluated (3 to 100000; at most the trajectory's rows).
        wrench: (6,) ``(f, m)`` of the environment on the tool at O6, world axes (N, N m).
        payload: Point mass at O6, kg.
        path: The straight tool path (used when ``times`` is ``None``).
        times: (N,) the trajectory's strictly increasing times (s), or ``None``.
        actuators: (N, 6) its actuator values within the strokes (m, rad), or ``None``.
        speed: Peak tool speed the trajectory is rescaled to (m/s), or ``None``.
        source: The trajectory's label in the result (its CSV file).
    """

    params: Params
    points: int
    wrench: np.ndarray
    payload: float
    path: LinePath | None = None
    times: np.ndarray | None = None
    actuators: np.ndarray | None = None
    speed: float | None = None
    source: str = "path"


def read_torque_request(
    params_file: str | os.PathLike | None = None,
    overrides: Sequence[str] = (),
    *,
    points: int = DEFAULT_POINTS,
    force: object = LOAD_CASE.force_vector,
    moment: object = LOAD_CASE.moment_vector,
    payload: float = LOAD_CASE.payload,
    path: LinePath | None = None,
    csv: str | os.PathLike | None = None,
    speed: float | None = None,
    plots: str | os.PathLike | None = None,
) -> TorqueRequest:
    """Read and check the inputs of a torque computation, in the command's order.

    Args:
        params_file: A YAML file of parameters, or ``None`` for the defaults.
        overrides: ``NAME=VALUE`` strings applied last (``--set``).
        points: Instants evaluated (3 to 100000; at most the CSV's rows).
        force, moment: The wrench on the tool at O6, world axes (N, N m); default the
            paper's load case, as ``payload``.
        payload: Point mass at O6, kg.
        path: The straight path (default: the simulation's), when no ``csv``.
        csv: An actuator trajectory ``t,L1..theta6`` (``dpra simulate --csv``).
        speed: Peak tool speed to rescale the trajectory to (m/s), or ``None``.
        plots: The folder the plots will be written into, checked first.

    Raises:
        InputError: An unwritable ``plots`` folder, an unreadable or malformed CSV, one
            without a time column, too few rows for ``points``, a bad number.
        ParameterError: Bad parameters.
        OutOfStrokeError: A CSV row outside the strokes.
    """
    if plots is not None:
        check_output_dir(plots, "--plots")
    values = parse_overrides(overrides)
    params = load_params(params_file, values)
    n = check_int(points, "points", MIN_POINTS, MAX_POINTS)
    wrench, mp = as_wrench(force, moment), check_payload(payload)
    if csv is None:
        path = path if path is not None else LinePath()
        check_instance(path, LinePath, "path", "a LinePath")
        return TorqueRequest(params, n, wrench, mp, path=path)
    t, A = read_actuator_csv(csv, params)
    if t is None:
        raise InputError(f"CSV {csv}", csv, "needs a time column t (s)")
    t, A, n, speed = check_trajectory(params, t, A, n, speed)
    return TorqueRequest(params, n, wrench, mp, times=t, actuators=A, speed=speed, source=str(csv))


def compute_torques(request: TorqueRequest) -> TorqueProfile:
    """The static and dynamic loads of a checked request (the model loaded from its
    parameters).

    Raises:
        WorkspaceExitError, UnreachablePoseError: The motion leaves the workspace.
        DriveSpeedError: An actuator would be faster than its drive allows.
        InputError: ``speed`` given for a trajectory that does not move the tool.
    """
    r = request
    dm = load(r.params)
    if r.times is None:
        return compute_torques_along_path(dm, r.path, r.points, r.wrench, r.payload)
    return compute_torques_along_trajectory(
        dm, r.times, r.actuators, r.points, r.speed, r.wrench, r.payload, r.source
    )
