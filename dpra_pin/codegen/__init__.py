"""The real-time kernel: the control cycle of the DPRA generated as plain C.

``dpra codegen -o DIR`` writes, for one design, ``dpra_kernel.h`` and ``dpra_kernel.c``
(C99, ``<math.h>`` only, no allocation, no global state) with the direct kinematics, the
Jacobian and the velocity control cycle, and ``dpra_kernel_test.c``, their self-test
(docs/realtime.md). The C is generated from the package's own formulas: they are written
once over a function namespace ``xp`` (:mod:`dpra_pin.kinematics.xp`), and
:class:`~.trace.Tracer` is a namespace whose values are C expressions, so that running a
formula on it writes that formula in C. The modules:

* :mod:`.trace`: the tracing namespace and the generated C functions;
* :mod:`.symbols`: the design's constants as named C constants;
* :mod:`.functions`: which formula each generated function traces;
* :mod:`.template`: the hand-written control flow (the Newton loop, the fallback, the
  checks, the status codes);
* :mod:`.kernel`: the header and the source; :mod:`.selftest`: the C self-test program;
  :mod:`.reference`: the Python's answers in the kernel's status codes;
* :mod:`.files`: writing them into a folder; :mod:`.build`: compiling and loading them
  where a C compiler is present (never needed to use the package).
"""

from __future__ import annotations

from .kernel import STATUS, GeneratedKernel, generate_kernel

__all__ = ["STATUS", "GeneratedKernel", "generate_kernel"]
