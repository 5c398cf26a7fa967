"""The plain-float constants of one parameter set that every kinematics formula reads: the
anchors of the five legs, their length offsets, the central-axis lengths and the systems of
the simplified-DPRA initial values (docs/geometry.md, docs/calibration.md).

:func:`constants` builds them once per :class:`~dpra_pin.params.Params` (cached by
identity); the formulas of :mod:`.geometry`, :mod:`.constraints`, :mod:`.inverse` and
:mod:`dpra_pin.jacobians` take them as their ``k`` argument. The anchors are the
parameters' (the drawing plus the calibration deviations): general points, neither
symmetric nor in the ``z = 0`` planes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, TypeVar

from ..errors import ParameterError
from ..params import Params
from ..validation import check_params

__all__ = [
    "FirstLeg",
    "FirstSimplified",
    "JointLimits",
    "KinematicConstants",
    "SecondLeg",
    "SecondSimplified",
    "constants",
    "per_params_cache",
]


T = TypeVar("T")


def per_params_cache(factory: Callable[[Params], T]) -> Callable[[Params], T]:
    """Cache ``factory(params)`` per :class:`Params` object, keyed by identity.

    The kinematics hot paths derive plain-float constants from the parameters once;
    looking them up by ``id`` costs tens of nanoseconds, where hashing the fields of a
    frozen dataclass would cost microseconds. The cached object must keep a reference
    to its ``params`` in an attribute of that name (so a recycled ``id`` is detected).
    The returned function's ``store`` attribute is the ``{id: object}`` dict itself.

    Raises:
        InputError: ``params`` is not a :class:`Params`.
    """
    store: dict[int, T] = {}

    def get(params: Params) -> T:
        k = store.get(id(params))
        if k is not None and k.params is params:
            return k
        check_params(params)
        if len(store) > 64:
            store.clear()
        k = factory(params)
        store[id(params)] = k
        return k

    get.store = store  # for hot paths that inline the lookup
    return get


class FirstLeg(NamedTuple):
    """The anchors of a leg of the first mechanism (legs 1-3), m.

    Attributes:
        px, py, pz: The platform anchor ``p_i`` in {3} (Platform-1).
        Bx, By, Bz: The base anchor ``B_i`` in {0} (Base-1).
    """

    px: float
    py: float
    pz: float
    Bx: float
    By: float
    Bz: float


class SecondLeg(NamedTuple):
    """The anchors of a leg of the second mechanism (legs 4-5), m.

    Attributes:
        bx, by, bz: The base anchor ``b_i`` in {2} (Base-2), the spherical joint.
        px, py, pz: The platform anchor ``p_i`` in {5} (Platform-2), the universal joint.
    """

    bx: float
    by: float
    bz: float
    px: float
    py: float
    pz: float


class FirstSimplified(NamedTuple):
    """The simplified first mechanism (Eq. 13'): ``cp = 0`` and every platform anchor at
    O3, base anchors in the plane ``z = 0`` (their ``B_z`` ignored). Subtracting sphere 3
    from spheres 1 and 2 leaves ``2 (B_3 - B_i) . (x, y) = L_i^2 - L_3^2 - |B_i|^2 +
    |B_3|^2``, i = 1, 2.

    Attributes:
        i11, i12, i21, i22: The inverse of that 2x2 matrix (1/m).
        bb1, bb2: ``|B_i|^2 - |B_3|^2`` of the ``(x, y)`` parts, i = 1, 2 (m^2).
        B3x, B3y: ``B_3``'s ``(x, y)`` (m).
    """

    i11: float
    i12: float
    i21: float
    i22: float
    bb1: float
    bb2: float
    B3x: float
    B3y: float


class SecondSimplified(NamedTuple):
    """The simplified second mechanism (Eq. 17'): ``cp = 0`` and the base anchors at O2,
    platform anchors in the plane ``z = 0`` (their ``p_z`` ignored). Then
    ``L_i^2 = l2^2 + |p_i|^2 - 2 l2 (p_x s4 - p_y c4 s5)``, linear in ``(s4, c4 s5)``.

    Attributes:
        i11, i12, i21, i22: The inverse of ``[[p_x, -p_y]]`` of legs 4 and 5 (1/m).
        k4, k5: ``l2^2 + p_x^2 + p_y^2`` of legs 4 and 5 (m^2).
        h: ``1 / (2 l2)`` (1/m).
    """

    i11: float
    i12: float
    i21: float
    i22: float
    k4: float
    k5: float
    h: float


class JointLimits(NamedTuple):
    """The passive joints' limits of :mod:`.limits` (rad; m for ``theta3``).

    Attributes:
        theta12: ``theta12_limit``, the bound of ``|theta1|`` and ``|theta2|``.
        theta3_min, theta3_max: The travel of the central prismatic joint (m).
        theta45: ``theta45_limit``, the bound of ``|theta4|`` and ``|theta5|``.
        theta6_min, theta6_max: The roll range.
        leg_u: ``leg_u_limit``, the bound of every ``|leg{i}_u1|``, ``|leg{i}_u2|``.
        cones: The cone limit of each leg's spherical joint, legs 1..5
            (``sph13_cone_limit`` three times, ``sph45_cone_limit`` twice).
    """

    theta12: float
    theta3_min: float
    theta3_max: float
    theta45: float
    theta6_min: float
    theta6_max: float
    leg_u: float
    cones: tuple


def _inverse2(a11: float, a12: float, a21: float, a22: float, what: str) -> tuple:
    det = a11 * a22 - a12 * a21
    if not abs(det) > 1e-12 * max(abs(a11), abs(a12), abs(a21), abs(a22)) ** 2:
        raise ParameterError(what, (a11, a12, a21, a22), "the anchors are collinear")
    return a22 / det, -a12 / det, -a21 / det, a11 / det


class KinematicConstants:
    """Plain-float constants of one :class:`Params` (one per instance, see :func:`constants`).

    The anchors are those of :class:`Params` (the drawing plus the calibration deviations);
    nothing here assumes their symmetry or that they lie in the ``z = 0`` planes.

    Attributes:
        params: The parameters they come from.
        cp, h2, l2, d6: As in :class:`Params` (m); ``rho0 = h2 + l2``.
        offsets: ``leg{i}_offset``, i = 1..5 (m): true length = reading + offset.
        legs_first: The :class:`FirstLeg` anchors of legs 1-3.
        legs_second: The :class:`SecondLeg` anchors of legs 4-5.
        B123, p123, b45, p45: The same anchors as 3-tuples: ``B_i`` in {0} and ``p_i`` in
            {3} (legs 1-3), ``b_i`` in {2} and ``p_i`` in {5} (legs 4-5).
        simplified_first, simplified_second: The :class:`FirstSimplified` and
            :class:`SecondSimplified` systems of the initial values.
        low, high: Strokes of ``a = (L1..L5, theta6)`` (the readings).
        limits: The :class:`JointLimits` of the passive joints.
    """

    __slots__ = (
        "B123",
        "b45",
        "cp",
        "d6",
        "h2",
        "high",
        "l2",
        "legs_first",
        "legs_second",
        "limits",
        "low",
        "offsets",
        "p45",
        "p123",
        "params",
        "rho0",
        "simplified_first",
        "simplified_second",
    )

    def __init__(self, params: Params) -> None:
        self.params = params
        self.cp, self.h2, self.l2, self.d6 = (
            float(params.cp),
            float(params.h2),
            float(params.l2),
            float(params.d6),
        )
        self.rho0 = self.h2 + self.l2
        self.offsets = tuple(params.leg_offsets.tolist())
        B, p = params.base1_anchors.tolist(), params.platform1_anchors.tolist()
        b, q = params.base2_anchors.tolist(), params.platform2_anchors.tolist()
        self.B123, self.p123 = tuple(map(tuple, B)), tuple(map(tuple, p))
        self.b45, self.p45 = tuple(map(tuple, b)), tuple(map(tuple, q))
        self.legs_first = tuple(FirstLeg(*p[i], *B[i]) for i in range(3))
        self.legs_second = tuple(SecondLeg(*b[i], *q[i]) for i in range(2))
        # Eq. 13': 2 (B3 - Bi) . (x, y) = Li^2 - L3^2 - |Bi|^2 + |B3|^2, i = 1, 2
        bb = [B[i][0] ** 2 + B[i][1] ** 2 for i in range(3)]
        self.simplified_first = FirstSimplified(
            *_inverse2(
                2.0 * (B[2][0] - B[0][0]),
                2.0 * (B[2][1] - B[0][1]),
                2.0 * (B[2][0] - B[1][0]),
                2.0 * (B[2][1] - B[1][1]),
                "base1_anchors",
            ),
            bb[0] - bb[2],
            bb[1] - bb[2],
            B[2][0],
            B[2][1],
        )
        # Eq. 17': p_x s4 - p_y (c4 s5) = (l2^2 + |p|^2 - L^2) / (2 l2), legs 4 and 5
        self.simplified_second = SecondSimplified(
            *_inverse2(q[0][0], -q[0][1], q[1][0], -q[1][1], "platform2_anchors"),
            self.l2**2 + q[0][0] ** 2 + q[0][1] ** 2,
            self.l2**2 + q[1][0] ** 2 + q[1][1] ** 2,
            0.5 / self.l2,
        )
        self.low = tuple(params.stroke_low.tolist())
        self.high = tuple(params.stroke_high.tolist())
        p = params
        self.limits = JointLimits(
            *(float(v) for v in (p.theta12_limit, p.theta3_min, p.theta3_max, p.theta45_limit)),
            float(p.theta6_min),
            float(p.theta6_max),
            float(p.leg_u_limit),
            (float(p.sph13_cone_limit),) * 3 + (float(p.sph45_cone_limit),) * 2,
        )


#: The :class:`KinematicConstants` of a :class:`Params` (cached by identity).
constants = per_params_cache(KinematicConstants)
