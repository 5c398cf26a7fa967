"""The algebra of the five closed loops, written once for the Jacobians, the statics and
the dynamics.

``K`` (15, 21) is a loop-closure Jacobian: ``K dq = 0`` for every motion that keeps the
loops closed (Pinocchio's point-anchor constraint Jacobian, or the difference of the
frame Jacobians of each leg tip and its anchor). Split into its actuated columns ``K_a``
(15, 6) and its passive ones ``K_p`` (15, 15):

* :func:`passive_map`: ``dq = G da`` with ``G[actuated] = I`` and
  ``G[passive] = -K_p^-1 K_a`` (so ``K G = 0``); ``K_p`` is regular away from the
  forward-kinematic singularities;
* :func:`actuator_loads`: the equilibrium of the open tree with the loop-closure forces
  (Lagrange multipliers ``lambda``), ``S^T tau_a + K^T lambda = tau - J_tool^T w``, a
  square system (21 equations, 6 + 15 unknowns) that is regular exactly when ``K_p`` is.
  ``tau`` is the open tree's joint torques: ``g(q)`` for the statics (the zero-speed
  case), ``rnea(q, dq, ddq)`` for the inverse dynamics;
* :func:`conditioned_inverse`: a matrix inverse refused when the 1-norm condition number
  ``||A||_1 ||A^-1||_1`` (free once the inverse is known; within a factor ``n`` of the
  2-norm one) exceeds a threshold.

These functions trust their inputs (the callers have checked them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SingularityError
from ..validation import require_conditioned

__all__ = ["PassiveMap", "actuator_loads", "conditioned_inverse", "passive_map"]


def conditioned_inverse(name: str, A: np.ndarray, threshold: float) -> np.ndarray:
    """``A^-1``, refused when ``A``'s 1-norm condition number exceeds ``threshold``.

    Raises:
        SingularityError: ``A`` is singular, or its condition number is above
            ``threshold`` (NaN counts as singular).
    """
    try:
        inv = np.linalg.inv(A)
    except np.linalg.LinAlgError:
        raise SingularityError(name, math.inf, threshold) from None
    cond = float(np.abs(A).sum(axis=0).max() * np.abs(inv).sum(axis=0).max())
    require_conditioned(name, cond, threshold)
    return inv


@dataclass(frozen=True, eq=False)
class PassiveMap:
    """The joint velocities that keep the loops closed, per actuator rate.

    Attributes:
        G: (21, 6) ``dq = G da``: identity on the actuated joints, ``-K_p^-1 K_a`` on
            the passive ones.
        K_p_inv: (15, 15) the inverse of ``K``'s passive columns.
    """

    G: np.ndarray
    K_p_inv: np.ndarray


def passive_map(
    K: np.ndarray, actuated: np.ndarray, passive: np.ndarray, threshold: float
) -> PassiveMap:
    """``G = [I; -K_p^-1 K_a]`` (rows in the order of ``q``) and ``K_p^-1``.

    Args:
        K: (15, nv) loop-closure Jacobian.
        actuated, passive: Column indices of ``a`` (6) and of the passive joints (15).
        threshold: Largest 1-norm condition number of ``K_p``.

    Raises:
        SingularityError: ``K_p`` singular or too ill-conditioned (a forward-kinematic
            singularity).
    """
    K_p_inv = conditioned_inverse("K_p", K[:, passive], threshold)
    G = np.zeros((K.shape[1], len(actuated)))
    G[actuated] = np.eye(len(actuated))
    G[passive] = -K_p_inv @ K[:, actuated]
    return PassiveMap(G, K_p_inv)


def actuator_loads(
    K: np.ndarray,
    J_tool: np.ndarray,
    tau: np.ndarray,
    wrench: np.ndarray,
    actuated: np.ndarray,
    threshold: float,
) -> np.ndarray:
    """Solve ``S^T tau_a + K^T lambda = tau - J_tool^T w`` for ``(tau_a, lambda)``.

    Args:
        K: (nc, nv) loop-closure Jacobian (``nc = nv - 6``).
        J_tool: (6, nv) tool Jacobian at O6, world axes (linear first).
        tau: (nv,) joint torques of the open tree for the motion (``g(q)`` at rest).
        wrench: (6,) ``(f, m)`` applied by the environment on the tool at O6.
        actuated: The 6 actuated columns (``S`` selects them).
        threshold: Reported in the error when the system is singular.

    Returns:
        (nv,) ``tau_a`` (6: N for legs 1-5, N m for the roll; positive extends a leg)
        followed by ``lambda`` (nc, in the frame and sign of ``K``'s rows).

    Raises:
        SingularityError: ``[S^T K^T]`` is singular.
    """
    nv = K.shape[1]
    M = np.zeros((nv, nv))
    M[actuated, np.arange(len(actuated))] = 1.0
    M[:, len(actuated) :] = K.T
    try:
        return np.linalg.solve(M, tau - J_tool.T @ wrench)
    except np.linalg.LinAlgError:
        raise SingularityError("[S^T K^T]", math.inf, threshold) from None
