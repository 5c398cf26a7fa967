"""``make docs`` (scripts/make_docs.py): its dry run, and tiny real runs (``--quick``:
tool and sweep; realtime, dynamics and calibration) into a temporary folder: the stamped
sections, the figures, the figures' values against the library and against each other,
and sections of groups not run kept as they were."""

import importlib.util
import re
from pathlib import Path

import pytest

from dpra_pin.workspace.tool import tool_workspace

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "make_docs.py"


def _script():
    spec = importlib.util.spec_from_file_location("make_docs", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_dry_run_lists_the_groups_and_writes_nothing(tmp_path, capsys):
    md = _script()
    out = tmp_path / "docs"
    assert md.main(["--dry-run", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    for g in md.DEFAULT_GROUPS:
        assert sum(line.startswith(f"{g}: ") for line in lines) == 1
    assert "sweep_images" not in text  # long: only when named
    assert not out.exists()


def test_bad_group_is_a_usage_error(tmp_path):
    with pytest.raises(SystemExit) as exc:
        _script().main(["--only", "tool,nonsense", "--out", str(tmp_path)])
    assert exc.value.code == 2


@pytest.mark.slow  # 3.5 s of CPU
def test_quick_run_of_two_groups(tmp_path, params):
    md = _script()
    out = tmp_path / "docs"
    assert md.main(["--quick", "--only", "tool,sweep", "--out", str(out)]) == 0
    text = (out / "measured.md").read_text()
    assert text.startswith("# Measured figures (generated)")
    stamps = re.findall(r"_Generated (\d{4}-\d\d-\d\d \d\d:\d\d UTC).* on (.+?); commit", text)
    assert len(stamps) == 2 and all("cores" in m for _, m in stamps)
    for rpy in md.TOOL_RPYS:
        w = tool_workspace(params, rpy, 0.08)
        head = "| (" + ", ".join(f"{a:g}" for a in rpy) + ") rad"
        (row,) = [line for line in text.splitlines() if line.startswith(head)]
        assert f"| {w.strokes_only.volume:.4f} | {w.with_limits.volume:.4f} |" in row
        tag = md.rpy_tag(rpy)
        for stem in ("tool_section", "tool_conditioning", "tool_workspace_3d"):
            png = out / "img" / "workspace" / f"{stem}_{tag}.png"
            assert png.stat().st_size > 10_000
    tool_section = text.split("<!-- group:tool -->")[1].split("<!-- /group -->")[0]
    # a second run of another group keeps this one's section, stamp included
    assert md.main(["--quick", "--only", "sweep", "--out", str(out)]) == 0
    again = (out / "measured.md").read_text()
    assert tool_section in again and again.count("<!-- group:sweep -->") == 1


def _cells(section: str, first: str) -> list[str]:
    """The cells of the table row of ``section`` whose first cell is ``first``."""
    (row,) = [line for line in section.splitlines() if line.startswith(f"| {first} |")]
    return [c.strip().strip("*") for c in row.strip("|").split("|")][1:]


def _section(text: str, group: str) -> str:
    return text.split(f"<!-- group:{group} -->")[1].split("<!-- /group -->")[0]


@pytest.mark.slow
def test_quick_run_of_realtime_dynamics_calibration(tmp_path, params):
    import numpy as np

    import dpra_pin
    from dpra_pin.control.velocity_control import LinePath
    from dpra_pin.mechanics.torques import DEFAULT_POINTS, torques_along_path
    from dpra_pin.params import ACTUATOR_NAMES, DEVIATION_NAMES

    md = _script()
    out = tmp_path / "docs"
    groups = ("realtime", "dynamics", "calibration")
    assert md.main(["--quick", "--only", ",".join(groups), "--out", str(out)]) == 0
    text = (out / "measured.md").read_text()
    stamps = re.findall(
        r"^_Generated \d{4}-\d\d-\d\d \d\d:\d\d UTC.* on .+cores.+; commit", text, re.M
    )
    assert len(stamps) == 3

    rt = _section(text, "realtime")
    if "not timed" not in rt:
        cycle = float(_cells(rt, "control cycle, cold")[0])
        pin_warm = float(_cells(rt, "Pinocchio warm closed-loop solve (baseline)")[0])
        ratio = float(re.search(r"the compiled cycle \*\*(\d+)x\*\* cold", rt).group(1))
        assert ratio == pytest.approx(pin_warm / cycle, abs=1.0)

    dyn = _section(text, "dynamics")
    dm = dpra_pin.load()
    prof = torques_along_path(dm, LinePath(speed=0.5), points=DEFAULT_POINTS)
    for k, name in enumerate(ACTUATOR_NAMES):
        cells = _cells(dyn, name)
        assert float(cells[0]) == pytest.approx(
            np.abs(prof.static_motor_torques[:, k]).max(), abs=6e-4
        )
        assert float(cells[2]) == pytest.approx(
            np.abs(prof.dynamic_motor_torques[:, k]).max(), abs=6e-4
        )
    durations = [float(v) for v in _cells(dyn, "duration (s)")]
    assert durations[0] == durations[1] < durations[2]  # same ramps: same time; longer ramps
    speed = [line for line in dyn.split("### Speed")[1].splitlines() if line.startswith("| ")][2:]
    base = float(speed[0].split("|")[2])
    for line in speed:
        med, ratio = (float(c) for c in line.split("|")[2:4])
        # every cell is rounded to 0.1: the true ratio lies between these bounds
        low, high = (med - 0.05) / (base + 0.05), (med + 0.05) / (base - 0.05)
        assert low - 0.05 - 1e-9 <= ratio <= high + 0.05 + 1e-9

    cal = _section(text, "calibration")
    for case in ("full pose, random", "positions only, planned"):
        rms_before, _, rms_after, *_rest = (float(v) for v in _cells(cal, case)[:4])
        assert rms_after * 1e-6 < 1e-2 * rms_before * 1e-3  # the fit removes the error
        # leg3_platform_dy is unidentifiable (docs/calibration.md), every other is seen
        assert _cells(cal, case)[6] == str(len(DEVIATION_NAMES) - 1)
