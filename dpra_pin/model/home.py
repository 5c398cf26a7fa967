"""The home configuration of docs/geometry.md, in closed form.

theta1 = theta2 = theta4 = theta5 = theta6 = 0 and theta3 such that L1 = L2 =
(L13_min + L13_max) / 2 (mid-stroke; 941 mm with the paper's strokes). The other leg
lengths follow: L3 = 941.242 mm (the offset's first axis is x0 for all three legs) and
L4 = L5 = 714.898 mm.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..kinematics import leg_joints
from ..params import Params, load_params
from ..validation import check_params
from .closed_loop import ClosedLoopSolution, closure_distances
from .robot import DpraModel, check_model, load

__all__ = ["home_actuators", "home_central_joints", "home_configuration"]


def home_central_joints(params: Params | None = None) -> np.ndarray:
    """Central joints theta1..theta6 at home (rad; theta3 in m).

    At home ``O3 = (0, 0, cp + theta3)`` and ``R3 = I``, so leg 1's vector is
    ``d = (p_x - B_x, p_y - B_y, cp + theta3)`` and ``L1^2 = d_x^2 + (sqrt(d_y^2 +
    d_z^2) - cp)^2`` (Eq. 12-13) gives
    ``theta3 = sqrt((cp + sqrt(L1^2 - d_x^2))^2 - d_y^2) - cp``.
    """
    p = check_params(params if params is not None else load_params())
    target = 0.5 * (p.L13_min + p.L13_max)
    dx, dy, _ = p.platform1_anchors[0] - p.base1_anchors[0]
    inner = target**2 - dx**2
    outer = (p.cp + math.sqrt(max(inner, 0.0))) ** 2 - dy**2
    theta3 = math.sqrt(max(outer, 0.0)) - p.cp
    if inner <= 0.0 or outer <= 0.0 or not theta3 > 0.0:
        raise ParameterError(
            "L13_min, L13_max",
            (p.L13_min, p.L13_max),
            f"the mid-stroke length {target:.6g} m of legs 1-3 cannot reach Platform-1 "
            f"upright above Base-1 (anchors rB1 = {p.rB1:g} m, rP1 = {p.rP1:g} m): no home "
            "configuration",
        )
    return np.array([0.0, 0.0, theta3, 0.0, 0.0, 0.0])


def home_actuators(params: Params | None = None, *, dm: DpraModel | None = None) -> np.ndarray:
    """Actuators ``(L1, .., L5, theta6)`` at home (m, rad).

    Args:
        params: Design parameters (``None``: defaults); ignored when ``dm`` is given.
        dm: A loaded model, whose parameters are used.
    """
    if dm is not None:
        p = check_model(dm).params
    else:
        p = check_params(params if params is not None else load_params())
    return np.array([*leg_joints(p, home_central_joints(p))[:, 2], 0.0])


def home_configuration(dm: DpraModel | None = None) -> ClosedLoopSolution:
    """The full 21-vector ``q`` at home, with its closure residual (m).

    ``iterations`` is 0: nothing is iterated, the legs follow from the central joints.
    """
    dm = check_model(dm if dm is not None else load())
    theta = home_central_joints(dm.params)
    q = dm.assemble(theta, leg_joints(dm.params, theta))
    return ClosedLoopSolution(q=q, iterations=0, residual=float(closure_distances(dm, q).max()))
