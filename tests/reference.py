"""Independent reference formulas of docs/geometry.md, written out for the tests only.

Nothing here imports the library's kinematics: rotations are built from their matrix
entries and the chains are composed step by step as docs/geometry.md states them.
"""

from __future__ import annotations

import math

import numpy as np

EZ = np.array([0.0, 0.0, 1.0])


def Rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def Ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def anchors(p):
    """B_i, p_i (legs 1-3) and b_i, p_i (legs 4-5) from docs/geometry.md."""
    phi = [math.radians(120), math.radians(240), 0.0]
    B = [p.rB1 * np.array([math.cos(f), math.sin(f), 0.0]) for f in phi]
    P1 = [p.rP1 * np.array([math.cos(f), math.sin(f), 0.0]) for f in phi]
    b = [p.rB2 * np.array([math.cos(p.zeta1), s * math.sin(p.zeta1), 0.0]) for s in (1, -1)]
    P2 = [p.rP2 * np.array([math.cos(p.zeta2), s * math.sin(p.zeta2), 0.0]) for s in (1, -1)]
    return B, P1, b, P2


def central_chain(p, th):
    """Frames of the central axis (docs/geometry.md steps 1-8): dict of (R, O)."""
    t1, t2, t3, t4, t5, t6 = th
    R3 = Rx(t1) @ Ry(t2)
    O3 = Rx(t1) @ (p.cp * EZ + Ry(t2) @ (t3 * EZ))
    O2 = O3 + R3 @ (p.h2 * EZ)
    O4 = O2 + R3 @ (p.l2 * EZ)
    R5 = R3 @ Ry(t4) @ Rx(t5)
    O5 = O4 + R3 @ Ry(t4) @ (p.cp * EZ)
    R6 = R5 @ Rz(t6)
    O6 = O5 + R6 @ (p.d6 * EZ)
    return {
        "platform_1": (R3, O3),
        "base_2": (R3, O2),
        "post_top": (R3, O4),
        "platform_2": (R5, O5),
        "tool": (R6, O6),
    }


def leg_vectors(p, th):
    """Leg vectors d_i in the frame of each leg's offset U-joint ({0} or {5})."""
    f = central_chain(p, th)
    B, P1, b, P2 = anchors(p)
    R3, O3 = f["platform_1"]
    _, O2 = f["base_2"]
    R5, O5 = f["platform_2"]
    d = [O3 + R3 @ P1[i] - B[i] for i in range(3)]
    d += [R5.T @ (O2 + R3 @ b[k] - O5) - P2[k] for k in range(2)]
    return d


def leg_length(p, d):
    return math.sqrt(d[0] ** 2 + (math.hypot(d[1], d[2]) - p.cp) ** 2)


def leg_joint_angles(p, th):
    """(u1, u2, L) of each leg, by inverting the leg chains of docs/geometry.md."""
    out = []
    for i, d in enumerate(leg_vectors(p, th)):
        r = math.hypot(d[1], d[2]) - p.cp
        if i < 3:  # d = Rx(u1) (cp ez + Ry(u2) L ez)
            out.append((math.atan2(-d[1], d[2]), math.atan2(d[0], r), math.hypot(d[0], r)))
        else:  # d = Rx(u1) (-cp ez + Ry(u2) (-L) ez)
            out.append((math.atan2(d[1], -d[2]), math.atan2(-d[0], r), math.hypot(d[0], r)))
    return np.array(out)


def home_theta3(p, L=0.941):
    """theta3 at home such that L1 = L (bisection on the reference leg length)."""
    lo, hi = 0.3, 1.5
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if leg_length(p, leg_vectors(p, [0, 0, mid, 0, 0, 0])[0]) < L:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def random_feasible_theta(p, rng, n):
    """n central-joint vectors whose leg lengths lie inside the strokes."""
    out = []
    while len(out) < n:
        th = np.array(
            [
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
                rng.uniform(0.7, 1.15),
                rng.uniform(-0.6, 0.6),
                rng.uniform(-0.6, 0.6),
                rng.uniform(-3.0, 3.0),
            ]
        )
        L = [leg_length(p, d) for d in leg_vectors(p, th)]
        if all(p.L13_min < x < p.L13_max for x in L[:3]) and all(
            p.L45_min < x < p.L45_max for x in L[3:]
        ):
            out.append(th)
    return np.array(out)
