"""The identification model: the tool poses a parameter set predicts for measured actuator
readings, and their derivatives with respect to the 35 calibration deviations
(docs/calibration.md).

The poses come from the paper's direct kinematics (:func:`~dpra_pin.kinematics.
direct_kinematics_batch`). The derivatives are exact, by implicit differentiation of the
GC equations ``G(theta, delta) = 0`` at the solution (Eq. 12-18): ``dtheta/ddelta =
-G_theta^-1 G_delta`` with ``G_theta`` the GC Jacobians of the two mechanisms, and the
tool twist ``J_c dtheta`` (Eq. 21). For leg ``i`` with vector ``d`` and ``cf = d_x^2 +
(r - cp)^2 - (L + o)^2``, ``dcf/dd = (2 d_x, g d_y, g d_z)`` (``g = 2 (r - cp) / r``) and

* legs 1-3 (``d = O3 + R3 p - B`` in {0}): ``dd/dB = -I``, ``dd/dp = R3``;
* legs 4-5 (``d = R25^T (b - O5) - p`` in {5}, ``R25 = R3^T R5``): ``dd/db = R25^T``,
  ``dd/dp = -I``;
* every leg: ``dcf/do = -2 (L + o)``, the true length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ConvergenceError
from ..jacobians import central_jacobian
from ..kinematics import central_frames_batch, direct_kinematics_batch, leg_vectors_batch
from ..kinematics.constants import constants
from ..kinematics.constraints import iterate_first, iterate_second
from ..kinematics.newton import Probe
from ..kinematics.xp import ARRAY
from ..params import DEVIATION_NAMES, Params

__all__ = ["PER_LEG", "Prediction", "deviation_jacobian", "pose_errors", "predict"]

#: Deviations per leg, in :data:`~dpra_pin.params.DEVIATION_NAMES` order: base anchor
#: (3), platform anchor (3), offset (1).
PER_LEG = 7


@dataclass(frozen=True, eq=False)
class Prediction:
    """The tool poses predicted for N actuator vectors.

    Attributes:
        positions: O6 in {0}, shape (N, 3) (m).
        rotations: R6, shape (N, 3, 3).
        central_joints: ``theta1..theta6``, shape (N, 6).
    """

    positions: np.ndarray
    rotations: np.ndarray
    central_joints: np.ndarray


def predict(params: Params, actuators: np.ndarray) -> Prediction:
    """The direct kinematics of every actuator vector (the batch's full Newton).

    Raises:
        ConvergenceError: Some actuator vector has no assembly with these parameters.
    """
    dk = direct_kinematics_batch(params, actuators, check_strokes=False)
    if not dk.converged.all():
        row = int(np.flatnonzero(~dk.converged)[0])
        exc = ConvergenceError("direct kinematics", int(dk.iterations[row].sum()), math.nan, 0.0)
        exc.args = (
            f"row {row + 1}: these parameters have no assembly for the readings "
            f"{', '.join(f'{v:.6g}' for v in actuators[row])} (the direct kinematics fails)",
        )
        raise exc
    return Prediction(dk.positions, dk.rotations, dk.central_joints)


def _gc_jacobians(params: Params, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``G_theta`` of both mechanisms at N closed configurations: (N, 3, 3), (N, 2, 2).

    One probe step of each mechanism's iteration on arrays (the Jacobian does not depend
    on the leg lengths, taken as zero here).
    """
    k = constants(params)
    n = theta.shape[0]
    zero = np.zeros(n)
    first = iterate_first(ARRAY, k, list(theta[:, :3].T), [zero] * 3, True, Probe())
    second = iterate_second(ARRAY, k, list(theta[:, 3:5].T), [zero] * 2, True, Probe())
    J1 = np.stack(first.J, axis=1).reshape(n, 3, 3)
    J2 = np.stack(second.J, axis=1).reshape(n, 2, 2)
    return J1, J2


def _leg_derivatives(params: Params, theta: np.ndarray) -> np.ndarray:
    """``G_delta``: ``dcf_i / d(leg i's 7 deviations)``, shape (N, 5, 7) (m)."""
    d = leg_vectors_batch(params, theta)
    f = central_frames_batch(params, theta)
    R3, R5 = f["R3"], f["R5"]
    r = np.hypot(d[..., 1], d[..., 2])
    e = r - params.cp
    g = 2.0 * e / r
    grad = np.stack([2.0 * d[..., 0], g * d[..., 1], g * d[..., 2]], axis=-1)  # (N, 5, 3)
    true = np.hypot(d[..., 0], e)
    out = np.empty((theta.shape[0], 5, PER_LEG))
    out[:, :3, 0:3] = -grad[:, :3]
    out[:, :3, 3:6] = np.einsum("nlj,njk->nlk", grad[:, :3], R3)
    R25 = np.einsum("nji,njk->nik", R3, R5)  # R3^T R5
    out[:, 3:, 0:3] = np.einsum("nlj,nkj->nlk", grad[:, 3:], R25)  # grad R25^T
    out[:, 3:, 3:6] = -grad[:, 3:]
    out[:, :, 6] = -2.0 * true
    return out


def deviation_jacobian(params: Params, theta: np.ndarray) -> np.ndarray:
    """The tool twist per unit deviation at N closed configurations, shape (N, 6, 35):
    rows ``(v_O6, w)`` in world axes (m/m, rad/m), columns in
    :data:`~dpra_pin.params.DEVIATION_NAMES` order, with the actuator readings held.

    Args:
        params: The parameters (with their current deviations).
        theta: Central joints of the closed configurations, shape (N, 6) (from
            :func:`predict`).
    """
    n = theta.shape[0]
    J1, J2 = _gc_jacobians(params, theta)
    G = _leg_derivatives(params, theta)
    dtheta = np.zeros((n, 5, len(DEVIATION_NAMES)))
    for leg in range(5):
        cols = slice(PER_LEG * leg, PER_LEG * (leg + 1))
        if leg < 3:
            dtheta[:, :3, cols] = -np.linalg.solve(J1, _unit(G[:, leg], 3, leg))
        else:
            dtheta[:, 3:, cols] = -np.linalg.solve(J2, _unit(G[:, leg], 2, leg - 3))
    Jc = np.array([central_jacobian(params, th)[:, :5] for th in theta])
    return np.einsum("nij,njk->nik", Jc, dtheta)


def _unit(g: np.ndarray, size: int, row: int) -> np.ndarray:
    """(N, size, 7): the leg's derivatives ``g`` (N, 7) in row ``row``, zeros elsewhere."""
    out = np.zeros((g.shape[0], size, PER_LEG))
    out[:, row] = g
    return out


def pose_errors(
    prediction: Prediction, positions: np.ndarray, rotations: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray | None]:
    """Predicted minus measured: position errors (N, 3) (m) and rotation errors
    ``log3(R_predicted R_measured^T)`` (N, 3) (rad, world axes), or ``None``."""
    dp = prediction.positions - positions
    if rotations is None:
        return dp, None
    E = np.einsum("nij,nkj->nik", prediction.rotations, rotations)
    return dp, np.array([pin.log3(R) for R in E])


def rotation_error_jacobian(
    prediction: Prediction, rotations: np.ndarray, twist: np.ndarray
) -> np.ndarray:
    """d log3(R_predicted R_measured^T) / d deviations, shape (N, 3, 35), from the
    angular rows of ``twist`` (:func:`deviation_jacobian`): ``Jlog3(E) E^T w``."""
    E = np.einsum("nij,nkj->nik", prediction.rotations, rotations)
    left = np.array([pin.Jlog3(R) @ R.T for R in E])
    return np.einsum("nij,njk->nik", left, twist[:, 3:])
