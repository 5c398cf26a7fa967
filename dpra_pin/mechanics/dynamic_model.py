"""The dynamic model of the closed-loop DPRA: Pinocchio's open tree with the motors'
rotors and a payload, and the legacy constraint models of its five loops.

The open tree of :mod:`dpra_pin.model.robot` (21 one-dof joints) is copied (the kinematic
model is untouched) with the **rotor inertia** of each motor reflected to its actuated
joint as ``armature`` (``J_rotor n^2``, :mod:`dpra_pin.mechanics.drives`: about 237 kg per
leg and 1.2 kg m^2 for the roll) and an optional **payload**, a point mass at O6 (it
weighs and it has inertia; the statics count only its weight). Each closure of
``closures.yaml`` is a 3D ``RigidConstraintModel`` with Baumgarte terms, for the forward
dynamics of :mod:`dpra_pin.mechanics.integration`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..errors import InputError
from ..model.robot import DpraModel
from ..params import Params
from ..validation import (
    check_bool,
    check_instance,
    check_payload,
    check_real,
    check_type,
    real_array,
)
from .drives import reflected_inertias

__all__ = [
    "DEFAULT_BAUMGARTE",
    "ClosedLoopDynamics",
    "DynamicsWorkspace",
    "build_dynamics",
    "closed_loop_dynamics",
    "dynamics_workspace",
]

#: Baumgarte gains ``(Kp [1/s^2], Kd [1/s])`` of the closures in forward dynamics: the
#: closure error obeys ``e'' + Kd e' + Kp e = 0`` (critically damped at 10 rad/s). Stiffer
#: gains react to the O(dt^2) gaps of RK4's intermediate stages and cost accuracy
#: (1e4, 2e2: 2e-8 m of actuator error after 0.5 s at dt = 2 ms, against 6e-13 m here).
DEFAULT_BAUMGARTE = (1.0e2, 2.0e1)


@dataclass(frozen=True, eq=False)
class ClosedLoopDynamics:
    """The dynamic model: the DPRA's open tree with rotors and payload, and its loops.

    Build it with :func:`closed_loop_dynamics`.

    Attributes:
        dm: The kinematic model (its ``model`` is not modified).
        model: Copy of ``dm.model`` with ``armature`` on the actuated joints and the
            payload on the tool's joint.
        payload: Point mass at O6, kg.
        armature: (6,) reflected rotor inertias on ``a`` (zeros without rotors).
        closure_frames: ``(tip, anchor)`` frame ids, in the order of the closures.
        rigid_constraints: The legacy 3D ``RigidConstraintModel`` of each closure
            (``LOCAL``), with Baumgarte gains, for ``pin.constraintDynamics``.
        baumgarte: ``(Kp, Kd)`` of those constraints.
    """

    dm: DpraModel
    model: pin.Model
    payload: float
    armature: np.ndarray
    closure_frames: tuple[tuple[int, int], ...]
    rigid_constraints: pin.StdVec_RigidConstraintModel
    baumgarte: tuple[float, float]

    @property
    def params(self) -> Params:
        """The design parameters."""
        return self.dm.params

    def create_workspace(self) -> DynamicsWorkspace:
        """A fresh :class:`DynamicsWorkspace` (Pinocchio datas to reuse)."""
        kin_data, kin_cdatas = self.dm.create_data()
        cdatas = pin.StdVec_RigidConstraintData()
        for cm in self.rigid_constraints:
            cdatas.append(cm.createData())
        data = self.model.createData()
        pin.initConstraintDynamics(self.model, data, self.rigid_constraints, cdatas)
        return DynamicsWorkspace(data, kin_data, kin_cdatas, cdatas)


@dataclass(eq=False)
class DynamicsWorkspace:
    """Mutable Pinocchio datas for one thread of dynamics computations.

    Attributes:
        data: ``pin.Data`` of :attr:`ClosedLoopDynamics.model`.
        kin_data, kin_cdatas: Data and point-anchor datas of the kinematic model (for
            the closed-loop Newton).
        rigid_datas: Datas of the legacy constraints (forward dynamics).
        q_warm: Last closed configuration, the next Newton's warm start.
    """

    data: pin.Data
    kin_data: pin.Data
    kin_cdatas: list
    rigid_datas: pin.StdVec_RigidConstraintData
    q_warm: np.ndarray | None = field(default=None, repr=False)


def closed_loop_dynamics(
    dm: DpraModel,
    *,
    payload: float = 0.0,
    rotor_inertia: bool = True,
    baumgarte: tuple[float, float] = DEFAULT_BAUMGARTE,
) -> ClosedLoopDynamics:
    """The dynamic model of the closed-loop DPRA.

    Args:
        dm: The kinematic model from :func:`dpra_pin.load`.
        payload: Point mass at O6 (kg, >= 0).
        rotor_inertia: Add the motors' reflected rotor inertia (:func:`reflected_inertias`).
        baumgarte: ``(Kp, Kd)`` of the closures in forward dynamics (1/s^2, 1/s, >= 0).

    Raises:
        InputError: A negative or non-finite payload or gain.
    """
    check_type(dm, DpraModel, "dm")
    mp = check_payload(payload)
    rotor_inertia = check_bool(rotor_inertia, "rotor_inertia")
    gains = real_array(baumgarte, "baumgarte", "2 numbers (Kp, Kd)")
    if gains.shape != (2,):
        raise InputError("baumgarte", baumgarte, "must be 2 numbers (Kp, Kd)")
    kp, kd = (check_real(float(v), n, 0.0, 1e8) for n, v in zip(("Kp", "Kd"), gains, strict=True))
    return build_dynamics(dm, mp, rotor_inertia, (kp, kd))


def build_dynamics(
    dm: DpraModel, payload: float, rotor_inertia: bool, baumgarte: tuple[float, float]
) -> ClosedLoopDynamics:
    """:func:`closed_loop_dynamics` for checked inputs (the torques' path)."""
    model = pin.Model(dm.model)
    arm = reflected_inertias(dm.params) if rotor_inertia else np.zeros(6)
    armature = np.zeros(model.nv)
    armature[dm.actuated_idx] = arm
    model.armature = armature
    tool = model.frames[dm.tool_frame]
    if payload > 0.0:
        point = pin.Inertia(payload, tool.placement.translation, np.zeros((3, 3)))
        model.inertias[tool.parentJoint] = model.inertias[tool.parentJoint] + point
    pairs = tuple((dm.frame_id(c.frame1), dm.frame_id(c.frame2)) for c in dm.closures.closures)
    rigid = pin.StdVec_RigidConstraintModel()
    kp, kd = baumgarte
    for i1, i2 in pairs:
        f1, f2 = model.frames[i1], model.frames[i2]
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D,
            model,
            f1.parentJoint,
            f1.placement,
            f2.parentJoint,
            f2.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.setBaumgarteCorrectorParameters(pin.BaumgarteCorrectorParameters(kp, kd))
        rigid.append(cm)
    return ClosedLoopDynamics(dm, model, float(payload), arm, pairs, rigid, (kp, kd))


def dynamics_workspace(dyn: object, ws: object = None) -> DynamicsWorkspace:
    """Check the dynamic model and return the workspace ``ws`` (a new one for ``None``).

    Raises:
        InputTypeError: ``dyn`` is not a :class:`ClosedLoopDynamics` or ``ws`` not a
            :class:`DynamicsWorkspace`.
    """
    check_instance(dyn, ClosedLoopDynamics, "dyn", "a ClosedLoopDynamics (closed_loop_dynamics)")
    if ws is None:
        return dyn.create_workspace()
    check_instance(ws, DynamicsWorkspace, "ws", "a DynamicsWorkspace (create_workspace)")
    return ws
