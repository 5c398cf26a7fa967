"""What the C kernel must return, computed by the package's Python: the reference of the
kernel's tests and of its self-test program (:mod:`.selftest`).

:func:`reference_call` runs :func:`~dpra_pin.kinematics.direct.direct_kinematics` (and
:func:`~dpra_pin.jacobians.velocity.velocity_jacobian`) and translates their outcome into
the kernel's status codes (:data:`~.kernel.STATUS`): an :class:`OutOfStrokeError` or a
non-finite input is ``DPRA_OUT_OF_STROKE``, a :class:`NoAssemblyError` ``DPRA_NO_ASSEMBLY``,
a solution with ``within_limits`` false ``DPRA_BEYOND_LIMITS``, a
:class:`SingularityError` of the Jacobian ``DPRA_SINGULAR``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, NoAssemblyError, OutOfStrokeError, SingularityError
from ..jacobians.velocity import velocity_jacobian
from ..kinematics.direct import direct_kinematics
from ..params import Params

__all__ = [
    "BAD_INPUT",
    "BEYOND_LIMITS",
    "NO_ASSEMBLY",
    "OK",
    "OUT_OF_STROKE",
    "SINGULAR",
    "ReferenceCall",
    "reference_call",
]

#: The status codes of ``dpra_kernel.h``.
OK, BEYOND_LIMITS, NO_ASSEMBLY, OUT_OF_STROKE, SINGULAR, BAD_INPUT = 0, 1, -1, -2, -3, -4


@dataclass(frozen=True)
class ReferenceCall:
    """The Python's answer for one actuator vector.

    Attributes:
        status: The kernel's status code for it.
        theta: The central joints (6,), ``None`` when the status is negative.
        T: The tool pose (4, 4), or ``None``.
        J: The Jacobian (6, 6) when asked for and defined, else ``None``.
    """

    status: int
    theta: np.ndarray | None = None
    T: np.ndarray | None = None
    J: np.ndarray | None = None


def reference_call(
    params: Params,
    a: Sequence[float] | np.ndarray,
    *,
    initial: Sequence[float] | np.ndarray | None = None,
    jacobian: bool = False,
) -> ReferenceCall:
    """The Python direct kinematics (and Jacobian) of ``a`` as the kernel reports them.

    Args:
        params: The design.
        a: Six actuator values (any floats: NaN, inf, out of stroke).
        initial: The warm start (``dpra_direct_kinematics_warm``), or ``None``.
        jacobian: Also the full Jacobian (``dpra_jacobian``).
    """
    a = np.asarray(a, dtype=float)
    if not np.all(np.isfinite(a)):
        return ReferenceCall(OUT_OF_STROKE)
    if initial is not None and not math.isfinite(float(np.sum(np.asarray(initial)[:5]))):
        return ReferenceCall(BAD_INPUT)
    try:
        dk = direct_kinematics(params, a, initial=initial)
    except OutOfStrokeError:
        return ReferenceCall(OUT_OF_STROKE)
    except NoAssemblyError:
        return ReferenceCall(NO_ASSEMBLY)
    except InputError:  # pragma: no cover - every input above is finite and of shape (6,)
        return ReferenceCall(OUT_OF_STROKE)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = dk.pose.rotation, dk.pose.translation
    status = OK if dk.within_limits else BEYOND_LIMITS
    J = None
    if jacobian:
        try:
            J = velocity_jacobian(params, dk.central_joints, "full")
        except SingularityError:
            return ReferenceCall(SINGULAR)
    return ReferenceCall(status, dk.central_joints.copy(), T, J)
