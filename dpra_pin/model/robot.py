"""The Pinocchio model of the DPRA: open tree, geometry and loop-closure constraints.

:func:`load` builds everything from the generated URDF, the closures sidecar and the
SRDF: the kinematic :class:`pinocchio.Model` (21 one-dof joints, ``nq = nv = 21``), the
visual and collision :class:`pinocchio.GeometryModel` (the collision model holds every
pair of geometries on different links except the allowed contacts of the SRDF), and one
3D :class:`pinocchio.PointAnchorConstraintModel` per cut spherical joint.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..errors import InputError, InputTypeError
from ..kinematics.joints import CENTRAL_JOINTS, LEG_JOINTS
from ..params import Params, load_params
from ..validation import MAX_ANGLE, as_vector, check_params, real_array
from .description import ClosureSpec, load_closures, render_urdf, srdf_string

__all__ = ["DpraModel", "check_model", "load"]


@dataclass(frozen=True, eq=False)
class DpraModel:
    """Everything Pinocchio needs for the closed-loop DPRA.

    Attributes:
        params: The design parameters the model was built from.
        urdf: The generated open-tree URDF.
        model: The kinematic tree (21 one-dof joints rooted at ``base_1``).
        visual_model: Visual geometry (for meshcat).
        collision_model: Collision geometry, with its collision pairs: every pair of
            geometries on two different links, less the allowed contacts of
            ``description/srdf/dpra.srdf``.
        constraint_models: One 3D point-anchor constraint per closure, in the order of
            ``closures.closures``: the point ``leg{i}_tip`` (joint 1) and its anchor
            (joint 2) must coincide.
        closures: The closures sidecar.
        actuated_idx: Indices in ``q`` (= in ``v``) of ``a = (L1, .., L5, theta6)``.
        passive_idx: Indices of the other 15 coordinates, in increasing order.
        central_idx: Indices of ``theta1..theta6``.
        leg_idx: Indices of ``(u1, u2, prismatic)`` of each leg, shape (5, 3).
        tool_frame: Frame id of ``tool`` (frame {6}).
    """

    params: Params
    urdf: str
    model: pin.Model
    visual_model: pin.GeometryModel
    collision_model: pin.GeometryModel
    constraint_models: tuple[pin.PointAnchorConstraintModel, ...]
    closures: ClosureSpec
    actuated_idx: np.ndarray
    passive_idx: np.ndarray
    central_idx: np.ndarray
    leg_idx: np.ndarray
    tool_frame: int
    _frame_ids: dict[str, int] = field(repr=False)

    def frame_id(self, name: str) -> int:
        """Frame id of a named frame (raises :class:`InputError` if unknown)."""
        try:
            return self._frame_ids[name]
        except KeyError:
            raise InputError("frame", name, "no such frame in the DPRA model") from None

    def create_data(self) -> tuple[pin.Data, list]:
        """A fresh ``pin.Data`` and the constraint datas, one per closure."""
        return self.model.createData(), [cm.createData() for cm in self.constraint_models]

    def configuration(self, central: np.ndarray, legs: np.ndarray) -> np.ndarray:
        """Assemble ``q`` from the central joints and the leg joints.

        Args:
            central: ``theta1..theta6`` (rad, m for theta3), shape (6,) or (N, 6).
            legs: ``(u1, u2, L)`` per leg (rad, rad, m), shape (5, 3) or (N, 5, 3).

        Returns:
            The configuration, shape (21,), or (N, 21) for batches.
        """
        central = real_array(central, "central", "central joints (..., 6)")
        legs = real_array(legs, "legs", "leg joints (..., 5, 3)")
        if central.shape[-1:] != (6,) or legs.shape != (*central.shape[:-1], 5, 3):
            raise InputError(
                "configuration",
                (central.shape, legs.shape),
                f"expected central (..., 6) and legs (..., 5, 3), got {central.shape} and "
                f"{legs.shape}",
            )
        return self.assemble(central, legs)

    def assemble(self, central: np.ndarray, legs: np.ndarray) -> np.ndarray:
        """:meth:`configuration` of checked float arrays (..., 6) and (..., 5, 3)."""
        q = np.empty((*central.shape[:-1], self.model.nq))
        q[..., self.central_idx] = central
        q[..., self.leg_idx.ravel()] = legs.reshape(*legs.shape[:-2], 15)
        return q

    def actuators(self, q: np.ndarray) -> np.ndarray:
        """The actuated coordinates ``a`` read from ``q`` (21,).

        Raises:
            InputError: ``q`` is not 21 finite numbers.
        """
        return as_vector(q, self.model.nq, "q")[self.actuated_idx].copy()

    def as_configuration(self, q: object, what: str = "q") -> np.ndarray:
        """``q`` validated: a float array of the model's ``nq`` (21) finite numbers, each
        within +-MAX_ANGLE (1000 rad or m).

        Raises:
            InputError: Anything else (an :class:`InputTypeError` for non-numbers).
        """
        qv = as_vector(q, self.model.nq, what)
        if not np.all(np.abs(qv) <= MAX_ANGLE):
            raise InputError(what, q, f"each joint must be within +-{MAX_ANGLE:g} (rad, m)")
        return qv

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The 21 joint names in the order of ``q`` (the URDF's names)."""
        order = sorted(range(1, self.model.njoints), key=lambda j: self.model.idx_qs[j])
        return tuple(self.model.names[j] for j in order)

    def joint_values(self, q: object) -> dict[str, float]:
        """``q`` as ``{joint name: value}`` (rad, or m for the prismatic joints), in the
        order of ``q``: what a URDF tool (yourdfpy, RViz, MuJoCo) needs to pose the
        open tree.

        Raises:
            InputError: ``q`` is not 21 finite numbers.
        """
        qv = as_vector(q, self.model.nq, "q")
        return {name: float(qv[k]) for k, name in enumerate(self.joint_names)}

    def q_from_joint_values(self, values: Mapping[str, object]) -> np.ndarray:
        """The inverse of :meth:`joint_values`: ``q`` (21,) from a name -> value mapping.

        Raises:
            InputError: A joint missing, an unknown name, or a value that is not a
                finite number.
        """
        if not isinstance(values, Mapping):
            raise InputError("joint values", values, "must be a mapping of joint name: value")
        names = self.joint_names
        unknown = sorted(set(map(str, values)) - set(names))
        if unknown:
            raise InputError("joint values", unknown, "unknown joints; known: " + ", ".join(names))
        missing = [n for n in names if n not in values]
        if missing:
            raise InputError("joint values", missing, "missing joints: " + ", ".join(missing))
        return as_vector([values[n] for n in names], self.model.nq, "joint values")


def check_model(dm: object, what: str = "dm") -> DpraModel:
    """``dm`` if it is a :class:`DpraModel`.

    Raises:
        InputTypeError: Anything else (build one with :func:`load`).
    """
    if not isinstance(dm, DpraModel):
        raise InputTypeError(
            what, dm, f"must be a DpraModel (from dpra_pin.load()), got {type(dm).__name__}"
        )
    return dm


def _q_index(model: pin.Model, joint: str) -> int:
    jid = model.getJointId(joint)
    if jid >= model.njoints:
        raise InputError("joint", joint, "missing from the generated URDF")
    if model.nqs[jid] != 1 or model.nvs[jid] != 1:
        raise InputError("joint", joint, "expected a one-dof joint")
    return int(model.idx_qs[jid])


def load(params: Params | None = None) -> DpraModel:
    """Build the closed-loop Pinocchio model of the DPRA.

    Args:
        params: Design parameters; ``None`` uses the packaged defaults.

    Returns:
        A :class:`DpraModel`.
    """
    params = check_params(params if params is not None else load_params())
    urdf = render_urdf(params)
    model = pin.buildModelFromXML(urdf)
    visual = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.VISUAL)
    collision = pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.COLLISION)
    collision.addAllCollisionPairs()
    pin.removeCollisionPairsFromXML(model, collision, srdf_string(), False)
    spec = load_closures()
    frame_ids = {f.name: i for i, f in enumerate(model.frames)}

    constraints = []
    for closure in spec.closures:
        f1 = model.frames[frame_ids[closure.frame1]]
        f2 = model.frames[frame_ids[closure.frame2]]
        cm = pin.PointAnchorConstraintModel(
            model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement
        )
        cm.name = closure.name
        constraints.append(cm)

    actuated = np.array([_q_index(model, j) for j in spec.actuated_joints])
    passive = np.array(sorted(set(range(model.nq)) - set(actuated.tolist())))
    central = np.array([_q_index(model, j) for j in CENTRAL_JOINTS])
    legs = np.array([[_q_index(model, j) for j in leg] for leg in LEG_JOINTS])
    return DpraModel(
        params=params,
        urdf=urdf,
        model=model,
        visual_model=visual,
        collision_model=collision,
        constraint_models=tuple(constraints),
        closures=spec,
        actuated_idx=actuated,
        passive_idx=passive,
        central_idx=central,
        leg_idx=legs,
        tool_frame=frame_ids["tool"],
        _frame_ids=frame_ids,
    )
