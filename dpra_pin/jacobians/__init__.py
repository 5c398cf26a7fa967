"""Jacobians of the DPRA: the paper's motor-vector Jacobian, its simplified form, and
Pinocchio's closed-loop Jacobian, with singularity measures.

Conventions (docs/geometry.md, "Velocities"):

* A **twist** is ``(v, w)``, linear first: ``v`` the velocity of a named point, ``w``
  the angular velocity, both in **world axes** ({0}). For the tool this is Pinocchio's
  ``LOCAL_WORLD_ALIGNED`` Jacobian of the ``tool`` frame (point O6).
* The paper writes motor vectors angular first, ``M = [Omega; V]`` (Eq. 19). Every
  matrix here is linear first; :func:`to_motor_order` converts a twist or a matrix
  with twist rows to the paper's order. Apart from that ordering, ``J_c``, ``iJ_c`` and
  ``iJ_i`` are exactly the paper's motor-vector matrices.
* ``J`` (the paper's Jacobian, Eq. 27-28) maps the tool twist to ``da/dt`` with
  ``a = (L1, L2, L3, L4, L5, theta6)``; Pinocchio's ``J_closed`` maps ``da/dt`` to the
  tool twist, so ``J = J_closed^-1``.

The modules:

* :mod:`.central`: ``J_c`` (6x6), the tool twist for unit rates of the central joints
  theta1..theta6 (Eq. 21), and its inverse in closed form;
* :mod:`.paper`: the paper's construction (section 4), piece by piece in
  :func:`paper_jacobian`;
* :mod:`.simplified`: the simplified Jacobian (Eq. 29-30);
* :mod:`.velocity`: the same ``J`` (or ``J_s``) for the control loop,
  :func:`velocity_jacobian`;
* :mod:`.closed_chain`: Pinocchio's Jacobians of the closed chain;
* :mod:`.conditioning`: condition numbers (singularity measures); :mod:`.common`: the
  twist order and the condition-number helpers; :mod:`.geometry`: points and axes.

The paper's construction (section 4) is described in :mod:`.paper`: ``J_c`` (6x6, Eq.
21), the ``iJ_c`` blocks of ``B`` (Eq. 24), the leg Jacobians ``iJ_i`` (Eq. 23), their
prismatic rows ``iS_3`` (Eq. 26), ``A`` and ``B`` (Eq. 27) and ``J = A B J_c^-1`` (Eq.
28).

The verification of these Jacobians against Pinocchio and finite differences is in
:mod:`dpra_pin.checks`.
"""

from __future__ import annotations

from ..validation import DEFAULT_THRESHOLD
from .central import central_jacobian, central_jacobian_inverse
from .closed_chain import ClosedLoopJacobians, closed_loop_jacobians, configuration_from_actuators
from .common import to_motor_order
from .conditioning import ConditionNumbers, condition_numbers
from .paper import PaperJacobian, matrix_A, matrix_B, paper_jacobian
from .simplified import SimplifiedJacobian, matrix_A_s, matrix_B_s, simplified_jacobian
from .velocity import JACOBIAN_KINDS, velocity_jacobian

__all__ = [
    "DEFAULT_THRESHOLD",
    "JACOBIAN_KINDS",
    "ClosedLoopJacobians",
    "ConditionNumbers",
    "PaperJacobian",
    "SimplifiedJacobian",
    "central_jacobian",
    "central_jacobian_inverse",
    "closed_loop_jacobians",
    "condition_numbers",
    "configuration_from_actuators",
    "matrix_A",
    "matrix_A_s",
    "matrix_B",
    "matrix_B_s",
    "paper_jacobian",
    "simplified_jacobian",
    "to_motor_order",
    "velocity_jacobian",
]
