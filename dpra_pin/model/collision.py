"""Collisions between the links of the DPRA: Pinocchio/coal queries and a batch version.

The collision geometry is the URDF's (``<collision>`` elements, sized by the parameters
of ``dpra.yaml``): plates and discs are solid cylinders, the leg cylinders and rods, the
central guide, Platform-1's sliding rod, the central post and the universal-joint
housings (each cross, from its first axis to its second) are capsules (a cylinder with a
sphere at each end), the spherical-joint housings are spheres. The allowed contacts
(pairs that do touch within the limits: jointed neighbours, U3's housing with the roll
drive, the two sides of each cut spherical joint; docs/geometry.md, section 8) are the
SRDF's ``disable_collisions``; :func:`dpra_pin.model.robot.load` removes them from the
collision pairs. Every other pair of links, the bodies behind the universal joints
against the plates included, must keep a positive distance.

* :func:`clearance` asks Pinocchio and coal (``pin.computeDistances``) for the distance
  of every enabled pair at one configuration: the reference.
* :class:`BatchCollision` computes the same distances for many configurations at once
  with numpy: a batch forward kinematics of the open tree, closed-form segment-segment
  distances for capsules and spheres, and a golden-section search (the distance to a
  convex solid is convex along a segment) for a capsule against a plate. The distance
  between two plates is bounded from below by their bounding spheres. It agrees with
  coal to its tolerance where the links are apart and in the sign where they touch.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..errors import InputError
from ..validation import MAX_ANGLE, real_array
from .robot import DpraModel, check_model

__all__ = [
    "GJK_TOLERANCE",
    "TIE_TOLERANCE",
    "BatchCollision",
    "Clearance",
    "clearance",
    "link_pairs",
    "make_geometry_data",
    "segment_distance",
]

#: coal's GJK tolerance in :func:`make_geometry_data` (m): its default, 1e-6, leaves distance
#: errors of that order; 1e-10 gives them to ~1e-10 m.
GJK_TOLERANCE = 1e-10
#: Pairs within this distance of the smallest one tie with it (m): coal's distances are good
#: to ~1e-10 m with :data:`GJK_TOLERANCE`; symmetric pairs (legs 4 and 5) agree to ~1e-12 m.
TIE_TOLERANCE = 1e-9
_GOLDEN_ITERATIONS = 60  # 0.618^60 ~ 3e-13 of a segment's length
_CHUNK = 2048  # configurations at a time: the temporaries stay in cache


@functools.lru_cache(maxsize=512)  # a few models' geometries (56 each): clearance asks per pair
def _link_of(dm: DpraModel, gid: int) -> str:
    return dm.model.frames[dm.collision_model.geometryObjects[gid].parentFrame].name


def link_pairs(dm: DpraModel) -> tuple[tuple[str, str], ...]:
    """The pairs of links that may not touch (the enabled collision pairs), sorted."""
    pairs = set()
    for cp in dm.collision_model.collisionPairs:
        a, b = _link_of(dm, cp.first), _link_of(dm, cp.second)
        pairs.add((a, b) if a < b else (b, a))
    return tuple(sorted(pairs))


def make_geometry_data(dm: DpraModel, tolerance: float = GJK_TOLERANCE) -> pin.GeometryData:
    """A ``pin.GeometryData`` of the collision model with coal's GJK tolerance set."""
    gd = pin.GeometryData(dm.collision_model)
    for request in gd.distanceRequests:
        request.gjk_tolerance = tolerance
    return gd


@dataclass(frozen=True)
class Clearance:
    """Distances between the links that may not touch, at one configuration.

    Attributes:
        distances: ``(link1, link2)`` -> the smallest distance between their geometries
            (m; negative: penetration depth as coal reports it).
        min_distance: The smallest of them (m).
        closest_pair: The first of :attr:`closest_pairs`.
        colliding_pairs: Pairs at a distance <= 0, closest first.
        closest_pairs: Every pair within :data:`TIE_TOLERANCE` of ``min_distance``,
            sorted by name (symmetric pairs tie exactly).
    """

    distances: dict[tuple[str, str], float]
    min_distance: float
    closest_pair: tuple[str, str]
    colliding_pairs: tuple[tuple[str, str], ...]
    closest_pairs: tuple[tuple[str, str], ...] = ()

    @property
    def colliding_links(self) -> frozenset[str]:
        """Every link that takes part in a collision."""
        return frozenset(name for pair in self.colliding_pairs for name in pair)


def clearance(
    dm: DpraModel,
    q: object,
    *,
    data: pin.Data | None = None,
    geometry_data: pin.GeometryData | None = None,
) -> Clearance:
    """Distances of every enabled link pair by Pinocchio and coal (``computeDistances``).

    Args:
        dm: The model.
        q: A configuration (21,), usually closed (e.g. ``solve_closed_loop(...).q``).
        data, geometry_data: Workspaces to reuse (default: :func:`make_geometry_data`).

    Raises:
        InputError: ``q`` is not 21 finite numbers.
    """
    check_model(dm)
    qv = dm.as_configuration(q)
    data = data if data is not None else dm.model.createData()
    gd = geometry_data if geometry_data is not None else make_geometry_data(dm)
    pin.computeDistances(dm.model, data, dm.collision_model, gd, qv)
    dist: dict[tuple[str, str], float] = {}
    for k, cp in enumerate(dm.collision_model.collisionPairs):
        a, b = _link_of(dm, cp.first), _link_of(dm, cp.second)
        key = (a, b) if a < b else (b, a)
        d = float(gd.distanceResults[k].min_distance)
        if d < dist.get(key, math.inf):
            dist[key] = d
    smallest = min(dist.values())
    tied = tuple(sorted(k for k, v in dist.items() if v <= smallest + TIE_TOLERANCE))
    colliding = tuple(sorted((k for k, v in dist.items() if v <= 0.0), key=dist.__getitem__))
    return Clearance(dist, smallest, tied[0], colliding, tied)


# ------------------------------------------------------------------------------------
# batch distances
# ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Capsule:
    joint: int
    a: np.ndarray  # end points in the joint frame (equal for a sphere)
    b: np.ndarray
    radius: float


@dataclass(frozen=True)
class _Plate:
    joint: int
    rotation: np.ndarray  # placement in the joint frame, axis = local z
    centre: np.ndarray
    radius: float
    half_length: float


def _components(dm: DpraModel) -> dict[str, list]:
    """Each link's solids: capsules (a cylinder with equal spheres on both ends, or a
    lone sphere) and plates (the other cylinders)."""
    by_link: dict[str, list[pin.GeometryObject]] = {}
    for gid, obj in enumerate(dm.collision_model.geometryObjects):
        by_link.setdefault(_link_of(dm, gid), []).append(obj)
    out: dict[str, list] = {}
    for link, objs in by_link.items():
        spheres = [o for o in objs if isinstance(o.geometry, coal.Sphere)]
        used: set[int] = set()
        solids: list = []
        for o in objs:
            g = o.geometry
            if isinstance(g, coal.Sphere):
                continue
            if not isinstance(g, coal.Cylinder):
                raise InputError("collision geometry", o.name, "only spheres and cylinders")
            M = o.placement
            axis = M.rotation[:, 2] * g.halfLength
            a, b = M.translation - axis, M.translation + axis
            ends = []
            for e in (a, b):
                ends += [
                    k
                    for k, s in enumerate(spheres)
                    if k not in used
                    and abs(s.geometry.radius - g.radius) < 1e-12
                    and np.linalg.norm(s.placement.translation - e) < 1e-12
                ][:1]
            if len(ends) == 2:
                used.update(ends)
                solids.append(_Capsule(o.parentJoint, a, b, float(g.radius)))
            else:
                solids.append(
                    _Plate(
                        o.parentJoint,
                        M.rotation.copy(),
                        M.translation.copy(),
                        float(g.radius),
                        float(g.halfLength),
                    )
                )
        for k, s in enumerate(spheres):
            if k not in used:
                c = s.placement.translation.copy()
                solids.append(_Capsule(s.parentJoint, c, c, float(s.geometry.radius)))
        out[link] = solids
    return out


def _check_pairs(pairs: object, comps: dict) -> tuple[tuple[str, str], ...]:
    """``pairs`` as sorted, distinct ``(link1, link2)`` of two different links with geometry."""
    try:
        out = {tuple(sorted((str(a), str(b)))) for a, b in pairs}  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise InputError("pairs", pairs, "must be pairs of link names") from None
    bad = sorted(p for p in out if p[0] == p[1] or not set(p) <= set(comps))
    if bad or not out:
        raise InputError("pairs", bad or pairs, "must be pairs of two links with geometry")
    return tuple(sorted(out))


def segment_distance(p1, q1, p2, q2) -> np.ndarray:
    """Distance between segments ``[p1, q1]`` and ``[p2, q2]`` (arrays (..., 3)); either
    may be a point. Closest parameters ``s``, ``t`` in [0, 1]: the unconstrained ``s``
    clamped, ``t`` from it, and ``s`` again from a clamped ``t`` (exact: the squared
    distance is a convex quadratic in ``(s, t)``)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("...i,...i", d1, d1)
    e = np.einsum("...i,...i", d2, d2)
    f = np.einsum("...i,...i", d2, r)
    c = np.einsum("...i,...i", d1, r)
    b = np.einsum("...i,...i", d1, d2)
    tiny = 1e-24
    a_ok, e_ok = a > tiny, e > tiny
    a_s, e_s = np.where(a_ok, a, 1.0), np.where(e_ok, e, 1.0)
    denom = a * e - b * b
    general = denom > 1e-12 * a_s * e_s  # not parallel
    s = np.clip(np.where(general, (b * f - c * e) / np.where(general, denom, 1.0), 0.0), 0, 1)
    t = (b * s + f) / e_s
    s = np.where(
        t < 0.0, np.clip(-c / a_s, 0, 1), np.where(t > 1.0, np.clip((b - c) / a_s, 0, 1), s)
    )
    t = np.clip(t, 0.0, 1.0)
    # a point against a segment, or two points
    s = np.where(e_ok, s, np.clip(-c / a_s, 0.0, 1.0))
    t = np.where(e_ok, t, 0.0)
    s = np.where(a_ok, s, 0.0)
    t = np.where(a_ok, t, np.where(e_ok, np.clip(f / e_s, 0.0, 1.0), 0.0))
    diff = r + d1 * s[..., None] - d2 * t[..., None]
    return np.sqrt(np.einsum("...i,...i", diff, diff))


def _plate_distance(x, radius, half) -> np.ndarray:
    """Signed distance from points ``x`` (..., 3), in a plate's own frame (axis z, centre
    at the origin), to the solid cylinder: positive outside, minus the depth inside."""
    dr = np.hypot(x[..., 0], x[..., 1]) - radius
    dh = np.abs(x[..., 2]) - half
    outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dh, 0.0))
    return np.where((dr > 0.0) | (dh > 0.0), outside, np.maximum(dr, dh))


def _extreme_points(solid) -> list[np.ndarray]:
    if isinstance(solid, _Capsule):
        return [solid.a, solid.b]
    return [solid.centre]


def _reach(solid, c: np.ndarray) -> float:
    """Radius about ``c`` of a ball that contains the solid."""
    if isinstance(solid, _Capsule):
        return max(np.linalg.norm(solid.a - c), np.linalg.norm(solid.b - c)) + solid.radius
    return float(np.linalg.norm(solid.centre - c) + np.hypot(solid.radius, solid.half_length))


def _golden_minimum(f, shape: tuple[int, ...]) -> np.ndarray:
    """Minimum over ``t`` in [0, 1] of a convex ``f(t)`` (elementwise over ``shape``),
    by golden-section search, one evaluation per iteration, ends included."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    lo, hi = np.zeros(shape), np.ones(shape)
    x1, x2 = hi - g, lo + g
    f1, f2 = f(x1), f(x2)
    for _ in range(_GOLDEN_ITERATIONS):
        left = f1 < f2  # the minimum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - g * (hi - lo), lo + g * (hi - lo))
        fn = f(xn)
        x1, f1, x2, f2 = (
            np.where(left, xn, x2),
            np.where(left, fn, f2),
            np.where(left, x1, xn),
            np.where(left, f1, fn),
        )
    return np.minimum(np.minimum(f1, f2), np.minimum(f(lo * 0.0), f(hi * 0.0 + 1.0)))


class BatchCollision:
    """Distances of every enabled link pair for many configurations at once.

    Built once from a model; :meth:`link_distances` takes configurations (N, 21).

    Args:
        dm: The model.
        pairs: The link pairs to compute (any pairs of links with collision geometry, the
            SRDF's disabled ones included); ``None``: the enabled pairs (:func:`link_pairs`).

    Attributes:
        pairs: The link pairs, in the order of the columns of :meth:`link_distances`.
        exact: Per pair, whether its distance is exact (capsules, spheres and a capsule
            against a plate) or a lower bound (two plates: their bounding spheres).
    """

    def __init__(self, dm: DpraModel, pairs: object = None) -> None:
        self.dm = dm
        m = dm.model
        self._parents = np.array(m.parents)
        self._placements = [
            (np.array(M.rotation), np.array(M.translation)) for M in m.jointPlacements
        ]
        self._axes = []
        for j in range(1, m.njoints):
            jm = m.joints[j]
            jd = jm.createData()
            jm.calc(jd, np.zeros(1))
            S = np.array(jd.S).ravel()
            self._axes.append((S[:3], S[3:], int(jm.idx_q)))
        comps = _components(dm)
        self.pairs = link_pairs(dm) if pairs is None else _check_pairs(pairs, comps)
        self._caps: list[_Capsule] = []
        self._plates: list[_Plate] = []
        cc, cp, pp = [], [], []  # (pair, i, j) by kind
        index: dict[int, tuple[str, int]] = {}
        for link in sorted(comps):
            for s in comps[link]:
                if isinstance(s, _Capsule):
                    index[id(s)] = ("c", len(self._caps))
                    self._caps.append(s)
                else:
                    index[id(s)] = ("p", len(self._plates))
                    self._plates.append(s)
        exact = []
        for k, (la, lb) in enumerate(self.pairs):
            ok = True
            for sa in comps[la]:
                for sb in comps[lb]:
                    (ka, ia), (kb, ib) = index[id(sa)], index[id(sb)]
                    if ka == "c" and kb == "c":
                        cc.append((k, ia, ib))
                    elif ka == "c":
                        cp.append((k, ia, ib))
                    elif kb == "c":
                        cp.append((k, ib, ia))
                    else:
                        pp.append((k, ia, ib))
                        ok = False
            exact.append(ok)
        self.exact = np.array(exact)
        self._cc = np.array(cc, dtype=int).reshape(-1, 3)
        self._cp = np.array(cp, dtype=int).reshape(-1, 3)
        self._pp = np.array(pp, dtype=int).reshape(-1, 3)
        self._cap_joint = np.array([s.joint for s in self._caps])
        self._cap_a = np.array([s.a for s in self._caps]).reshape(-1, 3)
        self._cap_b = np.array([s.b for s in self._caps]).reshape(-1, 3)
        self._cap_r = np.array([s.radius for s in self._caps])
        self._plate_joint = np.array([s.joint for s in self._plates], dtype=int)
        self._plate_R = np.array([s.rotation for s in self._plates]).reshape(-1, 3, 3)
        self._plate_c = np.array([s.centre for s in self._plates]).reshape(-1, 3)
        self._plate_r = np.array([s.radius for s in self._plates])
        self._plate_h = np.array([s.half_length for s in self._plates])
        # one bounding sphere per link, in its joint's frame (all of a link's solids hang
        # from the same joint)
        links = sorted(comps)
        self._link_joint = np.array([comps[n][0].joint for n in links])
        centres, radii = [], []
        for n in links:
            pts = [x for sld in comps[n] for x in _extreme_points(sld)]
            c = 0.5 * (np.min(pts, axis=0) + np.max(pts, axis=0))
            centres.append(c)
            radii.append(max(_reach(sld, c) for sld in comps[n]))
        self._link_c = np.array(centres)
        self._link_r = np.array(radii)
        pos = {n: k for k, n in enumerate(links)}
        self._pair_links = np.array([(pos[a], pos[b]) for a, b in self.pairs]).reshape(-1, 2)
        # which coordinates move one link of a pair relative to the other: the joints on
        # the tree path between the two links' joints
        supports = [set(m.supports[j]) for j in range(m.njoints)]
        self._path = np.zeros((len(self.pairs), m.nq), dtype=bool)
        for k, (ia, ib) in enumerate(self._pair_links):
            ja, jb = self._link_joint[ia], self._link_joint[ib]
            for j in supports[ja] ^ supports[jb]:
                self._path[k, m.idx_qs[j]] = True

    def joint_placements(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World placements of every joint for configurations ``q`` (N, nq).

        Returns:
            Rotations (N, njoints, 3, 3) and translations (N, njoints, 3); joint 0 is the
            world. ``oMi = oM(parent) jointPlacement exp(S q_i)``, as Pinocchio does.
        """
        N = q.shape[0]
        nj = self.dm.model.njoints
        R = np.empty((N, nj, 3, 3))
        p = np.empty((N, nj, 3))
        R[:, 0] = np.eye(3)
        p[:, 0] = 0.0
        for j in range(1, nj):
            lin, ang, iq = self._axes[j - 1]
            Rp, pp = R[:, self._parents[j]], p[:, self._parents[j]]
            Rj, pj = self._placements[j]
            Rb = Rp @ Rj
            pb = pp + Rp @ pj
            x = q[:, iq]
            if np.any(ang):
                K = np.array(
                    [[0.0, -ang[2], ang[1]], [ang[2], 0.0, -ang[0]], [-ang[1], ang[0], 0.0]]
                )
                s, c = np.sin(x)[:, None, None], np.cos(x)[:, None, None]
                R[:, j] = Rb @ (np.eye(3) + s * K + (1.0 - c) * (K @ K))
                p[:, j] = pb
            else:
                R[:, j] = Rb
                p[:, j] = pb + (Rb @ lin) * x[:, None]
        return R, p

    def link_distances(self, q: object, cutoff: float = math.inf) -> np.ndarray:
        """Distances (N, len(pairs)) of the link pairs at configurations ``q`` (N, 21), m.

        Args:
            q: Configurations, shape (N, 21).
            cutoff: Distances below it are computed exactly; above it a pair may get a
                lower bound that is itself at least ``cutoff`` (bounding spheres of the
                links, then of the solids), which is all a collision test
                (``cutoff = 0``) needs. ``inf``: all exact.

        Returns:
            Exact (to rounding) where :attr:`exact` and below ``cutoff``; negative values
            are a penetration measure whose sign, not size, matches coal's.
        """
        qv = real_array(q, "q", f"an (N, {self.dm.model.nq}) array")
        if qv.ndim != 2 or qv.shape[1] != self.dm.model.nq or not np.all(np.abs(qv) <= MAX_ANGLE):
            raise InputError("q", q, f"must be finite, of shape (N, {self.dm.model.nq})")
        return self.compute_link_distances(qv, cutoff)

    def compute_link_distances(self, qv: np.ndarray, cutoff: float = math.inf) -> np.ndarray:
        """:meth:`link_distances` of checked configurations, a finite float array (N, nq)."""
        R, p = self.joint_placements(qv)
        # a pair whose relative placement no varying coordinate changes is computed once
        moving = self._path[:, np.ptp(qv, axis=0) > 0].any(axis=1)
        out = np.empty((qv.shape[0], len(self.pairs)))
        fixed = np.flatnonzero(~moving)
        if fixed.size:
            out[:, fixed] = self._distances(R[:1], p[:1], fixed, cutoff)
        cols = np.flatnonzero(moving)
        if cols.size:
            for lo in range(0, qv.shape[0], _CHUNK):
                sl = slice(lo, lo + _CHUNK)
                out[sl, cols] = self._distances(R[sl], p[sl], cols, cutoff)
        return out

    def _distances(self, R, p, cols: np.ndarray, cutoff: float) -> np.ndarray:
        """Distances (N, len(cols)) of the pairs ``cols`` from joint placements."""
        J = self._link_joint
        centres = (R[:, J] @ self._link_c[:, :, None])[..., 0] + p[:, J]
        xyz = np.moveaxis(centres, 2, 0)  # (3, N, links): contiguous per coordinate
        la, lb = self._pair_links[cols].T
        bound = np.zeros((R.shape[0], cols.size))
        for x in xyz:
            dx = x[:, la] - x[:, lb]
            bound += dx * dx
        bound = np.sqrt(bound, out=bound) - (self._link_r[la] + self._link_r[lb])
        need = bound < cutoff
        out = np.where(need, np.inf, bound)
        column = np.full(len(self.pairs), -1)
        column[cols] = np.arange(cols.size)
        Rc, pc = R[:, self._cap_joint], p[:, self._cap_joint]
        A = (Rc @ self._cap_a[:, :, None])[..., 0] + pc
        B = (Rc @ self._cap_b[:, :, None])[..., 0] + pc

        def capsules(n, i, j):
            d = segment_distance(A[n, i], B[n, i], A[n, j], B[n, j])
            return d - self._cap_r[i] - self._cap_r[j]

        def capsule_plate(n, i, j):
            Jp = self._plate_joint[j]
            Rp = R[n, Jp] @ self._plate_R[j]
            c = np.einsum("mij,mj->mi", R[n, Jp], self._plate_c[j]) + p[n, Jp]
            # the capsule's axis in the plate's frame
            a = np.einsum("mji,mj->mi", Rp, A[n, i] - c)
            b = np.einsum("mji,mj->mi", Rp, B[n, i] - c)
            rj, hj, ri = self._plate_r[j], self._plate_h[j], self._cap_r[i]
            zero = np.zeros_like(a)
            d = segment_distance(a, b, zero, zero) - np.hypot(rj, hj) - ri
            close = d < cutoff
            if close.any():
                ac, bc, rc, hc = a[close], b[close], rj[close], hj[close]
                d[close] = _golden_minimum(
                    lambda t: _plate_distance(ac + (bc - ac) * t[:, None], rc, hc),
                    (ac.shape[0],),
                )
                d[close] -= ri[close]
            return d

        def plates(n, i, j):
            Ji, Jj = self._plate_joint[i], self._plate_joint[j]
            ci = np.einsum("mij,mj->mi", R[n, Ji], self._plate_c[i]) + p[n, Ji]
            cj = np.einsum("mij,mj->mi", R[n, Jj], self._plate_c[j]) + p[n, Jj]
            d = np.linalg.norm(ci - cj, axis=-1)
            return (
                d
                - np.hypot(self._plate_r[i], self._plate_h[i])
                - np.hypot(self._plate_r[j], self._plate_h[j])
            )

        for rows, fn in ((self._cc, capsules), (self._cp, capsule_plate), (self._pp, plates)):
            rows = rows[column[rows[:, 0]] >= 0]  # grouped by pair, as built
            if not len(rows):
                continue
            k, i, j = rows.T
            n, r = np.nonzero(need[:, column[k]])
            dense = np.full((R.shape[0], len(rows)), np.inf)
            dense[n, r] = fn(n, i[r], j[r])
            first = np.flatnonzero(np.r_[True, k[1:] != k[:-1]])
            c = column[k[first]]
            out[:, c] = np.minimum(out[:, c], np.minimum.reduceat(dense, first, axis=1))
        return out

    def min_distance(self, q: object) -> np.ndarray:
        """The smallest link-pair distance per configuration (N,), m (exact)."""
        return self.link_distances(q).min(axis=1)

    def collision_free(self, q: object, margin: float = 0.0) -> np.ndarray:
        """Whether every link pair is farther apart than ``margin`` (m), per configuration.

        Uses ``cutoff = margin``, so only the pairs that come close are computed exactly.
        """
        return self.link_distances(q, cutoff=margin).min(axis=1) > margin

    def compute_collision_free(self, qv: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """:meth:`collision_free` of checked configurations (N, nq)."""
        return self.compute_link_distances(qv, cutoff=margin).min(axis=1) > margin
