"""The geometric-constraint (GC) equations of the two parallel mechanisms and Newton's
method on them, and the initial values from the simplified DPRA (paper section 3).

For each leg the GC equation is ``cf_i = L(d_i)^2 - L_i^2`` (m^2) with ``d_i`` the leg
vector of :func:`~dpra_pin.kinematics.geometry.leg_vectors` and
``L(d)^2 = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2`` (Eq. 12-13 and 17, in the form of
docs/geometry.md). The two mechanisms are written out with the mirror symmetry of their
anchors (legs 1 and 2 are mirror images in the x-z plane and leg 3 lies on the x axis;
legs 4 and 5 are mirror images), so that legs of a pair share their terms; their
Jacobians are analytic. :func:`iterate_first` and :func:`iterate_second` hold them, each
inside its mechanism's Newton iteration (Eq. 18): the one place where each mechanism's
equations are written, run with floats by the scalar solver and with arrays by the
batch solver, stepped once by :func:`gc_first` / :func:`gc_second` and by the
line-search fallback (:class:`~.newton.Probe`). Each function takes the namespace ``xp``
of :mod:`.xp`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..params import Params
from ..validation import as_vector
from .geometry import KinematicConstants, constants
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

    ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - L_i^2`` (Eq. 12-13). With
    ``v = (t3 s2 + c2 p_x, p_y, cp + t3 c2 - s2 p_x)`` the anchor ``P_i`` in {1} (so
    ``d = Rx(t1) v - B_i``, :func:`~dpra_pin.kinematics.geometry.leg_vectors`),
    ``|(d_y, d_z)|^2 = K + v_z^2 - G c1 +- H s1 v_z`` for legs 1 and 2 (shared ``v_z``,
    ``d_x``; ``K, G, H`` of :class:`~dpra_pin.kinematics.geometry.KinematicConstants`)
    and ``v_z^2`` for leg 3. With ``r = |(d_y, d_z)|``, ``e = r - cp``, ``g = 2 e / r``
    and ``w = v_z + s1 B_y``: ``d cf / d t1 = g d_z B_y``,
    ``d cf / d t2 = 2 d_x (t3 c2 - s2 p_x) - g v_x w``, ``d cf / d t3 = 2 d_x s2 + g c2 w``.

    Args:
        xp: Function namespace (floats or arrays of N samples).
        k: The constants of the parameters.
        x: The starting point ``(t1, t2, t3)`` (rad, rad, m).
        Lsq: The squared leg lengths ``L1^2, L2^2, L3^2`` (m^2).
        newton: ``False``: the paper's constant matrix ``M = J(X^0)^-1``; ``True``: full
            Newton, ``M = J(X)^-1`` at every step.
        stop: A stop record of :mod:`.newton` (``tol``, ``max_iter``, ``ends`` and
            ``settle``), which receives each step that ``ends(|step|, |previous
            step|, tol)``: ``settle(iteration, |step|, |previous step|, F, X after the
            step, J)``
            with ``F`` (m^2) and the row-major ``J = dF/dX1`` (m^2/rad, m) at the
            point the step was taken from (for the paper's method, ``J(X^0)``).

    Returns:
        ``stop``.
    """
    t1, t2, t3 = x
    q1, q2, q3 = Lsq
    cp, px, Bx, py, By, K, G, H, p3x, B3x = k.first
    sin, cos, sqrt = xp.sin, xp.cos, xp.sqrt
    tol, ends, settle = stop.tol, stop.ends, stop.settle
    prev = MAX_STEP  # the first step has no predecessor: take the largest allowed
    jacobian = True
    for it in range(1, stop.max_iter + 1):
        s1 = sin(t1)
        c1 = cos(t1)
        s2 = sin(t2)
        c2 = cos(t2)
        a = t3 * s2
        tc = t3 * c2
        b = cp + tc
        vx = a + c2 * px
        vz = b - s2 * px
        dx = vx - Bx
        u = K + vz * vz - G * c1
        w = H * s1 * vz
        vx3 = a + c2 * p3x
        vz3 = b - s2 * p3x
        dx3 = vx3 - B3x
        r1 = sqrt(u + w)
        r2 = sqrt(u - w)
        r3 = abs(vz3)
        e1, e2, e3 = r1 - cp, r2 - cp, r3 - cp
        dd = dx * dx
        f1, f2, f3 = dd + e1 * e1 - q1, dd + e2 * e2 - q2, dx3 * dx3 + e3 * e3 - q3
        if jacobian:  # the first step, and every step of full Newton
            A2, A3 = 2.0 * dx * (tc - s2 * px), 2.0 * dx * s2
            g1, g2, g3 = 2.0 * e1 / r1, 2.0 * e2 / r2, 2.0 * e3 / r3
            s1By, s1py, c1vz = s1 * By, s1 * py, c1 * vz
            w1, w2, w3 = g1 * (vz + s1By), g2 * (vz - s1By), g3 * vz3
            J = (
                g1 * (s1py + c1vz) * By,
                A2 - vx * w1,
                A3 + c2 * w1,
                g2 * (s1py - c1vz) * By,
                A2 - vx * w2,
                A3 + c2 * w2,
                0.0 * s1,
                2.0 * dx3 * (tc - s2 * p3x) - vx3 * w3,
                2.0 * dx3 * s2 + c2 * w3,
            )
            m11, m12, m13, m21, m22, m23, m31, m32, m33 = inverse3(xp, J)
        d1 = m11 * f1 + m12 * f2 + m13 * f3
        d2 = m21 * f1 + m22 * f2 + m23 * f3
        d3 = m31 * f1 + m32 * f2 + m33 * f3
        t1, t2, t3 = t1 - d1, t2 - d2, t3 - d3
        size = sqrt(d1 * d1 + d2 * d2 + d3 * d3)
        if ends(size, prev, tol):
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

    Everything is in {2}, so neither ``t1..t3`` nor ``h2`` enters: with
    ``u = Ry(t4)^T (b_i - O5) = (c4 b_x + l2 s4, b_y, s4 b_x - cp - l2 c4)`` and
    ``d = Rx(t5)^T u - p_i`` (Eq. 14-16), ``|(d_y, d_z)|^2 = K + u_z^2 - G c5 -+ H s5 u_z``
    for legs 4 and 5 (shared ``u_z``, ``d_x``). With ``g = 2 (r - cp) / r``:
    ``d cf / d t4 = 2 d_x (l2 c4 - s4 b_x) + g u_x (u_z -+ s5 p_y)``,
    ``d cf / d t5 = -+ g d_z p_y``.
    """
    t4, t5 = x
    q4, q5 = Lsq
    l2, cp, bx, by, px, py, K, G, H = k.second
    sin, cos, sqrt = xp.sin, xp.cos, xp.sqrt
    tol, ends, settle = stop.tol, stop.ends, stop.settle
    prev = MAX_STEP  # the first step has no predecessor: take the largest allowed
    jacobian = True
    for it in range(1, stop.max_iter + 1):
        s4 = sin(t4)
        c4 = cos(t4)
        s5 = sin(t5)
        c5 = cos(t5)
        ux = c4 * bx + l2 * s4
        uz = s4 * bx - (cp + l2 * c4)
        dx = ux - px
        u = K + uz * uz - G * c5
        w = H * s5 * uz
        r4 = sqrt(u - w)
        r5 = sqrt(u + w)
        e4, e5 = r4 - cp, r5 - cp
        dd = dx * dx
        f4, f5 = dd + e4 * e4 - q4, dd + e5 * e5 - q5
        if jacobian:  # the first step, and every step of full Newton
            A1 = 2.0 * dx * (l2 * c4 - s4 * bx)
            g4, g5 = 2.0 * e4 / r4, 2.0 * e5 / r5
            c5uz, s5by, s5py = c5 * uz, s5 * by, s5 * py
            J = (
                A1 + g4 * ux * (uz - s5py),
                -g4 * (c5uz - s5by) * py,
                A1 + g5 * ux * (uz + s5py),
                g5 * (c5uz + s5by) * py,
            )
            m11, m12, m21, m22 = inverse2(xp, J)
        d4 = m11 * f4 + m12 * f5
        d5 = m21 * f4 + m22 * f5
        t4, t5 = t4 - d4, t5 - d5
        size = sqrt(d4 * d4 + d5 * d5)
        if ends(size, prev, tol):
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
    three spheres ``|O3 - B_i| = L_i`` centred in the plane ``z = 0``. Subtracting sphere 3
    from spheres 1 and 2 leaves the 2x2 linear system
    ``2 (B_3 - B_i) . (x, y) = L_i^2 - L_3^2 - |B_i|^2 + |B_3|^2`` (its inverse is a
    constant); then ``z = +sqrt(L_3^2 - |(x, y) - B_3|^2)`` (1 micrometre if the spheres
    do not meet above the base), ``t3 = |O3|``, ``t2 = asin(x / t3)``,
    ``t1 = atan2(-y, z)``.
    """
    i11, i12, i21, i22, bb1, bb2, B3x, B3y = k.init1
    q3 = L3 * L3
    r1 = L1 * L1 - q3 - bb1
    r2 = L2 * L2 - q3 - bb2
    x = i11 * r1 + i12 * r2
    y = i21 * r1 + i22 * r2
    ex, ey = x - B3x, y - B3y
    z2 = q3 - ex * ex - ey * ey
    z = xp.sqrt(xp.maximum(z2, 1e-12))  # 1e-6 where the spheres do not meet above
    t3 = xp.sqrt(x * x + y * y + z * z)
    return xp.atan2(-y, z), xp.asin(x / t3), t3


def second_initial(xp, k: KinematicConstants, L4, L5) -> tuple:
    """``X2^0 = (t4, t5)`` from the simplified DPRA (``cp = rB2 = 0``, Eq. 17').

    Legs 4-5 then end at ``O2`` and ``L_i^2 = l2^2 + rP2^2 + 2 l2 rP2 (-s4 c(zeta2) +-
    c4 s5 s(zeta2))``, ``+`` for leg 4: with ``A_i = (L_i^2 - l2^2 - rP2^2) / (2 l2 rP2)``,
    ``s4 = -(A_4 + A_5) / (2 c(zeta2))`` and ``c4 s5 = (A_4 - A_5) / (2 s(zeta2))``; the
    sines are clipped to [-1, 1] and ``|t4|, |t5| < 90 deg``.
    """
    c0, c1, cz, sz = k.init2
    A4 = (L4 * L4 - c0) / c1
    A5 = (L5 * L5 - c0) / c1
    s4 = xp.clip(-(A4 + A5) / (2.0 * cz), -1.0, 1.0)
    c4 = xp.sqrt(1.0 - s4 * s4)
    ok = c4 > 1e-12
    s5 = xp.where(ok, (A4 - A5) / (2.0 * sz * xp.where(ok, c4, 1.0)), 0.0)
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

    ``cf_i = d_x^2 + (sqrt(d_y^2 + d_z^2) - cp)^2 - L_i^2`` for ``i = 1, 2, 3`` with
    ``d = P_i - B_i`` in {0} (Eq. 12-13: ``sb_i = d_x``, ``cb_i = sqrt(ss_i^2 + cc_i^2) -
    cp``, the positive root); see :func:`iterate_first`.

    Args:
        params: Design parameters.
        x1: ``X1 = (t1, t2, t3)`` (rad, rad, m).
        L123: Leg lengths ``L1, L2, L3`` (m).

    Returns:
        ``F`` shape (3,) (m^2) and ``J = dF/dX1`` shape (3, 3) (m^2/rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    x = as_vector(x1, 3, "x1").tolist()
    L = as_vector(L123, 3, "L123")
    probe = iterate_first(SCALAR, constants(params), x, (L * L).tolist(), True, Probe())
    return np.array(probe.F), np.array(probe.J).reshape(3, 3)


def gc_second(
    params: Params, x2: Sequence[float] | np.ndarray, L45: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """GC equations of the second parallel mechanism and their Jacobian (Eq. 14-17).

    Written in {2}, so they depend neither on ``t1..t3`` nor on ``h2``: ``O5 = l2 ez +
    Ry(t4) cp ez``, ``R_2^5 = Ry(t4) Rx(t5)`` (Eq. 14) and ``d = R_2^5^T (b_i - O5) -
    p_i`` (Eq. 16); see :func:`iterate_second`.

    Returns:
        ``F`` shape (2,) (m^2) and ``J = dF/dX2`` shape (2, 2) (m^2/rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    x = as_vector(x2, 2, "x2").tolist()
    L = as_vector(L45, 2, "L45")
    probe = iterate_second(SCALAR, constants(params), x, (L * L).tolist(), True, Probe())
    return np.array(probe.F), np.array(probe.J).reshape(2, 2)


def initial_first(params: Params, L123: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X1 = (t1, t2, t3)`` from the simplified DPRA (Eq. 13').

    See :func:`first_initial`; ``cp``, ``rP1`` and ``rB2`` are ignored.

    Returns:
        ``(t1, t2, t3)``, shape (3,) (rad, rad, m).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    L = as_vector(L123, 3, "L123").tolist()
    return np.array(first_initial(SCALAR, constants(params), *L))


def initial_second(params: Params, L45: Sequence[float] | np.ndarray) -> np.ndarray:
    """Initial value of ``X2 = (t4, t5)`` from the simplified DPRA (Eq. 17').

    See :func:`second_initial`; ``cp`` and ``rB2`` are ignored.

    Returns:
        ``(t4, t5)``, shape (2,) (rad).

    Raises:
        InputError: Wrong shape or non-finite input.
    """
    L = as_vector(L45, 2, "L45").tolist()
    return np.array(second_initial(SCALAR, constants(params), *L))
