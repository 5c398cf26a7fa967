"""Actuator trajectories as CSV files: ``t,L1,L2,L3,L4,L5,theta6`` (s, m, rad).

:func:`write_trajectory_csv` writes them (``dpra simulate --csv``), :func:`read_actuator_csv`
reads them back (``dpra view --animate``), with or without the header and the time
column.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ..errors import InputError, InputTypeError, OutOfStrokeError
from ..files import atomic_write, read_input_file
from ..params import ACTUATOR_NAMES, Params
from ..validation import (
    MAX_TIME,
    MIN_TIME_STEP,
    check_actuators,
    check_params,
    check_times,
    is_float_text,
    real_array,
)

__all__ = [
    "MAX_CSV_BYTES",
    "MAX_TIME",
    "MIN_TIME_STEP",
    "check_times",
    "read_actuator_csv",
    "write_trajectory_csv",
]

#: Largest trajectory file read (bytes): about 500 000 rows of full-precision floats.
MAX_CSV_BYTES = 64 << 20


def write_trajectory_csv(
    times: Sequence[float],
    actuators: np.ndarray,
    path: str | os.PathLike,
    columns: Mapping[str, np.ndarray] | None = None,
) -> Path:
    """Write ``t,L1,..,theta6`` rows (floats in ``repr`` precision), atomically
    (:func:`dpra_pin.files.atomic_write`).

    Args:
        times: The instants (s), shape (N,).
        actuators: The actuator vectors (m, rad), shape (N, 6).
        path: The file to write.
        columns: More named columns of N values each (e.g. the tool pose and the
            joints), after the actuators; :func:`read_actuator_csv` skips them.

    Returns:
        The path written.

    Raises:
        InputError: The file cannot be written.
    """
    t = real_array(times, "times", "an (N,) array of times (s)")
    A = real_array(actuators, "actuators", "an (N, 6) array of actuator values")
    if t.ndim != 1 or A.shape != (t.size, 6):
        raise InputError("actuators", A.shape, f"expected ({t.size}, 6) for the {t.size} times")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(A))):
        raise InputError("trajectory", "(times, actuators)", "must be finite")
    buffer = io.StringIO(newline="")
    writer = csv.writer(buffer)
    extra = dict(columns or {})
    clash = [n for n in extra if n in ("t", *ACTUATOR_NAMES)]
    if clash:
        raise InputError("columns", clash, "names the time or an actuator: each column once")
    writer.writerow(["t", *ACTUATOR_NAMES, *extra])
    columns_in = [real_array(c, f"column {k}", "N numbers") for k, c in extra.items()]
    if any(c.shape != t.shape or not np.all(np.isfinite(c)) for c in columns_in):
        raise InputError("columns", list(extra), f"each must be {t.size} finite numbers")
    values = np.column_stack([A, *columns_in])
    for tk, row in zip(t.tolist(), values.tolist(), strict=True):
        writer.writerow([repr(tk), *(repr(x) for x in row)])
    path = atomic_write(path, buffer.getvalue(), "csv")
    return path


def read_actuator_csv(
    path: str | os.PathLike, params: Params | None = None
) -> tuple[np.ndarray | None, np.ndarray]:
    """Read actuator vectors from a CSV file.

    Columns ``L1, L2, L3, L4, L5, theta6`` (m, rad), optionally preceded by a time
    column ``t`` (s). A header row is optional; with one, columns are taken by name
    (extra columns are ignored), without one the file has 6 or 7 columns.

    Args:
        path: The CSV file.
        params: When given, every row is checked against the strokes.

    Returns:
        ``(t, A)``: the times (N,) or ``None``, and the actuators (N, 6).

    A file whose last line has no line end is refused as truncated (an interrupted copy
    or write): every file :func:`write_trajectory_csv` writes ends with one.

    Raises:
        InputError: Unreadable, not a regular file, larger than :data:`MAX_CSV_BYTES`,
            not UTF-8, truncated, bad header, wrong column count, non-numbers, times
            beyond :func:`check_times`.
        OutOfStrokeError: Some row outside the strokes (the row is named).
    """
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)) or not str(path):
        raise InputTypeError("CSV", path, "must be the path of a CSV file")
    if params is not None:
        check_params(params)
    what = f"CSV {os.fspath(path)}"
    raw = read_input_file(path, what, MAX_CSV_BYTES)  # a regular file: a FIFO would block
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(what, str(path), "is not UTF-8 text") from None
    if text and not text.endswith(("\n", "\r")):
        raise InputError(what, str(path), "its last line has no line end: the file looks truncated")
    try:
        rows = [
            r for r in csv.reader(io.StringIO(text, newline="")) if r and any(c.strip() for c in r)
        ]
    except csv.Error as exc:
        raise InputError(what, str(path), f"not a CSV file: {exc}") from None
    if not rows:
        raise InputError(what, path, "no rows")
    header = [c.strip() for c in rows[0]]
    first_line = 1
    if not all(is_float_text(c) for c in header):
        missing = [n for n in ACTUATOR_NAMES if n not in header]
        if missing:
            raise InputError(
                what, header, "header lacks column(s) " + ", ".join(missing) + " (need L1..theta6)"
            )
        cols = [header.index(n) for n in ACTUATOR_NAMES]
        t_col = header.index("t") if "t" in header else None
        rows, first_line = rows[1:], 2
        if not rows:
            raise InputError(what, path, "a header and no data")
    else:
        if len(header) not in (6, 7):
            raise InputError(
                what, header, f"expected 6 columns (L1..theta6) or 7 (t, L1..), got {len(header)}"
            )
        t_col = 0 if len(header) == 7 else None
        cols = list(range(len(header) - 6, len(header)))
    width = len(rows[0]) if first_line == 1 else len(header)
    values = np.empty((len(rows), 7))
    for k, row in enumerate(rows):
        line = first_line + k
        if len(row) != width:
            raise InputError(what, row, f"line {line}: {len(row)} columns, expected {width}")
        try:
            picked = [float(row[c]) for c in ([t_col] if t_col is not None else []) + cols]
        except ValueError:
            raise InputError(what, row, f"line {line}: not a number") from None
        if not all(math.isfinite(v) for v in picked):
            raise InputError(what, row, f"line {line}: non-finite value")
        values[k, 7 - len(picked) :] = picked
    A = values[:, 1:]
    t = values[:, 0].copy() if t_col is not None else None
    if t is not None:
        check_times(t, what)
    if params is not None:
        for k, a in enumerate(A):
            try:
                check_actuators(params, a)
            except OutOfStrokeError as exc:
                raise OutOfStrokeError(
                    [(f"{n} (line {first_line + k})", *rest) for n, *rest in exc.violations]
                ) from None
    return t, A
