"""Explicit cases for the items of issue 25 (reliability, second round) that need no
subprocess: the roll inside its stroke, huge numbers and odd keys in parameters, empty
and odd paths, FIFOs and devices, repeated options and the other silent choices, counts,
bounded times and workspace sweeps. The signals are in ``test_robustness_signals.py``,
the sweep table and Dask in ``test_robustness_dask.py``."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from helpers import reject_constant

import dpra_pin
from dpra_pin.cli import main
from dpra_pin.errors import BrowserNotFoundError, InputError, ParameterError

HOME = ["0.941", "0.941", "0.94124206", "0.71489817", "0.71489817", "0"]


def run(capsys, argv):
    status = main(argv)
    cap = capsys.readouterr()
    assert "Traceback" not in cap.err
    return status, cap.out, cap.err


def one_line_error(capsys, argv, *words):
    status, out, err = run(capsys, argv)
    assert status == 2, (argv, out, err)
    assert err.count("\n") == 1 and err.startswith(f"dpra {argv[0]}: error:"), err
    for w in words:
        assert w in err, (w, err)
    return err


def json_out(capsys, argv):
    status, out, err = run(capsys, argv)
    assert status == 0, err
    return json.loads(out, parse_constant=reject_constant)


# --- the roll inside its stroke (the wrong answer) -----------------------------------------

#: The issue's strokes and rolls: (theta6_min, theta6_max, theta6).
ROLL_CASES = [(-6.0, -3.5, -5.0), (0.0, 6.2, 4.0), (3.0, 6.0, 3.1416)]


@pytest.mark.parametrize(("low", "high", "roll"), ROLL_CASES)
def test_ik_returns_the_roll_inside_its_stroke(low, high, roll, capsys):
    strokes = ["--set", f"theta6_min={low}", "--set", f"theta6_max={high}"]
    a = ["0.9", "0.9", "0.9", "0.7", "0.7", repr(roll)]
    dk = json_out(capsys, ["dk", *a, *strokes, "--json"])
    assert dk["within_limits"]
    pose = [repr(v) for v in (*dk["position"], *dk["rpy"])]
    ik = json_out(capsys, ["ik", *pose, *strokes, "--json"])
    np.testing.assert_allclose(ik["actuators"], [float(x) for x in a], atol=1e-11)
    assert ik["central_joints"][5] == ik["actuators"][5]
    assert ik["other_roll"] is None  # a stroke narrower than one turn holds one value


@pytest.mark.parametrize(("low", "high", "roll"), ROLL_CASES)
def test_library_ik_scalar_and_batch_agree_on_the_roll(low, high, roll, params):
    p = params.replace(theta6_min=low, theta6_max=high)
    a = np.array([0.9, 0.9, 0.9, 0.7, 0.7, roll])
    pose = dpra_pin.direct_kinematics(p, a).pose
    one = dpra_pin.inverse_kinematics(p, pose)
    assert abs(one.actuators[5] - roll) < 1e-12 and low <= one.actuators[5] <= high
    batch = dpra_pin.inverse_kinematics_batch(p, [pose.translation], [pose.rotation])
    assert batch.in_stroke[0] and abs(batch.actuators[0, 5] - roll) < 1e-12
    assert np.isnan(batch.other_roll[0])


def test_a_stroke_of_more_than_one_turn_names_the_other_roll(params, capsys):
    p = params.replace(theta6_min=-2 * math.pi, theta6_max=2 * math.pi)
    pose = dpra_pin.direct_kinematics(p, [0.9, 0.9, 0.9, 0.7, 0.7, 1.0]).pose
    ik = dpra_pin.inverse_kinematics(p, pose)
    assert abs(ik.actuators[5] - 1.0) < 1e-12  # the value atan2 gives, inside the stroke
    assert abs(ik.other_roll - (1.0 - 2 * math.pi)) < 1e-12
    batch = dpra_pin.inverse_kinematics_batch(p, [pose.translation], [pose.rotation])
    assert abs(batch.other_roll[0] - ik.other_roll) < 1e-12
    strokes = ["--set", f"theta6_min={-2 * math.pi!r}", "--set", f"theta6_max={2 * math.pi!r}"]
    words = [repr(float(v)) for v in (*pose.translation, *pin.rpy.matrixToRpy(pose.rotation))]
    status, out, _ = run(capsys, ["ik", *words, *strokes])
    assert status == 0 and "is also inside its stroke" in out


def test_a_roll_outside_every_turn_of_the_stroke_is_out_of_stroke(params):
    p = params.replace(theta6_min=0.5, theta6_max=1.0)
    pose = dpra_pin.pose_from_xyzrpy(0.0, 0.0, 1.7, 0.0, 0.0, 2.0)  # 2 + 2 pi k: none inside
    with pytest.raises(dpra_pin.OutOfStrokeError, match="theta6"):
        dpra_pin.inverse_kinematics(p, pose)
    batch = dpra_pin.inverse_kinematics_batch(p, [pose.translation], [pose.rotation])
    assert batch.reachable[0] and not batch.in_stroke[0]


# --- parameters: huge integers, list and mapping keys, FIFOs, devices ---------------------


@pytest.mark.parametrize("digits", [400, 5000])
def test_huge_integers_in_parameters_are_one_error(digits, params, tmp_path, capsys):
    big = 10**digits if digits < 4300 else None
    if big is not None:
        with pytest.raises(ParameterError, match="cp"):
            params.replace(cp=big)
        with pytest.raises(ParameterError, match="cp"):
            dpra_pin.load_params(overrides={"cp": big})
    f = tmp_path / "big.yaml"
    f.write_text("cp: " + "9" * digits + "\n")
    one_line_error(capsys, ["dk", *HOME, "--params", str(f)], "params" if big is None else "cp")


@pytest.mark.parametrize("key", ["[1, 2]", "{a: 1}", "? [cp]\n"])
def test_a_list_or_mapping_as_a_key_is_one_error(key, tmp_path, capsys):
    f = tmp_path / "k.yaml"
    f.write_text(f"{key}: 0.02\n" if not key.startswith("?") else key + ": 0.02\n")
    one_line_error(capsys, ["urdf", "--params", str(f)], "key")


def test_a_fifo_or_a_device_is_refused_without_blocking(tmp_path, capsys):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)  # no writer: opening it for reading would wait forever
    for path, words in ((fifo, "regular file"), (Path("/dev/zero"), "regular file")):
        with pytest.raises(ParameterError, match=words):
            dpra_pin.load_params(path)
        one_line_error(capsys, ["dk", *HOME, "--params", str(path)], words)
    one_line_error(capsys, ["dk", *HOME, "--params", str(tmp_path)], "folder")
    one_line_error(capsys, ["view", "--animate", str(fifo), "--no-wait"], "regular file")
    one_line_error(capsys, ["torques", "--csv", str(fifo)], "regular file")
    one_line_error(capsys, ["calibrate", str(fifo), "-o", str(tmp_path / "c.yaml")], "regular")


def test_a_parameter_set_twice_is_refused(capsys):
    one_line_error(capsys, ["urdf", "--set", "cp=0.02", "--set", "cp=0.03"], "cp", "twice")


# --- empty and odd paths -----------------------------------------------------------------

LONG = "x" * 300


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["urdf", "-o", ""], ["-o", "empty"]),
        (["mjcf", "-o", ""], ["-o", "empty"]),
        (["simulate", "--csv", ""], ["--csv", "empty"]),
        (["simulate", "--plots", ""], ["--plots", "empty"]),
        (["view", "--html", ""], ["--html", "empty"]),
        (["view", "--screenshot", ""], ["--screenshot", "empty"]),
        (["urdf", "-o", "-"], ["'-'"]),
        (["urdf", "-o", "a\nb.urdf"], ["line break"]),
        (["urdf", "-o", LONG], ["300 bytes", "255"]),
        (["mjcf", "-o", f"{LONG}/x.xml"], ["300 bytes"]),
        (["urdf", "-o", "/dev/null"], ["not a regular file"]),
        (["sweep", "--vary", "cp=0.01:0.03:2", "-o", "/dev/null"], ["not a regular file"]),
        (["urdf", "--params", ""], ["--params", "empty"]),
    ],
)
def test_odd_paths_are_one_error(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    one_line_error(capsys, argv, *words)
    assert list(tmp_path.iterdir()) == []  # nothing written, no folder made


def test_library_writers_refuse_long_names_and_odd_targets(params, tmp_path):
    for target in (tmp_path / LONG, tmp_path / LONG / "x.urdf", "-", "/dev/null", ""):
        with pytest.raises(InputError):
            dpra_pin.write_urdf(target, params)
        with pytest.raises(InputError):
            dpra_pin.write_mjcf(target, params)
    assert list(tmp_path.iterdir()) == []


def test_a_name_near_the_limit_is_written(params, tmp_path):
    """255 bytes is allowed: the temporary file beside it keeps a short name."""
    path = tmp_path / ("u" * 251 + ".xml")
    assert dpra_pin.write_urdf(path, params) == path and path.stat().st_size > 1000
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_a_failed_write_leaves_no_folder(tmp_path, capsys):
    deep = tmp_path / "deep" / "a" / "b" / "out.urdf"
    one_line_error(capsys, ["urdf", "-o", str(deep), "--set", "cp=99"], "cp")
    assert list(tmp_path.iterdir()) == []
    status, _, _ = run(capsys, ["urdf", "-o", str(deep)])
    assert status == 0 and deep.stat().st_size > 1000


def test_html_and_screenshot_on_one_file_are_refused(tmp_path, capsys):
    x = tmp_path / "x"
    x.write_text("old")
    one_line_error(capsys, ["view", "--html", str(x), "--screenshot", str(x)], "--html")
    assert x.read_text() == "old"


# --- repeated options and the other silent choices ---------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["urdf", "--params", "a.yaml", "--params", "b.yaml"],
        ["dk", *HOME, "--method", "paper", "--method", "pinocchio"],
        ["sweep", "--vary", "cp=0:0.04:2", "--step", "0.1", "--step", "0.2"],
        ["view", "--size", "64", "64", "--size", "32", "32", "--no-wait"],
        ["simulate", "--csv", "a.csv", "--csv", "b.csv"],
    ],
)
def test_an_option_given_twice_is_refused(argv, capsys):
    one_line_error(capsys, argv, "given twice")


def test_flags_and_collecting_options_may_repeat(capsys, tmp_path):
    a = json_out(capsys, ["dk", *HOME, "--json", "--json"])
    b = json_out(capsys, ["dk", *HOME, "--json"])
    assert a == b
    c = json_out(capsys, ["dk", *HOME, "--set", "cp=0.021", "--set", "h2=0.05", "--json"])
    assert c["position"] != b["position"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["sweep", "--vary", "cp=0.01:0.03:5", "--samples", "3"], ["leave out :COUNT"]),
        (["sweep", "--vary", "cp=0.01:0.03:2", "--plots", "d", "--no-plots"], ["--no-plots"]),
        (["sweep", "--vary", "cp=0.01:0.03:2", "--resume", "--overwrite"], ["--overwrite"]),
        (["sweep", "--vary", "cp=0.01:0.03:1e9"], ["COUNT", "[1, 1000000]"]),
        (["sweep", "--vary", "cp=0.01:0.03:1.5"], ["COUNT", "integer"]),
        (["dk", *HOME[:5], "-1e"], ["THETA6", "'-1e'"]),
        (["ik", "0", "0", "1.7", "0", "-2x", "0"], ["PITCH", "'-2x'"]),
    ],
)
def test_silent_choices_and_bad_counts_are_named(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    one_line_error(capsys, argv, *words)


def test_counts_in_float_form_are_counts(capsys, tmp_path):
    out = tmp_path / "s.csv"
    argv = ["sweep", "--vary", "cp=0.01:0.03:2e0", "--workers", "0", "--no-plots", "-o", str(out)]
    fast = ["--step", "0.25", "--angle-step", "0.17", "--points", "1e0", "--no-interference"]
    status, _, err = run(capsys, [*argv, *fast])
    assert status == 0, err
    assert out.read_text().count("\n") == 3  # header and 2 designs


def test_a_chromium_named_by_the_environment_is_never_replaced(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("DPRA_CHROMIUM", "/nonexistent/chromium")
    with pytest.raises(BrowserNotFoundError, match="nonexistent"):
        dpra_pin.viewer.find_chromium()
    one_line_error(capsys, ["view", "--screenshot", str(tmp_path / "x.png")], "nonexistent")
    assert list(tmp_path.iterdir()) == []


def _trajectory(tmp_path, times) -> Path:
    row = ",".join(HOME)
    f = tmp_path / "t.csv"
    f.write_text("t,L1,L2,L3,L4,L5,theta6\n" + "".join(f"{t!r},{row}\n" for t in times))
    return f


@pytest.mark.parametrize(
    ("times", "words"),
    [
        ([0.0, 1e300, 2e300, 1e308], ["+-1e+06 s"]),
        ([-1e308, 0.0, 1e308], ["+-1e+06 s"]),
        ([0.0, 1e-300, 2e-300, 3e-300], ["1e-09 s"]),
    ],
)
def test_trajectory_times_are_bounded(times, words, tmp_path, capsys):
    f = _trajectory(tmp_path, times)
    one_line_error(capsys, ["torques", "--csv", str(f), "--points", "3"], *words)  # no warning
    one_line_error(capsys, ["view", "--animate", str(f), "--no-wait"], *words)


def test_an_animation_step_from_the_t_column_is_bounded_like_dt(tmp_path, capsys):
    f = _trajectory(tmp_path, [0.0, 1e-6, 2e-6])
    one_line_error(capsys, ["view", "--animate", str(f), "--no-wait"], "t column", "--dt")


def test_the_library_workspace_is_bounded_like_the_cli(params):
    with pytest.raises(InputError, match="allow_long"):
        dpra_pin.positional_workspace(params, 0.001)
    with pytest.raises(InputError, match="allow_long"):
        dpra_pin.workspace.stewart_positional_workspace(params, None, 0.001)


# --- an interrupt that a library turns into another error, or swallows --------------------

#: A stand-in for a library whose import meets a Ctrl-C: it catches the interrupt and
#: either raises an ImportError ("MuJoCo is not installed" followed) or goes on.
FAKE_MUJOCO = """
import os, signal, time
try:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(2)
except BaseException:
    if {raise_import_error}:
        raise ImportError("no mujoco after the interrupt")
"""


@pytest.mark.parametrize("raise_import_error", [True, False])
def test_an_interrupt_a_library_turns_into_an_error_or_swallows(
    raise_import_error, tmp_path, monkeypatch, capsys
):
    (tmp_path / "mujoco.py").write_text(FAKE_MUJOCO.format(raise_import_error=raise_import_error))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "mujoco", raising=False)
    status, _, err = run(capsys, ["mjcf"])
    assert status == 130 and err == "dpra mjcf: interrupted\n", err
    assert "not installed" not in err


_MAIN = "import sys; from dpra_pin.cli import main; sys.exit(main(sys.argv[1:]))"


@pytest.mark.slow
def test_a_closed_stdout_is_one_line(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-c", _MAIN, "ik", "0", "0", "1.7", "0", "0", "0", "--json"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        timeout=120,
        cwd=tmp_path,
        close_fds=True,
        preexec_fn=lambda: os.close(1),  # as `>&-`
    )
    assert proc.returncode == 2
    assert proc.stderr == "dpra ik: error: cannot write to stdout: it is closed\n"
