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


def deviation(p, i, body):
    """The calibration deviation of leg i's ``body`` ("base" or "platform") anchor, read
    from the parameter fields ``leg{i}_{body}_d{x,y,z}`` (docs/calibration.md)."""
    return np.array([getattr(p, f"leg{i}_{body}_d{axis}") for axis in "xyz"])


def random_deviations(rng, anchor: float, length: float) -> dict[str, float]:
    """Normal calibration deviations by name: sigma ``anchor`` per anchor coordinate,
    ``length`` per leg offset (m)."""
    names = [
        f"leg{i}_{name}"
        for i in range(1, 6)
        for name in (
            "base_dx",
            "base_dy",
            "base_dz",
            "platform_dx",
            "platform_dy",
            "platform_dz",
            "offset",
        )
    ]
    return {n: float(rng.normal(0.0, length if n.endswith("offset") else anchor)) for n in names}


def offset(p, i):
    """leg i's offset: its true length minus its reading."""
    return getattr(p, f"leg{i}_offset")


def anchors(p):
    """B_i, p_i (legs 1-3) and b_i, p_i (legs 4-5) from docs/geometry.md, plus the
    calibration deviations of docs/calibration.md (each in its body's frame)."""
    phi = [math.radians(120), math.radians(240), 0.0]
    B = [p.rB1 * np.array([math.cos(f), math.sin(f), 0.0]) for f in phi]
    P1 = [p.rP1 * np.array([math.cos(f), math.sin(f), 0.0]) for f in phi]
    b = [p.rB2 * np.array([math.cos(p.zeta1), s * math.sin(p.zeta1), 0.0]) for s in (1, -1)]
    P2 = [p.rP2 * np.array([math.cos(p.zeta2), s * math.sin(p.zeta2), 0.0]) for s in (1, -1)]
    B = [B[i] + deviation(p, i + 1, "base") for i in range(3)]
    P1 = [P1[i] + deviation(p, i + 1, "platform") for i in range(3)]
    b = [b[k] + deviation(p, k + 4, "base") for k in range(2)]
    P2 = [P2[k] + deviation(p, k + 4, "platform") for k in range(2)]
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
    """The geometric length of a leg with vector d (from its U-joint's centre)."""
    return math.sqrt(d[0] ** 2 + (math.hypot(d[1], d[2]) - p.cp) ** 2)


def readings(p, th):
    """The five leg lengths as the actuators read them: geometric minus offset."""
    return np.array([leg_length(p, d) - offset(p, i + 1) for i, d in enumerate(leg_vectors(p, th))])


def leg_joint_angles(p, th):
    """(u1, u2, L) of each leg, by inverting the leg chains of docs/geometry.md; L is the
    prismatic joint's value, the reading (the geometric length minus the offset)."""
    out = []
    for i, d in enumerate(leg_vectors(p, th)):
        r = math.hypot(d[1], d[2]) - p.cp
        L = math.hypot(d[0], r) - offset(p, i + 1)
        if i < 3:  # d = Rx(u1) (cp ez + Ry(u2) (L + offset) ez)
            out.append((math.atan2(-d[1], d[2]), math.atan2(d[0], r), L))
        else:  # d = Rx(u1) (-cp ez + Ry(u2) (-(L + offset)) ez)
            out.append((math.atan2(d[1], -d[2]), math.atan2(-d[0], r), L))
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
        L = readings(p, th)
        if all(p.L13_min < x < p.L13_max for x in L[:3]) and all(
            p.L45_min < x < p.L45_max for x in L[3:]
        ):
            out.append(th)
    return np.array(out)
