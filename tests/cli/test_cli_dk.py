"""``dpra dk --method newton`` and ``dpra dk --csv IN -o OUT`` through ``main([...])``:
the batch file against the scalar command row by row and the reference chain."""

import csv
import json

import numpy as np
import pinocchio as pin
import pytest
from reference import central_chain, random_feasible_theta, readings

from dpra_pin.cli import main

#: Another assembly mode (Platform-1 below the base): outside the limits.
OUTSIDE = [0.754, 0.754, 1.1236, 0.7, 0.7, 0.0]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("method", ["paper", "newton", "pinocchio"])
def test_the_method_round_trips_and_newton_agrees_with_the_chain(method, params, rng, capsys):
    th = random_feasible_theta(params, rng, 1)[0]
    a = [*readings(params, th), th[5]]
    out = _json(capsys, ["dk", *(repr(float(x)) for x in a), "--method", method, "--json"])
    assert out["method"] == method  # a value --method accepts
    again = _json(capsys, ["dk", *(repr(float(x)) for x in a), "--method", out["method"], "--json"])
    assert again["method"] == method
    R, O = central_chain(params, th)["tool"]
    np.testing.assert_allclose(out["position"], O, atol=1e-10)
    np.testing.assert_allclose(out["rotation"], R, atol=1e-10)
    if method == "newton":
        assert out["solver"] == "newton"
        paper = _json(capsys, ["dk", *(repr(float(x)) for x in a), "--json"])
        assert paper["solver"] == "constant-jacobian"
        # full Newton converges quadratically: fewer iterations than the constant Jacobian
        assert out["iterations"] < paper["iterations"]


def test_dk_csv_matches_the_scalar_command_row_by_row(params, rng, tmp_path, capsys):
    th = random_feasible_theta(params, rng, 6)
    A = [[*readings(params, t), t[5]] for t in th] + [OUTSIDE]
    src = tmp_path / "in.csv"
    # columns by the header, in another order, with a column that is ignored
    order = ["theta6", "note", "L5", "L4", "L3", "L2", "L1"]
    lines = [",".join(order)]
    for a in A:
        by = dict(zip(["L1", "L2", "L3", "L4", "L5", "theta6"], a, strict=True))
        lines.append(",".join("x" if n == "note" else repr(float(by[n])) for n in order))
    src.write_text("\n".join(lines) + "\n")
    dst = tmp_path / "out.csv"
    assert main(["dk", "--csv", str(src), "-o", str(dst)]) == 0
    cap = capsys.readouterr()
    assert f"wrote {dst}" in cap.err and "7 rows" in cap.out
    rows = _rows(dst)
    assert list(rows[0]) == [
        *("L1", "L2", "L3", "L4", "L5", "theta6"),
        *("x", "y", "z", "roll", "pitch", "yaw"),
        "within_limits",
        "iterations",
    ]
    assert len(rows) == len(A)
    for k, (row, a) in enumerate(zip(rows, A, strict=True)):
        one = _json(capsys, ["dk", *(repr(float(x)) for x in a), "--json"])
        capsys.readouterr()
        np.testing.assert_allclose([float(row[n]) for n in "xyz"], one["position"], atol=1e-12)
        got = pin.rpy.rpyToMatrix(*(float(row[n]) for n in ("roll", "pitch", "yaw")))
        np.testing.assert_allclose(got, one["rotation"], atol=1e-12)
        assert row["within_limits"] == ("1" if one["within_limits"] else "0")
        assert int(row["iterations"]) == one["iterations"]
        if k < len(th):  # and the independent chain
            np.testing.assert_allclose(
                [float(row[n]) for n in "xyz"], central_chain(params, th[k])["tool"][1], atol=1e-10
            )
    assert rows[-1]["within_limits"] == "0"


def test_dk_csv_without_a_header_and_with_newton(params, rng, tmp_path, capsys):
    th = random_feasible_theta(params, rng, 3)
    src = tmp_path / "in.csv"
    src.write_text(
        "".join(",".join(repr(float(x)) for x in [*readings(params, t), t[5]]) + "\n" for t in th)
    )
    dst = tmp_path / "out.csv"
    assert main(["dk", "--csv", str(src), "-o", str(dst), "--method", "newton", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["rows"] == 3 and out["within_limits"] == 3
    for row, t in zip(_rows(dst), th, strict=True):
        np.testing.assert_allclose(
            [float(row[n]) for n in "xyz"], central_chain(params, t)["tool"][1], atol=1e-10
        )


HEADER = "L1,L2,L3,L4,L5,theta6\n"
GOOD = "0.941,0.941,0.941242,0.714898,0.714898,0\n"


@pytest.mark.parametrize(
    ("text", "extra", "words"),
    [
        (
            HEADER + GOOD + "\n" + "0.9,0.9,zero,0.7,0.7,0\n",
            [],
            "line 4: L3 = 'zero' is not a number",
        ),
        (HEADER + GOOD + "0.9,0.9,0.9,0.9,0.7,0\n", [], "L4 (CSV"),
        (
            HEADER + GOOD + "0.9,0.9,0.9,0.7,0.7,0\n" + "0.754,0.754,1.128,0.7,0.7,0\n",
            [],
            "line 4: no assembly",
        ),
        (HEADER + GOOD + "0.9,0.9,0.9,0.7\n", [], "line 3: 4 columns, expected 6"),
        (HEADER + "0.9,0.9,0.9,0.7,0.7,inf\n", [], "line 2: theta6 is not finite"),
        ("L1,L2,L3,L4,L5\n" + GOOD, [], "the header lacks theta6"),
        (HEADER, [], "a header and no data"),
        (HEADER + GOOD, ["--method", "pinocchio"], "--csv takes --method paper or newton"),
        (HEADER + GOOD, ["0.9"], "takes no positional values"),
    ],
)
def test_dk_csv_bad_input_is_one_line_exit_2_and_nothing_written(
    text, extra, words, tmp_path, capsys
):
    src = tmp_path / "in.csv"
    src.write_text(text)
    dst = tmp_path / "out.csv"
    assert main(["dk", "--csv", str(src), "-o", str(dst), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert not dst.exists()


def test_dk_csv_and_output_go_together(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text(HEADER + GOOD)
    assert main(["dk", "--csv", str(src)]) == 2
    assert "needs -o OUT" in capsys.readouterr().err
    assert main(["dk", "-o", str(tmp_path / "x.csv"), *GOOD.strip().split(",")]) == 2
    assert "give --csv IN too" in capsys.readouterr().err
    assert main(["dk", "--csv", str(src), "-o", str(src)]) == 2
    assert "is the input file" in capsys.readouterr().err
    assert src.read_text() == HEADER + GOOD
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.slow
def test_dk_csv_reads_the_calibration_plan_and_ik_inverts_it(tmp_path, capsys):
    """The plan of ``dpra calibrate --plan`` (with its # comment lines) through dk, and
    dk's output through ik: the actuators come back."""
    plan, poses, back = tmp_path / "plan.csv", tmp_path / "poses.csv", tmp_path / "back.csv"
    assert main(["calibrate", "--plan", "12", "-o", str(plan)]) == 0
    assert main(["dk", "--csv", str(plan), "-o", str(poses)]) == 0
    assert main(["ik", "--csv", str(poses), "-o", str(back)]) == 0
    capsys.readouterr()
    names = ["L1", "L2", "L3", "L4", "L5", "theta6"]
    with open(plan, newline="") as fh:
        start = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    end = _rows(back)
    assert len(start) == len(end) == 12
    a = np.array([[float(r[n]) for n in names] for r in start])
    b = np.array([[float(r[n]) for n in names] for r in end])
    np.testing.assert_allclose(b, a, atol=1e-9)


def test_a_bad_row_after_comments_is_named_by_its_line_in_the_file(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("# a comment\n" + HEADER + "# another\n" + GOOD + "0.9,x,0.9,0.7,0.7,0\n")
    assert main(["dk", "--csv", str(src), "-o", str(tmp_path / "o.csv")]) == 2
    assert "line 5: L2 = 'x' is not a number" in capsys.readouterr().err
