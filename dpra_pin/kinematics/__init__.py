"""The paper's own kinematics of the DPRA (Lee and Park 1998, section 3), independent of
Pinocchio's loop closures.

* :mod:`.geometry`: the central chain (``Kin_center``, Eq. 1-3, 7, 14) and the legs
  (vectors, lengths and passive joints, Eq. 8, 12, 15-16);
* :mod:`.constraints`: the GC equations of the two mechanisms with their Jacobians
  (Eq. 9-13, 14-17) and the simplified-DPRA initial values (Eq. 13', 17');
* :mod:`.newton`: the paper's constant-Jacobian Newton (Eq. 18) and full Newton, for
  one configuration or N at once;
* :mod:`.direct`, :mod:`.inverse`: the direct and inverse kinematics, scalar and batch.

Every formula is written once over a function namespace (:mod:`.xp`) and serves floats
and numpy arrays alike.
"""

from __future__ import annotations

from .constraints import gc_first, gc_second, initial_first, initial_second
from .direct import (
    BatchDirectKinematics,
    DirectKinematicsResult,
    direct_kinematics,
    direct_kinematics_batch,
)
from .geometry import (
    CentralFrames,
    actuators_from_central,
    central_frames_batch,
    kin_center,
    leg_joints,
    leg_joints_batch,
    leg_lengths,
    leg_lengths_batch,
    leg_vectors_batch,
)
from .inverse import (
    BatchInverseKinematics,
    InverseKinematicsResult,
    inverse_kinematics,
    inverse_kinematics_batch,
    pose_from_xyzrpy,
)
from .joints import CENTRAL_JOINTS, JOINT_NAMES, LEG_JOINTS, joint_values
from .newton import DEFAULT_FTOL, DEFAULT_MAX_ITER, DEFAULT_TOL

__all__ = [
    "CENTRAL_JOINTS",
    "DEFAULT_FTOL",
    "DEFAULT_MAX_ITER",
    "DEFAULT_TOL",
    "JOINT_NAMES",
    "LEG_JOINTS",
    "BatchDirectKinematics",
    "BatchInverseKinematics",
    "CentralFrames",
    "DirectKinematicsResult",
    "InverseKinematicsResult",
    "actuators_from_central",
    "central_frames_batch",
    "direct_kinematics",
    "direct_kinematics_batch",
    "gc_first",
    "gc_second",
    "initial_first",
    "initial_second",
    "inverse_kinematics",
    "inverse_kinematics_batch",
    "joint_values",
    "kin_center",
    "leg_joints",
    "leg_joints_batch",
    "leg_lengths",
    "leg_lengths_batch",
    "leg_vectors_batch",
    "pose_from_xyzrpy",
]
