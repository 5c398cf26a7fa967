"""``dpra ik``'s within_limits and ``dpra ik --csv IN -o OUT`` through ``main([...])``:
the batch file against the scalar command row by row and the reference legs."""

import csv
import json

import numpy as np
import pinocchio as pin
import pytest
from reference import central_chain, random_feasible_theta, readings

from dpra_pin.cli import main
from dpra_pin.kinematics.limits import LIMIT_NAMES


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _pose(params, th):
    R, O = central_chain(params, th)["tool"]
    return [*O, *pin.rpy.matrixToRpy(R)]


def test_ik_reports_within_limits_in_text_and_json(params, rng, capsys):
    th = random_feasible_theta(params, rng, 1)[0]
    pose = [repr(float(v)) for v in _pose(params, th)]
    out = _json(capsys, ["ik", *pose, "--json"])
    dk = _json(capsys, ["dk", *(repr(v) for v in out["actuators"]), "--json"])
    # the same configuration: the same verdict and the same violations as dk's
    assert out["within_limits"] is dk["within_limits"]
    assert out["limit_violations"] == dk["limit_violations"]
    assert set(out["limit_violations"]) <= set(LIMIT_NAMES)
    assert main(["ik", *pose]) == 0
    text = capsys.readouterr().out
    assert ("within the joint limits: yes" in text) is out["within_limits"]


def test_ik_outside_the_limits_is_named(params, capsys):
    # theta1 = 0.3 rad with the central U-joint limited to 0.2 rad: beyond it
    th = [0.3, 0.1, 0.95, -0.1, 0.05, 0.2]
    pose = [repr(float(v)) for v in _pose(params, th)]
    tight = ["--set", "theta12_limit=0.2"]
    out = _json(capsys, ["ik", *pose, *tight, "--json"])
    assert out["within_limits"] is False and out["limit_violations"] == ["theta1"]
    assert main(["ik", *pose, *tight]) == 0
    assert "within the joint limits: NO (theta1)" in capsys.readouterr().out
    assert _json(capsys, ["ik", *pose, "--json"])["within_limits"] is True


def test_ik_csv_matches_the_scalar_command_and_the_reference(params, rng, tmp_path, capsys):
    th = random_feasible_theta(params, rng, 8)
    src = tmp_path / "poses.csv"
    with open(src, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["yaw", "pitch", "roll", "z", "y", "x"])
        for t in th:
            w.writerow([repr(float(v)) for v in reversed(_pose(params, t))])
    dst = tmp_path / "act.csv"
    assert main(["ik", "--csv", str(src), "-o", str(dst), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["rows"] == 8 and out["output"] == str(dst)
    with open(dst, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == [
        *("x", "y", "z", "roll", "pitch", "yaw"),
        *("L1", "L2", "L3", "L4", "L5", "theta6"),
        "within_limits",
    ]
    names = ["L1", "L2", "L3", "L4", "L5", "theta6"]
    for row, t in zip(rows, th, strict=True):
        got = [float(row[n]) for n in names]
        np.testing.assert_allclose(got, [*readings(params, t), t[5]], atol=1e-10)
        one = _json(
            capsys, ["ik", *(row[n] for n in ("x", "y", "z", "roll", "pitch", "yaw")), "--json"]
        )
        np.testing.assert_allclose(got, one["actuators"], atol=1e-13)
        assert row["within_limits"] == ("1" if one["within_limits"] else "0")
    assert out["within_limits"] == sum(r["within_limits"] == "1" for r in rows)


HEADER = "x,y,z,roll,pitch,yaw\n"
GOOD = "0,0,1.7,0,0,0\n"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (HEADER + GOOD + "0,0,-1,0,0,0\n", "line 3: the pose is unreachable"),
        (HEADER + GOOD + GOOD + "0,0,2.7,0,0,0\n", "L1 (CSV"),
        (HEADER + GOOD + "0,0,1.7,0,nan,0\n", "line 3: pitch is not finite"),
        (HEADER + GOOD + "0,0,1.7,0,0,1e12\n", "line 3: angles must be within"),
        ("x,y,z\n" + GOOD, "the header lacks roll, pitch, yaw"),
        ("1,2\n", "line 1: no header, so 6 columns"),
    ],
)
def test_ik_csv_bad_rows_are_one_line_exit_2_and_nothing_written(text, words, tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text(text)
    dst = tmp_path / "out.csv"
    assert main(["ik", "--csv", str(src), "-o", str(dst)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert not dst.exists()
