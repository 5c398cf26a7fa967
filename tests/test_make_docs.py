"""``make docs`` (scripts/make_docs.py): its dry run, and a tiny real run (``--quick``,
two groups) into a temporary folder: the stamped sections, the figures, the figures'
values against the library, and sections of groups not run kept as they were."""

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
