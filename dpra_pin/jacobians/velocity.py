"""The control-loop path to the paper's Jacobian: ``J = M J_c^-1`` in closed form, with
nothing inverted numerically (Eq. 24-28 without the intermediate matrices)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, SingularityError
from ..kinematics.geometry import KinematicConstants, constants, leg_length, leg_vectors
from ..kinematics.xp import SCALAR
from ..params import Params
from ..validation import DEFAULT_THRESHOLD, check_threshold, require_conditioned, theta_list
from .central import central_terms, jc_columns, jc_inverse_rows
from .common import condition_1

__all__ = [
    "JACOBIAN_KINDS",
    "compute_velocity_conditions",
    "compute_velocity_jacobian",
    "jacobian_rows",
    "velocity_jacobian",
    "velocity_jacobian_terms",
]

#: The ``kind`` arguments: the paper's full Jacobian (Eq. 28) or the simplified one (28').
JACOBIAN_KINDS = ("full", "simplified")


def velocity_jacobian(
    params: Params,
    theta: object,
    kind: str = "full",
    *,
    threshold: float = DEFAULT_THRESHOLD,
) -> np.ndarray:
    """The paper's ``J`` (``kind="full"``) or ``J_s`` (``"simplified"``), fast (6x6).

    Maps the tool twist ``(v_O6, w)`` (world axes, linear first) to ``da/dt``; equal to
    ``paper_jacobian(...).J`` / ``simplified_jacobian(...).J`` to rounding, but built
    for the control loop: ``J = M J_c^-1`` with ``M = A B`` (6x6, the rates of
    ``a`` per unit central-joint rates) in closed form, ``J_c^-1`` in closed form (see
    :func:`~dpra_pin.jacobians.central.central_jacobian_inverse`), and nothing inverted
    numerically. Only the central joints are needed: the leg vectors ``d_i`` follow from
    them (:func:`~dpra_pin.kinematics.geometry.leg_vectors`).

    The rows of ``M`` are ``iS_3 . iJ_c`` (Eq. 26, 24) with the closed forms of ``iS_3``
    that the tests verify for :func:`~dpra_pin.jacobians.paper.paper_jacobian`:

    * legs 1-3: ``iS_3`` is the unit prismatic axis ``n_i``; with ``r = |(d_y, d_z)|``
      and ``L``, ``e = r - cp`` of :func:`~dpra_pin.kinematics.geometry.leg_length`,
      ``n_i = (d_x / L, e d_y / (r L), e d_z / (r L))`` (the cos/sin of ``u1`` are
      ``d_z / r``, ``-d_y / r``; no trigonometry). The row is
      ``n_i . (x0 x P_i, y1 x (P_i - A1), z3)`` with ``P_i = B_i + d_i``.
    * legs 4-5: ``iS_3`` is the unit force along the prismatic axis through ``B_i``; its
      power with the unit twist of joint j (axis ``a_j`` through ``O_j``) is the moment
      ``n_i . ((B_i - O_j) x a_j)``, with ``n_i`` built from ``d_i = B_i - P_i`` (in {5})
      as for legs 1-3 and everything expressed in the frame {4} = R3 Ry(t4), where
      ``B_i - O5 = Rx(t5) (d_i + p_i)`` and ``O5 - O4 = cp ez``.

    ``kind="simplified"`` uses the unit leg vectors ``d_i / |d_i|`` of Eq. 29 instead of
    ``n_i`` (``cp`` neglected in ``iS_3``, not in the geometry), as
    :func:`~dpra_pin.jacobians.simplified.simplified_jacobian`.

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6 (rad, rad, m, rad, rad, rad), shape (6,).
        kind: ``"full"`` (Eq. 28) or ``"simplified"`` (Eq. 28').
        threshold: Largest accepted 1-norm condition number of ``J_c``.

    Returns:
        ``J``, shape (6, 6): ``da/dt = J (v, w)``.

    Raises:
        InputError: Wrong shapes, non-finite values or an unknown ``kind``.
        SingularityError: ``J_c`` is singular or too ill-conditioned.
    """
    if kind not in JACOBIAN_KINDS:
        raise InputError("kind", kind, "must be 'full' or 'simplified'")
    return compute_velocity_jacobian(
        constants(params), theta_list(theta), kind == "full", threshold
    )


def compute_velocity_jacobian(
    k: KinematicConstants, t: list, full: bool = True, threshold: float = DEFAULT_THRESHOLD
) -> np.ndarray:
    """:func:`velocity_jacobian` for checked central joints ``t`` (six floats) and the
    constants ``k`` of the parameters; ``full`` is Eq. 28, else Eq. 28'.

    Raises:
        SingularityError: ``J_c`` is singular or too ill-conditioned.
    """
    try:
        cols, X, J = velocity_jacobian_terms(SCALAR, k, t, full)
    except ZeroDivisionError:  # exactly singular (see jc_inverse_rows)
        raise SingularityError("J_c", math.inf, check_threshold(threshold)) from None
    require_conditioned("J_c", condition_1(cols, X), threshold)
    return np.fromiter(J, float, 36).reshape(6, 6)


def compute_velocity_conditions(k: KinematicConstants, theta: np.ndarray) -> np.ndarray:
    """The 2-norm condition number of ``J`` (Eq. 28) at each row of ``theta`` (N, 6),
    checked central joints: ``inf`` where ``J_c`` is singular or ``J`` not finite.

    Returns:
        (N,) condition numbers (the design sweep's ``jacobian_cond_*``).
    """
    conds = []
    for t in theta.tolist():
        try:
            J = compute_velocity_jacobian(k, t, threshold=math.inf)
        except SingularityError:
            conds.append(math.inf)
            continue
        c = float(np.linalg.cond(J)) if np.all(np.isfinite(J)) else math.inf
        conds.append(c if math.isfinite(c) else math.inf)
    return np.array(conds)


def velocity_jacobian_terms(xp, k: KinematicConstants, t: list, full: bool = True) -> tuple:
    """``(columns of J_c, rows of J_c^-1, J)`` at the central joints ``t``, unchecked:
    the formulas of :func:`compute_velocity_jacobian` before the conditioning check (``J``
    the 36 entries, row-major; see
    :func:`~dpra_pin.jacobians.central.jc_inverse_rows` for where ``J_c^-1`` does not
    exist). The C kernel (:mod:`dpra_pin.codegen`) is generated from this."""
    q = central_terms(xp, k, t)
    cols, X = jc_columns(k, q), jc_inverse_rows(k, q)
    return cols, X, jacobian_rows(xp, k, t, q, X, full)


def jacobian_rows(xp, k: KinematicConstants, t: list, q: tuple, X: tuple, full: bool) -> list:
    """The 36 entries of ``J = M J_c^-1`` (row-major) from the central terms ``q`` and the
    rows ``X`` of ``J_c^-1`` (see :func:`velocity_jacobian`)."""
    c1, s1, c2, s2, _, _, c5, s5, _, _, _ = q
    X1, X2, X3, X4, X5, X6 = X
    cp = k.cp
    out: list = []
    add = out.extend
    # per leg i: n = the iS_3 direction in its U-joint's frame, then the row n . iJ_c
    for i, d in enumerate(leg_vectors(xp, k, t[0], t[1], t[2], t[3], t[4])):
        dx, dy, dz = d
        if full:
            L, e = leg_length(xp, cp, d)
            h = e / ((e + cp) * L)
            nx, ny, nz = dx / L, dy * h, dz * h
        else:
            iL = 1.0 / xp.sqrt(dx * dx + dy * dy + dz * dz)
            nx, ny, nz = dx * iL, dy * iL, dz * iL
        if i < 3:
            # legs 1-3, world axes: y1 = (0, c1, s1), z3 = (s2, -s1 c2, c1 c2),
            # A1 = cp (0, -s1, c1); P = B + d
            Bx, By, Bz = k.B123[i]
            Px, Py, Pz = Bx + dx, By + dy, Bz + dz
            wy, wz = Py + cp * s1, Pz - cp * c1  # P - A1 (its x is Px)
            m1 = nz * Py - ny * Pz  # n . (x0 x P)
            m2 = nx * (c1 * wz - s1 * wy) + (ny * s1 - nz * c1) * Px  # n . (y1 x (P - A1))
            m3 = nx * s2 + (nz * c1 - ny * s1) * c2  # n . z3
            add(
                (
                    m2 * X2[0] + m3 * X3[0],
                    m1 * X1[1] + m2 * X2[1] + m3 * X3[1],
                    m1 * X1[2] + m2 * X2[2] + m3 * X3[2],
                    m1 * X1[3] + m2 * X2[3] + m3 * X3[3],
                    m1 * X1[4] + m2 * X2[4] + m3 * X3[4],
                    m1 * X1[5] + m2 * X2[5] + m3 * X3[5],
                )
            )
        else:
            # legs 4-5, in {4}: n rotated by Rx(t5); u = B - O5 = Rx(t5) (d + p)
            mx, my, mz = nx, c5 * ny - s5 * nz, s5 * ny + c5 * nz
            px, py, pz = k.p45[i - 3]
            wy, wz = dy + py, dz + pz
            ux, uy, uz = dx + px, c5 * wy - s5 * wz, s5 * wy + c5 * wz
            m4 = mz * ux - mx * (uz + cp)  # n . ((B - O4) x y2)
            m5 = uz * my - uy * mz  # n . ((B - O5) x x4)
            add(
                (
                    m4 * X4[0],
                    m4 * X4[1] + m5 * X5[1],
                    m4 * X4[2] + m5 * X5[2],
                    m4 * X4[3] + m5 * X5[3],
                    m4 * X4[4] + m5 * X5[4],
                    m4 * X4[5] + m5 * X5[5],
                )
            )
    add(X6)
    return out
