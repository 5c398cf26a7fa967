"""Pinocchio's closed-loop Jacobians of the DPRA: the constraint Jacobian of the five
loop cuts, the passive-joint map and the tool Jacobian of the closed chain.

``J_closed`` maps ``da/dt`` to the tool twist ``(v_O6, w)`` (``LOCAL_WORLD_ALIGNED`` at
``tool``), so ``J_closed^-1`` is the paper's ``J``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InputError
from ..kinematics import direct_kinematics
from ..model.closed_loop import constraint_jacobian
from ..model.loops import conditioned_inverse, passive_map
from ..model.robot import DpraModel, check_model
from ..validation import DEFAULT_THRESHOLD, check_real, check_threshold

__all__ = [
    "ClosedLoopJacobians",
    "closed_loop_jacobians",
    "compute_closed_loop_jacobians",
    "configuration_from_actuators",
]


@dataclass(frozen=True, eq=False)
class ClosedLoopJacobians:
    """Pinocchio's closed-loop Jacobians at a configuration ``q``.

    Attributes:
        K: (15, 21) stacked point-anchor constraint Jacobian (``K dq = 0``).
        G: (21, 6) ``dq = G da``: ``G[actuated] = I``, ``G[passive] = -K_p^-1 K_a``.
        J_tool: (6, 21) ``LOCAL_WORLD_ALIGNED`` frame Jacobian of ``tool`` (open tree).
        J_closed: (6, 6) ``J_tool G``: ``da/dt`` -> tool twist ``(v_O6, w)``.
        J_inverse: (6, 6) ``J_closed^-1``: tool twist -> ``da/dt`` (the paper's ``J``).
        residual: Largest loop-closure error at ``q`` (m).
    """

    K: np.ndarray
    G: np.ndarray
    J_tool: np.ndarray
    J_closed: np.ndarray
    J_inverse: np.ndarray
    residual: float


def closed_loop_jacobians(
    dm: DpraModel,
    q: object,
    data: pin.Data | None = None,
    cdatas: list | None = None,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    closure_tol: float = 1e-6,
) -> ClosedLoopJacobians:
    """Pinocchio's Jacobians of the closed chain at a closed configuration ``q``.

    ``K`` from :func:`dpra_pin.model.closed_loop.constraint_jacobian`; ``J_tool`` by
    ``computeJointJacobians`` + ``updateFramePlacements`` + ``getFrameJacobian``
    (``LOCAL_WORLD_ALIGNED`` at ``tool``).

    Args:
        dm: The model.
        q: A closed configuration (21,).
        data, cdatas: Workspace from :meth:`DpraModel.create_data`, to reuse.
        threshold: Largest 1-norm condition number of ``K_p`` and of ``J_closed``
            (:func:`~dpra_pin.model.loops.conditioned_inverse`).
        closure_tol: Largest loop-closure error accepted (m).

    Raises:
        InputError: ``q`` malformed, or it does not close the loops.
        SingularityError: ``K_p`` (a forward-kinematic singularity) or ``J_closed``
            (an inverse-kinematic one) is singular or too ill-conditioned.
    """
    check_model(dm)
    q = dm.as_configuration(q)
    threshold = check_threshold(threshold)
    closure_tol = check_real(closure_tol, "closure_tol", 0.0, 1.0, low_open=True, unit="m")
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    return compute_closed_loop_jacobians(dm, data, cdatas, q, threshold, closure_tol)


def compute_closed_loop_jacobians(
    dm: DpraModel, data: pin.Data, cdatas: list, q: np.ndarray, threshold: float, closure_tol: float
) -> ClosedLoopJacobians:
    """:func:`closed_loop_jacobians` for checked inputs (the statics' and the sweep's path).

    Raises:
        InputError: ``q`` does not close the loops.
        SingularityError: ``K_p`` or ``J_closed`` singular or too ill-conditioned.
    """
    r, K = constraint_jacobian(dm, data, cdatas, q)
    residual = float(np.sqrt((r.reshape(-1, 3) ** 2).sum(axis=1)).max())
    if not residual <= closure_tol:
        raise InputError("q", q, f"does not close the loops (error {residual:.3g} m)")
    pin.updateFramePlacements(dm.model, data)
    J_tool = pin.getFrameJacobian(dm.model, data, dm.tool_frame, pin.LOCAL_WORLD_ALIGNED)
    G = passive_map(K, dm.actuated_idx, dm.passive_idx, threshold).G
    J_closed = J_tool @ G
    J_inverse = conditioned_inverse("J_closed", J_closed, threshold)
    return ClosedLoopJacobians(K, G, J_tool, J_closed, J_inverse, residual)


def configuration_from_actuators(dm: DpraModel, a: object) -> tuple[np.ndarray, np.ndarray]:
    """Central joints (6,) and leg joints (5, 3) for actuators ``a``, by the paper's
    direct kinematics.

    Raises:
        InputError, OutOfStrokeError, NoAssemblyError: As the direct kinematics.
    """
    res = direct_kinematics(dm.params, a)
    return np.asarray(res.central_joints, dtype=float), np.asarray(res.leg_joints, dtype=float)
