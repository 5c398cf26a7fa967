"""Verification of the Jacobians, independent of the paper's kinematics and Jacobians:
Pinocchio's own tool-pose Newton (:func:`pose_closed_loop`), central finite differences
of an inverse kinematics (:func:`fd_inverse_jacobian`), and their worst-case agreement
over random configurations within the limits (:func:`check_jacobians`, a row group of
``dpra check``).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from .errors import ConvergenceError
from .jacobians import closed_loop_jacobians, paper_jacobian, simplified_jacobian
from .kinematics import inverse_kinematics, leg_joints
from .model.closed_loop import constraint_jacobian
from .model.robot import DpraModel
from .workspace.sampling import sample_central_joints

__all__ = ["check_jacobians", "fd_inverse_jacobian", "pose_closed_loop"]


def pose_closed_loop(
    dm: DpraModel,
    pose: pin.SE3,
    q0: np.ndarray,
    *,
    tol: float = 1e-13,
    max_iter: int = 30,
    data: pin.Data | None = None,
    cdatas: list | None = None,
) -> np.ndarray:
    """Closed configuration whose tool frame is ``pose``, by Newton with Pinocchio only.

    Solves the 15 loop closures and the 6 tool-pose equations (position of O6 and
    ``log3(R R_target^T)``, world axes) for all 21 joints, starting from ``q0``
    (a nearby closed configuration). Independent of the paper's kinematics.

    Raises:
        ConvergenceError: No solution within ``max_iter`` Newton steps.
    """
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    q = np.array(q0, dtype=float)
    Rt = pose.rotation
    err = math.inf
    for _ in range(max_iter):
        r, K = constraint_jacobian(dm, data, cdatas, q)
        pin.updateFramePlacements(dm.model, data)
        M = data.oMf[dm.tool_frame]
        e = np.concatenate((r, M.translation - pose.translation, pin.log3(M.rotation @ Rt.T)))
        err = float(np.abs(e).max())
        if err <= tol:
            return q
        Jt = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        q = q - np.linalg.solve(np.vstack((K, Jt)), e)
    raise ConvergenceError("Pinocchio tool-pose Newton", max_iter, err, tol)


def _random_configurations(dm: DpraModel, rng: np.random.Generator, n: int):
    """``n`` feasible configurations ``(theta, legs)`` (:mod:`dpra_pin.workspace.sampling`)."""
    thetas = sample_central_joints(dm.params, n, rng)
    return [(th, leg_joints(dm.params, th)) for th in thetas]


def _ik_actuators(
    dm: DpraModel, pose: pin.SE3, q0: np.ndarray, data, cdatas, ik: str
) -> np.ndarray:
    if ik == "paper":
        return np.asarray(inverse_kinematics(dm.params, pose, check_strokes=False).actuators)
    return pose_closed_loop(dm, pose, q0, data=data, cdatas=cdatas)[dm.actuated_idx]


def fd_inverse_jacobian(
    dm: DpraModel,
    q: np.ndarray,
    *,
    h: float = 1e-6,
    ik: str = "paper",
    data=None,
    cdatas=None,
) -> np.ndarray:
    """Central finite differences of the inverse kinematics: twist -> ``da/dt`` (6x6).

    Column j: the tool pose is moved by ``+-h`` along unit twist j (position of O6, and
    rotation ``exp3(h w) R`` in world axes), the actuators are recomputed by an inverse
    kinematics independent of the Jacobians (``ik="paper"``: the paper's closed form;
    ``ik="pinocchio"``: Pinocchio's tool-pose Newton), and differenced.
    """
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    pin.framesForwardKinematics(dm.model, data, q)
    M = data.oMf[dm.tool_frame].copy()
    out = np.empty((6, 6))
    for j in range(6):
        cols = []
        for sgn in (1.0, -1.0):
            xi = np.zeros(6)
            xi[j] = sgn * h
            target = pin.SE3(pin.exp3(xi[3:]) @ M.rotation, M.translation + xi[:3])
            cols.append(_ik_actuators(dm, target, q, data, cdatas, ik))
        d = cols[0] - cols[1]
        d[5] = math.remainder(d[5], 2 * math.pi)
        out[:, j] = d / (2 * h)
    return out


def check_jacobians(dm: DpraModel, n_samples: int, rng: np.random.Generator) -> dict:
    """Worst-case agreement of the Jacobians over random feasible configurations.

    Returns a dict (for ``dpra check``):

    * ``paper_vs_pinocchio``: max relative Frobenius error of the paper's ``J`` against
      Pinocchio's ``J_closed^-1``;
    * ``paper_vs_fd``: max relative error of ``J`` against finite differences of the
      inverse kinematics (on at most 20 of the samples);
    * ``Jc_vs_frame_jacobian``: max abs difference of ``J_c`` and the central-joint
      columns of Pinocchio's open-tree ``tool`` Jacobian;
    * ``simplified_median``, ``simplified_max``: relative error of the actuator rates
      predicted by ``J_s`` for unit twists (``|J_s x - J x| / |J x|``, over the 6 unit
      linear and angular twists; theta6 excluded, as it is exact);
    * ``cond_min``, ``cond_max``: range of the 2-norm condition number of ``J``;
    * ``n_samples``.
    """
    data, cdatas = dm.create_data()
    worst_pin = worst_fd = worst_jc = 0.0
    simp = []
    conds = []
    for s, (th, legs) in enumerate(_random_configurations(dm, rng, n_samples)):
        q = dm.assemble(th, legs)
        pj = paper_jacobian(dm.params, th, legs)
        cl = closed_loop_jacobians(dm, q, data, cdatas)
        worst_pin = max(worst_pin, _rel(pj.J, cl.J_inverse))
        worst_jc = max(worst_jc, float(np.abs(pj.J_c - cl.J_tool[:, dm.central_idx]).max()))
        if s < 20:
            worst_fd = max(
                worst_fd, _rel(pj.J, fd_inverse_jacobian(dm, q, data=data, cdatas=cdatas))
            )
        sj = simplified_jacobian(dm.params, th, legs)
        simp.extend(_simplified_errors(pj.J, sj.J))
        conds.append(float(np.linalg.cond(pj.J)))
    return {
        "paper_vs_pinocchio": worst_pin,
        "paper_vs_fd": worst_fd,
        "Jc_vs_frame_jacobian": worst_jc,
        "simplified_median": float(np.median(simp)),
        "simplified_max": float(np.max(simp)),
        "cond_min": float(np.min(conds)),
        "cond_max": float(np.max(conds)),
        "n_samples": n_samples,
    }


def _rel(X: np.ndarray, Y: np.ndarray) -> float:
    return float(np.linalg.norm(X - Y) / np.linalg.norm(Y))


def _simplified_errors(J: np.ndarray, J_s: np.ndarray) -> list[float]:
    """Relative errors ``|J_s e_j - J e_j| / |J e_j|`` of the leg rates (rows 0-4)."""
    num = np.linalg.norm(J_s[:5] - J[:5], axis=0)
    den = np.linalg.norm(J[:5], axis=0)
    return (num / den).tolist()
