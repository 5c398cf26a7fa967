"""The geometric-constraint (GC) equations of the two parallel mechanisms and Newton's
method on them, and the initial values from the simplified DPRA (paper section 3).

For each leg the GC equation is ``cf_i = L(d_i)^2 - L_i^2`` (m^2) with ``d_i`` the leg
vector of :func:`~dpra_pin.kinematics.geometry.leg_vectors`,
``L(d)^2 = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2`` (Eq. 12-13 and 17, in the form of
docs/geometry.md) and ``L_i`` the true length (the actuator reading plus the leg's
offset). The equations are written for general anchors (:class:`~.constants.FirstLeg`,
:class:`~.constants.SecondLeg`: the drawing plus the calibration deviations, in no plane
and with no symmetry); the drawing's symmetric design is one case of them. Each leg
vector is evaluated in the frame where it costs least: {1} = Rx(t1) for legs 1-3 and
{4} = {2} Ry(t4) for legs 4-5 (a rotation about x leaves ``L(d)`` unchanged), so that
each iteration needs four sines and cosines and one square root per leg. Their Jacobians
are analytic. :func:`iterate_first` and :func:`iterate_second` hold them, each inside
its mechanism's Newton iteration (Eq. 18): the one place where each mechanism's
equations are written, run with floats by the scalar solver and with arrays by the batch
solver, stepped once by :func:`gc_first` / :func:`gc_second` and by the line-search
fallback (:class:`~.newton.Probe`). Each function takes the namespace ``xp`` of
:mod:`.xp`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..params import Params
from ..validation import as_vector
from .constants import KinematicConstants, constants
from .linalg import inverse2, inverse3
from .newton import MAX_STEP, Probe
from .xp import SCALAR

__all__ = [
    "FIRST",
    "SECOND",
    "Mechanism",
    "first_initial",
    "gc_first",
    "gc_second",
    "initial_first",
    "initial_second",
    "iterate_first",
    "iterate_second",
    "second_initial",
]

_HALF_PI = 0.5 * math.pi


def iterate_first(xp, k: KinematicConstants, x: Sequence, Lsq: Sequence, newton, stop):
    """Newton's method (Eq. 18) on the GC equations of the first mechanism, from
    ``X1 = x = (t1, t2, t3)`` until the stop record says so.

    For each of legs 1-3, ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - L_i^2``
    (Eq. 12-13) with the leg vector ``d`` of
    :func:`~dpra_pin.kinematics.geometry.leg_vectors` taken in the frame {1} = Rx(t1),
    where it is ``d' = v - Rx(t1)^T B_i`` (the same lengths: Rx turns about x): the
    anchor ``P_i`` in {1} is ``v = (v_x, p_y, cp + h)`` with ``a = t3 + p_z``,
    ``v_x = a s2 + p_x c2``, ``h = a c2 - p_x s2``, and ``B_i`` in {1} is
    ``(B_x, beta_y, beta_z) = (B_x, c1 B_y + s1 B_z, c1 B_z - s1 B_y)``. With
    ``r = |(d'_y, d'_z)|``, ``e = r - cp`` and ``g = 2 e / r``:
    ``d cf / d t1 = g (d'_z beta_y - d'_y beta_z)``, ``d cf / d t2 = 2 d_x h - g v_x d'_z``,
    ``d cf / d t3 = 2 d_x s2 + g c2 d'_z``. The anchors are general points (no symmetry,
    not in the ``z = 0`` planes): the three legs run through the same formulas, one line
    per formula.

    Args:
        xp: Function namespace (floats or arrays of N samples).
        k: The constants of the parameters.
        x: The starting point ``(t1, t2, t3)`` (rad, rad, m).
        Lsq: The squared true leg lengths ``L1^2, L2^2, L3^2`` (m^2): each reading plus
            its offset, squared.
        newton: ``False``: the paper's constant matrix ``M = J(X^0)^-1``; ``True``: full
            Newton, ``M = J(X)^-1`` at every step.
        stop: A stop record of :mod:`.newton` (``tol``, ``max_iter``, ``every_step``
            and ``settle``), which receives each step that may end the iteration
            (:func:`~.newton.step_ends`, or every step if ``every_step``):
            ``settle(iteration, |step|, |previous step|, F, X after the step, J)`` with
            ``F`` (m^2) and the row-major ``J = dF/dX1`` (m^2/rad, m) at the point the
            step was taken from (for the paper's method, ``J(X^0)``). Its verdict:
            ``True`` stops, ``False`` goes on, anything else is a selector: the
            iteration goes on with ``v[verdict]`` of its state, in this order ``X``,
            ``Lsq``, the step size, ``M`` (numpy: the rows still open; the C generator,
            :mod:`dpra_pin.codegen.functions`: the inputs of the next traced step).

    Returns:
        ``stop``.
    """
    t1, t2, t3 = x
    q1, q2, q3 = Lsq
    (px1, py1, pz1, Bx1, By1, Bz1), (px2, py2, pz2, Bx2, By2, Bz2), leg3 = k.legs_first
    px3, py3, pz3, Bx3, By3, Bz3 = leg3
    cp = k.cp
    sin, cos, sqrt = xp.sin, xp.cos, xp.sqrt
    tol, every, settle = stop.tol, stop.every_step, stop.settle
    prev = MAX_STEP  # the first step has no predecessor: take the largest allowed
    jacobian = True
    for it in range(1, stop.max_iter + 1):
        s1 = sin(t1)
        c1 = cos(t1)
        s2 = sin(t2)
        c2 = cos(t2)
        # each line: one formula for legs 1, 2, 3 (a loop over the legs costs 1.5-1.9x
        # the time of these lines with floats: docs/calibration.md)
        a1, a2, a3 = t3 + pz1, t3 + pz2, t3 + pz3
        vx1, vx2, vx3 = a1 * s2 + px1 * c2, a2 * s2 + px2 * c2, a3 * s2 + px3 * c2
        h1, h2, h3 = a1 * c2 - px1 * s2, a2 * c2 - px2 * s2, a3 * c2 - px3 * s2
        by1, by2, by3 = c1 * By1 + s1 * Bz1, c1 * By2 + s1 * Bz2, c1 * By3 + s1 * Bz3
        bz1, bz2, bz3 = c1 * Bz1 - s1 * By1, c1 * Bz2 - s1 * By2, c1 * Bz3 - s1 * By3
        dx1, dx2, dx3 = vx1 - Bx1, vx2 - Bx2, vx3 - Bx3
        dy1, dy2, dy3 = py1 - by1, py2 - by2, py3 - by3
        dz1, dz2, dz3 = h1 + cp - bz1, h2 + cp - bz2, h3 + cp - bz3
        r1 = sqrt(dy1 * dy1 + dz1 * dz1)
        r2 = sqrt(dy2 * dy2 + dz2 * dz2)
        r3 = sqrt(dy3 * dy3 + dz3 * dz3)
        e1, e2, e3 = r1 - cp, r2 - cp, r3 - cp
        f1, f2, f3 = dx1 * dx1 + e1 * e1 - q1, dx2 * dx2 + e2 * e2 - q2, dx3 * dx3 + e3 * e3 - q3
        if jacobian:  # the first step, and every step of full Newton
            g1, g2, g3 = 2.0 * e1 / r1, 2.0 * e2 / r2, 2.0 * e3 / r3
            w1, w2, w3 = g1 * dz1, g2 * dz2, g3 * dz3
            u1, u2, u3 = 2.0 * dx1, 2.0 * dx2, 2.0 * dx3
            J = (
                g1 * (dz1 * by1 - dy1 * bz1),
                u1 * h1 - vx1 * w1,
                u1 * s2 + c2 * w1,
                g2 * (dz2 * by2 - dy2 * bz2),
                u2 * h2 - vx2 * w2,
                u2 * s2 + c2 * w2,
                g3 * (dz3 * by3 - dy3 * bz3),
                u3 * h3 - vx3 * w3,
                u3 * s2 + c2 * w3,
            )
            m11, m12, m13, m21, m22, m23, m31, m32, m33 = inverse3(xp, J)
        d1 = m11 * f1 + m12 * f2 + m13 * f3
        d2 = m21 * f1 + m22 * f2 + m23 * f3
        d3 = m31 * f1 + m32 * f2 + m33 * f3
        t1, t2, t3 = t1 - d1, t2 - d2, t3 - d3
        size = sqrt(d1 * d1 + d2 * d2 + d3 * d3)
        if every or size <= tol or size * size <= tol * (prev - size) or not size < MAX_STEP:
            verdict = settle(it, size, prev, (f1, f2, f3), (t1, t2, t3), J)
            if verdict is True:
                break
            if verdict is not False:  # arrays: go on with the rows still open
                t1, t2, t3, q1, q2, q3, size = (v[verdict] for v in (t1, t2, t3, q1, q2, q3, size))
                m11, m12, m13, m21, m22, m23, m31, m32, m33 = (
                    v[verdict] for v in (m11, m12, m13, m21, m22, m23, m31, m32, m33)
                )
        prev = size
        jacobian = newton
    return stop


def iterate_second(xp, k: KinematicConstants, x: Sequence, Lsq: Sequence, newton, stop):
    """Newton's method (Eq. 18) on the GC equations of the second mechanism, from
    ``X2 = x = (t4, t5)``, as :func:`iterate_first` (2x2 ``J`` in m^2/rad).

    Everything is in {2}, so neither ``t1..t3`` nor ``h2`` enters (Eq. 14-16). The leg
    vector is taken in the frame {4} = {2} Ry(t4) at O5, where it is
    ``d' = u - Rx(t5) p_i`` (the same lengths as in {5}): ``u = Ry(t4)^T (b_i - l2 ez) -
    cp ez = (u_x, b_y, u_z)`` with ``l = l2 - b_z``, ``u_x = c4 b_x + s4 l``,
    ``u_z = s4 b_x - c4 l - cp``, and ``Rx(t5) p_i = (p_x, c5 p_y - s5 p_z, s5 p_y + c5
    p_z) = (p_x, q_y, q_z)``. With ``g = 2 (r - cp) / r``:
    ``d cf / d t4 = -2 d_x (u_z + cp) + g u_x d'_z``,
    ``d cf / d t5 = g (d'_y q_z - d'_z q_y)``.
    """
    t4, t5 = x
    q4, q5 = Lsq
    (bx4, by4, bz4, px4, py4, pz4), (bx5, by5, bz5, px5, py5, pz5) = k.legs_second
    cp = k.cp
    l4, l5 = k.l2 - bz4, k.l2 - bz5
    sin, cos, sqrt = xp.sin, xp.cos, xp.sqrt
    tol, every, settle = stop.tol, stop.every_step, stop.settle
    prev = MAX_STEP  # the first step has no predecessor: take the largest allowed
    jacobian = True
    for it in range(1, stop.max_iter + 1):
        s4 = sin(t4)
        c4 = cos(t4)
        s5 = sin(t5)
        c5 = cos(t5)
        # each line: one formula for legs 4 and 5 (as in iterate_first)
        ux4, ux5 = c4 * bx4 + s4 * l4, c4 * bx5 + s4 * l5
        uz4, uz5 = s4 * bx4 - c4 * l4 - cp, s4 * bx5 - c4 * l5 - cp
        qy4, qy5 = c5 * py4 - s5 * pz4, c5 * py5 - s5 * pz5
        qz4, qz5 = s5 * py4 + c5 * pz4, s5 * py5 + c5 * pz5
        dx4, dx5 = ux4 - px4, ux5 - px5
        dy4, dy5 = by4 - qy4, by5 - qy5
        dz4, dz5 = uz4 - qz4, uz5 - qz5
        r4 = sqrt(dy4 * dy4 + dz4 * dz4)
        r5 = sqrt(dy5 * dy5 + dz5 * dz5)
        e4, e5 = r4 - cp, r5 - cp
        f4, f5 = dx4 * dx4 + e4 * e4 - q4, dx5 * dx5 + e5 * e5 - q5
        if jacobian:  # the first step, and every step of full Newton
            g4, g5 = 2.0 * e4 / r4, 2.0 * e5 / r5
            J = (
                g4 * ux4 * dz4 - 2.0 * dx4 * (uz4 + cp),
                g4 * (dy4 * qz4 - dz4 * qy4),
                g5 * ux5 * dz5 - 2.0 * dx5 * (uz5 + cp),
                g5 * (dy5 * qz5 - dz5 * qy5),
            )
            m11, m12, m21, m22 = inverse2(xp, J)
        d4 = m11 * f4 + m12 * f5
        d5 = m21 * f4 + m22 * f5
        t4, t5 = t4 - d4, t5 - d5
        size = sqrt(d4 * d4 + d5 * d5)
        if every or size <= tol or size * size <= tol * (prev - size) or not size < MAX_STEP:
            verdict = settle(it, size, prev, (f4, f5), (t4, t5), J)
            if verdict is True:
                break
            if verdict is not False:  # arrays: go on with the rows still open
                t4, t5, q4, q5, size = (v[verdict] for v in (t4, t5, q4, q5, size))
                m11, m12, m21, m22 = (v[verdict] for v in (m11, m12, m21, m22))
        prev = size
        jacobian = newton
    return stop


def first_initial(xp, k: KinematicConstants, L1, L2, L3) -> tuple:
    """``X1^0 = (t1, t2, t3)`` from the simplified DPRA (``cp = rP1 = 0``, Eq. 13').

    All three legs then meet at ``O3 = t3 (s2, -s1 c2, c1 c2)`` and the GC equations are
    three spheres ``|O3 - B_i| = L_i`` (the true lengths) centred in the plane ``z = 0``
    (the base anchors' ``z`` deviations are ignored). Subtracting sphere 3 from spheres 1
    and 2 leaves the 2x2 linear system of
    :class:`~dpra_pin.kinematics.constants.FirstSimplified` (its inverse is a constant);
    then ``z = +sqrt(L_3^2 - |(x, y) - B_3|^2)`` (1 micrometre if the spheres do not meet
    above the base), ``t3 = |O3|``, ``t2 = asin(x / t3)``, ``t1 = atan2(-y, z)``.
    """
    s = k.simplified_first
    q3 = L3 * L3
    r1 = L1 * L1 - q3 - s.bb1
    r2 = L2 * L2 - q3 - s.bb2
    x = s.i11 * r1 + s.i12 * r2
    y = s.i21 * r1 + s.i22 * r2
    ex, ey = x - s.B3x, y - s.B3y
    z2 = q3 - ex * ex - ey * ey
    z = xp.sqrt(xp.maximum(z2, 1e-12))  # 1e-6 where the spheres do not meet above
    t3 = xp.sqrt(x * x + y * y + z * z)
    return xp.atan2(-y, z), xp.asin(x / t3), t3


def second_initial(xp, k: KinematicConstants, L4, L5) -> tuple:
    """``X2^0 = (t4, t5)`` from the simplified DPRA (``cp = rB2 = 0``, Eq. 17').

    Legs 4-5 then end at ``O2`` and ``L_i^2 = l2^2 + |p_i|^2 - 2 l2 (p_x s4 - p_y c4 s5)``
    (the true lengths; the platform anchors' ``z`` deviations are ignored), linear in
    ``(s4, c4 s5)`` (:class:`~dpra_pin.kinematics.constants.SecondSimplified`). With the
    drawing's ``p = rP2 (c(zeta2), +-s(zeta2))`` it is the paper's ``L_i^2 = l2^2 + rP2^2
    + 2 l2 rP2 (-s4 c(zeta2) +- c4 s5 s(zeta2))``. The sines are clipped to [-1, 1] and
    ``|t4|, |t5| < 90 deg``.
    """
    s = k.simplified_second
    A4 = (s.k4 - L4 * L4) * s.h
    A5 = (s.k5 - L5 * L5) * s.h
    s4 = xp.clip(s.i11 * A4 + s.i12 * A5, -1.0, 1.0)
    c4s5 = s.i21 * A4 + s.i22 * A5
    c4 = xp.sqrt(1.0 - s4 * s4)
    ok = c4 > 1e-12
    s5 = xp.where(ok, c4s5 / xp.where(ok, c4, 1.0), 0.0)
    return xp.asin(s4), xp.asin(xp.clip(s5, -1.0, 1.0))


@dataclass(frozen=True, eq=False)
class Mechanism:
    """What the solvers need of one parallel mechanism.

    Attributes:
        name: ``"first"`` (legs 1-3, ``X1 = (t1, t2, t3)``) or ``"second"`` (legs 4-5,
            ``X2 = (t4, t5)``).
        size: Number of unknowns (3 or 2).
        legs: Its slice of ``a``.
        iterate: ``(xp, k, x, Lsq, newton, stop) -> stop``, Newton's method on its GC
            equations (:func:`iterate_first`, :func:`iterate_second`).
        initial: ``(xp, k, *L) -> X^0`` from the simplified DPRA.
    """

    name: str
    size: int
    legs: slice
    iterate: Callable
    initial: Callable

    def valid(self, x: Sequence[float]) -> bool:
        """Inside the joint ranges that make the solution unique: ``|t1|, |t2| < 90 deg``
        and ``t3 > 0`` (first), ``|t4|, |t5| < 90 deg`` (second)."""
        ok = -_HALF_PI < x[0] < _HALF_PI and -_HALF_PI < x[1] < _HALF_PI
        return ok and (self.size == 2 or x[2] > 0.0)


FIRST = Mechanism("first", 3, slice(0, 3), iterate_first, first_initial)
SECOND = Mechanism("second", 2, slice(3, 5), iterate_second, second_initial)


def gc_first(
    params: Params, x1: Sequence[float] | np.ndarray, L123: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GC equations of the first parallel mechanism and their Jacobian (Eq. 9-13).

    ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - (L_i + o_i)^2`` for ``i = 1, 2, 3``
    with ``d = P_i - B_i`` in {0} (Eq. 12-13: ``sb_i = d_x``, ``cb_i = sqrt(ss_i^2 +
    cc_i^2) - cp``, the positive root) and ``o_i`` the leg's offset (``leg{i}_offset``);
    see :func:`iterate_first`.

    Args:
        params: Design parameters.
        x1: ``X1 = (t1, t2, t3)`` (rad, rad, m).
        L123: Leg lengths ``L1, L2, L3`` as the actuators read them (m).

    Returns:
        ``F`` shape (3,) (m^2) and ``J = dF/dX1`` shape (3, 3) (m^2/rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    x = as_vector(x1, 3, "x1").tolist()
    k = constants(params)
    L = as_vector(L123, 3, "L123") + k.offsets[:3]
    probe = iterate_first(SCALAR, k, x, (L * L).tolist(), True, Probe())
    return np.array(probe.F), np.array(probe.J).reshape(3, 3)


def gc_second(
    params: Params, x2: Sequence[float] | np.ndarray, L45: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GC equations of the second parallel mechanism and their Jacobian (Eq. 14-17).

    Written in {2}, so they depend neither on ``t1..t3`` nor on ``h2``: ``O5 = l2 ez +
    Ry(t4) cp ez``, ``R_2^5 = Ry(t4) Rx(t5)`` (Eq. 14) and ``d = R_2^5^T (b_i - O5) -
    p_i`` (Eq. 16); see :func:`iterate_second`. ``L45`` are the readings, as for
    :func:`gc_first`.

    Returns:
        ``F`` shape (2,) (m^2) and ``J = dF/dX2`` shape (2, 2) (m^2/rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    x = as_vector(x2, 2, "x2").tolist()
    k = constants(params)
    L = as_vector(L45, 2, "L45") + k.offsets[3:]
    probe = iterate_second(SCALAR, k, x, (L * L).tolist(), True, Probe())
    return np.array(probe.F), np.array(probe.J).reshape(2, 2)


def initial_first(params: Params, L123: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X1 = (t1, t2, t3)`` from the simplified DPRA (Eq. 13').

    See :func:`first_initial`; ``cp``, ``rP1``, ``rB2`` and the anchors' deviations out
    of the ``z = 0`` planes are ignored. ``L123`` are the readings (the offsets are
    added).

    Returns:
        ``(t1, t2, t3)``, shape (3,) (rad, rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = constants(params)
    L = (as_vector(L123, 3, "L123") + k.offsets[:3]).tolist()
    return np.array(first_initial(SCALAR, k, *L))


def initial_second(params: Params, L45: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X2 = (t4, t5)`` from the simplified DPRA (Eq. 17').

    See :func:`second_initial`; ``cp``, ``rB2`` (the base anchors) and the platform
    anchors' deviations out of the ``z = 0`` plane are ignored. ``L45`` are the readings.

    Returns:
        ``(t4, t5)``, shape (2,) (rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    k = constants(params)
    L = (as_vector(L45, 2, "L45") + k.offsets[3:]).tolist()
    return np.array(second_initial(SCALAR, k, *L))
