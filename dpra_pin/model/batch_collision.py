"""Distances between the links of the DPRA for many configurations at once (numpy).

:class:`BatchCollision` is built once from a model. Its exact path
(:meth:`~BatchCollision.link_distances`) is a batch forward kinematics of the open tree,
a bounding ball per link, closed-form segment-segment distances for capsules and
spheres and a golden-section search (the distance to a convex solid is convex along a
segment) for a capsule against a plate; two plates are bounded from below by their
bounding spheres. It agrees with coal to its tolerance where the links are apart and in
the sign where they touch.

Its fast verdict (:meth:`~BatchCollision.compute_collision_free` with ``groups``) gives
the same answers with far less work, by bounds that are proven, not estimated. Let
``f(q)`` be the value the exact path computes for a pair (the smallest distance between
their solids; for two plates, their bounding spheres). Every point of a link's solids
lies in the link's ball (centre ``c``, radius ``r``, fixed in the link), so between two
configurations ``q0`` and ``q`` every such point moves by at most
``|c - c0| + ||R - R0||_2 r`` with ``||R - R0||_2 = 2 sin(angle / 2) =
sqrt(3 - trace(R0^T R))``, and ``f`` changes by at most the sum of the two links'
moves. Seen from one link of the pair (the distance does not change under a common
rigid motion), only the other one moves: its move relative to the first is often far
smaller (two bodies joined by a spherical joint). So with ``f`` (or a lower bound of it)
computed exactly at a representative ``q0`` of each group of nearby configurations,
``f(q0) - move > margin`` proves a pair clear at ``q`` wholesale; only the pairs that
this does not prove get the exact path, and its golden-section searches stop as soon as
their minimum is proven above the margin.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..validation import MAX_ANGLE, real_array
from .primitives import (
    Capsule,
    components,
    extreme_points,
    golden_minimum,
    link_pairs,
    plate_distance,
    ranges,
    reach,
    relative_pose,
    segment_distance,
)
from .robot import DpraModel
from .tree_kinematics import TreeKinematics

__all__ = ["REPRESENTATIVE_CUTOFF", "BatchCollision"]

_CHUNK = 2048  # configurations at a time in the exact path: the temporaries stay in cache
_FAST_CHUNK = 2048  # configurations at a time in the bounds of the fast verdict (in cache)
#: Distances at a group's representative are computed exactly up to ``margin +`` this
#: (m); above it a lower bound, which the moves within a group (cm) never reach.
REPRESENTATIVE_CUTOFF = 0.06
_SLACK = 1e-6  # m: a bound must beat the margin by this (rounding of traces, norms)


def _squared_norm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``|a - b|^2`` over the first axis (the coordinates' rows), in place in ``b``."""
    np.subtract(a, b, out=b)
    b *= b
    return b.sum(axis=0)


def _trace_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``trace(A^T B)`` of row-major rotations stacked along the first axis (9, ...),
    in place in ``b``."""
    b *= a
    return b.sum(axis=0)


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


class BatchCollision(TreeKinematics):
    """Distances of every enabled link pair (or of the pairs given) for many
    configurations at once.

    Args:
        dm: The model.
        pairs: The link pairs to compute (any pairs of links with collision geometry, the
            SRDF's disabled ones included); ``None``: the enabled pairs (:func:`link_pairs`).

    Attributes:
        pairs: The link pairs, in the order of the columns of :meth:`link_distances`.
        exact: Per pair, whether its distance is exact (capsules, spheres and a capsule
            against a plate) or a lower bound (two plates: their bounding spheres).
        stats: Counters of the work done (configurations, representatives, exact
            capsule-capsule and capsule-plate evaluations, golden-section evaluations),
            for benchmarks; never read by the computation.
    """

    def __init__(self, dm: DpraModel, pairs: object = None) -> None:
        super().__init__(dm.model)
        self.dm = dm
        m = dm.model
        comps = components(dm)
        self.pairs = link_pairs(dm) if pairs is None else _check_pairs(pairs, comps)
        self._caps, self._plates = [], []
        cc, cp, pp = [], [], []  # (pair, i, j) by kind
        index: dict[int, tuple[str, int]] = {}
        for link in sorted(comps):
            for s in comps[link]:
                if isinstance(s, Capsule):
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
        # one bounding ball per link, in its joint's frame (all of a link's solids hang
        # from the same joint); it holds every point of the link's solids
        links = sorted(comps)
        self._link_joint = np.array([comps[n][0].joint for n in links])
        centres, radii = [], []
        for n in links:
            pts = [x for sld in comps[n] for x in extreme_points(sld)]
            c = 0.5 * (np.min(pts, axis=0) + np.max(pts, axis=0))
            centres.append(c)
            radii.append(max(reach(sld, c) for sld in comps[n]))
        # the distinct rotations of the links' joints: a prismatic joint (or one with an
        # identity placement and no rotation) turns as its parent
        source = self.rotation_sources()
        link_source = [source[j] for j in self._link_joint]
        self._rot_joint = np.array(sorted(set(link_source)), dtype=int)
        self._link_rot = np.searchsorted(self._rot_joint, link_source)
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
        self.stats: dict[str, int] = {}

    def _link_frames(self, Rs: list, ps: list) -> tuple[np.ndarray, np.ndarray]:
        """Centres (3, links, N) of the links' balls and the distinct row-major rotations
        (9, len(_rot_joint), N) of their joints (a prismatic joint's is its parent's; link
        ``k`` has ``_rot_joint[_link_rot[k]]``'s): one contiguous row per coordinate, for
        the bounds' elementwise sums."""
        N = ps[0].shape[0]
        J = self._link_joint
        C = np.empty((3, J.size, N))
        R = np.empty((9, self._rot_joint.size, N))
        for r, j in enumerate(self._rot_joint):
            R[:, r] = np.broadcast_to(Rs[j], (N, 3, 3)).reshape(N, 9).T
        for k, j in enumerate(J):
            Rk = np.ascontiguousarray(np.broadcast_to(Rs[j], (N, 3, 3))).reshape(-1, 3)
            C[:, k] = (ps[j] + (Rk @ self._link_c[k]).reshape(N, 3)).T
        return C, R

    # -- the exact path ----------------------------------------------------------------

    def link_distances(self, q: object, cutoff: float = math.inf) -> np.ndarray:
        """Distances (N, len(pairs)) of the link pairs at configurations ``q`` (N, 21), m.

        Args:
            q: Configurations, shape (N, 21).
            cutoff: Distances below it are computed exactly; above it a pair may get a
                lower bound that is itself at least ``cutoff`` (bounding spheres of the
                links, then of the solids, or a golden-section search stopped early),
                which is all a collision test (``cutoff = 0``) needs. ``inf``: all exact.

        Returns:
            Exact (to rounding) where :attr:`exact` and below ``cutoff``; negative values
            are a penetration measure whose sign, not size, matches coal's.
        """
        return self.compute_link_distances(self._checked(q), cutoff)

    def _checked(self, q: object) -> np.ndarray:
        qv = real_array(q, "q", f"an (N, {self.dm.model.nq}) array")
        if qv.ndim != 2 or qv.shape[1] != self.dm.model.nq or not np.all(np.abs(qv) <= MAX_ANGLE):
            raise InputError("q", q, f"must be finite, of shape (N, {self.dm.model.nq})")
        return qv

    def _moving(self, qv: np.ndarray) -> np.ndarray:
        """Per pair, whether a coordinate that varies over the batch moves it."""
        return self._path[:, np.ptp(qv, axis=0) > 0].any(axis=1)

    def compute_link_distances(self, qv: np.ndarray, cutoff: float = math.inf) -> np.ndarray:
        """:meth:`link_distances` of checked configurations, a finite float array (N, nq)."""
        # a pair whose relative placement no varying coordinate changes is computed once
        moving = self._moving(qv)
        out = np.empty((qv.shape[0], len(self.pairs)))
        fixed = np.flatnonzero(~moving)
        if fixed.size:
            R, p = self.joint_placements(qv[:1])
            out[:, fixed] = self._distances(R, p, fixed, cutoff)
        cols = np.flatnonzero(moving)
        if cols.size:
            for lo in range(0, qv.shape[0], _CHUNK):
                sl = slice(lo, lo + _CHUNK)
                R, p = self.joint_placements(qv[sl])
                out[sl, cols] = self._distances(R, p, cols, cutoff)
        return out

    def _count(self, key: str, n: int) -> None:
        self.stats[key] = self.stats.get(key, 0) + int(n)

    def _distances(self, R, p, cols: np.ndarray, cutoff: float, mask=None) -> np.ndarray:
        """Distances (N, len(cols)) of the pairs ``cols`` from joint placements; with
        ``mask`` (N, len(cols)), only the marked entries (the others are ``inf``)."""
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
        if mask is not None:
            need &= mask
            out[~mask] = np.inf
        column = np.full(len(self.pairs), -1)
        column[cols] = np.arange(cols.size)
        Rc, pc = R[:, self._cap_joint], p[:, self._cap_joint]
        A = (Rc @ self._cap_a[:, :, None])[..., 0] + pc
        B = (Rc @ self._cap_b[:, :, None])[..., 0] + pc

        def capsules(n, i, j):
            self._count("capsule_capsule", n.size)
            d = segment_distance(A[n, i], B[n, i], A[n, j], B[n, j])
            return d - self._cap_r[i] - self._cap_r[j]

        def capsule_plate(n, i, j):
            self._count("capsule_plate", n.size)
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
                ac, bc = a[close], b[close]
                finite = math.isfinite(cutoff)
                d[close] = golden_minimum(
                    lambda t, a0, ab, r, h: plate_distance(a0 + ab * t[:, None], r, h),
                    (ac, bc - ac, rj[close], hj[close]),
                    np.linalg.norm(bc - ac, axis=1) if finite else None,
                    cutoff + ri[close] if finite else None,
                    self.stats,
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
            if n.size:
                dense[n, r] = fn(n, i[r], j[r])
            first = np.flatnonzero(np.r_[True, k[1:] != k[:-1]])
            c = column[k[first]]
            out[:, c] = np.minimum(out[:, c], np.minimum.reduceat(dense, first, axis=1))
        return out

    def min_distance(self, q: object) -> np.ndarray:
        """The smallest link-pair distance per configuration (N,), m (exact)."""
        return self.link_distances(q).min(axis=1)

    def collision_free(self, q: object, margin: float = 0.0, groups: object = None) -> np.ndarray:
        """Whether every link pair is farther apart than ``margin`` (m), per configuration.

        Args:
            q: Configurations (N, 21).
            margin: Clearance required (m).
            groups: Optional integer labels (N,) of groups of nearby configurations (a
                cell of a grid): the fast verdict of :meth:`compute_collision_free`.
        """
        qv = self._checked(q)
        g = None
        if groups is not None:
            g = np.asarray(groups)
            if g.shape != (qv.shape[0],) or g.dtype.kind not in "iu":
                raise InputError("groups", groups, f"must be {qv.shape[0]} integer labels")
        return self.compute_collision_free(qv, margin, g)

    # -- the fast verdict ----------------------------------------------------------------

    def compute_collision_free(
        self, qv: np.ndarray, margin: float = 0.0, groups: np.ndarray | None = None
    ) -> np.ndarray:
        """:meth:`collision_free` of checked configurations (N, nq).

        Without ``groups``: the exact path with ``cutoff = margin`` (only the pairs that
        come close are computed exactly). With ``groups``: each group's representative
        (the member nearest the group's mean ``q``) gets the exact path; every member's
        pairs are proven clear by the moves of the links from the representative (module
        docstring), first of both links, then of one link seen from the other; the
        pairs left get the exact path. The verdicts are the exact path's.
        """
        N = qv.shape[0]
        self._count("configurations", N)
        if N == 0:
            return np.zeros(0, dtype=bool)
        if groups is None:
            return self.compute_link_distances(qv, cutoff=margin).min(axis=1) > margin
        labels, inverse = np.unique(groups, return_inverse=True)
        inverse = inverse.ravel()
        G = labels.size
        count = np.bincount(inverse, minlength=G)
        mean = np.stack([np.bincount(inverse, qv[:, i], G) for i in range(qv.shape[1])], 1)
        gap = np.linalg.norm(qv - (mean / count[:, None])[inverse], axis=1)
        order = np.lexsort((gap, inverse))
        rep = order[np.r_[True, inverse[order][1:] != inverse[order][:-1]]]
        self._count("representatives", G)
        moving = self._moving(qv)
        D0 = self.compute_link_distances(qv[rep], cutoff=margin + REPRESENTATIVE_CUTOFF)
        free = np.empty(N, dtype=bool)
        free[rep] = D0.min(axis=1) > margin
        C0, R0 = self._link_frames(*self.frames(qv[rep]))
        is_rep = np.zeros(N, dtype=bool)
        is_rep[rep] = True
        others = order[~is_rep[order]]  # sorted by group
        cols = np.flatnonzero(moving)
        fixed_ok = np.all(D0[:, ~moving] > margin, axis=1)  # the same at every member
        D0c = np.ascontiguousarray(D0[:, cols])
        others = others[fixed_ok[inverse[others]]]  # the others collide as their group does
        free[~is_rep] = False
        for lo in range(0, others.size, _FAST_CHUNK):
            idx = others[lo : lo + _FAST_CHUNK]
            free[idx] = self._members_free(qv[idx], inverse[idx], C0, R0, D0c, cols, margin)
        return free

    def _members_free(self, q, g, C0, R0, D0c, cols, margin) -> np.ndarray:
        """Verdicts of configurations ``q`` of the groups ``g`` (sorted) on the pairs
        ``cols`` (``D0c``: the representatives' distances of those pairs)."""
        n = q.shape[0]
        if not cols.size:
            return np.ones(n, dtype=bool)
        Rs, ps = self.frames(q)
        C, R = self._link_frames(Rs, ps)
        la, lb = self._pair_links[cols].T
        # how far any point of each link moves from its place at the representative
        # (the members come sorted by group: runs of one group, its representative's
        # placements repeated along them)
        start = np.flatnonzero(np.r_[True, g[1:] != g[:-1]])
        size = np.diff(np.r_[start, n])
        gs = g[start]
        along = np.repeat(gs, size)
        move = _squared_norm(C, np.take(C0, along, axis=2))
        np.sqrt(move, out=move)
        tr = _trace_product(R, np.take(R0, along, axis=2))
        turn = np.sqrt(np.maximum(3.0 - tr, 0.0, out=tr), out=tr)  # ||R - R0||_2 per rotation
        move += turn[self._link_rot] * self._link_r[:, None]
        # first for each run at once: its members' largest moves
        worst = np.maximum.reduceat(move, start, axis=1).T
        bound = D0c[gs] - worst[:, la] - worst[:, lb]
        run, kr = np.nonzero(bound <= margin + _SLACK)
        # then member by member for the pairs a run does not prove
        sz = size[run]
        e = np.repeat(np.arange(run.size), sz)  # the run and pair of each entry
        m = start[run][e] + ranges(sz)
        k = kr[e]
        gm = gs[run][e]
        keep = D0c[gm, k] - move[la[k], m] - move[lb[k], m] <= margin + _SLACK
        m, k, gm, e = m[keep], k[keep], gm[keep], e[keep]
        rel = None
        if m.size:
            # the link with the smaller ball seen from the other (the moves of its points);
            # the representative's side once per run and pair
            self._count("relative_bounds", m.size)
            ar, br = la[kr], lb[kr]
            swap = self._link_r[ar] < self._link_r[br]
            ar, br = np.where(swap, br, ar), np.where(swap, ar, br)
            g0 = gs[run]
            ra, rb = self._link_rot[ar], self._link_rot[br]
            c0, rot0 = relative_pose(C0[:, ar, g0], R0[:, ra, g0], C0[:, br, g0], R0[:, rb, g0])
            a, b = ar[e], br[e]
            ia, ib = a * n + m, b * n + m  # columns of the flattened (links x n) rows
            ja, jb = ra[e] * n + m, rb[e] * n + m  # and of the (rotations x n) rows
            Cf, Rf = C.reshape(3, -1), R.reshape(9, -1)
            c, rot = relative_pose(
                np.take(Cf, ia, axis=1),
                np.take(Rf, ja, axis=1),
                np.take(Cf, ib, axis=1),
                np.take(Rf, jb, axis=1),
            )
            tr = sum(x * y[e] for x, y in zip(rot, rot0, strict=True))
            shift = np.sqrt(sum((x - y[e]) ** 2 for x, y in zip(c, c0, strict=True)))
            rel = shift + np.sqrt(np.maximum(3.0 - tr, 0.0)) * self._link_r[b]
            keep = D0c[gm, k] - rel <= margin + _SLACK
            m, k, gm, rel = m[keep], k[keep], gm[keep], rel[keep]
        free = np.ones(n, dtype=bool)
        if m.size:
            # the move bounds the distance from above as well, where the representative's
            # is the exact one (below its cutoff): proven in collision, no search needed
            d0 = D0c[gm, k]
            hit = (d0 < margin + REPRESENTATIVE_CUTOFF) & (d0 + rel < margin - _SLACK)
            free[m[hit]] = False
            keep = free[m]
            m, k = m[keep], k[keep]
        self._count("exact_pairs", m.size)
        if m.size:
            rows, inv = np.unique(m, return_inverse=True)
            cand = np.zeros((rows.size, cols.size), dtype=bool)
            cand[inv.ravel(), k] = True
            R_ = np.stack([np.broadcast_to(r, (n, 3, 3))[rows] for r in Rs], axis=1)
            p_ = np.stack([p[rows] for p in ps], axis=1)
            free[rows] = self._distances(R_, p_, cols, margin, cand).min(axis=1) > margin
        return free
