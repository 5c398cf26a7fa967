"""Points and joint axes of one configuration (world axes, plain float triples), as the
motor-vector Jacobians of the paper need them (Eq. 21-24).

The central axis comes from :func:`dpra_pin.kinematics.geometry.frames` (the one chain
formula of the package); the legs from their joints ``(u1, u2, L)``.
"""

from __future__ import annotations

from ..kinematics.geometry import KinematicConstants, frames
from ..kinematics.xp import SCALAR

__all__ = ["JacobianGeometry", "comb", "cross", "dot", "sub"]

_sin, _cos = SCALAR.sin, SCALAR.cos


def cross(a, b) -> tuple:
    """``a x b`` of two triples."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b) -> tuple:
    """``a - b`` of two triples."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b) -> float:
    """``a . b`` of two triples."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def comb(o, x, y, z, p) -> tuple:
    """``o + p_x x + p_y y + p_z z``: a point given in a frame with axes x, y, z."""
    return (
        o[0] + p[0] * x[0] + p[1] * y[0] + p[2] * z[0],
        o[1] + p[0] * x[1] + p[1] * y[1] + p[2] * z[1],
        o[2] + p[0] * x[2] + p[1] * y[2] + p[2] * z[2],
    )


def _column(R: tuple, j: int) -> tuple:
    return R[j], R[3 + j], R[6 + j]


class JacobianGeometry:
    """Points and axes of the central axis and the legs at one configuration.

    Central axis (docs/geometry.md): ``R3 = Rx(t1) Ry(t2)`` with axes ``x3``, ``y1`` (the
    theta2 and theta4 axes are parallel), ``z3``; ``R5 = Rx(t1) Ry(t2 + t4) Rx(t5)``
    with axes ``x4`` (theta5), ``y5``, ``z5`` (theta6). Joint axes ``a1 = x0`` through O0,
    ``a2 = y1`` through ``A1 = O3 - t3 z3``, ``a3 = z3`` (prismatic), ``a4 = y1`` through
    O4, ``a5 = x4`` through O5, ``a6 = z5`` through O5 and O6. Anchors: ``P_i = O3 + R3
    p_i`` (i = 1..3), ``B_i = O2 + R3 b_i`` and ``P_i = O5 + R5 p_i`` (i = 4, 5).

    Legs 1-3 (with ``legs``): ``B_i -> u1 (x0) -> cp Rx(u1) ez -> u2 (Rx(u1) ey, through
    A_i) -> L n`` with ``n = Rx(u1) Ry(u2) ez``. Legs 4-5 (from ``P_i`` on Platform-2):
    ``u1 (x5) -> -cp Rx(u1) ez -> u2 (through A_i) -> L n`` with ``n = -R5 Rx(u1) Ry(u2)
    ez``, towards ``B_i`` on Base-2. ``L`` is the true length: the joint value of
    ``legs`` (the reading) plus the leg's offset. The anchors are general points (the
    drawing plus the calibration deviations).
    """

    __slots__ = (
        "A1",
        "A45",
        "A123",
        "B45",
        "O4",
        "O5",
        "O6",
        "P45",
        "P123",
        "a2",
        "a3",
        "a5",
        "a6",
        "ex45",
        "ey45",
        "ey123",
        "k",
        "n45",
        "n123",
        "tip45",
        "tip123",
    )

    def __init__(self, k: KinematicConstants, theta: list, legs: list | None) -> None:
        f = frames(SCALAR, k, *theta)
        R3, R5 = f["R3"], f["R5"]
        x3, y1, z3 = _column(R3, 0), _column(R3, 1), _column(R3, 2)
        x4, y5, z5 = _column(R5, 0), _column(R5, 1), _column(R5, 2)
        O3, t3 = f["O3"], theta[2]
        self.k = k
        self.A1 = (O3[0] - t3 * z3[0], O3[1] - t3 * z3[1], O3[2] - t3 * z3[2])
        self.O4, self.O5, self.O6 = f["O4"], f["O5"], f["O6"]
        self.a2, self.a3, self.a5, self.a6 = y1, z3, x4, z5
        self.P123 = [comb(O3, x3, y1, z3, p) for p in k.p123]
        self.B45 = [comb(f["O2"], x3, y1, z3, b) for b in k.b45]
        self.P45 = [comb(self.O5, x4, y5, z5, p) for p in k.p45]
        if legs is None:
            return
        cp = k.cp
        self.ey123, self.n123, self.A123, self.tip123 = [], [], [], []
        for (u1, u2, reading), B, off in zip(legs[:3], k.B123, k.offsets[:3], strict=True):
            L = reading + off
            cu1, su1, cu2, su2 = _cos(u1), _sin(u1), _cos(u2), _sin(u2)
            n = (su2, -su1 * cu2, cu1 * cu2)
            A = (B[0], B[1] - cp * su1, B[2] + cp * cu1)
            self.ey123.append((0.0, cu1, su1))
            self.n123.append(n)
            self.A123.append(A)
            self.tip123.append((A[0] + L * n[0], A[1] + L * n[1], A[2] + L * n[2]))
        self.ex45, self.ey45, self.n45, self.A45, self.tip45 = [], [], [], [], []
        for (u1, u2, reading), P, off in zip(legs[3:], self.P45, k.offsets[3:], strict=True):
            L = reading + off
            cu1, su1, cu2, su2 = _cos(u1), _sin(u1), _cos(u2), _sin(u2)
            # R5 Rx(u1) ey, R5 Rx(u1) ez, R5 Rx(u1) Ry(u2) ex, -R5 Rx(u1) Ry(u2) ez
            ey = (cu1 * y5[0] + su1 * z5[0], cu1 * y5[1] + su1 * z5[1], cu1 * y5[2] + su1 * z5[2])
            ez = (cu1 * z5[0] - su1 * y5[0], cu1 * z5[1] - su1 * y5[1], cu1 * z5[2] - su1 * y5[2])
            ex = (cu2 * x4[0] - su2 * ez[0], cu2 * x4[1] - su2 * ez[1], cu2 * x4[2] - su2 * ez[2])
            n = (-su2 * x4[0] - cu2 * ez[0], -su2 * x4[1] - cu2 * ez[1], -su2 * x4[2] - cu2 * ez[2])
            A = (P[0] - cp * ez[0], P[1] - cp * ez[1], P[2] - cp * ez[2])
            self.ex45.append(ex)
            self.ey45.append(ey)
            self.n45.append(n)
            self.A45.append(A)
            self.tip45.append((A[0] + L * n[0], A[1] + L * n[1], A[2] + L * n[2]))
