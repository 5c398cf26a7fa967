"""Design parameters of the DPRA: one frozen, validated dataclass read from YAML.

The values live in ``description/config/dpra.yaml`` (packaged as
``dpra_pin.data``); the xacro description reads the same file with
``xacro.load_yaml``, so no number is typed twice. All values are SI (m, rad, kg).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import TypeVar

import numpy as np
import yaml

from .errors import ParameterError

T = TypeVar("T")

__all__ = [
    "ACTUATOR_NAMES",
    "Params",
    "default_params_path",
    "load_params",
    "parse_overrides",
    "per_params_cache",
]

#: Names of the actuated coordinates ``a``, in order (geometry.md).
ACTUATOR_NAMES: tuple[str, ...] = ("L1", "L2", "L3", "L4", "L5", "theta6")

_HALF_PI = math.pi / 2


def _spec(kind: str, low: float | None = None, high: float | None = None) -> dict:
    return {"kind": kind, "low": low, "high": high}


def _positive() -> dict:
    return _spec("open", 0.0, None)


def _nonnegative() -> dict:
    return _spec("closed", 0.0, None)


@dataclass(frozen=True)
class Params:
    """DPRA design parameters (geometry.md), SI units.

    Attributes mirror the keys of ``dpra.yaml``; see that file for which values are
    the paper's and which are assumed. Build one with :func:`load_params`.
    """

    rB1: float = field(metadata=_positive())
    rP1: float = field(metadata=_nonnegative())
    rB2: float = field(metadata=_nonnegative())
    rP2: float = field(metadata=_positive())
    cp: float = field(metadata=_nonnegative())
    zeta1: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    zeta2: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    L13_min: float = field(metadata=_positive())
    L13_max: float = field(metadata=_positive())
    L45_min: float = field(metadata=_positive())
    L45_max: float = field(metadata=_positive())
    theta6_min: float = field(metadata=_spec("closed", -2 * math.pi, 2 * math.pi))
    theta6_max: float = field(metadata=_spec("closed", -2 * math.pi, 2 * math.pi))
    h2: float = field(metadata=_nonnegative())
    l2: float = field(metadata=_positive())
    d6: float = field(metadata=_nonnegative())
    theta12_limit: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    theta3_min: float = field(metadata=_positive())
    theta3_max: float = field(metadata=_positive())
    theta45_limit: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    leg_u_limit: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    sph13_cone_limit: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    sph45_cone_limit: float = field(metadata=_spec("open", 0.0, _HALF_PI))
    screw_lead: float = field(metadata=_positive())
    screw_efficiency: float = field(metadata=_spec("halfopen", 0.0, 1.0))
    worm_ratio: float = field(metadata=_positive())
    worm_efficiency: float = field(metadata=_spec("halfopen", 0.0, 1.0))
    leg_motor_rated_torque: float = field(metadata=_positive())
    leg_motor_rated_speed: float = field(metadata=_positive())
    leg_motor_rotor_inertia: float = field(metadata=_nonnegative())
    roll_motor_rated_torque: float = field(metadata=_positive())
    roll_motor_rated_speed: float = field(metadata=_positive())
    roll_motor_rotor_inertia: float = field(metadata=_nonnegative())
    mass_base_1: float = field(metadata=_nonnegative())
    mass_central_u: float = field(metadata=_nonnegative())
    mass_platform_1: float = field(metadata=_nonnegative())
    mass_base_2: float = field(metadata=_nonnegative())
    mass_platform_2: float = field(metadata=_nonnegative())
    mass_tool: float = field(metadata=_nonnegative())
    mass_leg_cross: float = field(metadata=_nonnegative())
    mass_leg_cylinder: float = field(metadata=_nonnegative())
    mass_leg_rod: float = field(metadata=_nonnegative())
    visual_leg_radius: float = field(metadata=_positive())
    visual_rod_radius: float = field(metadata=_positive())
    visual_post_radius: float = field(metadata=_positive())
    visual_disc_thickness: float = field(metadata=_positive())
    visual_cylinder_length: float = field(metadata=_positive())
    spherical_housing_radius: float = field(metadata=_positive())
    central_guide_length: float = field(metadata=_positive())
    central_rod_length: float = field(metadata=_positive())

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            _check_range(f.name, value, f.metadata)
        for low, high in (
            ("L13_min", "L13_max"),
            ("L45_min", "L45_max"),
            ("theta6_min", "theta6_max"),
            ("theta3_min", "theta3_max"),
        ):
            lo, hi = getattr(self, low), getattr(self, high)
            if not lo < hi:
                raise ParameterError(low, lo, f"must be less than {high} = {hi!r}")
        if self.cp >= self.L45_min:
            raise ParameterError("cp", self.cp, f"must be less than L45_min = {self.L45_min!r}")
        top = self.theta3_min - self.visual_disc_thickness / 2
        if self.central_guide_length > top:
            raise ParameterError(
                "central_guide_length",
                self.central_guide_length,
                f"must be at most theta3_min - visual_disc_thickness / 2 = {top:.6g} m "
                "(the guide stays below Platform-1)",
            )
        if self.central_rod_length > self.theta3_min:
            raise ParameterError(
                "central_rod_length",
                self.central_rod_length,
                f"must be at most theta3_min = {self.theta3_min!r} m (the sliding rod would "
                "pass through the central universal joint)",
            )
        engaged = self.theta3_max - self.central_guide_length
        if self.central_rod_length <= engaged:
            raise ParameterError(
                "central_rod_length",
                self.central_rod_length,
                f"must exceed theta3_max - central_guide_length = {engaged:.6g} m (the "
                "sliding rod must stay in its guide over the whole travel of theta3)",
            )
        for name, lmin in (("L13_min", self.L13_min), ("L45_min", self.L45_min)):
            shortest = self.visual_leg_radius + self.visual_rod_radius
            if lmin <= shortest:
                raise ParameterError(
                    name,
                    lmin,
                    f"must exceed visual_leg_radius + visual_rod_radius = {shortest:.6g} m "
                    "(the length of the leg rods)",
                )

    # --- derived quantities (the anchor points of geometry.md) -------------------------

    @cached_property
    def stroke_low(self) -> np.ndarray:
        """Lower bounds of ``a = (L1, L2, L3, L4, L5, theta6)`` (m, rad)."""
        return np.array([self.L13_min] * 3 + [self.L45_min] * 2 + [self.theta6_min])

    @cached_property
    def stroke_high(self) -> np.ndarray:
        """Upper bounds of ``a`` (m, rad)."""
        return np.array([self.L13_max] * 3 + [self.L45_max] * 2 + [self.theta6_max])

    @cached_property
    def phi(self) -> np.ndarray:
        """Angles of legs 1-3 around the z axis: 120, 240, 0 deg (Eq. 6), rad."""
        return np.radians([120.0, 240.0, 0.0])

    @cached_property
    def base1_anchors(self) -> np.ndarray:
        """``B_i`` in {0}, i = 1..3, shape (3, 3), one row per leg (Eq. 6a)."""
        return self.rB1 * np.stack([np.cos(self.phi), np.sin(self.phi), np.zeros(3)], axis=1)

    @cached_property
    def platform1_anchors(self) -> np.ndarray:
        """``p_i`` in {3}, i = 1..3, shape (3, 3) (Eq. 6b)."""
        return self.rP1 * np.stack([np.cos(self.phi), np.sin(self.phi), np.zeros(3)], axis=1)

    @cached_property
    def base2_anchors(self) -> np.ndarray:
        """``b_i`` in {2}, i = 4, 5, shape (2, 3); leg 4 takes +zeta1, leg 5 -zeta1."""
        c, s = math.cos(self.zeta1), math.sin(self.zeta1)
        return self.rB2 * np.array([[c, s, 0.0], [c, -s, 0.0]])

    @cached_property
    def platform2_anchors(self) -> np.ndarray:
        """``p_i`` in {5}, i = 4, 5, shape (2, 3); leg 4 takes +zeta2, leg 5 -zeta2."""
        c, s = math.cos(self.zeta2), math.sin(self.zeta2)
        return self.rP2 * np.array([[c, s, 0.0], [c, -s, 0.0]])

    # --- drives (the paper's lead and worm ratio, the assumed motor ratings) ---------

    @cached_property
    def drive_ratios(self) -> np.ndarray:
        """Actuator load per motor torque (6,): ``2 pi eta / lead`` (N per N m) for the
        five ball screws, ``worm_ratio eta_worm`` (N m per N m) for the roll."""
        screw = 2.0 * math.pi * self.screw_efficiency / self.screw_lead
        return np.array([screw] * 5 + [self.worm_ratio * self.worm_efficiency])

    @cached_property
    def actuator_force_limits(self) -> np.ndarray:
        """Largest actuator loads (6,) at the motors' rated torque: N for legs 1-5, N m
        for the roll (the URDF's ``effort``)."""
        rated = [self.leg_motor_rated_torque] * 5 + [self.roll_motor_rated_torque]
        return self.drive_ratios * np.array(rated)

    @cached_property
    def actuator_speed_limits(self) -> np.ndarray:
        """Largest actuator speeds (6,) at the motors' rated speed: m/s for legs 1-5
        (``w lead / (2 pi)``), rad/s for the roll (``w / worm_ratio``) (the URDF's
        ``velocity``)."""
        leg = self.leg_motor_rated_speed * self.screw_lead / (2.0 * math.pi)
        return np.array([leg] * 5 + [self.roll_motor_rated_speed / self.worm_ratio])

    # --- conversions -------------------------------------------------------------------

    def as_dict(self) -> dict[str, float]:
        """All parameters as a plain ``{name: value}`` mapping (SI)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def replace(self, **changes: float) -> Params:
        """A copy with some values changed (validated again)."""
        return Params.from_mapping({**self.as_dict(), **changes})

    def to_yaml(self, path: str | Path) -> Path:
        """Write the parameters to a YAML file that the xacro can load.

        Floats are written with ``repr`` precision, so the round trip is exact.
        """
        path = Path(path)
        path.write_text(yaml.safe_dump(self.as_dict(), sort_keys=False))
        return path

    @classmethod
    def from_mapping(cls, values: Mapping[str, object]) -> Params:
        """Validate a complete ``{name: value}`` mapping into :class:`Params`.

        Raises:
            ParameterError: An unknown or missing key, a non-number, a value out of
                range, or an inconsistent pair (e.g. a stroke with min >= max).
        """
        names = [f.name for f in dataclasses.fields(cls)]
        for key in values:
            if key not in names:
                raise ParameterError(
                    str(key), values[key], "unknown parameter; known: " + ", ".join(names)
                )
        missing = [n for n in names if n not in values]
        if missing:
            raise ParameterError(missing[0], None, "missing from the parameter file")
        return cls(**{n: _as_float(n, values[n]) for n in names})


def _as_float(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(name, value, "must be a number (SI units)")
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(name, value, "must be finite")
    return value


def _check_range(name: str, value: float, spec: Mapping[str, object]) -> None:
    kind, low, high = spec["kind"], spec["low"], spec["high"]
    lo_ok = low is None or (value > low if kind in ("open", "halfopen") else value >= low)
    hi_ok = high is None or (value < high if kind == "open" else value <= high)
    if lo_ok and hi_ok:
        return
    left = "(" if kind in ("open", "halfopen") else "["
    right = ")" if kind == "open" else "]"
    lo_s = "-inf" if low is None else f"{low:.6g}"
    hi_s = "inf" if high is None else f"{high:.6g}"
    raise ParameterError(name, value, f"must be in {left}{lo_s}, {hi_s}{right}")


def per_params_cache(factory: Callable[[Params], T]) -> Callable[[Params], T]:
    """Cache ``factory(params)`` per :class:`Params` object, keyed by identity.

    The kinematics hot paths derive plain-float constants from the parameters once;
    looking them up by ``id`` costs tens of nanoseconds, where hashing the 39 fields of
    a frozen dataclass would cost microseconds. The cached object must keep a reference
    to its ``params`` in an attribute of that name (so a recycled ``id`` is detected).
    The returned function's ``store`` attribute is the ``{id: object}`` dict itself.

    Raises:
        InputError: ``params`` is not a :class:`Params`.
    """
    store: dict[int, T] = {}

    def get(params: Params) -> T:
        k = store.get(id(params))
        if k is not None and k.params is params:
            return k
        if not isinstance(params, Params):
            from .errors import InputError

            raise InputError("params", params, "must be a dpra_pin.params.Params")
        if len(store) > 64:
            store.clear()
        k = factory(params)
        store[id(params)] = k
        return k

    get.store = store  # for hot paths that inline the lookup
    return get


def default_params_path() -> Path:
    """Path of the packaged ``dpra.yaml``."""
    return Path(str(resources.files("dpra_pin.data") / "config" / "dpra.yaml"))


def _read_yaml(path: Path) -> dict:
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ParameterError("params", str(path), f"cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ParameterError("params", str(path), f"not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ParameterError("params", str(path), "must be a mapping of name: value")
    return data


def parse_overrides(items: Iterable[str]) -> dict[str, float]:
    """Parse ``NAME=VALUE`` strings (the CLI's ``--set``) into a mapping.

    Raises:
        ParameterError: A malformed item or a value that is not a number.
    """
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(item, item, "expected NAME=VALUE")
        try:
            out[name] = float(text)
        except ValueError:
            raise ParameterError(name, text, "must be a number (SI units)") from None
    return out


def load_params(
    path: str | Path | None = None, overrides: Mapping[str, object] | None = None
) -> Params:
    """Load and validate the design parameters.

    Args:
        path: A YAML file. Keys it gives replace the packaged defaults; ``None`` uses
            the defaults alone.
        overrides: Values applied last, e.g. ``{"cp": 0.03}``.

    Returns:
        The validated :class:`Params`.

    Raises:
        ParameterError: Unknown key, non-number, or a value out of range.
    """
    values = _read_yaml(default_params_path())
    if path is not None:
        values.update(_read_yaml(Path(path)))
    if overrides:
        values.update(overrides)
    return Params.from_mapping(values)
