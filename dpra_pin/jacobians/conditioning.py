"""Singularity measures: the 2-norm condition numbers of the paper's Jacobians and of
Pinocchio's passive constraint block at one configuration."""

from __future__ import annotations

from dataclasses import dataclass

import pinocchio as pin

from ..model.closed_loop import constraint_jacobian
from ..model.robot import DpraModel
from ..validation import DEFAULT_THRESHOLD, as_legs, as_theta, require_conditioned
from .common import condition_2
from .paper import paper_jacobian

__all__ = ["ConditionNumbers", "condition_numbers"]


@dataclass(frozen=True)
class ConditionNumbers:
    """2-norm condition numbers at one configuration (``inf`` = singular).

    Attributes:
        J: The paper's full Jacobian (twist -> da/dt; mixed units m, rad).
        J_c: The central-axis Jacobian.
        mechanism_1: The 3x3 map theta1..3 rates -> L1..3 rates (first mechanism).
        mechanism_2: The 2x2 map theta4, theta5 rates -> L4, L5 rates (second mechanism).
        K_p: The passive block (15x15) of Pinocchio's constraint Jacobian.
    """

    J: float
    J_c: float
    mechanism_1: float
    mechanism_2: float
    K_p: float

    def as_dict(self) -> dict[str, float]:
        return {
            "J": self.J,
            "J_c": self.J_c,
            "mechanism_1": self.mechanism_1,
            "mechanism_2": self.mechanism_2,
            "K_p": self.K_p,
        }


def condition_numbers(
    dm: DpraModel,
    theta: object,
    legs: object,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    data: pin.Data | None = None,
    cdatas: list | None = None,
) -> ConditionNumbers:
    """Condition numbers of ``J``, ``J_c``, the two mechanisms' maps and ``K_p``.

    Raises:
        InputError: Wrong shapes or non-finite values.
        SingularityError: Any of these matrices is singular or its condition number
            exceeds ``threshold`` (the first one found is named).
    """
    th = as_theta(theta)
    lg = as_legs(legs)
    pj = paper_jacobian(dm.params, th, lg, threshold=threshold)
    if data is None or cdatas is None:
        data, cdatas = dm.create_data()
    _, K = constraint_jacobian(dm, data, cdatas, dm.configuration(th, lg))
    values = {
        "mechanism_1": condition_2(pj.mechanism_1),
        "mechanism_2": condition_2(pj.mechanism_2),
        "J": condition_2(pj.J),
        "J_c": condition_2(pj.J_c),
        "K_p": condition_2(K[:, dm.passive_idx]),
    }
    for name, c in values.items():
        require_conditioned(name, c, threshold)
    return ConditionNumbers(**values)
