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
those rows back for ``--resume``. At the end the table is rewritten in design order
(:func:`write_csv`, :func:`write_parquet`), atomically.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..errors import InputError
from ..files import atomic_write
from .evaluation import METRICS, DesignResult, SweepSettings

__all__ = [
    "SETTINGS_COLUMNS",
    "TableWriter",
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

    Lines that do not parse (a row cut short by a crash while it was written) are
    skipped.

    Raises:
        InputError: The file cannot be read or has no header.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(str(path), str(path), f"cannot read: {exc.strerror}") from None
    records = list(csv.reader(io.StringIO(text)))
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
    ``"design"``); rows lost by a worker or crashed are evaluated again. Rows are
    matched to designs by their values (to 12 significant digits).

    Returns:
        ``{design index: result}``; empty if ``path`` does not exist.

    Raises:
        InputError: The table has other columns, was computed with other settings,
            fixed parameters or version (another ``config``), or holds designs not in ``designs``.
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
            "has other columns than this sweep (another --vary?); use another --output "
            "or drop --resume",
        )
    index = {_key(d, names): i for i, d in enumerate(designs)}
    done: dict[int, DesignResult] = {}
    for row in rows:
        if row["config"] != config:
            raise InputError(
                str(path),
                row["config"],
                "was computed with other settings, fixed parameters (step, points, "
                "seed, --set ...) or dpra_pin version; use another --output or drop --resume",
            )
        i = index.get(_key(row, names))
        if i is None:
            raise InputError(
                str(path),
                {n: row[n] for n in names},
                "holds a design that is not in this sweep; use another --output or drop --resume",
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


class TableWriter:
    """Appends rows to a sweep table as results arrive, one flushed line each.

    Args:
        path: The CSV file.
        columns: Its columns (:func:`table_columns`).
        append: Keep the rows already in ``path`` (``--resume``); otherwise the file
            starts anew with the header (written atomically).
    """

    def __init__(self, path: str | Path, columns: Sequence[str], *, append: bool = False):
        self.path = Path(path)
        self.columns = list(columns)
        header = _line(self.columns, {c: c for c in self.columns})
        if not (append and self.path.exists()):
            atomic_write(self.path, header, "table")
        else:
            text = self.path.read_text()
            if text and not text.endswith("\n"):  # a line cut short: end it
                with self.path.open("a") as f:
                    f.write("\n")
        self._file = self.path.open("a")

    def append(self, row: Mapping[str, object]) -> None:
        """Write one row and flush it to the file."""
        self._file.write(_line(self.columns, row))
        self._file.flush()

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> TableWriter:
        return self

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
