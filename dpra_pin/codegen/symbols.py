"""The constants of one design as named C constants: what the traced formulas read.

:func:`symbolic_constants` mirrors a :class:`~dpra_pin.kinematics.constants.KinematicConstants`
(every attribute the formulas read, the same structure) with named constants of a
:class:`~.trace.Tracer` carrying the same float values, so that the generated C reads
``DPRA_CP`` or ``DPRA_LEG2_BX`` where the Python reads ``k.cp`` or ``k.legs_first[1].Bx``.
The header defines each name once (``#define``, the value as Python has it, to the last
bit). :data:`DESIGN_PARAMETERS` are the :class:`~dpra_pin.params.Params` fields the
kinematics depend on; they are defined in the header too (the derived constants, such as
the anchors, are computed from them by the package).
"""

from __future__ import annotations

from types import SimpleNamespace

from ..kinematics.constants import (
    FirstLeg,
    FirstSimplified,
    JointLimits,
    KinematicConstants,
    SecondLeg,
    SecondSimplified,
)
from ..params import DEVIATION_NAMES, Params
from .trace import Tracer

__all__ = [
    "DESIGN_PARAMETERS",
    "SYMBOLIC_ATTRIBUTES",
    "c_name",
    "parameter_constants",
    "symbolic_constants",
]

#: The parameters the kinematics kernel depends on (the anchors, the central axis, the
#: strokes, the joint limits and the 35 calibration deviations), in header order.
DESIGN_PARAMETERS: tuple[str, ...] = (
    "rB1",
    "rP1",
    "rB2",
    "rP2",
    "cp",
    "zeta1",
    "zeta2",
    "h2",
    "l2",
    "d6",
    "L13_min",
    "L13_max",
    "L45_min",
    "L45_max",
    "theta6_min",
    "theta6_max",
    "theta12_limit",
    "theta3_min",
    "theta3_max",
    "theta45_limit",
    "leg_u_limit",
    "sph13_cone_limit",
    "sph45_cone_limit",
    *DEVIATION_NAMES,
)
#: The attributes of :class:`KinematicConstants` mirrored (all but ``params``).
SYMBOLIC_ATTRIBUTES: tuple[str, ...] = tuple(
    a for a in KinematicConstants.__slots__ if a != "params"
)
_STROKE = ("L13", "L13", "L13", "L45", "L45", "theta6")


def c_name(parameter: str) -> str:
    """The C name of a parameter: ``cp`` -> ``DPRA_CP``."""
    return "DPRA_" + parameter.upper()


def symbolic_constants(tr: Tracer, k: KinematicConstants) -> SimpleNamespace:
    """The constants ``k`` as named constants of ``tr`` (the same attributes and values).

    Raises:
        TracingError: Two names given one value each disagree (an inconsistent ``k``).
    """

    def param(name: str, value: float) -> object:
        return tr.constant(c_name(name), value, f"parameter {name}")

    def derived(name: str, value: float, comment: str) -> object:
        return tr.constant(f"DPRA_{name}", value, comment)

    def point(leg: int, kind: str, xyz: tuple, where: str) -> tuple:
        return tuple(
            derived(f"LEG{leg}_{kind}{axis.upper()}", v, f"{where}, drawing + deviation (m)")
            for axis, v in zip("xyz", xyz, strict=True)
        )

    B123 = tuple(point(i + 1, "B", k.B123[i], "base anchor B_i in {0}") for i in range(3))
    p123 = tuple(point(i + 1, "P", k.p123[i], "platform anchor p_i in {3}") for i in range(3))
    b45 = tuple(point(i + 4, "B", k.b45[i], "base anchor b_i in {2}") for i in range(2))
    p45 = tuple(point(i + 4, "P", k.p45[i], "platform anchor p_i in {5}") for i in range(2))
    s1, s2 = k.simplified_first, k.simplified_second
    lim = k.limits
    return SimpleNamespace(
        cp=param("cp", k.cp),
        h2=param("h2", k.h2),
        l2=param("l2", k.l2),
        d6=param("d6", k.d6),
        rho0=derived("RHO0", k.rho0, "h2 + l2 (m)"),
        offsets=tuple(param(f"leg{i + 1}_offset", v) for i, v in enumerate(k.offsets)),
        B123=B123,
        p123=p123,
        b45=b45,
        p45=p45,
        legs_first=tuple(FirstLeg(*p123[i], *B123[i]) for i in range(3)),
        legs_second=tuple(SecondLeg(*b45[i], *p45[i]) for i in range(2)),
        simplified_first=FirstSimplified(
            *(
                derived(f"SIMPLE1_{f.upper()}", getattr(s1, f), "Eq. 13' initial value")
                for f in FirstSimplified._fields
            )
        ),
        simplified_second=SecondSimplified(
            *(
                derived(f"SIMPLE2_{f.upper()}", getattr(s2, f), "Eq. 17' initial value")
                for f in SecondSimplified._fields
            )
        ),
        low=tuple(param(f"{s}_min", v) for s, v in zip(_STROKE, k.low, strict=True)),
        high=tuple(param(f"{s}_max", v) for s, v in zip(_STROKE, k.high, strict=True)),
        limits=JointLimits(
            param("theta12_limit", lim.theta12),
            param("theta3_min", lim.theta3_min),
            param("theta3_max", lim.theta3_max),
            param("theta45_limit", lim.theta45),
            param("theta6_min", lim.theta6_min),
            param("theta6_max", lim.theta6_max),
            param("leg_u_limit", lim.leg_u),
            tuple(
                param("sph13_cone_limit" if i < 3 else "sph45_cone_limit", v)
                for i, v in enumerate(lim.cones)
            ),
        ),
    )


def parameter_constants(tr: Tracer, params: Params) -> None:
    """Define every parameter of :data:`DESIGN_PARAMETERS` in ``tr`` (those the traced
    formulas did not use are still the header's record of the design)."""
    for name in DESIGN_PARAMETERS:
        tr.constant(c_name(name), getattr(params, name), f"parameter {name}")
