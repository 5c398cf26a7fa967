"""The names of the DPRA's 21 joints (docs/geometry.md, the URDF's names) and the joint
values of a configuration by name: the central axis ``theta1..theta6``, then each leg's
universal joint ``(u1, u2)`` and prismatic joint (its length ``L``)."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["CENTRAL_JOINTS", "JOINT_NAMES", "LEG_JOINTS", "joint_values"]

#: The central axis joints theta1..theta6 (docs/geometry.md).
CENTRAL_JOINTS: tuple[str, ...] = tuple(f"theta{k}" for k in range(1, 7))
#: The joints of each leg, in chain order: (u1, u2, prismatic), legs 1..5.
LEG_JOINTS: tuple[tuple[str, str, str], ...] = tuple(
    (f"leg{i}_u1", f"leg{i}_u2", f"leg{i}_prismatic") for i in range(1, 6)
)
#: All 21 joints: the central ones, then the legs'.
JOINT_NAMES: tuple[str, ...] = CENTRAL_JOINTS + tuple(n for leg in LEG_JOINTS for n in leg)


def joint_values(central: Sequence[float], legs: Sequence[Sequence[float]]) -> dict[str, float]:
    """``{joint name: value}`` (rad, or m for theta3 and the prismatic joints) in the order
    of :data:`JOINT_NAMES`, from the central joints (6) and the leg joints (5, 3)."""
    values = [float(v) for v in central] + [float(v) for leg in legs for v in leg]
    return dict(zip(JOINT_NAMES, values, strict=True))
