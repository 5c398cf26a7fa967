"""``dpra codegen``: the files it writes, its check, and its bad input (one line, exit 2)."""

import re

import pytest

from dpra_pin.cli import main
from dpra_pin.codegen.build import find_compiler


def test_codegen_writes_the_kernel_of_the_design(tmp_path, capsys):
    out = tmp_path / "k"
    assert main(["codegen", "-o", str(out), "--set", "leg2_base_dx=0.003"]) == 0
    captured = capsys.readouterr()
    names = ["dpra_kernel.h", "dpra_kernel.c", "dpra_kernel_test.c"]
    assert captured.err.splitlines() == [f"wrote {out / n}" for n in names]
    header = (out / "dpra_kernel.h").read_text()
    assert re.search(r"^#define DPRA_LEG2_BASE_DX 0\.003$", header, re.MULTILINE)
    assert re.search(r"^ \*   leg2_base_dx +\= 0\.003$", header, re.MULTILINE)
    lines = sum(len((out / n).read_text().splitlines()) for n in names[:2])
    assert f"kernel: {lines} lines" in captured.out


@pytest.mark.slow
@pytest.mark.skipif(find_compiler() is None, reason="no C compiler (.ci/run installs gcc)")
def test_codegen_check_compiles_and_runs_the_self_test(tmp_path, capsys):
    assert main(["codegen", "-o", str(tmp_path), "--check", "--set", "cp=0.03"]) == 0
    out = capsys.readouterr().out
    assert "all agree with the Python" in out and "largest errors" in out


@pytest.mark.parametrize(
    "args",
    [
        ["--set", "L13_min=2"],  # min above max: no design
        ["--set", "cp=0.9"],  # the offset exceeds the legs
        ["--set", "leg1_base_dz=0.5"],  # beyond any calibration deviation
        ["--set", "leg_u_limit=0.01"],  # no workspace for the self-test's configurations
        ["--params", "/no/such.yaml"],
    ],
)
def test_codegen_of_an_impossible_design_is_one_line(args, tmp_path, capsys):
    assert main(["codegen", "-o", str(tmp_path / "k"), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err and "Traceback" not in err
    assert not (tmp_path / "k" / "dpra_kernel.c").exists()


def test_codegen_into_an_unwritable_folder_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    for target in (blocker, blocker / "sub"):
        assert main(["codegen", "-o", str(target)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "error" in err and "Traceback" not in err
    assert main(["codegen"]) == 2  # -o is required
    assert "-o" in capsys.readouterr().err
