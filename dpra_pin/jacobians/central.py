"""The central-axis Jacobian ``J_c`` (paper Eq. 21) and its inverse in closed form
(step 4 of Table 1).

The columns of ``J_c`` are the motor vectors of the six central joints: tool twists
``(v_O6, w)`` in world axes, linear first, for unit joint rates. In the frame {1} =
Rx(theta1) of the first joint the chain up to O5 is planar
(:func:`~dpra_pin.kinematics.geometry.chain_points`), which makes ``J_c^-1`` a
triangular sequence of 1x1 and 2x2 solves (:func:`jc_inverse_rows`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import SingularityError
from ..kinematics.geometry import KinematicConstants, chain_points, constants
from ..kinematics.xp import SCALAR
from ..params import Params
from ..validation import DEFAULT_THRESHOLD, check_threshold, require_conditioned, theta_list
from .common import condition_1

__all__ = [
    "central_inverse",
    "central_inverse_terms",
    "central_jacobian",
    "central_jacobian_inverse",
    "central_terms",
    "jc_columns",
    "jc_inverse_rows",
]


def central_terms(xp, k: KinematicConstants, t: list) -> tuple:
    """Scalars of the central axis in the frame {1} = Rx(t1) of the theta1 joint:
    ``(c1, s1, c2, s2, c_b, s_b, c5, s5, rho, O5'_x, O5'_z)``.

    In {1} the whole chain up to O5 lies in the x-z plane:
    ``O5' = (rho s2 + cp s_b, 0, cp + rho c2 + cp c_b)`` with ``rho = t3 + h2 + l2`` and
    ``b = t2 + t4``; the axes are ``x0``, ``y`` (theta2 and theta4), ``z3 = (s2, 0, c2)``,
    ``x4 = (c_b, 0, -s_b)`` (theta5) and ``z5 = (c5 s_b, -s5, c5 c_b)`` (theta6).
    """
    sin, cos = xp.sin, xp.cos
    t1, t2, t3, t4, t5 = t[0], t[1], t[2], t[3], t[4]
    b = t2 + t4
    c2, s2, cb, sb = cos(t2), sin(t2), cos(b), sin(b)
    x5, z5 = chain_points(k, s2, c2, sb, cb, t3)[4:]
    return cos(t1), sin(t1), c2, s2, cb, sb, cos(t5), sin(t5), t3 + k.rho0, x5, z5


def jc_inverse_rows(k: KinematicConstants, q: tuple) -> tuple:
    """The six rows of ``J_c^-1`` (functionals of the twist ``(v_O6, w)``), closed form.

    With primes for {1} components: ``v5 = v - d6 w x z5`` is the velocity of O5, on the
    theta5 and theta6 axes. In {1} the joint twists give

    * ``v5'_y = -O5'_z th1'`` (only theta1 moves O5 out of the x-z plane of {1}),
    * ``w'_x = th1' + c_b th5' + c5 s_b th6'``, ``w'_z = -s_b th5' + c5 c_b th6'``,
      ``w'_y = sigma - s5 th6'`` with ``sigma = th2' + th4'``,
    * ``(v5'_x, v5'_z) = rho (c2, -s2) th2' + (s2, c2) th3' + cp (c_b, -s_b) sigma``,

    a triangular system: ``th1'``, then ``(th5', th6')`` (determinant ``c5``), ``sigma``,
    ``(th2', th3')`` (determinant ``rho``), ``th4' = sigma - th2'``. It is singular only at
    ``O5'_z = 0``, ``c5 = 0`` (theta5 = +-90 deg) or ``rho = 0``: there the divisions raise
    ``ZeroDivisionError`` with floats (and give inf or NaN in the C kernel).
    """
    c1, s1, c2, s2, cb, sb, c5, s5, rho, _, wz = q
    cp, d6 = k.cp, k.d6
    zx, zy, zz = c5 * sb, -s5, c5 * cb
    iw = 1.0 / wz
    f = d6 * iw
    g = zx * f
    # th1' = -v5'_y / O5'_z; entry 0 (v_x) of X1, X5, X6, sigma is zero
    a1, a2, a3, a4, a5 = -c1 * iw, -s1 * iw, -zz * f, -g * s1, g * c1
    # u = w'_x - th1'
    u1, u2, u3, u4, u5 = -a1, -a2, 1.0 - a3, -a4, -a5
    # th5' = c_b u - s_b w'_z, th6' = (s_b u + c_b w'_z) / c5, w'_z = (0, 0, 0, 0, -s1, c1)
    e1, e2, e3, e4, e5 = cb * u1, cb * u2, cb * u3, cb * u4 + sb * s1, cb * u5 - sb * c1
    i5 = 1.0 / c5
    f1, f2, f3 = sb * u1 * i5, sb * u2 * i5, sb * u3 * i5
    f4, f5 = (sb * u4 - cb * s1) * i5, (sb * u5 + cb * c1) * i5
    # sigma = w'_y + s5 th6', w'_y = (0, 0, 0, 0, c1, s1)
    g1, g2, g3, g4, g5 = s5 * f1, s5 * f2, s5 * f3, c1 + s5 * f4, s1 + s5 * f5
    # x = v5'_x - cp c_b sigma, z = v5'_z + cp s_b sigma
    kc, ks, dz = cp * cb, cp * sb, d6 * zx
    h1, h2, h3 = -kc * g1, -kc * g2, -kc * g3
    h4 = -d6 * (zz * c1 + zy * s1) - kc * g4
    h5 = d6 * (zy * c1 - zz * s1) - kc * g5
    m1, m2, m3 = ks * g1 - s1, c1 + ks * g2, ks * g3 - d6 * zy
    m4, m5 = dz * c1 + ks * g4, dz * s1 + ks * g5
    # th2' = (c2 x - s2 z) / rho, th3' = s2 x + c2 z (entry 0: x = 1, z = 0)
    ir = 1.0 / rho
    X2 = (
        c2 * ir,
        (c2 * h1 - s2 * m1) * ir,
        (c2 * h2 - s2 * m2) * ir,
        (c2 * h3 - s2 * m3) * ir,
        (c2 * h4 - s2 * m4) * ir,
        (c2 * h5 - s2 * m5) * ir,
    )
    X3 = (s2, s2 * h1 + c2 * m1, s2 * h2 + c2 * m2, s2 * h3 + c2 * m3, s2 * h4 + c2 * m4)
    X3 = (*X3, s2 * h5 + c2 * m5)
    X4 = (-X2[0], g1 - X2[1], g2 - X2[2], g3 - X2[3], g4 - X2[4], g5 - X2[5])
    return (
        (0.0, a1, a2, a3, a4, a5),
        X2,
        X3,
        X4,
        (0.0, e1, e2, e3, e4, e5),
        (0.0, f1, f2, f3, f4, f5),
    )


def jc_columns(k: KinematicConstants, q: tuple) -> tuple:
    """The six columns ``(v_O6, w)`` of ``J_c`` (world axes) from the {1} quantities."""
    c1, s1, c2, s2, cb, sb, c5, s5, rho, wx, wz = q
    cp, d6 = k.cp, k.d6
    zx, zy, zz = c5 * sb, -s5, c5 * cb
    Ox, Oy, Oz = wx + d6 * zx, d6 * zy, wz + d6 * zz  # O6 in {1}
    ex = rho * s2 - Ox  # (O4 - O6)_x in {1}
    vx, vy, vz = -d6 * sb * s5, -d6 * c5, -d6 * cb * s5  # x4 x (O6 - O5) in {1}
    return (
        (0.0, -c1 * Oz - s1 * Oy, c1 * Oy - s1 * Oz, 1.0, 0.0, 0.0),
        (Oz - cp, s1 * Ox, -c1 * Ox, 0.0, c1, s1),
        (s2, -s1 * c2, c1 * c2, 0.0, 0.0, 0.0),
        (Oz - cp - rho * c2, -s1 * ex, c1 * ex, 0.0, c1, s1),
        (vx, c1 * vy - s1 * vz, s1 * vy + c1 * vz, cb, s1 * sb, -c1 * sb),
        (0.0, 0.0, 0.0, zx, c1 * zy - s1 * zz, s1 * zy + c1 * zz),
    )


def central_inverse_terms(xp, k: KinematicConstants, t: list) -> tuple:
    """``(central_terms, columns of J_c, rows of J_c^-1)`` at the central joints ``t``,
    unchecked (see :func:`jc_inverse_rows` for where they do not exist)."""
    q = central_terms(xp, k, t)
    return q, jc_columns(k, q), jc_inverse_rows(k, q)


def central_inverse(k: KinematicConstants, t: list, threshold: float) -> tuple:
    """``(central_terms, columns of J_c, rows of J_c^-1)``.

    Raises:
        SingularityError: ``J_c`` is singular or its 1-norm condition number exceeds
            ``threshold``.
    """
    try:
        q, cols, rows = central_inverse_terms(SCALAR, k, t)
    except ZeroDivisionError:  # exactly singular: "nothing is singular but" that (inf)
        raise SingularityError("J_c", math.inf, check_threshold(threshold)) from None
    require_conditioned("J_c", condition_1(cols, rows), threshold)
    return q, cols, rows


def central_jacobian(params: Params, theta: object) -> np.ndarray:
    """``J_c`` (6x6): tool twist ``(v_O6, w)`` (world axes) for unit central-joint rates.

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
    """
    k = constants(params)
    return np.array(jc_columns(k, central_terms(SCALAR, k, theta_list(theta)))).T


def central_jacobian_inverse(
    params: Params, theta: object, *, threshold: float = DEFAULT_THRESHOLD
) -> tuple[np.ndarray, np.ndarray]:
    """``(J_c, J_c^-1)``: step 4 of the paper's Table 1 (Eq. 21), in closed form.

    The columns of ``J_c`` are the motor vectors of the six central joints (twists
    ``(v_O6, w)`` in world axes, linear first). ``J_c^-1`` is not computed by a general
    6x6 inversion: the chain is planar in the frame {1} = Rx(theta1) up to O5, and the
    velocity of O5 (on the theta5 and theta6 axes) splits the system into a triangular
    sequence of 1x1 and 2x2 solves (see :func:`jc_inverse_rows`). Agrees with
    ``numpy.linalg.inv(J_c)`` to rounding (the tests check 1e-12).

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6, shape (6,).
        threshold: Largest accepted 1-norm condition number of ``J_c``.

    Returns:
        ``J_c`` and ``J_c^-1``, both (6, 6).

    Raises:
        InputError: ``theta`` is not 6 finite numbers.
        SingularityError: ``J_c`` is singular (theta5 = +-90 deg, ...) or its condition
            number exceeds ``threshold``.
    """
    k = constants(params)
    _, cols, rows = central_inverse(k, theta_list(theta), threshold)
    return np.array(cols).T, np.array(rows)
