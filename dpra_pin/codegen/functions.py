"""The generated functions of the kernel: which of the package's formulas each one traces.

Each function below runs a formula of :mod:`dpra_pin.kinematics` or
:mod:`dpra_pin.jacobians` (the very functions the scalar and batch Python paths run) on a
:class:`~.trace.Tracer` and the design's named constants (:mod:`.symbols`):

* ``first_initial``, ``second_initial``: the simplified-DPRA initial values (Eq. 13', 17',
  :func:`~dpra_pin.kinematics.constraints.first_initial` and ``second_initial``);
* ``first_step_jacobian``, ``first_step_constant`` and the ``second_`` pair: one step of
  each mechanism's Newton iteration (Eq. 18) with the Jacobian evaluated (and inverted,
  ``M``) or the paper's constant ``M``, traced from
  :func:`~dpra_pin.kinematics.constraints.iterate_first` / ``iterate_second`` by a stop
  record that cuts the loop after its first step (:class:`~.trace.Cut`);
* ``step_ends``: the stopping rule, :func:`~dpra_pin.kinematics.newton.step_ends`;
* ``pose_limits``: the tool pose (Eq. 1, :func:`~dpra_pin.kinematics.geometry.tool_pose`)
  and the 26 limit margins (:func:`~dpra_pin.kinematics.limits.configuration_margins` of the
  leg joints of :func:`~dpra_pin.kinematics.geometry.leg_joint_terms`);
* ``pose_limits_jacobian``: the same and the Jacobian ``J`` (Eq. 28) with ``J_c`` and
  ``J_c^-1`` for its conditioning check
  (:func:`~dpra_pin.jacobians.velocity.velocity_jacobian_terms`), sharing every sine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..jacobians.velocity import velocity_jacobian_terms
from ..kinematics.constants import KinematicConstants
from ..kinematics.constraints import FIRST, SECOND, Mechanism
from ..kinematics.geometry import leg_joint_terms, tool_pose
from ..kinematics.limits import LIMIT_NAMES, configuration_margins
from ..kinematics.newton import DEFAULT_TOL, step_ends
from ..params import Params
from .symbols import parameter_constants, symbolic_constants
from .trace import CFunction, Cut, Tracer, TracingError

__all__ = ["N_LIMITS", "TracedStep", "TracedStop", "trace_kernel"]

#: The number of limit margins checked (:data:`~dpra_pin.kinematics.limits.LIMIT_NAMES`).
N_LIMITS = len(LIMIT_NAMES)


@dataclass(frozen=True)
class TracedStep:
    """One traced Newton step: what the stop record received.

    Attributes:
        size: The step's Euclidean norm.
        F: The GC equations at the point the step was taken from.
        x: The point after the step.
        J: Their Jacobian there (the one ``M`` inverts, for the first step).
    """

    size: object
    F: tuple
    x: tuple
    J: tuple


class TracedStop:
    """A stop record (:mod:`dpra_pin.kinematics.newton`) that traces two steps of an
    iteration: the first (the Jacobian evaluated and inverted), then, after a
    :class:`~.trace.Cut` that hands on the state ``(x, Lsq, size, M)``, the second (with
    the constant ``M`` when the iteration is the paper's)."""

    every_step = True
    tol = math.inf
    max_iter = 2

    def __init__(self, tr: Tracer, n: int) -> None:
        self.cut = Cut(tr, (("x", n), ("Lsq", n), ("size", 1), ("M", n * n)))
        self.steps: list[TracedStep] = []

    def settle(self, it: int, size, prev, F: tuple, x: tuple, J: tuple):
        self.steps.append(TracedStep(size, tuple(F), tuple(x), tuple(J)))
        return self.cut if it == 1 else True


def _mechanism_functions(tr: Tracer, ks, mech: Mechanism) -> list[CFunction]:
    n, name = mech.size, mech.name
    L = tr.input("L", n)
    x0 = mech.initial(tr, ks, *L)
    out = [
        CFunction(
            f"{name}_initial",
            (("L", L),),
            (("x", tuple(x0)),),
            doc=f"X^0 of the {name} mechanism from its true leg lengths L (simplified DPRA)",
        )
    ]
    x, Lsq = tr.input("x", n), tr.input("Lsq", n)
    stop = TracedStop(tr, n)
    mech.iterate(tr, ks, x, Lsq, False, stop)
    if len(stop.steps) != 2 or not stop.cut.complete():
        raise TracingError(f"the {name} iteration did not hand on its state (x, Lsq, size, M)")
    first, second = stop.steps
    M = tuple(stop.cut.outgoing[2 * n + 1 :])
    inc = stop.cut.incoming
    out.append(
        CFunction(
            f"{name}_step_jacobian",
            (("x", x), ("Lsq", Lsq)),
            (("F", first.F), ("xn", first.x), ("size", (first.size,)), ("M", M)),
            doc=f"a Newton step of the {name} mechanism from x: F(x), M = J(x)^-1 (NaN if "
            "singular), xn = x - M F, |xn - x|",
        )
    )
    out.append(
        CFunction(
            f"{name}_step_constant",
            (("x", inc["x"]), ("Lsq", inc["Lsq"]), ("M", inc["M"])),
            (("F", second.F), ("xn", second.x), ("size", (second.size,))),
            doc=f"a step of the paper's iteration (Eq. 18) of the {name} mechanism with the "
            "constant M",
        )
    )
    return out


def _pose_limits(tr: Tracer, ks, theta: tuple) -> tuple:
    """``(T, margins)`` at the central joints ``theta``."""
    R, O = tool_pose(tr, ks, *theta)
    T = (*R[0:3], O[0], *R[3:6], O[1], *R[6:9], O[2], 0.0, 0.0, 0.0, 1.0)
    legs = [leg[:3] for leg in leg_joint_terms(tr, ks, *theta[:5])]
    return T, tuple(configuration_margins(tr, ks, theta, legs))


def trace_kernel(params: Params, k: KinematicConstants) -> tuple[Tracer, list[CFunction]]:
    """Trace every generated function of the kernel for one design.

    Args:
        params: The design (its parameters become named constants).
        k: Its kinematic constants.

    Returns:
        The tracer (its graph and named constants) and the functions, in source order.

    Raises:
        TracingError: A formula could not be traced (it branches on a value).
    """
    tr = Tracer()
    ks = symbolic_constants(tr, k)
    parameter_constants(tr, params)
    functions: list[CFunction] = []
    for mech in (FIRST, SECOND):
        functions += _mechanism_functions(tr, ks, mech)
    s = tr.input("s", 2)
    ends = step_ends(s[0], s[1], tr.constant("DPRA_TOL", DEFAULT_TOL, "step tolerance"))
    functions.append(
        CFunction(
            "step_ends",
            (("s", s),),
            (),
            returns=ends,
            doc="whether the iteration ends after a step of size s[0] (the previous s[1])",
        )
    )
    theta = tr.input("theta", 6)
    T, margins = _pose_limits(tr, ks, theta)
    functions.append(
        CFunction(
            "pose_limits",
            (("theta", theta),),
            (("T", T), ("m", margins)),
            doc="the tool pose T (Eq. 1) and the limit margins m at theta",
        )
    )
    theta = tr.input("theta", 6)
    T, margins = _pose_limits(tr, ks, theta)
    cols, rows, J = velocity_jacobian_terms(tr, ks, list(theta), True)
    functions.append(
        CFunction(
            "pose_limits_jacobian",
            (("theta", theta),),
            (
                ("T", T),
                ("m", margins),
                ("cols", tuple(v for c in cols for v in c)),
                ("rows", tuple(v for r in rows for v in r)),
                ("J", tuple(J)),
            ),
            doc="pose_limits, the columns of J_c, the rows of J_c^-1 and J (Eq. 28) at theta",
        )
    )
    return tr, functions
