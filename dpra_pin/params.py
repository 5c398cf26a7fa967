"""Design parameters of the DPRA: one frozen, validated dataclass read from YAML.

The values live in ``description/config/dpra.yaml`` (packaged as
``dpra_pin.data``); the xacro description reads the same file with
``xacro.load_yaml``, so no number is typed twice. All values are SI (m, rad, kg).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import ClassVar

import numpy as np
import yaml

from .errors import InputError, ParameterError
from .files import read_input_file

__all__ = [
    "ACTUATOR_NAMES",
    "DEVIATION_NAMES",
    "MAX_DEVIATION",
    "Params",
    "default_params_path",
    "load_params",
    "parse_overrides",
]

#: Names of the actuated coordinates ``a``, in order (docs/geometry.md).
ACTUATOR_NAMES: tuple[str, ...] = ("L1", "L2", "L3", "L4", "L5", "theta6")

_HALF_PI = math.pi / 2


#: Largest length accepted for any size (m): a robot of tens of metres is a typo.
MAX_LENGTH = 10.0
#: Smallest positive size (m): below a millimetre the formulas lose their precision.
MIN_LENGTH = 1e-3


def _spec(kind: str, low: float, high: float) -> dict:
    """A range: ``kind`` is ``"open"`` ``(low, high)``, ``"closed"`` ``[low, high]`` or
    ``"halfopen"`` ``(low, high]``."""
    return {"kind": kind, "low": low, "high": high}


def _length() -> dict:
    """A size that must be positive: [1 mm, 10 m]."""
    return _spec("closed", MIN_LENGTH, MAX_LENGTH)


def _offset() -> dict:
    """A size that may be zero: [0, 10 m]."""
    return _spec("closed", 0.0, MAX_LENGTH)


def _angle_limit() -> dict:
    """A half-range of a joint: (0, 90) deg."""
    return _spec("open", 0.0, _HALF_PI)


def _efficiency() -> dict:
    return _spec("halfopen", 0.0, 1.0)


def _mass() -> dict:
    return _spec("closed", 0.0, 1e5)


#: Largest deviation of an anchor coordinate or a leg's length offset from the drawing (m):
#: manufacturing errors are tenths of a millimetre to millimetres; 50 mm is far beyond any
#: of them (a larger change is a different design: change ``rB1`` and the like) and keeps
#: the derived bounds of the workspace and the leg rods valid (docs/calibration.md).
MAX_DEVIATION = 0.05


def _deviation() -> dict:
    """A deviation of the built robot from the drawing: [-50 mm, 50 mm]."""
    return _spec("closed", -MAX_DEVIATION, MAX_DEVIATION)


#: Names of the 35 calibration deviations, leg by leg: ``leg{i}_base_d{x,y,z}`` (the base
#: anchor: Base-1 for legs 1-3, Base-2 for legs 4-5), ``leg{i}_platform_d{x,y,z}`` (the
#: platform anchor: Platform-1 for legs 1-3, Platform-2 for legs 4-5), each in the frame
#: of the body that carries it, and ``leg{i}_offset`` (true length minus reading), all m.
DEVIATION_NAMES: tuple[str, ...] = tuple(
    f"leg{i}_{name}"
    for i in range(1, 6)
    for name in (
        *(f"{body}_d{axis}" for body in ("base", "platform") for axis in "xyz"),
        "offset",
    )
)


@dataclass(frozen=True)
class Params:
    """DPRA design parameters (docs/geometry.md), SI units.

    Attributes mirror the keys of ``dpra.yaml``; see that file for which values are
    the paper's and which are assumed. Build one with :func:`load_params`.
    """

    rB1: float = field(metadata=_length())
    rP1: float = field(metadata=_offset())
    rB2: float = field(metadata=_offset())
    rP2: float = field(metadata=_length())
    cp: float = field(metadata=_offset())
    zeta1: float = field(metadata=_angle_limit())
    zeta2: float = field(metadata=_angle_limit())
    L13_min: float = field(metadata=_length())
    L13_max: float = field(metadata=_length())
    L45_min: float = field(metadata=_length())
    L45_max: float = field(metadata=_length())
    theta6_min: float = field(metadata=_spec("closed", -2 * math.pi, 2 * math.pi))
    theta6_max: float = field(metadata=_spec("closed", -2 * math.pi, 2 * math.pi))
    h2: float = field(metadata=_offset())
    l2: float = field(metadata=_length())
    d6: float = field(metadata=_offset())
    theta12_limit: float = field(metadata=_angle_limit())
    theta3_min: float = field(metadata=_length())
    theta3_max: float = field(metadata=_length())
    theta45_limit: float = field(metadata=_angle_limit())
    leg_u_limit: float = field(metadata=_angle_limit())
    sph13_cone_limit: float = field(metadata=_angle_limit())
    sph45_cone_limit: float = field(metadata=_angle_limit())
    screw_lead: float = field(metadata=_spec("closed", 1e-4, 1.0))
    screw_efficiency: float = field(metadata=_efficiency())
    worm_ratio: float = field(metadata=_spec("closed", 1.0, 1e4))
    worm_efficiency: float = field(metadata=_efficiency())
    leg_motor_rated_torque: float = field(metadata=_spec("halfopen", 0.0, 1e4))
    leg_motor_rated_speed: float = field(metadata=_spec("halfopen", 0.0, 1e5))
    leg_motor_rotor_inertia: float = field(metadata=_spec("closed", 0.0, 10.0))
    roll_motor_rated_torque: float = field(metadata=_spec("halfopen", 0.0, 1e4))
    roll_motor_rated_speed: float = field(metadata=_spec("halfopen", 0.0, 1e5))
    roll_motor_rotor_inertia: float = field(metadata=_spec("closed", 0.0, 10.0))
    mass_base_1: float = field(metadata=_mass())
    mass_central_u: float = field(metadata=_mass())
    mass_platform_1: float = field(metadata=_mass())
    mass_base_2: float = field(metadata=_mass())
    mass_platform_2: float = field(metadata=_mass())
    mass_tool: float = field(metadata=_mass())
    mass_leg_cross: float = field(metadata=_mass())
    mass_leg_cylinder: float = field(metadata=_mass())
    mass_leg_rod: float = field(metadata=_mass())
    visual_leg_radius: float = field(metadata=_length())
    visual_rod_radius: float = field(metadata=_length())
    visual_post_radius: float = field(metadata=_length())
    visual_disc_thickness: float = field(metadata=_length())
    visual_cylinder_length: float = field(metadata=_length())
    spherical_housing_radius: float = field(metadata=_length())
    ujoint_housing_radius: float = field(metadata=_length())
    leg_cylinder_start: float = field(metadata=_length())
    central_guide_start: float = field(metadata=_length())
    central_guide_length: float = field(metadata=_length())
    central_rod_length: float = field(metadata=_length())
    # calibration deviations (DEVIATION_NAMES; 0 for the drawing, docs/calibration.md)
    leg1_base_dx: float = field(metadata=_deviation())
    leg1_base_dy: float = field(metadata=_deviation())
    leg1_base_dz: float = field(metadata=_deviation())
    leg1_platform_dx: float = field(metadata=_deviation())
    leg1_platform_dy: float = field(metadata=_deviation())
    leg1_platform_dz: float = field(metadata=_deviation())
    leg1_offset: float = field(metadata=_deviation())
    leg2_base_dx: float = field(metadata=_deviation())
    leg2_base_dy: float = field(metadata=_deviation())
    leg2_base_dz: float = field(metadata=_deviation())
    leg2_platform_dx: float = field(metadata=_deviation())
    leg2_platform_dy: float = field(metadata=_deviation())
    leg2_platform_dz: float = field(metadata=_deviation())
    leg2_offset: float = field(metadata=_deviation())
    leg3_base_dx: float = field(metadata=_deviation())
    leg3_base_dy: float = field(metadata=_deviation())
    leg3_base_dz: float = field(metadata=_deviation())
    leg3_platform_dx: float = field(metadata=_deviation())
    leg3_platform_dy: float = field(metadata=_deviation())
    leg3_platform_dz: float = field(metadata=_deviation())
    leg3_offset: float = field(metadata=_deviation())
    leg4_base_dx: float = field(metadata=_deviation())
    leg4_base_dy: float = field(metadata=_deviation())
    leg4_base_dz: float = field(metadata=_deviation())
    leg4_platform_dx: float = field(metadata=_deviation())
    leg4_platform_dy: float = field(metadata=_deviation())
    leg4_platform_dz: float = field(metadata=_deviation())
    leg4_offset: float = field(metadata=_deviation())
    leg5_base_dx: float = field(metadata=_deviation())
    leg5_base_dy: float = field(metadata=_deviation())
    leg5_base_dz: float = field(metadata=_deviation())
    leg5_platform_dx: float = field(metadata=_deviation())
    leg5_platform_dy: float = field(metadata=_deviation())
    leg5_platform_dz: float = field(metadata=_deviation())
    leg5_offset: float = field(metadata=_deviation())

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = _as_float(f.name, getattr(self, f.name))
            object.__setattr__(self, f.name, value)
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
        shortest = float(np.min(self.stroke_low[:5] + self.leg_offsets))
        if self.cp >= shortest:
            raise ParameterError(
                "cp",
                self.cp,
                f"must be less than the shortest stroke end (plus its leg's offset) {shortest!r} m",
            )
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
        for start, length, body in (
            ("leg_cylinder_start", "visual_cylinder_length", "leg cylinder"),
            ("central_guide_start", "central_guide_length", "central guide"),
        ):
            if getattr(self, start) >= getattr(self, length):
                raise ParameterError(
                    start,
                    getattr(self, start),
                    f"must be less than {length} = {getattr(self, length)!r} m (the {body} "
                    "would have no length)",
                )
        rods = self.visual_leg_radius + self.visual_rod_radius
        for i, lmin in enumerate(self.stroke_low[:5].tolist()):
            name = "L13_min" if i < 3 else "L45_min"
            if lmin + self.leg_offsets[i] <= rods:
                raise ParameterError(
                    name,
                    lmin,
                    f"plus leg{i + 1}_offset = {self.leg_offsets[i]!r} m must exceed "
                    f"visual_leg_radius + visual_rod_radius = {rods:.6g} m (the length of "
                    "the leg rods)",
                )

    # --- derived quantities (the anchor points of docs/geometry.md) -------------------------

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
    def leg_offsets(self) -> np.ndarray:
        """``leg{i}_offset``, i = 1..5, shape (5,) (m): the true length of leg i is its
        actuator reading plus its offset."""
        return np.array([getattr(self, f"leg{i}_offset") for i in range(1, 6)])

    @cached_property
    def base_deviations(self) -> np.ndarray:
        """``leg{i}_base_d{x,y,z}``, shape (5, 3) (m): rows 0-2 in {0} (Base-1), rows 3-4
        in {2} (Base-2)."""
        return self._deviations("base")

    @cached_property
    def platform_deviations(self) -> np.ndarray:
        """``leg{i}_platform_d{x,y,z}``, shape (5, 3) (m): rows 0-2 in {3} (Platform-1),
        rows 3-4 in {5} (Platform-2)."""
        return self._deviations("platform")

    def _deviations(self, body: str) -> np.ndarray:
        return np.array(
            [[getattr(self, f"leg{i}_{body}_d{axis}") for axis in "xyz"] for i in range(1, 6)]
        )

    @cached_property
    def base1_anchors(self) -> np.ndarray:
        """``B_i`` in {0}, i = 1..3, shape (3, 3), one row per leg: the drawing's (Eq. 6a,
        in the plane ``z = 0``) plus ``leg{i}_base_d{x,y,z}``."""
        drawing = self.rB1 * np.stack([np.cos(self.phi), np.sin(self.phi), np.zeros(3)], axis=1)
        return drawing + self.base_deviations[:3]

    @cached_property
    def platform1_anchors(self) -> np.ndarray:
        """``p_i`` in {3}, i = 1..3, shape (3, 3): the drawing's (Eq. 6b) plus
        ``leg{i}_platform_d{x,y,z}``."""
        drawing = self.rP1 * np.stack([np.cos(self.phi), np.sin(self.phi), np.zeros(3)], axis=1)
        return drawing + self.platform_deviations[:3]

    @cached_property
    def base2_anchors(self) -> np.ndarray:
        """``b_i`` in {2}, i = 4, 5, shape (2, 3): the drawing's (leg 4 at +zeta1, leg 5 at
        -zeta1) plus ``leg{i}_base_d{x,y,z}``."""
        c, s = math.cos(self.zeta1), math.sin(self.zeta1)
        return self.rB2 * np.array([[c, s, 0.0], [c, -s, 0.0]]) + self.base_deviations[3:]

    @cached_property
    def platform2_anchors(self) -> np.ndarray:
        """``p_i`` in {5}, i = 4, 5, shape (2, 3): the drawing's (leg 4 at +zeta2, leg 5 at
        -zeta2) plus ``leg{i}_platform_d{x,y,z}``."""
        c, s = math.cos(self.zeta2), math.sin(self.zeta2)
        return self.rP2 * np.array([[c, s, 0.0], [c, -s, 0.0]]) + self.platform_deviations[3:]

    @property
    def deviations(self) -> dict[str, float]:
        """The 35 calibration deviations ``{name: value}`` (m), in :data:`DEVIATION_NAMES`
        order."""
        return {name: getattr(self, name) for name in DEVIATION_NAMES}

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
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(name, value, "must be a number (SI units)")
    try:
        value = float(value)
    except (OverflowError, ValueError):  # an integer of hundreds of digits
        raise ParameterError(
            name, _digits(value), "is beyond the largest float (about 1.8e308)"
        ) from None
    if not math.isfinite(value):
        raise ParameterError(name, value, "must be finite")
    return value


def _digits(value: object) -> str:
    """A huge integer named by its size, not printed whole."""
    if isinstance(value, numbers.Integral):
        return f"an integer of about {int(int(value).bit_length() * 0.30103) + 1} digits"
    return repr(value)[:40]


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


def default_params_path() -> Path:
    """Path of the packaged ``dpra.yaml``."""
    return Path(str(resources.files("dpra_pin.data") / "config" / "dpra.yaml"))


#: Largest parameter file read (bytes); the packaged one is about 5 KB.
MAX_PARAMS_FILE = 1 << 20

# YAML 1.1 reads 2e-2 or 1E3 (no decimal point) as strings; a parameter file means numbers.
_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")


class _ParamsLoader(yaml.SafeLoader):
    """PyYAML's safe loader, stricter: no aliases (no expansion bombs), no duplicate
    keys, and exponent floats without a decimal point are numbers."""

    # a copy, so that the resolver added below does not change yaml.SafeLoader
    yaml_implicit_resolvers: ClassVar[dict] = {
        k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, "aliases (*name) are not allowed in a parameter file", mark
            )
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode):  # a list or a mapping as a key
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    "a key must be a parameter name, not a list or a mapping",
                    key_node.start_mark,
                )
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


_ParamsLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789"))


def _yaml_message(exc: yaml.YAMLError) -> str:
    """One line: what is wrong and where."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"not valid YAML{where}: {problem}"


def _read_yaml(path: object) -> dict:
    if not isinstance(path, (str, os.PathLike)) or isinstance(path, bytes):
        raise ParameterError("params", path, "must be the path of a YAML file")
    try:  # a regular file only (a FIFO would block), at most the limit
        raw = read_input_file(path, "params", MAX_PARAMS_FILE)
    except InputError as exc:
        reason = exc.reason + (": not a parameter file" if "larger" in exc.reason else "")
        raise ParameterError("params", str(exc.value), reason) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ParameterError("params", str(path), "is not UTF-8 text") from None
    try:
        data = yaml.load(text, Loader=_ParamsLoader)
    except yaml.YAMLError as exc:
        raise ParameterError("params", str(path), _yaml_message(exc)) from None
    except RecursionError:
        raise ParameterError("params", str(path), "is nested too deeply") from None
    except ValueError:  # Python reads integers of at most 4300 digits
        raise ParameterError(
            "params", str(path), "holds an integer of thousands of digits: not a parameter value"
        ) from None
    if not isinstance(data, dict):
        raise ParameterError("params", str(path), "must be a mapping of name: value")
    return data


#: The packaged defaults as last parsed, by (path, size, modification time) of the file.
_DEFAULTS: dict[tuple[str, int, int], dict] = {}


def _default_values() -> dict:
    """A fresh copy of the packaged defaults: the file is parsed again only when it has
    changed (its path, size or modification time), not by every :func:`load_params`
    (PyYAML's parser takes ~6 ms of CPU for it, and the CLI and the library load the
    parameters many times)."""
    path = default_params_path()
    try:
        st = os.stat(path)
    except OSError:
        return _read_yaml(path)  # the reason, as for any parameter file
    key = (str(path), st.st_size, st.st_mtime_ns)
    values = _DEFAULTS.get(key)
    if values is None:
        values = _read_yaml(path)
        _DEFAULTS.clear()
        _DEFAULTS[key] = values
    return dict(values)


def parse_overrides(items: Iterable[str]) -> dict[str, float]:
    """Parse ``NAME=VALUE`` strings (the CLI's ``--set``) into a mapping.

    Raises:
        ParameterError: A malformed item, a value that is not a number, or a name
            given twice (the second would silently win).
    """
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(item, item, "expected NAME=VALUE")
        if name in out:
            raise ParameterError(
                name, text, f"is set twice ({out[name]!r}, then {text}): set it once"
            )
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
    values = _default_values()
    if path is not None:
        values.update(_read_yaml(path))
    if overrides is not None and not isinstance(overrides, Mapping):
        raise ParameterError("overrides", overrides, "must be a mapping of name: value")
    if overrides:
        values.update(overrides)
    return Params.from_mapping(values)
