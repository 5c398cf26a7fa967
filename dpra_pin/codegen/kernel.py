"""The C kernel of one design: ``dpra_kernel.h`` and ``dpra_kernel.c``.

:func:`generate_kernel` traces the package's formulas (:mod:`.functions`), adds the
hand-written control flow (:mod:`.template`) and writes the header: the status codes, the
solver's tolerances, the design's parameters and the constants derived from them (the
anchors with their calibration deviations, the initial-value systems) as ``#define`` s with
the values the package computes, and the API.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import __version__
from ..kinematics.constants import KinematicConstants, constants
from ..kinematics.limits import LIMIT_NAMES
from ..kinematics.newton import (
    DEFAULT_FTOL,
    DEFAULT_MAX_ITER,
    DEFAULT_TOL,
    FALLBACK_MIN_ITER,
    MAX_STEP,
)
from ..params import Params
from ..validation import DEFAULT_THRESHOLD, LIMIT_TOLERANCE, check_params
from .functions import N_LIMITS, trace_kernel
from .symbols import DESIGN_PARAMETERS, c_name
from .template import COMMON, MECHANISM, PRELUDE
from .trace import literal

__all__ = ["HEADER", "SOURCE", "STATUS", "GeneratedKernel", "generate_kernel"]

#: The file names of the kernel.
HEADER, SOURCE = "dpra_kernel.h", "dpra_kernel.c"
#: The status codes: ``(C name, value, meaning)``.
STATUS: tuple[tuple[str, int, str], ...] = (
    ("DPRA_OK", 0, "solved, within every joint limit"),
    (
        "DPRA_BEYOND_LIMITS",
        1,
        "solved, but beyond a joint limit (outputs written; within_limits false in Python)",
    ),
    ("DPRA_NO_ASSEMBLY", -1, "no convergence: no assembly (NoAssemblyError in Python)"),
    (
        "DPRA_OUT_OF_STROKE",
        -2,
        "an actuator outside its stroke, or not a number (OutOfStrokeError, InputError)",
    ),
    ("DPRA_SINGULAR", -3, "J_c singular or ill-conditioned (SingularityError)"),
    ("DPRA_BAD_INPUT", -4, "a null pointer, a twist or previous theta not finite"),
)
_MECHANISMS = (("first", 3, " && x[2] > 0.0"), ("second", 2, ""))

_API = """\
/* The direct kinematics (paper section 3, Eq. 18): actuators a = (L1..L5 in m, theta6 in
   rad) to the tool frame {6} in base_1, T row-major 4x4 (rotation R6, translation O6), and
   the central joints theta1..theta6 (rad, rad, m, rad, rad, rad). Returns DPRA_OK or
   DPRA_BEYOND_LIMITS (T and theta written), or a negative status (nothing written). */
int dpra_direct_kinematics(const double a[6], double T[16], double theta[6]);

/* The same, warm-started from a previous solution theta_prev (a control loop: the
   previous cycle's theta); falls back to the cold start where that fails. theta may be
   theta_prev itself. DPRA_BAD_INPUT if theta_prev[0..4] are not finite. */
int dpra_direct_kinematics_warm(const double a[6], const double theta_prev[6], double T[16],
                                double theta[6]);

/* The Jacobian (Eq. 28, `dpra jacobian --kind full`) at the configuration of a: the 6x6 map,
   row-major, from the tool twist (v of O6 in m/s, w in rad/s, world axes, linear first)
   to da/dt. Status as dpra_direct_kinematics, or DPRA_SINGULAR (nothing written). */
int dpra_jacobian(const double a[6], double J[36]);

/* One control cycle (Fig. 5): the direct kinematics, the Jacobian and da = J twist. */
int dpra_control_cycle(const double a[6], const double twist[6], double da[6]);

/* The cycle warm-started: theta holds the previous cycle's central joints on entry and
   this cycle's on return (unchanged when the status is negative). */
int dpra_control_cycle_warm(const double a[6], const double twist[6], double theta[6],
                            double da[6]);

/* A one-line description of a status code (a string literal). */
const char *dpra_status_message(int status);
"""


@dataclass(frozen=True)
class GeneratedKernel:
    """The C kernel of one design.

    Attributes:
        header: The text of ``dpra_kernel.h``.
        source: The text of ``dpra_kernel.c``.
        generated_lines: Lines of ``source`` traced from the package's formulas.
        template_lines: Lines of ``source`` from the hand-written template.
    """

    header: str
    source: str
    generated_lines: int
    template_lines: int

    @property
    def files(self) -> dict[str, str]:
        """``{file name: text}``."""
        return {HEADER: self.header, SOURCE: self.source}

    @property
    def lines(self) -> int:
        """Lines of the header and the source."""
        return self.header.count("\n") + self.source.count("\n")

    @property
    def size_bytes(self) -> int:
        """Bytes of the header and the source (UTF-8)."""
        return len(self.header.encode()) + len(self.source.encode())


def _define(name: str, value: object, comment: str = "") -> str:
    if isinstance(value, float):
        text = literal(value)
    else:
        text = f"({value})" if isinstance(value, int) and value < 0 else str(value)
    line = f"#define {name} {text}"
    return f"{line:<48} /* {comment} */" if comment else line


def _header(params: Params, k: KinematicConstants, named: dict) -> str:
    width = max(len(n) for n in params.as_dict())
    design = "\n".join(f" *   {n:<{width}} = {v!r}" for n, v in params.as_dict().items())
    out = [
        "/*",
        f" * {HEADER} -- real-time kinematics of the Double Parallel Robot Arm (Lee and Park",
        " * 1998) for one design: direct kinematics, Jacobian, velocity control cycle.",
        " *",
        f" * Generated by dpra_pin {__version__} (`dpra codegen`) from the formulas of the",
        " * package (traced, not rewritten); do not edit: regenerate for another design.",
        " * C99, <math.h> only, no allocation, no global state (reentrant); arrays row-major,",
        " * SI units (m, rad). Compile without floating-point contraction and without",
        " * -ffast-math (e.g. cc -std=c99 -O2) to round every operation as the package does.",
        " *",
        " * The design (every parameter, SI):",
        design,
        " */",
        "#ifndef DPRA_KERNEL_H",
        "#define DPRA_KERNEL_H",
        "",
        "#ifdef __cplusplus",
        'extern "C" {',
        "#endif",
        "",
        f'#define DPRA_KERNEL_VERSION "{__version__}"',
        "",
        "/* status codes (the return value of every function) */",
        *(_define(n, v, meaning) for n, v, meaning in STATUS),
        "",
        "/* the solver (dpra_pin.kinematics.newton) and the checks */",
        _define("DPRA_TOL", DEFAULT_TOL, "step tolerance (m or rad)"),
        _define("DPRA_FTOL", DEFAULT_FTOL, "residual tolerance on max |cf_i| (m^2)"),
        _define("DPRA_MAX_ITER", DEFAULT_MAX_ITER, "Newton iterations at most"),
        _define("DPRA_MAX_STEP", MAX_STEP, "a step this large is divergence"),
        _define(
            "DPRA_FALLBACK_ITER",
            max(2 * DEFAULT_MAX_ITER, FALLBACK_MIN_ITER),
            "iterations of the line-search fallback",
        ),
        _define("DPRA_LIMIT_TOLERANCE", LIMIT_TOLERANCE, "slack at every bound (m or rad)"),
        _define("DPRA_THRESHOLD", DEFAULT_THRESHOLD, "largest 1-norm condition number of J_c"),
        _define("DPRA_HALF_PI", 0.5 * math.pi, "90 deg"),
        _define("DPRA_N_LIMITS", N_LIMITS, "limit margins checked, in this order:"),
        *(f"/*   {i:2d} {name} */" for i, name in enumerate(LIMIT_NAMES)),
        "",
        "/* the design's parameters (SI) */",
    ]
    params_names = {c_name(n) for n in DESIGN_PARAMETERS}
    for n in DESIGN_PARAMETERS:
        out.append(_define(c_name(n), float(getattr(params, n))))
    out.append("")
    out.append("/* constants derived from them (exactly as the package computes them) */")
    for name, (value, comment) in named.items():
        if name not in params_names and name != "DPRA_TOL":
            out.append(_define(name, value, comment))
    low = ", ".join(c_name(f"{s}_min") for s in ("L13",) * 3 + ("L45",) * 2 + ("theta6",))
    high = low.replace("_MIN", "_MAX")
    offsets = ", ".join(c_name(f"leg{i}_offset") for i in range(1, 6))
    out += [
        "",
        "/* the strokes of a = (L1..L5, theta6) and the legs' length offsets (true length =",
        "   reading + offset), as initialisers */",
        f"#define DPRA_STROKE_LOW {{{low}}}",
        f"#define DPRA_STROKE_HIGH {{{high}}}",
        f"#define DPRA_LEG_OFFSETS {{{offsets}}}",
        "",
        _API,
        "#ifdef __cplusplus",
        "}",
        "#endif",
        "",
        "#endif /* DPRA_KERNEL_H */",
        "",
    ]
    return "\n".join(out)


def generate_kernel(params: Params) -> GeneratedKernel:
    """The C kernel of a design (``dpra codegen``).

    Args:
        params: The design.

    Returns:
        The header and the source.

    Raises:
        InputError: ``params`` is not a :class:`Params`.
        ParameterError: A design whose kinematics do not exist (collinear anchors).
    """
    check_params(params)
    k = constants(params)
    tr, functions = trace_kernel(params, k)
    generated = "\n".join(f.source(tr) for f in functions)
    template = "\n".join(
        [
            PRELUDE,
            *(MECHANISM.substitute(m=m, n=n, nn=n * n, valid=v) for m, n, v in _MECHANISMS),
            COMMON,
        ]
    )
    source = "\n".join(
        [
            f"/* {SOURCE} -- generated by dpra_pin {__version__} (`dpra codegen`); see "
            f"{HEADER}. */",
            "#include <math.h>",
            "",
            f'#include "{HEADER}"',
            "",
            "#ifdef __clang__",
            "#pragma STDC FP_CONTRACT OFF",
            "#endif",
            "",
            "/* ---- generated from the package's formulas (dpra_pin.codegen.functions) ---- */",
            "",
            generated,
            template,
        ]
    )
    return GeneratedKernel(
        _header(params, k, tr.constants),
        source,
        generated.count("\n"),
        template.count("\n"),
    )
