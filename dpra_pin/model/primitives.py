"""The solids of the batch collision model and their distances, in numpy.

A link's collision geometry (the URDF's ``<collision>`` elements) is read as capsules (a
cylinder with equal spheres on both ends, or a lone sphere) and plates (the other
cylinders). Everything here is generic in those two primitives: a new part of the model
(a joint housing, a bracket) made of spheres and cylinders needs no code.

* :func:`segment_distance`: closed-form distance between two segments (capsules and
  spheres are segments with a radius);
* :func:`plate_distance`: signed distance from points to a solid cylinder;
* :func:`golden_minimum`: the minimum of a convex function on [0, 1] by golden-section
  search, which stops early for the elements whose minimum is proven above a threshold
  (a Lipschitz lower bound over the bracket that still holds the minimiser);
* :func:`relative_pose` (one link's ball seen from another's, for the bounds of
  :mod:`.batch_collision`) and :func:`ranges` (index runs).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..errors import InputError
from .robot import DpraModel

__all__ = [
    "GOLDEN_ITERATIONS",
    "Capsule",
    "Plate",
    "components",
    "extreme_points",
    "golden_minimum",
    "link_of",
    "link_pairs",
    "plate_distance",
    "ranges",
    "reach",
    "relative_pose",
    "segment_distance",
]

#: Golden-section iterations of :func:`golden_minimum`: 0.618^60 ~ 3e-13 of a segment.
GOLDEN_ITERATIONS = 60
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@functools.lru_cache(maxsize=512)  # a few models' geometries (56 each): clearance asks per pair
def link_of(dm: DpraModel, gid: int) -> str:
    """The link (frame name) that carries geometry object ``gid``."""
    return dm.model.frames[dm.collision_model.geometryObjects[gid].parentFrame].name


def link_pairs(dm: DpraModel) -> tuple[tuple[str, str], ...]:
    """The pairs of links that may not touch (the enabled collision pairs), sorted."""
    pairs = set()
    for cp in dm.collision_model.collisionPairs:
        a, b = link_of(dm, cp.first), link_of(dm, cp.second)
        pairs.add((a, b) if a < b else (b, a))
    return tuple(sorted(pairs))


@dataclass(frozen=True)
class Capsule:
    """A segment ``[a, b]`` (in its joint's frame, m) swept by a ball of ``radius``; a
    sphere has ``a == b``."""

    joint: int
    a: np.ndarray
    b: np.ndarray
    radius: float


@dataclass(frozen=True)
class Plate:
    """A solid cylinder: placement in its joint's frame (axis = local z), radius and
    half length (m)."""

    joint: int
    rotation: np.ndarray
    centre: np.ndarray
    radius: float
    half_length: float


def components(dm: DpraModel) -> dict[str, list]:
    """Each link's solids: :class:`Capsule` and :class:`Plate` objects.

    Raises:
        InputError: A collision geometry other than a sphere or a cylinder.
    """
    by_link: dict[str, list[pin.GeometryObject]] = {}
    for gid, obj in enumerate(dm.collision_model.geometryObjects):
        by_link.setdefault(link_of(dm, gid), []).append(obj)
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
                solids.append(Capsule(o.parentJoint, a, b, float(g.radius)))
            else:
                solids.append(
                    Plate(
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
                solids.append(Capsule(s.parentJoint, c, c, float(s.geometry.radius)))
        out[link] = solids
    return out


def extreme_points(solid) -> list[np.ndarray]:
    """The points whose bounding box centres a link's bounding ball."""
    if isinstance(solid, Capsule):
        return [solid.a, solid.b]
    return [solid.centre]


def reach(solid, c: np.ndarray) -> float:
    """Radius about ``c`` of a ball that contains the solid (m)."""
    if isinstance(solid, Capsule):
        return max(np.linalg.norm(solid.a - c), np.linalg.norm(solid.b - c)) + solid.radius
    return float(np.linalg.norm(solid.centre - c) + np.hypot(solid.radius, solid.half_length))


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


def plate_distance(x, radius, half) -> np.ndarray:
    """Signed distance from points ``x`` (..., 3), in a plate's own frame (axis z, centre
    at the origin), to the solid cylinder: positive outside, minus the depth inside. It
    is convex and 1-Lipschitz in ``x``."""
    dr = np.hypot(x[..., 0], x[..., 1]) - radius
    dh = np.abs(x[..., 2]) - half
    outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dh, 0.0))
    return np.where((dr > 0.0) | (dh > 0.0), outside, np.maximum(dr, dh))


def golden_minimum(f, data: tuple, lipschitz=None, threshold=None, counter=None) -> np.ndarray:
    """Minimum over ``t`` in [0, 1] of convex functions ``f(t, *data)``, elementwise over
    the first axis of the arrays ``data``, by golden-section search, ends included.

    With ``lipschitz`` (n,), a Lipschitz constant of each function in ``t``, and
    ``threshold`` (n,), an element stops as soon as its minimum is proven above its
    threshold: the bracket ``[lo, hi]`` always holds a minimiser ``t*`` of a convex
    function, so ``f(t*) >= f(x) - L max(x - lo, hi - x)`` for both inner points ``x``;
    that lower bound (> threshold) is what it gets. The others get the full search, the
    same arithmetic as without early exit.

    Args:
        f: ``f(t, *data)`` -> values (m,) for parameters ``t`` (m,) and rows of ``data``.
        data: Arrays with the elements along their first axis (n of them).
        lipschitz, threshold: Arrays (n,), or ``None`` for no early exit.
        counter: A dict whose ``"golden"`` and ``"golden_searches"`` entries count the
            evaluations and the searches (benchmarks).
    """
    n = data[0].shape[0]
    out = np.empty(n)
    idx = np.arange(n)
    lo, hi = np.zeros(n), np.ones(n)
    x1, x2 = hi - _GOLDEN, lo + _GOLDEN
    f1, f2 = f(x1, *data), f(x2, *data)
    evaluations = 2 * n
    early = lipschitz is not None and threshold is not None
    if early:
        lip = np.asarray(lipschitz, dtype=float)
        thr = np.asarray(threshold, dtype=float) + 1e-12  # rounding of f
    for _ in range(GOLDEN_ITERATIONS):
        if early and idx.size:
            lb = np.maximum(
                f1 - lip * np.maximum(x1 - lo, hi - x1), f2 - lip * np.maximum(x2 - lo, hi - x2)
            )
            done = lb > thr
            if done.any():
                out[idx[done]] = lb[done]
                keep = ~done
                idx, lo, hi, x1, x2, f1, f2 = (v[keep] for v in (idx, lo, hi, x1, x2, f1, f2))
                lip, thr = lip[keep], thr[keep]
                data = tuple(v[keep] for v in data)
        if not idx.size:
            break
        left = f1 < f2  # the minimum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - _GOLDEN * (hi - lo), lo + _GOLDEN * (hi - lo))
        fn = f(xn, *data)
        evaluations += idx.size
        x1, f1, x2, f2 = (
            np.where(left, xn, x2),
            np.where(left, fn, f2),
            np.where(left, x1, xn),
            np.where(left, f1, fn),
        )
    if idx.size:
        ends = np.minimum(f(lo * 0.0, *data), f(hi * 0.0 + 1.0, *data))
        out[idx] = np.minimum(np.minimum(f1, f2), ends)
        evaluations += 2 * idx.size
    if counter is not None:
        counter["golden"] = counter.get("golden", 0) + evaluations
        counter["golden_searches"] = counter.get("golden_searches", 0) + n
    return out


def relative_pose(ca, Ra, cb, Rb):
    """Link b seen from link a: its centre ``Ra^T (cb - ca)`` (3 rows) and rotation
    ``Ra^T Rb`` (9 rows), from centres (3, m) and row-major rotations (9, m)."""
    d = cb - ca
    c = [Ra[i] * d[0] + Ra[3 + i] * d[1] + Ra[6 + i] * d[2] for i in range(3)]
    rot = [
        Ra[i] * Rb[j] + Ra[3 + i] * Rb[3 + j] + Ra[6 + i] * Rb[6 + j]
        for i in range(3)
        for j in range(3)
    ]
    return c, rot


def ranges(sizes: np.ndarray) -> np.ndarray:
    """``0 .. s - 1`` for each ``s`` of ``sizes``, concatenated."""
    total = int(sizes.sum())
    return np.arange(total) - np.repeat(np.cumsum(sizes) - sizes, sizes)
