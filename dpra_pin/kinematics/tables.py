"""Direct and inverse kinematics of whole CSV files (``dpra dk --csv``, ``dpra ik --csv``).

A table is a CSV file with a header naming its columns (in any order; other columns
are ignored) or, without a header, exactly the columns needed in their order; blank
lines and lines starting with ``#`` (comments, as in the plan ``dpra calibrate --plan``
writes) are skipped, and the lines named in errors count them:

* direct kinematics: ``L1, L2, L3, L4, L5, theta6`` (m, rad) in; the inputs plus the
  tool pose ``x, y, z`` (m) and ``roll, pitch, yaw`` (rad, Pinocchio's
  ``R = Rz(yaw) Ry(pitch) Rx(roll)``), ``within_limits`` (1 or 0: every joint limit
  holds) and ``iterations`` (of both mechanisms) out;
* inverse kinematics: ``x, y, z, roll, pitch, yaw`` in; the inputs plus
  ``L1..L5, theta6`` and ``within_limits`` out.

Both are solved by the batch solvers (:func:`~.direct.direct_kinematics_batch`,
:func:`~.inverse.inverse_kinematics_batch`) in blocks of :data:`BLOCK` rows, reporting
the fraction done. A row that cannot be solved (not a number, out of stroke, no
assembly, an unreachable pose) is refused by its line number in the file: nothing of
the table is returned.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import InputError, InputTypeError, OutOfStrokeError, UnreachablePoseError
from ..files import atomic_write, read_input_file
from ..params import ACTUATOR_NAMES, Params
from ..validation import MAX_ANGLE, is_float_text, stroke_violations
from .direct import direct_kinematics_batch
from .geometry import leg_joints_batch
from .inverse import inverse_kinematics_batch
from .limits import compute_within_limits

__all__ = [
    "BLOCK",
    "MAX_TABLE_BYTES",
    "POSE_COLUMNS",
    "KinematicsTable",
    "read_table",
    "solve_dk_table",
    "solve_ik_table",
    "write_table",
]

#: The pose columns: O6 (m) and roll-pitch-yaw (rad).
POSE_COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw")
#: Rows solved per batch call (between two progress reports).
BLOCK = 8192
#: Largest table read (bytes): about a million rows of full-precision floats.
MAX_TABLE_BYTES = 128 << 20


@dataclass(frozen=True, eq=False)
class KinematicsTable:
    """Named columns of equal length, in the order they are written.

    Attributes:
        columns: Column name -> (N,) values (SI; ``within_limits`` 0/1 and
            ``iterations`` are integers).
    """

    columns: dict[str, np.ndarray]

    @property
    def rows(self) -> int:
        """Number of rows."""
        return len(next(iter(self.columns.values())))


def read_table(
    path: str | os.PathLike, names: Sequence[str], what: str = "CSV"
) -> tuple[np.ndarray, np.ndarray]:
    """The columns ``names`` of a CSV file, and the line number of each row.

    Args:
        path: The file.
        names: The columns wanted, in the order returned.
        what: How the file is named in errors.

    Returns:
        ``(values (N, len(names)), lines (N,))``: finite floats and the 1-based line of
        each row in the file (blank lines and ``#`` comments are skipped).

    Raises:
        InputError: Unreadable, not UTF-8, no rows, a header without a wanted column,
            a row with the wrong number of columns, a value that is not a finite number
            (each named by its line).
    """
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)) or not str(path):
        raise InputTypeError(what, path, "must be the path of a CSV file")
    what = f"{what} {os.fspath(path)}"
    raw = read_input_file(path, what, MAX_TABLE_BYTES)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(what, str(path), "is not UTF-8 text") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    rows: list[list[str]] = []
    lines: list[int] = []
    try:
        for row in reader:
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#"):
                rows.append(row)
                lines.append(reader.line_num)
    except csv.Error as exc:
        raise InputError(what, str(path), f"line {reader.line_num}: not CSV: {exc}") from None
    if not rows:
        raise InputError(what, str(path), "no rows")
    header = [c.strip() for c in rows[0]]
    if all(is_float_text(c) for c in header):
        cols, width = list(range(len(names))), len(names)
        if len(header) != width:
            raise InputError(
                what,
                header,
                f"line {lines[0]}: no header, so {width} columns ({','.join(names)}) are "
                f"expected; got {len(header)}",
            )
    else:
        missing = [n for n in names if n not in header]
        if missing:
            raise InputError(
                what,
                header,
                f"line {lines[0]}: the header lacks {', '.join(missing)} (needs {','.join(names)})",
            )
        doubled = sorted({n for n in header if header.count(n) > 1 and n in names})
        if doubled:
            raise InputError(what, header, f"line {lines[0]}: column {doubled[0]} given twice")
        cols, width = [header.index(n) for n in names], len(header)
        rows, lines = rows[1:], lines[1:]
        if not rows:
            raise InputError(what, str(path), "a header and no data")
    values = np.empty((len(rows), len(names)))
    for k, (row, line) in enumerate(zip(rows, lines, strict=True)):
        if len(row) != width:
            raise InputError(what, row, f"line {line}: {len(row)} columns, expected {width}")
        for j, c in enumerate(cols):
            try:
                v = float(row[c])
            except ValueError:
                raise InputError(
                    what, row[c], f"line {line}: {names[j]} = {row[c].strip()!r} is not a number"
                ) from None
            if not math.isfinite(v):
                raise InputError(what, row[c], f"line {line}: {names[j]} is not finite")
            values[k, j] = v
    return values, np.array(lines, dtype=np.int64)


def _blocks(n: int, progress: Callable[[float], None] | None):
    for lo in range(0, n, BLOCK):
        yield slice(lo, min(n, lo + BLOCK))
        if progress is not None:
            progress(min(n, lo + BLOCK) / n)


def _rpy(R: np.ndarray) -> np.ndarray:
    """Roll-pitch-yaw of each rotation (N, 3, 3), as :func:`pin.rpy.matrixToRpy`."""
    return np.array([pin.rpy.matrixToRpy(r) for r in R]).reshape(-1, 3)


def solve_dk_table(
    params: Params,
    A: np.ndarray,
    lines: np.ndarray,
    *,
    method: str = "paper",
    what: str = "CSV",
    progress: Callable[[float], None] | None = None,
) -> KinematicsTable:
    """The direct kinematics of every row of a checked (N, 6) actuator table.

    Args:
        params: Design parameters.
        A: ``L1..L5, theta6`` per row (m, rad), finite.
        lines: The line of each row in its file (named in errors).
        method: ``"paper"`` (the paper's constant Jacobian) or ``"newton"``.
        what: The file, as named in errors.
        progress: Called with the fraction of rows done.

    Returns:
        The inputs, ``x, y, z, roll, pitch, yaw``, ``within_limits``, ``iterations``.

    Raises:
        OutOfStrokeError: A row outside the strokes (its line is named).
        InputError: A row with no assembly (its line is named).
    """
    n = A.shape[0]
    pos, rot, central = np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 6))
    its = np.empty(n, dtype=np.int64)
    for sl in _blocks(n, progress):
        try:
            res = direct_kinematics_batch(params, A[sl], method=method)
        except OutOfStrokeError as exc:
            line = int(lines[sl][exc.sample])
            raise OutOfStrokeError(
                [(f"{name} ({what} line {line})", *rest) for name, *rest in exc.violations]
            ) from None
        if not res.converged.all():
            k = int(np.flatnonzero(~res.converged)[0])
            raise InputError(
                what,
                A[sl][k].tolist(),
                f"line {int(lines[sl][k])}: no assembly of the mechanisms for these leg lengths",
            )
        pos[sl], rot[sl], central[sl] = res.positions, res.rotations, res.central_joints
        its[sl] = res.iterations.sum(axis=1)
    ok = compute_within_limits(params, central, leg_joints_batch(params, central))
    cols = {name: A[:, j] for j, name in enumerate(ACTUATOR_NAMES)}
    cols |= dict(zip(POSE_COLUMNS[:3], pos.T, strict=True))
    cols |= dict(zip(POSE_COLUMNS[3:], _rpy(rot).T, strict=True))
    cols |= {"within_limits": ok.astype(np.int64), "iterations": its}
    return KinematicsTable(cols)


def solve_ik_table(
    params: Params,
    P: np.ndarray,
    lines: np.ndarray,
    *,
    what: str = "CSV",
    progress: Callable[[float], None] | None = None,
) -> KinematicsTable:
    """The inverse kinematics of every row of a checked (N, 6) pose table.

    Args:
        params: Design parameters.
        P: ``x, y, z`` (m), ``roll, pitch, yaw`` (rad) per row, finite.
        lines: The line of each row in its file (named in errors).
        what: The file, as named in errors.
        progress: Called with the fraction of rows done.

    Returns:
        The inputs, ``L1..L5, theta6``, ``within_limits``.

    Raises:
        InputError: An angle beyond ``+-MAX_ANGLE`` rad (its line is named).
        UnreachablePoseError: A pose the closed form cannot reach (its line is named).
        OutOfStrokeError: A pose whose actuators leave their strokes (its line named).
    """
    n = P.shape[0]
    big = np.flatnonzero(np.any(np.abs(P[:, 3:]) > MAX_ANGLE, axis=1))
    if big.size:
        k = int(big[0])
        raise InputError(
            what,
            P[k, 3:].tolist(),
            f"line {int(lines[k])}: angles must be within +-{MAX_ANGLE:g} rad",
        )
    act, central = np.empty((n, 6)), np.empty((n, 6))
    for sl in _blocks(n, progress):
        R = np.array([pin.rpy.rpyToMatrix(*rpy) for rpy in P[sl, 3:]]).reshape(-1, 3, 3)
        res = inverse_kinematics_batch(params, P[sl, :3], R)
        bad = np.flatnonzero(~res.in_stroke)
        if bad.size:
            k = int(bad[0])
            line = int(lines[sl][k])
            if not res.reachable[k]:
                raise UnreachablePoseError(
                    f"{what} line {line}: the pose is unreachable", P[sl][k].tolist()
                )
            viol = stroke_violations(params.stroke_low, params.stroke_high, res.actuators[k])
            raise OutOfStrokeError(
                [(f"{name} ({what} line {line})", *rest) for name, *rest in viol]
            )
        act[sl], central[sl] = res.actuators, res.central_joints
    ok = compute_within_limits(params, central, leg_joints_batch(params, central))
    cols = {name: P[:, j] for j, name in enumerate(POSE_COLUMNS)}
    cols |= {name: act[:, j] for j, name in enumerate(ACTUATOR_NAMES)}
    cols["within_limits"] = ok.astype(np.int64)
    return KinematicsTable(cols)


def write_table(table: KinematicsTable, path: str | os.PathLike, what: str = "-o") -> Path:
    """Write the table as CSV (a header, floats in ``repr`` precision), atomically.

    Returns:
        The path written.

    Raises:
        InputError: The file cannot be written.
    """
    buffer = io.StringIO(newline="")
    writer = csv.writer(buffer)
    writer.writerow(list(table.columns))
    text = [
        [str(v) for v in col.tolist()] if col.dtype.kind == "i" else [repr(v) for v in col.tolist()]
        for col in table.columns.values()
    ]
    writer.writerows(zip(*text, strict=True))
    return atomic_write(path, buffer.getvalue(), what)
