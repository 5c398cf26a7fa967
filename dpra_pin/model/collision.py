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
* :class:`BatchCollision` (:mod:`.batch_collision`) computes the same distances for many
  configurations at once with numpy, and verdicts by proven bounds
  (:mod:`.primitives`: the solids and their distances).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .batch_collision import BatchCollision
from .primitives import link_of, link_pairs, segment_distance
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
    keys, group = _pair_links(dm)
    # one pass over coal's results (indexing them one by one costs 2 us each, and there
    # are ~2000): the smallest distance of each link pair
    found = np.fromiter((r.min_distance for r in gd.distanceResults), float, len(group))
    smallest_of = np.full(len(keys), math.inf)
    np.minimum.at(smallest_of, group, found)
    dist = {key: d for key, d in zip(keys, smallest_of.tolist(), strict=True) if d < math.inf}
    smallest = min(dist.values())
    tied = tuple(sorted(k for k, v in dist.items() if v <= smallest + TIE_TOLERANCE))
    colliding = tuple(sorted((k for k, v in dist.items() if v <= 0.0), key=dist.__getitem__))
    return Clearance(dist, smallest, tied[0], colliding, tied)


#: Per model: the link pairs of its collision pairs (see :func:`_pair_links`).
_PAIR_LINKS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _pair_links(dm: DpraModel) -> tuple[tuple[tuple[str, str], ...], np.ndarray]:
    """``(keys, group)``: the link pairs ``(a, b)`` (a < b) of ``dm``'s collision pairs,
    in the order they first appear, and the index in ``keys`` of each collision pair.
    Computed once per model (a Python loop over ~2000 pairs, ~2.5 ms) and again if the
    number of its collision pairs has changed. An edit that keeps their number (one pair
    removed, another added) is not seen: edit a copy in a new model instead
    (``dataclasses.replace(dm, collision_model=...)``); reading every pair to tell would
    cost 1.9 ms a call, most of what this saves."""
    n = len(dm.collision_model.collisionPairs)
    cached = _PAIR_LINKS.get(dm)
    if cached is not None and len(cached[1]) == n:
        return cached
    index: dict[tuple[str, str], int] = {}
    group = np.empty(n, dtype=np.intp)
    for k, cp in enumerate(dm.collision_model.collisionPairs):
        a, b = link_of(dm, cp.first), link_of(dm, cp.second)
        group[k] = index.setdefault((a, b) if a < b else (b, a), len(index))
    _PAIR_LINKS[dm] = cached = (tuple(index), group)
    return cached
