"""What the commands print: strict JSON, human tables in SI with mm and degrees beside,
and the ``wrote FILE`` line of each file written (on stderr)."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Iterable, Sequence

from ..errors import NumericalError

__all__ = ["emit_json", "finish_table", "joint_lines", "margin_text", "report_written"]

#: The coordinates that are lengths (m), printed with mm beside; the others are angles.
_LENGTHS = ("theta3", "L1", "L2", "L3", "L4", "L5")


def emit_json(data: object) -> None:
    """Write ``data`` as JSON to stdout: strict JSON, never NaN or Infinity.

    Raises:
        NumericalError: Some value is not finite (the first one is named by its key).
    """
    try:
        text = json.dumps(data, indent=2, allow_nan=False)
    except ValueError:
        raise NumericalError(
            "JSON output",
            f"{_first_non_finite(data, '') or 'a value'} is not finite (no NaN or inf in JSON)",
        ) from None
    sys.stdout.write(text + "\n")


def _first_non_finite(data: object, path: str) -> str:
    """The key path of the first non-finite float in ``data`` (``""`` if none)."""
    if isinstance(data, float) and not math.isfinite(data):
        return path or "a value"
    if isinstance(data, dict):
        items = data.items()
    elif isinstance(data, (list, tuple)):
        items = enumerate(data)
    else:
        return ""
    for key, value in items:
        found = _first_non_finite(value, f"{path}.{key}" if path else str(key))
        if found:
            return found
    return ""


def joint_lines(names: Sequence[str], values: Sequence[float]) -> list[str]:
    """One line per coordinate: m with mm beside, or rad with degrees beside."""
    out = []
    for name, v in zip(names, values, strict=True):
        if name in _LENGTHS:
            out.append(f"  {name:<7} {v: .9f} m    ({v * 1e3: .3f} mm)")
        else:
            out.append(f"  {name:<7} {v: .9f} rad  ({math.degrees(v): .4f} deg)")
    return out


def margin_text(name: str, value: float) -> str:
    """A limit margin with its unit: ``m`` (mm beside) for ``theta3`` and the strokes
    (``leg{i}_prismatic``), ``rad`` (degrees beside) for the angles."""
    if name == "theta3" or name.endswith("_prismatic"):
        return f"{value:.4g} m ({value * 1e3:.4g} mm)"
    return f"{value:.4g} rad ({math.degrees(value):.4g} deg)"


def report_written(paths: Iterable[object]) -> None:
    """``wrote FILE`` on stderr for each file written."""
    for path in paths:
        sys.stderr.write(f"wrote {path}\n")


def finish_table(args, table, *extra: str) -> int:
    """Write a :class:`~dpra_pin.kinematics.tables.KinematicsTable` to ``args.output``,
    say ``wrote OUT`` and print a summary (JSON with ``--json``): the rows, how many are
    within the joint limits, and the largest of each ``extra`` integer column."""
    from ..kinematics.tables import write_table

    path = write_table(table, args.output)
    ok = table.columns["within_limits"]
    out = {
        "input": str(args.csv),
        "output": str(path),
        "rows": table.rows,
        "within_limits": int(ok.sum()),
        "outside_limits_rows": int(table.rows - ok.sum()),
        "columns": list(table.columns),
    }
    for name in extra:
        out[f"max_{name}"] = int(table.columns[name].max())
    report_written([path])
    if args.json:
        emit_json(out)
        return 0
    text = f"{out['rows']} rows solved; {out['within_limits']} within the joint limits"
    for name in extra:
        text += f"; at most {out[f'max_{name}']} {name}"
    sys.stdout.write(text + "\n")
    return 0
