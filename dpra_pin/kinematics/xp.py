"""The two function namespaces the kinematics formulas are written over.

Every formula of :mod:`dpra_pin.kinematics` is written once, as a function whose first
argument ``xp`` supplies the elementary functions: :data:`SCALAR` for Python floats (the
per-cycle control path, where a numpy call would cost more than the arithmetic) and
:data:`ARRAY` for numpy arrays of N samples. Both are modules with the same names:
``sin``, ``cos``, ``sqrt``, ``atan2``, ``asin``, ``acos``, ``hypot``, ``isfinite``,
``clip``, ``maximum``, ``minimum``, ``where`` (numpy's meanings), ``absmax`` (the largest
absolute value of a sequence) and ``reciprocal(x, ok)`` (``1 / x`` where ``ok``, NaN
elsewhere); the arithmetic operators and the builtin ``abs`` serve both.

A third namespace, :class:`dpra_pin.codegen.trace.Tracer`, has the same names; its values
are C expressions, so that the same formulas generate the C kernel (``dpra codegen``). A
formula therefore computes with these names and the operators only, and branches on
Python values (flags, indices), never on the numbers it computes.
"""

from __future__ import annotations

from . import xp_array as ARRAY  # noqa: N812
from . import xp_float as SCALAR  # noqa: N812

__all__ = ["ARRAY", "SCALAR"]
