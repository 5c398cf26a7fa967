"""The legs of the comparison Stewart platform: its layout, anchors, orientation
parametrisation, the legs' joint terms and lengths, and whether two legs touch."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..errors import InputError
from ..kinematics.geometry import leg_length, leg_terms
from ..kinematics.xp import ARRAY
from ..model.collision import segment_distance
from ..params import Params
from ..validation import as_matrix, check_params, check_real

#: The capsule pairs of two legs (0 the cylinder, 1 the rod of each).
_CAPSULE_PAIRS = ((0, 0), (0, 1), (1, 0), (1, 1))

__all__ = [
    "StewartLayout",
    "StewartLegs",
    "stewart_anchors",
    "stewart_leg_lengths",
    "stewart_legs",
    "yaw_pitch",
]


@dataclass(frozen=True)
class StewartLayout:
    """Where the six legs of the comparison Stewart platform attach (assumed).

    The paper says only that the SP's legs are "installed between Base-1 and Platform-1
    without a central axis" with the DPRA's leg parameters. This is the usual
    semi-regular hexagon layout: with ``phi_k = phi0 + k 120 deg`` (k = 0, 1, 2), base
    anchors on the circle of radius ``rB1`` at ``phi_k -+ beta_B`` and platform anchors on
    the circle of radius ``rP1`` at ``phi_k +- 60 deg -+ beta_P``; leg ``2k + 1`` joins
    ``phi_k + beta_B`` to ``phi_k + 60 deg - beta_P``, leg ``2k + 2`` joins
    ``phi_k - beta_B`` to ``phi_k - 60 deg + beta_P``. ``beta_B = beta_P = 0`` is the 3-3
    octahedral platform (anchors merged in pairs, platform rotated 60 deg); ``beta_B = 0``,
    ``beta_P = 60 deg`` doubles each of the DPRA's legs 1-3.

    Attributes:
        beta_B: Half angle between the two base anchors of a pair (rad), 15 deg.
        beta_P: Half angle between the two platform anchors of a pair (rad), 15 deg.
        phi0: Azimuth of the first base pair (rad), 0 (so the pairs sit at the DPRA's
            leg azimuths 0, 120, 240 deg).
    """

    beta_B: float = math.radians(15.0)
    beta_P: float = math.radians(15.0)
    phi0: float = 0.0

    def __post_init__(self) -> None:
        for name in ("beta_B", "beta_P", "phi0"):
            v = check_real(getattr(self, name), name)
            object.__setattr__(self, name, v)
        for name in ("beta_B", "beta_P"):
            if not 0.0 <= getattr(self, name) <= math.radians(60.0) + 1e-12:
                raise InputError(name, getattr(self, name), "must be in [0, 60] deg")

    def as_dict(self) -> dict[str, float]:
        return {
            "beta_B_rad": self.beta_B,
            "beta_P_rad": self.beta_P,
            "phi0_rad": self.phi0,
            "beta_B_deg": math.degrees(self.beta_B),
            "beta_P_deg": math.degrees(self.beta_P),
            "phi0_deg": math.degrees(self.phi0),
        }


def stewart_anchors(params: Params, layout: StewartLayout) -> tuple[np.ndarray, np.ndarray]:
    """Base anchors in {0} and platform anchors in the platform frame, each (6, 3)."""
    check_params(params)
    base, plat = [], []
    sixty = math.radians(60.0)
    for k in range(3):
        phi = layout.phi0 + k * 2.0 * math.pi / 3.0
        for sign in (1.0, -1.0):
            a = phi + sign * layout.beta_B
            b = phi + sign * (sixty - layout.beta_P)
            base.append((params.rB1 * math.cos(a), params.rB1 * math.sin(a), 0.0))
            plat.append((params.rP1 * math.cos(b), params.rP1 * math.sin(b), 0.0))
    return np.array(base), np.array(plat)


def yaw_pitch(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """``R = Rz(alpha) Ry(beta)`` (yaw about z, then pitch about the moving y), (N, 3, 3)."""
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    R = np.zeros((np.size(alpha), 3, 3))
    R[:, 0, 0] = ca * cb
    R[:, 0, 1] = -sa
    R[:, 0, 2] = ca * sb
    R[:, 1, 0] = sa * cb
    R[:, 1, 1] = ca
    R[:, 1, 2] = sa * sb
    R[:, 2, 0] = -sb
    R[:, 2, 2] = cb
    return R


@dataclass(frozen=True, eq=False)
class StewartLegs:
    """The six legs of the SP at N platform poses (see :func:`stewart_legs`).

    Attributes:
        lengths: ``L`` (N, 6), m.
        valid: The positive root holds, ``sqrt(d_y^2 + d_z^2) > cp`` (N, 6).
        u1, u2: Universal-joint angles (N, 6), rad.
        cone: Angle between each leg's axis and the platform normal ``R ez`` at its
            spherical joint (N, 6), rad.
        cross: The u2 axis point of each leg ``B + Rx(u1) cp ez`` (N, 6, 3), m.
        axis: Each leg's unit axis ``Rx(u1) Ry(u2) ez`` (N, 6, 3).
    """

    lengths: np.ndarray
    valid: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    cone: np.ndarray
    cross: np.ndarray
    axis: np.ndarray

    def within_limits(self, params: Params) -> np.ndarray:
        """Every leg with its universal joint within ``leg_u_limit`` and its spherical
        joint within ``sph13_cone_limit`` (the DPRA's legs 1-3 limits), (N,)."""
        ok = (np.abs(self.u1) <= params.leg_u_limit) & (np.abs(self.u2) <= params.leg_u_limit)
        ok &= self.cone <= params.sph13_cone_limit
        return np.all(ok & self.valid, axis=1)

    def clearance(self, params: Params) -> np.ndarray:
        """Smallest distance between two legs (N,), m: each leg is the DPRA's leg
        geometry, a cylinder capsule from its u2 axis point (radius
        ``visual_leg_radius``, length ``visual_cylinder_length``) and a rod capsule from
        the tip back by ``L13_min - visual_leg_radius - visual_rod_radius`` (radius
        ``visual_rod_radius``)."""
        rl, rr = params.visual_leg_radius, params.visual_rod_radius
        tip = self.cross + self.axis * self.lengths[..., None]
        segs = (
            (self.cross, self.cross + self.axis * params.visual_cylinder_length, rl),
            (tip - self.axis * (params.L13_min - rl - rr), tip, rr),
        )
        best = np.full(self.lengths.shape[0], np.inf)
        k, m = np.triu_indices(6, 1)
        for a0, a1, ra in segs:
            for b0, b1, rb in segs:
                d = segment_distance(a0[:, k], a1[:, k], b0[:, m], b1[:, m]) - ra - rb
                best = np.minimum(best, d.min(axis=1))
        return best

    def subset(self, sel) -> StewartLegs:
        """The legs at the poses ``sel`` (an index or a mask of the first axis)."""
        return StewartLegs(*(getattr(self, f.name)[sel] for f in fields(self)))

    def _capsules(self, params: Params):
        """Each leg's two capsules: end points (N, 6, 3) and radius."""
        rl, rr = params.visual_leg_radius, params.visual_rod_radius
        tip = self.cross + self.axis * self.lengths[..., None]
        return (
            (self.cross, self.cross + self.axis * params.visual_cylinder_length, rl),
            (tip - self.axis * (params.L13_min - rl - rr), tip, rr),
        )

    @staticmethod
    def _capsule_clearance(segs, ca: int, cb: int, n, ka, kb) -> np.ndarray:
        """Clearance of capsule ``ca`` of the legs ``ka`` and capsule ``cb`` of the legs
        ``kb`` at the poses ``n`` (index arrays), from the capsules ``segs`` of
        :meth:`_capsules` (0 the cylinder, 1 the rod)."""
        (a0, a1, ra), (b0, b1, rb) = segs[ca], segs[cb]
        return segment_distance(a0[n, ka], a1[n, ka], b0[n, kb], b1[n, kb]) - ra - rb

    @classmethod
    def _pair_clearance(cls, segs, n, ka, kb) -> np.ndarray:
        """Clearance of the legs ``ka``, ``kb`` at the poses ``n``: the smallest of their
        four capsule pairs' (:data:`_CAPSULE_PAIRS`)."""
        return np.min(cls._capsule_clearances(segs, n, ka, kb), axis=0)

    @classmethod
    def _capsule_clearances(cls, segs, n, ka, kb) -> np.ndarray:
        """The four capsule pairs' clearances (4, len(n)), in :data:`_CAPSULE_PAIRS`' order."""
        return np.stack([cls._capsule_clearance(segs, a, b, n, ka, kb) for a, b in _CAPSULE_PAIRS])

    def clear(self, params: Params, margin: float = 0.0, groups=None) -> np.ndarray:
        """``clearance(params) > margin`` (N,), with less work.

        The two capsules of a leg lie on its axis, within the segment from
        ``cross + s_lo axis`` to ``cross + s_hi axis`` that spans both, so the distance
        between two legs' spans, less the larger radius twice, bounds all four capsule
        distances from below. With ``groups`` (integer labels (N,) of nearby poses), each
        capsule pair's clearance at the group's representative less how far each
        capsule's end points moved from there (a segment's points move no farther than
        its ends; a leg's cylinder, near its base joint, moves far less than its rod)
        bounds that pair instead. Only what a bound does not prove apart gets the exact
        capsule distances."""
        N = self.lengths.shape[0]
        k, m = np.triu_indices(6, 1)
        free = np.ones(N, dtype=bool)
        if not N:
            return free
        segs = self._capsules(params)
        if groups is None:
            rl, rr = params.visual_leg_radius, params.visual_rod_radius
            L = self.lengths[..., None]
            rod = params.L13_min - rl - rr
            lo = self.cross + self.axis * np.minimum(0.0, L - rod)
            hi = self.cross + self.axis * np.maximum(params.visual_cylinder_length, L)
            bound = segment_distance(lo[:, k], hi[:, k], lo[:, m], hi[:, m]) - 2.0 * max(rl, rr)
        else:
            _, first, inverse = np.unique(groups, return_index=True, return_inverse=True)
            inverse = inverse.ravel()
            reps = np.repeat(first, 15)
            pairs = np.tile(np.arange(15), first.size)
            D0 = self._capsule_clearances(segs, reps, k[pairs], m[pairs]).reshape(4, -1, 15)
            free[first] = D0.min(axis=(0, 2)) > margin
            move = []  # per capsule (N, 6): the farther of its two ends' moves
            for a0, a1, _ in segs:
                mv = np.zeros((N, 6))
                for e in (a0, a1):
                    dv = e - e[first][inverse]
                    mv = np.maximum(mv, np.sqrt(np.einsum("nki,nki->nk", dv, dv)))
                move.append(mv)
            # capsule pair by capsule pair: only the ones a bound does not prove apart
            for c, (ca, cb) in enumerate(_CAPSULE_PAIRS):
                bound = D0[c][inverse] - move[ca][:, k] - move[cb][:, m]
                bound[first] = np.inf  # decided above
                n, p = np.nonzero(bound <= margin + 1e-9)
                if n.size:
                    d = self._capsule_clearance(segs, ca, cb, n, k[p], m[p])
                    free[n[d <= margin]] = False
            return free
        n, p = np.nonzero(bound <= margin + 1e-9)
        if n.size:
            best = self._pair_clearance(segs, n, k[p], m[p])
            free[n[best <= margin]] = False
        return free


def stewart_legs(
    params: Params,
    layout: StewartLayout,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
) -> StewartLegs:
    """The SP's legs: ``d_k = O3 + R p_k - B_k`` in {0} and the DPRA's offset
    universal-joint model of legs 1-3, ``d = Rx(u1) (cp ez + Ry(u2) L ez)``
    (:func:`~dpra_pin.kinematics.geometry.leg_terms`; the positive root, valid while
    ``sqrt(d_y^2 + d_z^2) > cp``).

    Args:
        params: Design parameters (rB1, rP1, cp, the leg geometry).
        layout: Anchor layout.
        positions: Platform centres O3, (N, 3) (m).
        rotations: Platform orientations (N, 3, 3); ``None`` is the identity.
    """
    check_params(params)
    P = as_matrix(positions, 3, "points")
    base, d = _leg_vectors(params, layout, P, rotations)
    if rotations is None:
        normal = np.broadcast_to([0.0, 0.0, 1.0], (P.shape[0], 3))
    else:
        normal = rotations[:, :, 2]
    u1, u2, L, e = leg_terms(ARRAY, params.cp, d, True)
    s1, c1, s2, c2 = np.sin(u1), np.cos(u1), np.sin(u2), np.cos(u2)
    axis = np.stack([s2, -s1 * c2, c1 * c2], axis=-1)
    cross = base[None, :, :] + params.cp * np.stack([0.0 * s1, -s1, c1], axis=-1)
    cone = np.arccos(np.clip(np.einsum("nki,ni->nk", axis, normal), -1.0, 1.0))
    return StewartLegs(L, e > 0.0, u1, u2, cone, cross, axis)


def _leg_vectors(params: Params, layout: StewartLayout, P: np.ndarray, rotations):
    """The base anchors (6, 3) and the leg vectors ``d_k = (O3 + R p_k) - B_k`` of
    :func:`stewart_legs`, one (N, 6) array per coordinate; ``R p_k`` summed in the order
    of its coordinates."""
    base, plat = stewart_anchors(params, layout)
    d = []
    for i in range(3):
        if rotations is None:
            tip = P[:, i, None] + plat[None, :, i]
        else:
            Ri = rotations[:, i, :]
            rp = Ri[:, 0, None] * plat[None, :, 0] + Ri[:, 1, None] * plat[None, :, 1]
            rp += Ri[:, 2, None] * plat[None, :, 2]
            tip = P[:, i, None] + rp
        tip -= base[None, :, i]
        d.append(tip)
    return base, tuple(d)


def stewart_leg_lengths(
    params: Params,
    layout: StewartLayout,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
    *,
    u_limit: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Leg lengths of the SP and the mask of valid legs (see :func:`stewart_legs`).

    Args:
        params: Design parameters (rB1, rP1, cp).
        layout: Anchor layout.
        positions: Platform centres O3, (N, 3) (m).
        rotations: Platform orientations (N, 3, 3); ``None`` is the identity.
        u_limit: If given, a leg is valid only with ``|u1|, |u2| <= u_limit`` (rad).

    Returns:
        ``(L (N, 6), valid (N, 6))``.
    """
    check_params(params)
    if u_limit is None:  # the lengths alone, as stewart_legs has them
        _, d = _leg_vectors(params, layout, as_matrix(positions, 3, "points"), rotations)
        L, e = leg_length(np, params.cp, d)
        return L, e > 0.0
    legs = stewart_legs(params, layout, positions, rotations)
    valid = legs.valid.copy()
    if u_limit is not None:
        valid &= (np.abs(legs.u1) <= u_limit) & (np.abs(legs.u2) <= u_limit)
    return legs.lengths, valid
