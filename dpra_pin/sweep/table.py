"""The table of a design sweep: one row per design, CSV (and Parquet with pyarrow).

Columns (:func:`table_columns`): ``design`` (the index in the sweep), the varied
parameters by their :class:`~dpra_pin.params.Params` names (SI), the metrics of
:data:`dpra_pin.sweep.evaluation.METRICS` (units in the names), ``time_s`` (the design's wall
time), ``error`` and ``error_kind`` (empty when the design succeeded), then the
settings the row was computed with (``step_m``, ``angle_step_rad``, ``points``,
``seed``, ``interference`` 0 or 1) and ``config``
(:func:`dpra_pin.sweep.evaluation.config_fingerprint`). An empty cell is a metric not computed;
``inf`` a singular configuration among the points.

While a sweep runs, :class:`TableWriter` appends each row as it arrives and flushes it,
so an interrupted sweep keeps every finished design; :func:`resumed_results` reads
those rows back for ``--resume``. A row cut short by a crash (anywhere, its last field
``config`` included: a line without its line end) is dropped and its design evaluated
again, like a row that does not parse; when the writer appends to a table, it first cuts
such a last line off. At the end the table is rewritten in design order
(:func:`write_csv`, :func:`write_parquet`), atomically. No message advises a step that
would delete rows: a table of other settings is kept, and another ``--output`` asked for.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from contextlib import AbstractContextManager
from pathlib import Path

from ..errors import InputError
from ..files import atomic_write, read_input_file
from .evaluation import METRICS, DesignResult, SweepSettings

__all__ = [
    "MAX_TABLE_BYTES",
    "SETTINGS_COLUMNS",
    "TableWriter",
    "count_rows",
    "parquet_available",
    "read_rows",
    "result_row",
    "resumed_results",
    "table_columns",
    "write_csv",
    "write_parquet",
]

#: The settings columns, after the results.
SETTINGS_COLUMNS: tuple[str, ...] = (
    "step_m",
    "angle_step_rad",
    "points",
    "seed",
    "interference",
    "config",
)
_METRIC_KEYS = tuple(k for k, _ in METRICS)
_INT_COLUMNS = ("design", "points", "seed", "interference")
_TEXT_COLUMNS = ("error", "error_kind", "config")
#: Rows whose error is of these kinds are done; ``--resume`` evaluates the others
#: (``"crash"``, ``"worker"``) again.
_DONE_KINDS = ("", "design")
#: Largest table read back for ``--resume`` (bytes): a million designs of ~400 bytes.
MAX_TABLE_BYTES = 1 << 30


def table_columns(names: Sequence[str]) -> list[str]:
    """The columns of a sweep varying ``names``, in order."""
    return [
        "design",
        *names,
        *_METRIC_KEYS,
        "time_s",
        "error",
        "error_kind",
        *SETTINGS_COLUMNS,
    ]


def result_row(result: DesignResult, settings: SweepSettings, config: str) -> dict[str, object]:
    """One result as a table row ``{column: value}``."""
    return {
        "design": result.index,
        **result.values,
        **{k: result.metrics.get(k, math.nan) for k in _METRIC_KEYS},
        "time_s": result.seconds,
        "error": result.error,
        "error_kind": result.error_kind,
        "step_m": settings.step,
        "angle_step_rad": settings.angle_step,
        "points": settings.points,
        "seed": settings.seed,
        "interference": int(settings.interference),
        "config": config,
    }


def _cell(value: object) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, int):
        return str(value)
    x = float(value)  # type: ignore[arg-type]
    if math.isnan(x):
        return ""
    return repr(x)  # round-trips exactly


def _line(columns: Sequence[str], row: Mapping[str, object]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row[c]) for c in columns])
    return buf.getvalue()


def _parse(column: str, text: str) -> object:
    if column in _TEXT_COLUMNS:
        return text
    if column in _INT_COLUMNS:
        return int(text)
    return float(text) if text != "" else math.nan


def read_rows(path: str | Path) -> tuple[list[str], list[dict[str, object]]]:
    """The header and rows of a sweep table.

    Rows that do not parse are skipped (their designs are evaluated again): a last line
    without its line end (a row cut short by a crash while it was written, whichever
    field it was cut in), a row of the wrong length, a number that is not one, a field
    beyond the CSV reader's limit.

    Raises:
        InputError: The file cannot be read, is not a regular file, is larger than
            :data:`MAX_TABLE_BYTES`, is not UTF-8 text or has no header.
    """
    raw = read_input_file(path, str(path), MAX_TABLE_BYTES)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(str(path), str(path), "is not UTF-8 text (not a sweep table)") from None
    if text and not text.endswith("\n"):  # the last row was cut while it was written
        text = text[: text.rfind("\n") + 1]
    records = _records(text)
    if not records or "design" not in records[0]:
        raise InputError(str(path), str(path), "is not a sweep table (no header)")
    columns = records[0]
    rows = []
    for rec in records[1:]:
        if len(rec) != len(columns):
            continue
        try:
            rows.append({c: _parse(c, v) for c, v in zip(columns, rec, strict=True)})
        except ValueError:
            continue
    return columns, rows


def _records(text: str) -> list[list[str]]:
    """The CSV records of ``text``, skipping those the reader refuses (a field over its
    size limit)."""
    reader = csv.reader(io.StringIO(text))
    records = []
    while True:
        try:
            records.append(next(reader))
        except StopIteration:
            return records
        except csv.Error:
            continue


def count_rows(path: str | Path) -> int | None:
    """How many rows the table at ``path`` holds (0 if it is missing or empty); ``None``
    when the file is not a sweep table."""
    p = Path(path)
    if not p.exists() or p.stat().st_size == 0:
        return 0
    try:
        return len(read_rows(p)[1])
    except InputError:
        return None


def _key(values: Mapping[str, float], names: Sequence[str]) -> tuple[float, ...]:
    # 12 significant digits: the same design from linspace grids of other counts
    return tuple(float(f"{float(values[n]):.12g}") for n in names)


def resumed_results(
    path: str | Path,
    designs: Sequence[Mapping[str, float]],
    names: Sequence[str],
    config: str,
) -> dict[int, DesignResult]:
    """The designs of a sweep already done in the table at ``path`` (for ``--resume``).

    A row is done when it succeeded or its design failed (``error_kind`` ``""`` or
    ``"design"``); rows lost by a worker or crashed, and rows cut short (see
    :func:`read_rows`; a ``config`` that is the start of this sweep's, from a table
    whose cut line was ended rather than cut off), are evaluated again. Rows are matched
    to designs by their values (to 12 significant digits).

    Returns:
        ``{design index: result}``; empty if ``path`` does not exist.

    Raises:
        InputError: The table has other columns, was computed with other settings,
            fixed parameters or version (another ``config``), or holds designs not in
            ``designs``; the message asks for another output, never for a step that
            would delete the table's rows.
    """
    path = Path(path)
    if not path.exists():
        return {}
    columns, rows = read_rows(path)
    expected = table_columns(names)
    if columns != expected:
        raise InputError(
            str(path),
            columns,
            "has other columns than this sweep (another --vary?): it is kept as it is; "
            "give this sweep another --output",
        )
    index = {_key(d, names): i for i, d in enumerate(designs)}
    done: dict[int, DesignResult] = {}
    for row in rows:
        if row["config"] != config:
            if config.startswith(str(row["config"])):  # a row cut inside its last field
                continue
            raise InputError(
                str(path),
                row["config"],
                "was computed with other settings, fixed parameters (step, points, "
                "seed, --set ...) or dpra_pin version: it is kept as it is; give this "
                "sweep another --output",
            )
        i = index.get(_key(row, names))
        if i is None:
            raise InputError(
                str(path),
                {n: row[n] for n in names},
                "holds a design that is not in this sweep: it is kept as it is; give this "
                "sweep another --output",
            )
        if row["error_kind"] not in _DONE_KINDS:
            continue
        done[i] = DesignResult(
            i,
            dict(designs[i]),
            {k: float(row[k]) for k in _METRIC_KEYS},
            float(row["time_s"]),
            str(row["error"]),
            str(row["error_kind"]),
        )
    return done


class TableWriter(AbstractContextManager["TableWriter"]):
    """Appends rows to a sweep table as results arrive, one flushed line each.

    Args:
        path: The CSV file.
        columns: Its columns (:func:`table_columns`).
        append: Keep the rows already in ``path`` (``--resume``; a last line cut short is
            cut off first); otherwise the file starts anew with the header (written
            atomically).
    """

    def __init__(self, path: str | Path, columns: Sequence[str], *, append: bool = False):
        self.path = Path(path)
        self.columns = list(columns)
        header = _line(self.columns, {c: c for c in self.columns})
        if not (append and self.path.exists() and self.path.stat().st_size):
            atomic_write(self.path, header, "table")
        else:
            with self.path.open("rb+") as f:  # a last line cut short: cut it off
                data = f.read()
                if not data.endswith(b"\n"):
                    f.truncate(data.rfind(b"\n") + 1)
            if self.path.stat().st_size == 0:  # even the header was cut
                atomic_write(self.path, header, "table")
        self._file = self.path.open("a", encoding="utf-8")

    def append(self, row: Mapping[str, object]) -> None:
        """Write one row and flush it to the file."""
        self._file.write(_line(self.columns, row))
        self._file.flush()

    def close(self) -> None:
        self._file.close()

    def __exit__(self, *exc: object) -> None:
        self.close()


def write_csv(path: str | Path, columns: Sequence[str], rows: Sequence[Mapping]) -> Path:
    """Write the table atomically (temporary file, then rename); return ``path``."""
    header = _line(columns, {c: c for c in columns})
    return atomic_write(path, header + "".join(_line(columns, r) for r in rows), "table")


def parquet_available() -> bool:
    """Whether pyarrow is importable (for :func:`write_parquet`)."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return False
    return True


def write_parquet(path: str | Path, columns: Sequence[str], rows: Sequence[Mapping]) -> Path:
    """Write the table as Parquet atomically (needs pyarrow); return ``path``.

    Numbers are float64 (int64 for ``design``, ``points``, ``seed``, ``interference``),
    NaN where empty.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays = {}
    for c in columns:
        values = [r[c] for r in rows]
        if c in _TEXT_COLUMNS:
            arrays[c] = pa.array([str(v) for v in values], type=pa.string())
        elif c in _INT_COLUMNS:
            arrays[c] = pa.array([int(v) for v in values], type=pa.int64())
        else:
            arrays[c] = pa.array([float(v) for v in values], type=pa.float64())
    buffer = io.BytesIO()
    pq.write_table(pa.table(arrays), buffer)
    return atomic_write(path, buffer.getvalue(), "Parquet table")
