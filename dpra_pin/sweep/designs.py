"""The designs of a sweep: a grid or a seeded random sample of ranges of design
parameters (:class:`VaryRange`, the CLI's ``--vary NAME=START:STOP:COUNT``)."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, ParameterError
from ..params import Params
from ..validation import check_seed, int_from_text

__all__ = ["MAX_DESIGNS", "PARAMETER_NAMES", "VaryRange", "design_grid", "design_samples"]

#: The names a sweep may vary: every field of :class:`~dpra_pin.params.Params`.
PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Params))
#: Largest number of designs in one sweep.
MAX_DESIGNS = 1_000_000


def _finite(value: object, what: str) -> float:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InputError(what, value, "must be a number") from None
    if not math.isfinite(x):
        raise InputError(what, value, "must be finite")
    return x


@dataclass(frozen=True)
class VaryRange:
    """One varied parameter: ``count`` values from ``start`` to ``stop`` (SI).

    Attributes:
        name: A :class:`~dpra_pin.params.Params` field, e.g. ``"rB1"``.
        start, stop: The range, ``start <= stop``.
        count: Grid values (>= 1; 1 needs ``start == stop``). ``None`` for a random
            sample, which draws uniformly in ``[start, stop]``.

    Raises:
        ParameterError: An unknown name.
        InputError: A non-finite bound, ``start > stop``, a count < 1, or several
            grid values of an empty range.
    """

    name: str
    start: float
    stop: float
    count: int | None = None

    def __post_init__(self) -> None:
        if self.name not in PARAMETER_NAMES:
            raise ParameterError(
                self.name, None, "unknown parameter; known: " + ", ".join(PARAMETER_NAMES)
            )
        start = _finite(self.start, f"{self.name} start")
        stop = _finite(self.stop, f"{self.name} stop")
        if start > stop:
            raise InputError(
                self.name, (start, stop), f"START = {start:g} must not exceed STOP = {stop:g}"
            )
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "stop", stop)
        if self.count is not None:
            c = self.count
            if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or c < 1:
                raise InputError(self.name, c, "COUNT must be an integer >= 1")
            if c > MAX_DESIGNS:
                raise InputError(self.name, c, f"COUNT must be at most {MAX_DESIGNS}")
            if c > 1 and start == stop:
                raise InputError(self.name, c, "COUNT must be 1 when START = STOP")
            if c == 1 and start != stop:
                raise InputError(self.name, c, "COUNT = 1 needs START = STOP")
            object.__setattr__(self, "count", int(c))

    @classmethod
    def parse(cls, text: str, *, need_count: bool = True) -> VaryRange:
        """Parse ``NAME=START:STOP:COUNT`` (a grid, ``need_count``) or ``NAME=START:STOP``
        (a random sample, whose values are drawn: a COUNT there is refused, not ignored).

        Raises:
            ParameterError, InputError: As the constructor, a malformed text, or a COUNT
                that is not an integer in ``[1, MAX_DESIGNS]`` (``1e3`` is 1000).
        """
        name, sep, spec = str(text).partition("=")
        name = name.strip()
        parts = spec.split(":")
        if not sep or not name or len(parts) not in (2, 3):
            raise InputError("--vary", text, f"expected NAME=START:STOP:COUNT, got {text!r}")
        if len(parts) == 2 and need_count:
            raise InputError("--vary", text, f"{name}: COUNT missing (NAME=START:STOP:COUNT)")
        start, stop = (_number(name, p) for p in parts[:2])
        count = None
        if len(parts) == 3:
            if not need_count:
                raise InputError(
                    "--vary",
                    text,
                    f"{name}: a random sample draws its own values: leave out :COUNT "
                    "(NAME=START:STOP)",
                )
            try:  # 1e3 is 1000, as every count of the command line
                count = int_from_text(parts[2].strip(), f"{name} COUNT", 1, MAX_DESIGNS)
            except InputError as exc:
                raise InputError(name, parts[2], f"COUNT {exc.reason}") from None
        return cls(name, start, stop, count)

    def values(self) -> np.ndarray:
        """The grid values (``count`` of them, ``numpy.linspace``)."""
        if self.count is None:
            raise InputError(self.name, None, "a grid needs a COUNT")
        return np.linspace(self.start, self.stop, self.count)


def _number(name: str, text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise InputError(name, text, f"{text!r} is not a number (SI units)") from None
    return _finite(x, name)


def _check_names(ranges: Sequence[VaryRange]) -> list[str]:
    if not ranges:
        raise InputError("--vary", None, "give at least one NAME=START:STOP:COUNT")
    names = [r.name for r in ranges]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError("--vary", dup[0], f"{dup[0]} is varied twice")
    return names


def design_grid(ranges: Sequence[VaryRange]) -> list[dict[str, float]]:
    """Every combination of the ranges' values (the first range varies slowest).

    Raises:
        InputError: No range, a name twice, a range without a count, or more than
            :data:`MAX_DESIGNS` designs.
    """
    names = _check_names(ranges)
    grids = [r.values() for r in ranges]
    n = math.prod(g.size for g in grids)
    if n > MAX_DESIGNS:
        raise InputError("--vary", n, f"gives {n} designs (limit {MAX_DESIGNS})")
    return [
        dict(zip(names, (float(v) for v in combo), strict=True))
        for combo in itertools.product(*grids)
    ]


def design_samples(ranges: Sequence[VaryRange], n: int, seed: int = 0) -> list[dict[str, float]]:
    """``n`` designs drawn uniformly in the box of the ranges (seeded).

    Raises:
        InputError: No range, a name twice, or ``n`` not in ``[1, MAX_DESIGNS]``.
    """
    names = _check_names(ranges)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_DESIGNS:
        raise InputError("--samples", n, f"must be an integer in [1, {MAX_DESIGNS}]")
    rng = np.random.default_rng(np.random.SeedSequence(check_seed(seed), spawn_key=(0,)))
    lo = np.array([r.start for r in ranges])
    hi = np.array([r.stop for r in ranges])
    x = rng.uniform(lo, hi, size=(int(n), len(ranges)))
    return [dict(zip(names, (float(v) for v in row), strict=True)) for row in x]
