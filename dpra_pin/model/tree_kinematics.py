"""Forward kinematics of a Pinocchio model's open tree for many configurations at once
(numpy): the joints' world rotations and translations, ``oMi = oM(parent)
jointPlacement exp(S q_i)`` as Pinocchio computes them, with the work each joint needs
planned once (identity placements, zero offsets and unit axes skipped: the same values).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

__all__ = ["TreeKinematics"]


def _unit_axis(v: np.ndarray) -> tuple[int, float] | None:
    """``(k, sign)`` when ``v`` is ``sign * e_k``, else ``None``."""
    k = int(np.argmax(np.abs(v)))
    if abs(abs(v[k]) - 1.0) < 1e-15 and np.count_nonzero(v) == 1:
        return k, float(np.sign(v[k]))
    return None


class TreeKinematics:
    """The batch forward kinematics of ``model`` (one-dof revolute and prismatic joints).

    Args:
        model: A Pinocchio model.
    """

    def __init__(self, model: pin.Model) -> None:
        self._parents = np.array(model.parents)
        self._placements = [
            (np.array(M.rotation), np.array(M.translation)) for M in model.jointPlacements
        ]
        self._axes = []
        for j in range(1, model.njoints):
            jm = model.joints[j]
            jd = jm.createData()
            jm.calc(jd, np.zeros(1))
            S = np.array(jd.S).ravel()
            self._axes.append((S[:3], S[3:], int(jm.idx_q)))
        self._plan = [self._plan_of(j) for j in range(1, model.njoints)]

    def _plan_of(self, j: int) -> tuple:
        """What :meth:`frames` does for joint ``j``: ``(parent, placement rotation or
        None for the identity, placement offset or None for zero, rotation axis,
        translation axis, q index)``; an axis is ``(k, sign)`` for ``sign * e_k``, the
        vector otherwise, the rotation axis ``None`` for a prismatic joint."""
        lin, ang, iq = self._axes[j - 1]
        Rj, pj = self._placements[j]
        rot = None if np.array_equal(Rj, np.eye(3)) else Rj
        off = None if not np.any(pj) else pj
        if np.any(ang):
            return int(self._parents[j]), rot, off, _unit_axis(ang) or ang, None, iq
        return int(self._parents[j]), rot, off, None, _unit_axis(lin) or lin, iq

    def frames(self, q: np.ndarray) -> tuple[list, list]:
        """Per joint, world rotations (N, 3, 3) and translations (N, 3), contiguous."""
        N = q.shape[0]
        Rs = [np.broadcast_to(np.eye(3), (N, 3, 3))]
        ps = [np.zeros((N, 3))]
        for parent, Rj, pj, ang, lin, iq in self._plan:
            Rp, pp = Rs[parent], ps[parent]
            if Rj is None:  # an identity rotation
                Rb = Rp
            else:
                Rb = (np.ascontiguousarray(Rp).reshape(-1, 3) @ Rj).reshape(N, 3, 3)
            # a zero offset adds nothing (the product is zero)
            pb = (
                pp
                if pj is None
                else pp + (np.ascontiguousarray(Rp).reshape(-1, 3) @ pj).reshape(N, 3)
            )
            x = q[:, iq]
            if ang is not None:
                s, c = np.sin(x), np.cos(x)
                if isinstance(ang, np.ndarray):
                    K = np.array(
                        [[0.0, -ang[2], ang[1]], [ang[2], 0.0, -ang[0]], [-ang[1], ang[0], 0.0]]
                    )
                    Rot = np.eye(3) + s[:, None, None] * K + (1.0 - c)[:, None, None] * (K @ K)
                    R = Rb @ Rot
                else:
                    k, sign = ang
                    s = s * sign
                    i, jj = (k + 1) % 3, (k + 2) % 3
                    R = np.array(Rb)
                    bi, bj = Rb[:, :, i], Rb[:, :, jj]
                    R[:, :, i] = c[:, None] * bi + s[:, None] * bj
                    R[:, :, jj] = c[:, None] * bj - s[:, None] * bi
                Rs.append(R)
                ps.append(pb)
            else:
                Rs.append(Rb)
                if isinstance(lin, np.ndarray):
                    axis = (np.ascontiguousarray(Rb).reshape(-1, 3) @ lin).reshape(N, 3)
                    ps.append(pb + axis * x[:, None])
                else:  # along a unit axis: a column of the rotation, exactly the product
                    k, sign = lin
                    ps.append(pb + Rb[:, :, k] * (sign * x)[:, None])
        return Rs, ps

    def joint_placements(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World placements of every joint for configurations ``q`` (N, nq).

        Returns:
            Rotations (N, njoints, 3, 3) and translations (N, njoints, 3); joint 0 is the
            world. ``oMi = oM(parent) jointPlacement exp(S q_i)``, as Pinocchio does.
        """
        Rs, ps = self.frames(q)
        return np.stack(Rs, axis=1), np.stack(ps, axis=1)

    def rotation_sources(self) -> list[int]:
        """Per joint, the joint whose world rotation it has (in :meth:`frames` the same
        array): itself, or for a prismatic joint with an identity placement rotation its
        parent's source."""
        source = [0]
        for j, (parent, rot, _, ang, _, _) in enumerate(self._plan, start=1):
            source.append(j if ang is not None or rot is not None else source[parent])
        return source
