"""Closed-loop configurations with Pinocchio: the loop-closure residual, the stacked
constraint Jacobian, and a Newton solve of the passive joints for given actuators.

This is the generic method, independent of the paper's direct kinematics: it uses only
the open-tree model and the five 3D point-anchor constraints of :mod:`dpra_pin.model.robot`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ConvergenceError
from ..validation import check_actuators, check_int, check_real
from .robot import DpraModel, check_model

__all__ = [
    "ClosedLoopSolution",
    "closure_distances",
    "closure_residual",
    "compute_closed_loop",
    "constraint_jacobian",
    "initial_guess",
    "solve_closed_loop",
]


def closure_residual(dm: DpraModel, data: pin.Data, cdatas: list, q: np.ndarray) -> np.ndarray:
    """Stacked loop-closure residuals (15,), m.

    For each closure, Pinocchio's point-anchor error: the anchor point seen from the
    leg tip, in the tip's frame (zero when the loop is closed).
    """
    pin.forwardKinematics(dm.model, data, q)
    out = np.empty(3 * len(dm.constraint_models))
    for k, (cm, cd) in enumerate(zip(dm.constraint_models, cdatas, strict=True)):
        cm.calc(dm.model, data, cd)
        out[3 * k : 3 * k + 3] = cd.constraint_position_error
    return out


def constraint_jacobian(
    dm: DpraModel, data: pin.Data, cdatas: list, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The residual (15,) and the stacked constraint Jacobian ``K`` (15, 21) at ``q``.

    ``K`` is the derivative of :func:`closure_residual` with respect to ``q``
    (``nq = nv``, all joints are one-dof). In pin 4.1 ``calc`` must run after
    ``forwardKinematics`` and ``computeJointJacobians`` and before ``jacobian``.
    """
    pin.computeJointJacobians(dm.model, data, q)
    n = len(dm.constraint_models)
    r = np.empty(3 * n)
    K = np.empty((3 * n, dm.model.nv))
    for k, (cm, cd) in enumerate(zip(dm.constraint_models, cdatas, strict=True)):
        cm.calc(dm.model, data, cd)
        r[3 * k : 3 * k + 3] = cd.constraint_position_error
        K[3 * k : 3 * k + 3] = cm.jacobian(dm.model, data, cd)
    return r, K


def closure_distances(dm: DpraModel, q: np.ndarray, data: pin.Data | None = None) -> np.ndarray:
    """Distance between each leg tip and its anchor (5,), m, from frame placements.

    Independent of the constraint models: it reads ``oMf`` of the two frames named in
    the closures sidecar.
    """
    check_model(dm)
    qv = dm.as_configuration(q)
    data = data if data is not None else dm.model.createData()
    pin.framesForwardKinematics(dm.model, data, qv)
    return np.array(
        [
            np.linalg.norm(
                data.oMf[dm.frame_id(c.frame1)].translation
                - data.oMf[dm.frame_id(c.frame2)].translation
            )
            for c in dm.closures.closures
        ]
    )


@dataclass(frozen=True)
class ClosedLoopSolution:
    """A closed-loop configuration found by :func:`solve_closed_loop`.

    Attributes:
        q: The full 21-vector configuration.
        iterations: Newton iterations used.
        residual: Largest tip-to-anchor distance at ``q``, m.
    """

    q: np.ndarray
    iterations: int
    residual: float


def initial_guess(dm: DpraModel, a: np.ndarray) -> np.ndarray:
    """A cold-start configuration: central axis upright, legs straight, ``a`` set.

    theta3 is the mean of L1..L3 less the offset, every angle zero; Newton does the rest.
    """
    q = np.zeros(dm.model.nq)
    q[dm.central_idx[2]] = float(np.mean(a[:3])) - dm.params.cp
    q[dm.actuated_idx] = a
    return q


def solve_closed_loop(
    dm: DpraModel,
    a: object,
    q0: np.ndarray | None = None,
    *,
    tol: float = 1e-14,
    max_iter: int = 50,
    data: pin.Data | None = None,
    cdatas: list | None = None,
) -> ClosedLoopSolution:
    """Close all five loops with the actuated coordinates held at ``a``.

    Newton on the passive columns of the constraint Jacobian (15 equations, 15 passive
    coordinates), with a backtracking line search on the residual norm.

    Args:
        dm: The model from :func:`dpra_pin.model.robot.load`.
        a: Actuators ``(L1, .., L5, theta6)``, m and rad, inside their strokes.
        q0: Warm start (its actuated entries are replaced by ``a``); ``None`` uses
            :func:`initial_guess`.
        tol: Largest tip-to-anchor distance accepted, m (the default, 1e-14 m, is a few
            ulps of the robot's 2 m size; Newton converges quadratically, so it costs
            about one iteration more than 1e-12).
        max_iter: Newton iterations at most.
        data, cdatas: Workspace from :meth:`DpraModel.create_data`, to reuse.

    Returns:
        The :class:`ClosedLoopSolution`.

    Raises:
        InputError, OutOfStrokeError: Bad actuators, ``tol`` outside [1e-15, 1e-3] m or
            ``max_iter`` not an integer in [1, 10000].
        ConvergenceError: No closure within ``max_iter`` iterations.
    """
    check_model(dm)
    a = check_actuators(dm.params, a)
    tol = check_real(tol, "tol", 1e-15, 1e-3, unit="m")
    max_iter = check_int(max_iter, "max_iter", 1, 10_000)
    if q0 is not None:
        q0 = dm.as_configuration(q0, "q0")
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    return compute_closed_loop(dm, data, cdatas, a, q0, tol, max_iter)


def compute_closed_loop(
    dm: DpraModel,
    data: pin.Data,
    cdatas: list,
    a: np.ndarray,
    q0: np.ndarray | None = None,
    tol: float = 1e-14,
    max_iter: int = 50,
) -> ClosedLoopSolution:
    """:func:`solve_closed_loop` for checked inputs (the dynamics' path).

    Raises:
        ConvergenceError: No closure within ``max_iter`` iterations.
    """
    if q0 is None:
        q = initial_guess(dm, a)
    else:
        q = q0.copy()
        q[dm.actuated_idx] = a
    passive = dm.passive_idx
    r, K = constraint_jacobian(dm, data, cdatas, q)
    err = _max_distance(r)
    for it in range(max_iter + 1):
        if err <= tol:
            return ClosedLoopSolution(q=q, iterations=it, residual=err)
        if it == max_iter:
            break
        try:
            step = np.linalg.solve(K[:, passive], -r)
        except np.linalg.LinAlgError:
            step = np.linalg.lstsq(K[:, passive], -r, rcond=None)[0]
        t = 1.0
        while True:
            q_new = q.copy()
            q_new[passive] += t * step
            r_new = closure_residual(dm, data, cdatas, q_new)
            err_new = _max_distance(r_new)
            if err_new < err or t < 1e-4 or err_new <= tol:
                break
            t *= 0.5
        q = q_new
        r, K = constraint_jacobian(dm, data, cdatas, q)
        err = _max_distance(r)
    raise ConvergenceError("Pinocchio closed-loop Newton", max_iter, err, tol)


def _max_distance(r: np.ndarray) -> float:
    return float(np.sqrt((r.reshape(-1, 3) ** 2).sum(axis=1)).max())
