"""Measured tool poses for the calibration: the CSV file, read and checked.

One row per measurement: the actuator readings ``L1..L5`` (m) and ``theta6`` (rad), the
measured tool point ``x, y, z`` (O6 in the world frame {0}, m) and, optionally, the
measured tool orientation ``roll, pitch, yaw`` (rad, Pinocchio's ``R = Rz(yaw) Ry(pitch)
Rx(roll)``). Every other column, a missing one, a value that is not a finite number or a
reading outside its stroke is refused with the row and column named.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import InputError, MeasurementError
from ..files import atomic_write, read_input_file
from ..params import ACTUATOR_NAMES, Params
from ..validation import LIMIT_TOLERANCE

__all__ = [
    "MAX_MEASUREMENT_FILE",
    "ORIENTATION_COLUMNS",
    "POSITION_COLUMNS",
    "Measurements",
    "check_measurements",
    "read_measurements",
    "write_actuators",
]

#: The measured tool point O6 (m, world axes).
POSITION_COLUMNS: tuple[str, ...] = ("x", "y", "z")
#: The measured tool orientation (rad), all three or none.
ORIENTATION_COLUMNS: tuple[str, ...] = ("roll", "pitch", "yaw")
#: Largest measurement file read (bytes): a million rows would be a mistake.
MAX_MEASUREMENT_FILE = 64 << 20


@dataclass(frozen=True, eq=False)
class Measurements:
    """N measured tool poses with the actuator readings that gave them.

    Attributes:
        actuators: ``(L1..L5, theta6)`` per row, shape (N, 6) (m, rad).
        positions: Measured O6 in {0}, shape (N, 3) (m).
        rotations: Measured R6, shape (N, 3, 3), or ``None`` (position-only data).
    """

    actuators: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray | None = None

    @property
    def count(self) -> int:
        """N, the number of measurements."""
        return int(self.actuators.shape[0])

    @property
    def full_pose(self) -> bool:
        """Whether the orientation was measured too."""
        return self.rotations is not None


def _columns(header: list[str], where: str) -> bool:
    """Check the header; whether it has the orientation columns."""
    names = [h.strip() for h in header]
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise MeasurementError(where, name, f"column {name!r} appears twice")
        seen.add(name)
    required = (*ACTUATOR_NAMES, *POSITION_COLUMNS)
    allowed = (*required, *ORIENTATION_COLUMNS)
    extra = [n for n in names if n not in allowed]
    if extra:
        raise MeasurementError(
            where,
            extra[0],
            f"unknown column(s) {', '.join(map(repr, extra))}; allowed: " + ", ".join(allowed),
        )
    missing = [n for n in required if n not in seen]
    if missing:
        raise MeasurementError(where, missing[0], "missing column(s) " + ", ".join(missing))
    orientation = [n for n in ORIENTATION_COLUMNS if n in seen]
    if orientation and len(orientation) < 3:
        absent = [n for n in ORIENTATION_COLUMNS if n not in seen]
        raise MeasurementError(
            where, absent[0], "roll, pitch and yaw come together: missing " + ", ".join(absent)
        )
    return bool(orientation)


def _read_text(path: object) -> tuple[str, str]:
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise MeasurementError("measurements", path, "must be the path of a CSV file")
    p = Path(path)
    try:  # a regular file only: a FIFO would block
        raw = read_input_file(p, str(p), MAX_MEASUREMENT_FILE)
    except InputError as exc:
        raise MeasurementError(str(p), str(p), exc.reason) from None
    try:
        return raw.decode("utf-8-sig"), str(p)
    except UnicodeDecodeError:
        raise MeasurementError(str(p), str(p), "is not UTF-8 text") from None


def read_measurements(path: object, params: Params) -> Measurements:
    """Read and check a measurement CSV (module docstring).

    Args:
        path: The CSV file (a header row, then one row per measurement; ``#`` starts a
            comment line).
        params: The parameters whose strokes the readings must respect.

    Raises:
        MeasurementError: Unreadable file, missing, unknown or repeated columns, a row of
            the wrong length, a value that is not a finite number, a reading outside its
            stroke, or no measurement at all (the row and column are named).
    """
    text, where = _read_text(path)
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise MeasurementError(where, "", "is empty: expected a header and measurement rows")
    header = [h.strip() for h in rows[0]]
    orientation = _columns(header, where)
    if len(rows) < 2:
        raise MeasurementError(where, "", "has a header but no measurement")
    index = {name: k for k, name in enumerate(header)}
    values = np.empty((len(rows) - 1, len(header)))
    for r, row in enumerate(rows[1:], start=1):
        if len(row) != len(header):
            raise MeasurementError(
                where, r, f"row {r} has {len(row)} values, the header {len(header)} columns"
            )
        for c, text_value in enumerate(row):
            try:
                v = float(text_value)
            except ValueError:
                raise MeasurementError(
                    where, text_value, f"row {r}, column {header[c]}: not a number"
                ) from None
            if not math.isfinite(v):
                raise MeasurementError(where, v, f"row {r}, column {header[c]}: not finite")
            values[r - 1, c] = v
    actuators = values[:, [index[n] for n in ACTUATOR_NAMES]]
    positions = values[:, [index[n] for n in POSITION_COLUMNS]]
    rotations = None
    if orientation:
        rpy = values[:, [index[n] for n in ORIENTATION_COLUMNS]]
        rotations = np.array([pin.rpy.rpyToMatrix(*angles) for angles in rpy])
    m = Measurements(actuators, positions, rotations)
    check_measurements(m, params, where)
    return m


def check_measurements(m: Measurements, params: Params, where: str = "measurements") -> None:
    """Every reading within its stroke (to :data:`~dpra_pin.limits.LIMIT_TOLERANCE`).

    Raises:
        MeasurementError: The first reading outside, with its row (1 = the first
            measurement) and the stroke.
    """
    low, high = params.stroke_low, params.stroke_high
    bad = (m.actuators < low - LIMIT_TOLERANCE) | (m.actuators > high + LIMIT_TOLERANCE)
    if bad.any():
        r, c = (int(v) for v in np.argwhere(bad)[0])
        value = float(m.actuators[r, c])
        excess, side = (low[c] - value, "below") if value < low[c] else (value - high[c], "above")
        raise MeasurementError(
            where,
            value,
            f"row {r + 1}, {ACTUATOR_NAMES[c]} = {value!r} is {excess:.3g} {side} its stroke "
            f"[{low[c]:.6g}, {high[c]:.6g}]",
        )


def write_actuators(path: object, actuators: np.ndarray, comment: str = "") -> Path:
    """Write actuator vectors as a CSV with the columns ``L1..L5, theta6`` (atomically),
    ready for the measured ``x, y, z`` (and ``roll, pitch, yaw``) columns."""
    out = io.StringIO()
    for line in comment.splitlines():
        out.write(f"# {line}\n")
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(ACTUATOR_NAMES)
    for a in np.asarray(actuators, dtype=float):
        writer.writerow([repr(float(v)) for v in a])
    return atomic_write(path, out.getvalue(), "output")
