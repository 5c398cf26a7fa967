"""Exception hierarchy of dpra_pin.

Every error the library raises on purpose derives from :class:`DpraError` and carries
the offending values as attributes, so callers can react to them and the CLI can print
one clear line.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "BrowserNotFoundError",
    "CompilerError",
    "ConvergenceError",
    "DpraError",
    "DpraWarning",
    "DriveSpeedError",
    "IllConditionedWarning",
    "InputError",
    "InputTypeError",
    "MeasurementError",
    "NoAssemblyError",
    "NumericalError",
    "OutOfStrokeError",
    "OutputError",
    "ParameterError",
    "SamplingError",
    "SchedulerError",
    "SingularityError",
    "UnreachablePoseError",
    "ViewerError",
]


class DpraError(Exception):
    """Root of every error raised by dpra_pin."""


class DpraWarning(UserWarning):
    """Root of every warning issued by dpra_pin (``warnings.warn``); the CLI prints each
    as one ``dpra COMMAND: warning: ...`` line on stderr."""


class _Conditioning:
    """What :class:`IllConditionedWarning` and :class:`SingularityError` carry: a matrix's
    name, its condition number and the threshold; the message is the class's
    ``_template`` filled with them."""

    _template = ""

    def __init__(self, matrix: str, condition_number: float, threshold: float) -> None:
        self.matrix = matrix
        self.condition_number = condition_number
        self.threshold = threshold
        super().__init__(
            self._template.format(
                matrix=matrix, condition_number=condition_number, threshold=threshold
            )
        )


class IllConditionedWarning(_Conditioning, DpraWarning):
    """A result computed through a matrix whose condition number exceeds the warning
    threshold (:data:`dpra_pin.validation.WARN_CONDITION`): it is near a singularity,
    small input changes move it a lot, and loads through it grow large.

    Attributes:
        matrix: Name of the matrix.
        condition_number: Its 2-norm condition number.
        threshold: The warning threshold.
    """

    _template = (
        "near-singular configuration: condition number of {matrix} is "
        "{condition_number:.3g} (above {threshold:.3g}); the result is ill-conditioned"
    )


def _short(value: object, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters, on one line."""
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


class ParameterError(DpraError, ValueError):
    """A design parameter is unknown, not a number, or out of its allowed range.

    Attributes:
        name: The parameter's key (as in ``description/config/dpra.yaml``).
        value: The offending value.
        reason: Why it is rejected, with the allowed range.
    """

    def __init__(self, name: str, value: object, reason: str) -> None:
        self.name = name
        self.value = value
        self.reason = reason
        super().__init__(f"parameter {_short(name)} = {_short(value)}: {reason}")


class DriveSpeedError(DpraError, ValueError):
    """A motion faster than the drives can go (their motors' rated speed).

    Attributes:
        violations: One ``(name, speed, limit)`` tuple per actuator too fast (m/s for
            legs, rad/s for ``theta6``), at its worst point.
        time: Time of the worst point, s.
        max_speed: The largest tool speed along the same path within every limit
            (m/s), when the motion scales with a tool speed; otherwise ``None``.
    """

    def __init__(
        self,
        violations: Sequence[tuple[str, float, float]],
        time: float,
        max_speed: float | None = None,
    ) -> None:
        self.violations = [tuple(v) for v in violations]
        self.time = time
        self.max_speed = max_speed
        parts = [f"{n} at {v:.4g} (limit {lim:.4g})" for n, v, lim in self.violations]
        known = max_speed is not None and 0 < max_speed < float("inf")  # never "nan m/s"
        hint = f"; the drives allow about {max_speed:.4g} m/s on this path" if known else ""
        super().__init__(f"faster than the drives: at t = {time:.4f} s " + ", ".join(parts) + hint)


def _echo(value: object) -> str:
    """`` = value`` for a scalar worth echoing in a message (a number or a short string),
    else nothing."""
    if isinstance(value, bool) or value is None:
        return ""
    if isinstance(value, (int, float, complex, str, bytes, np.number)):
        return f" = {_short(value.item() if isinstance(value, np.number) else value, 60)}"
    return ""


class InputError(DpraError, ValueError):
    """An input has the wrong type, shape or value (out of range, not finite, ...).

    The message echoes the value when it is a number or a short string:
    ``"what = value: reason"``.

    Attributes:
        what: The name of the input.
        value: The offending value (as given).
        reason: What was expected, with the allowed range.
    """

    def __init__(self, what: str, value: object, reason: str) -> None:
        self.what = what
        self.value = value
        self.reason = reason
        super().__init__(self._message())

    def _message(self) -> str:
        """``"what = value: reason"`` (the value echoed when it is worth it)."""
        value = self.value
        echo = "" if isinstance(value, str) and value in self.what else _echo(value)
        return f"{self.what}{echo}: {self.reason}"


class InputTypeError(InputError, TypeError):
    """An input of the wrong type (``None`` for a model, a string for a number, ...).

    Also a :class:`TypeError`, as Python expects of a wrong type, and an
    :class:`InputError`.
    """


class MeasurementError(InputError):
    """A calibration measurement file (or its content) that cannot be used: unreadable,
    missing or unknown columns, a value that is not a finite number, a reading outside
    its stroke, too few measurements.

    Attributes:
        what: The file (or ``"measurements"``).
        value: The offending value, column name or row.
        reason: What is wrong, with the row and column and the allowed range.
    """

    def _message(self) -> str:
        """``"what: reason"`` (the reason names the row and column)."""
        return f"{self.what}: {self.reason}"


class NumericalError(DpraError, ArithmeticError):
    """A result that is not finite (an overflow): the inputs lie beyond what the model
    computes in floating point. Raised instead of returning NaN or inf.

    Attributes:
        what: The quantity computed.
        reason: What went wrong (and, when known, which input is too large).
    """

    def __init__(self, what: str, reason: str) -> None:
        self.what = what
        self.reason = reason
        super().__init__(f"{what}: {reason}")


class OutOfStrokeError(DpraError, ValueError):
    """Actuator coordinates outside their strokes.

    Attributes:
        violations: One ``(name, value, low, high)`` tuple per offending actuator
            (SI: m for legs, rad for ``theta6``).
    """

    def __init__(self, violations: Sequence[tuple[str, float, float, float]]) -> None:
        self.violations = [tuple(v) for v in violations]
        parts = []
        for name, value, low, high in self.violations:
            excess = low - value if value < low else value - high
            side = "below" if value < low else "above"
            parts.append(
                f"{name} = {value:.6g} is {excess:.3g} {side} its range [{low:.6g}, {high:.6g}]"
            )
        super().__init__("out of stroke: " + "; ".join(parts))


class OutputError(DpraError, OSError):
    """The output stream (stdout) cannot be written: a full device, a closed pipe.

    Attributes:
        stream: Which stream (``"stdout"``).
        reason: The system's message.
    """

    def __init__(self, stream: str, reason: str) -> None:
        self.stream = stream
        self.reason = reason
        super().__init__(f"cannot write to {stream}: {reason}")
        self.args = (f"cannot write to {stream}: {reason}",)


class UnreachablePoseError(DpraError, ValueError):
    """A tool pose (or a Platform-1 position) that the mechanism cannot reach.

    Attributes:
        reason: Which condition fails.
        value: The offending quantity, when there is one.
    """

    def __init__(self, reason: str, value: object = None) -> None:
        self.reason = reason
        self.value = value
        super().__init__(f"unreachable pose: {reason}")


class ConvergenceError(DpraError, RuntimeError):
    """An iterative solve did not converge.

    Attributes:
        solver: Which solver.
        iterations: Iterations done.
        residual: Residual reached (m for loop closures, m^2 for the GC equations).
        tolerance: Residual that was asked for.
    """

    def __init__(self, solver: str, iterations: int, residual: float, tolerance: float) -> None:
        self.solver = solver
        self.iterations = iterations
        self.residual = residual
        self.tolerance = tolerance
        super().__init__(
            f"{solver} did not converge: residual {residual:.3g} after {iterations} "
            f"iterations (tolerance {tolerance:.3g})"
        )


class NoAssemblyError(ConvergenceError):
    """Actuator lengths inside their strokes that no configuration realises.

    The stroke box is larger than the reachable set: e.g. legs 1-3 at (min, min, max)
    cannot all meet Platform-1. Raised when the paper's Newton and its line-search
    fallback both stall at a non-zero residual.

    Attributes:
        mechanism: ``"first"`` (legs 1-3) or ``"second"`` (legs 4-5).
        lengths: The leg lengths of that mechanism (m).
    """

    def __init__(
        self,
        mechanism: str,
        lengths: Sequence[float],
        iterations: int,
        residual: float,
        tolerance: float,
    ) -> None:
        self.mechanism = mechanism
        self.lengths = [float(x) for x in lengths]
        legs = "L1, L2, L3" if mechanism == "first" else "L4, L5"
        super().__init__(f"{mechanism} mechanism GC Newton", iterations, residual, tolerance)
        self.args = (
            f"no assembly: {legs} = ({', '.join(f'{x:.6g}' for x in self.lengths)}) m are "
            f"each inside their strokes but no configuration of the {mechanism} mechanism "
            f"realises them (Newton with line search stalls at residual {residual:.3g} m^2 "
            f"after {iterations} iterations)",
        )


class SamplingError(DpraError, RuntimeError):
    """Too few configurations within the limits to sample the workspace.

    Attributes:
        requested: Samples asked for.
        found: Feasible samples found.
        drawn: Candidates drawn.
    """

    def __init__(self, requested: int, found: int, drawn: int) -> None:
        self.requested = requested
        self.found = found
        self.drawn = drawn
        super().__init__(
            f"only {found} of {drawn} random configurations are within the joint limits "
            f"({requested} wanted): the design leaves (almost) no workspace; check the "
            "strokes and the joint limits"
        )


class SchedulerError(DpraError, ConnectionError):
    """A Dask scheduler that cannot be reached, or that has no workers, in time.

    Attributes:
        address: The scheduler's address as given.
        timeout: Seconds waited.
        reason: What went wrong.
    """

    def __init__(self, address: str, timeout: float, reason: str) -> None:
        self.address = address
        self.timeout = timeout
        self.reason = " ".join(str(reason).split())  # one line
        super().__init__(f"scheduler {address!r}: {self.reason} (waited {timeout:g} s)")


class SingularityError(_Conditioning, DpraError, ArithmeticError):
    """A matrix that must be inverted is singular (or numerically so).

    Attributes:
        matrix: Name of the matrix.
        condition_number: Its 2-norm condition number (``inf`` if exactly singular).
        threshold: The largest condition number accepted.
    """

    _template = (
        "singular configuration: condition number of {matrix} is "
        "{condition_number:.3g} (limit {threshold:.3g})"
    )


class BrowserNotFoundError(DpraError, FileNotFoundError):
    """No headless Chromium to render a screenshot with.

    Attributes:
        tried: The executable names looked for.
    """

    def __init__(self, tried: Sequence[str]) -> None:
        self.tried = list(tried)
        super().__init__(
            "no Chromium found (looked for "
            + ", ".join(self.tried)
            + "); install it with `apt-get install chromium` or set DPRA_CHROMIUM=/path"
        )


class ViewerError(DpraError, RuntimeError):
    """The meshcat server or the headless browser failed.

    Attributes:
        operation: What was attempted (``"meshcat server"``, ``"screenshot"``, ...).
        reason: What went wrong.
    """

    def __init__(self, operation: str, reason: str) -> None:
        self.operation = operation
        self.reason = reason
        super().__init__(f"{operation}: {reason}")


class CompilerError(DpraError, RuntimeError):
    """No C compiler, or the generated C did not compile (:mod:`dpra_pin.codegen.build`).

    Attributes:
        compiler: The compiler tried (``None``: none found).
        reason: What went wrong (the compiler's first lines of output).
    """

    def __init__(self, compiler: str | None, reason: str) -> None:
        self.compiler = compiler
        self.reason = reason
        super().__init__(f"{compiler or 'C compiler'}: {reason}")
