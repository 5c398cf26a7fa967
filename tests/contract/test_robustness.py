"""Explicit cases for every item of issue 14: bad input gets one line and exit 2 (or a
typed exception rooted at DpraError), nothing is half-written, no NaN is printed."""

from __future__ import annotations

import itertools
import json
import math
import random
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from helpers import reject_constant

import dpra_pin
import dpra_pin.control.trajectory
import dpra_pin.model.closed_loop
import dpra_pin.viewer
from dpra_pin.cli import main
from dpra_pin.errors import (
    DpraError,
    IllConditionedWarning,
    InputError,
    InputTypeError,
    NoAssemblyError,
    NumericalError,
    OutOfStrokeError,
    ParameterError,
    SingularityError,
    ViewerError,
)
from dpra_pin.validation import LIMIT_TOLERANCE

HOME = ["0.941", "0.941", "0.94124206", "0.71489817", "0.71489817", "0"]
#: Legs 1-2 on their lower stroke end, leg 3 near the fold where it crosses its U-joint
#: axis: condition number of J about 2.3e4 (outside the joint limits).
NEAR_SINGULAR = ["0.754", "0.754", "1.12", "0.7", "0.7", "0"]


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
    return json.loads(out, parse_constant=reject_constant), err


# --- 1. numbers in every float form ------------------------------------------------------


def test_negative_exponents_are_numbers_not_options(capsys):
    a, _ = json_out(capsys, ["ik", "0.1", "0", "1.7", "0", "-2e-1", "0", "--json"])
    b, _ = json_out(capsys, ["ik", "0.1", "0", "1.7", "0", "-0.2", "0", "--json"])
    assert a == b


@pytest.mark.slow
def test_dk_json_output_feeds_back_into_ik_and_view(capsys, tmp_path):
    dk, _ = json_out(capsys, ["dk", *HOME, "--json"])
    words = [repr(v) for v in (*dk["position"], *dk["rpy"])]
    assert any("e-" in w and w.startswith("-") for w in words), words  # e.g. -1.73e-17
    ik, _ = json_out(capsys, ["ik", *words, "--json"])
    np.testing.assert_allclose(ik["actuators"], dk["actuators"], atol=1e-12)
    html = tmp_path / "v.html"
    status, _, err = run(capsys, ["view", "--pose", *words, "--html", str(html)])
    assert status == 0 and html.stat().st_size > 1000, err


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["ik", "0", "0", "1.7", "nan", "0", "0"], ["ROLL", "finite"]),
        (["dk", *HOME[:5], "-inf"], ["THETA6", "finite"]),
        (["statics", *HOME, "--force", "1", "2", "x"], ["--force", "invalid number"]),
    ],
)
def test_bad_numbers_name_the_argument(argv, words, capsys):
    one_line_error(capsys, argv, *words)


# --- 2. every count, step, seed and period bounded; output paths first --------------------


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["check", "--samples", "0"], ["--samples", "[1, 100000]"]),
        (["check", "--samples", "1e12"], ["--samples", "[1, 100000]"]),
        (["check", "--seed", "-1"], ["--seed", ">= 0"]),
        (["bench", "--quick", "--seed", "-1"], ["--seed", ">= 0"]),
        (["simulate", "--period", "2e-6"], ["2e-06", "cycles", "at least"]),
        (["simulate", "--period", "-1"], ["--period", "(1e-06, 0.1]"]),
        (["workspace", "--angle-step", "10"], ["--angle-step", "rad"]),
        (["workspace", "--angle-step", "1"], ["--angle-step", "rad"]),
        (["workspace", "--step", "0.002"], ["--step", "--allow-long"]),
        (["view", "--animate", "demo", "--dt", "1e-300", "--no-wait"], ["--dt", "[0.001, 10]"]),
        (["view", "--size", "100000", "100000", "--no-wait"], ["--size", "[16, 4096]"]),
        (["torques", "--points", "0"], ["--points", "[3, 100000]"]),
        (["torques", "--points", "100000000"], ["--points"]),
        (["torques", "--speed", "1e-300"], ["--speed", "m/s"]),
        (["mjcf", "--timestep", "0"], ["--timestep"]),
        (["statics", *HOME, "--payload", "-5"], ["--payload", "kg"]),
        (["urdf", "--set", "rB1=1e300"], ["rB1", "[0.001, 10]"]),
        (["urdf", "--set", "d6=1e300"], ["d6"]),
        (["urdf", "--set", "l2=1e300"], ["l2"]),
        (["urdf", "--set", "rB1=1e-300"], ["rB1"]),
        (["check", "--set", "theta3_min=0.1", "--set", "theta3_max=0.2"], ["parameter"]),
    ],
)
def test_bounded_options(argv, words, capsys):
    one_line_error(capsys, argv, *words)


@pytest.fixture
def a_file(tmp_path):
    f = tmp_path / "a_file"
    f.write_text("old\n")
    return f


@pytest.mark.parametrize(
    ("argv", "target"),
    [
        (["simulate", "--plots", "{file}"], "dpra_pin.control.velocity_control.simulate"),
        (["simulate", "--csv", "{dir}"], "dpra_pin.control.velocity_control.simulate"),
        (["simulate", "--csv", "{file}/under"], "dpra_pin.control.velocity_control.simulate"),
        (["workspace", "--plots", "{file}"], "dpra_pin.workspace.positional_workspace"),
        (["torques", "--plots", "{file}"], "dpra_pin.mechanics.torques.torques_along_path"),
        (["view", "--html", "{dir}", "--no-wait"], "dpra_pin.viewer.show"),
        (["view", "--screenshot", "{dir}"], "dpra_pin.viewer.show"),
        (["view", "--screenshot", "{file}/under.png"], "dpra_pin.viewer.show"),
        (["urdf", "-o", "{dir}"], "dpra_pin.cli.commands.urdf.write_urdf"),
        (["mjcf", "-o", "/proc/dpra/x.xml"], "dpra_pin.mjcf.mjcf_string"),
    ],
)
def test_output_paths_are_checked_before_the_work(argv, target, a_file, monkeypatch, capsys):
    def never(*args, **kwargs):
        raise AssertionError(f"{target} ran before the output path was checked")

    module, name = target.rsplit(".", 1)
    monkeypatch.setattr(module + "." + name, never)
    argv = [w.format(file=a_file, dir=a_file.parent) for w in argv]
    one_line_error(capsys, argv)
    assert a_file.read_text() == "old\n"


def _fake_chromium(tmp_path: Path) -> Path:
    """A 'Chromium' that prints a GL log and writes no PNG."""
    exe = tmp_path / "chromium"
    exe.write_text(
        "#!/bin/sh\n"
        "echo '[0101/000000.000:ERROR:gl_surface_egl.cc(123)] EGL Driver message (Critical)'\n"
        "echo 'libGL error: failed to load driver: swrast'\n"
        "exit 1\n"
    )
    exe.chmod(0o755)
    return exe


def test_a_failed_screenshot_keeps_the_old_file_and_prints_no_gl_log(tmp_path, monkeypatch):
    monkeypatch.setenv("DPRA_CHROMIUM", str(_fake_chromium(tmp_path)))
    from dpra_pin.viewer import screenshot_html

    png = tmp_path / "old.png"
    png.write_bytes(b"old picture")
    with pytest.raises(ViewerError) as exc:
        screenshot_html("<html></html>", png)
    message = str(exc.value)
    assert "\n" not in message and "EGL" not in message and "libGL" not in message
    assert "libGL" in exc.value.log  # the log is kept, out of the message
    assert png.read_bytes() == b"old picture"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chromium", "old.png"]  # no temp


_MAIN = "import sys; from dpra_pin.cli import main; sys.exit(main(sys.argv[1:]))"


@pytest.mark.slow
def test_stdout_to_a_full_device_is_one_line_and_exit_2(tmp_path):
    with open("/dev/full", "w") as full:
        proc = subprocess.run(
            [sys.executable, "-c", _MAIN, "dk", *HOME, "--json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
            cwd=tmp_path,  # the installed package, not the source tree
        )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "stdout" in proc.stderr, proc.stderr


@pytest.mark.slow
def test_stdout_to_a_closed_pipe_is_one_line(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-c", _MAIN, "urdf"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    proc.stdout.close()  # the reader goes away (like `dpra urdf | head -0`)
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == 2
    assert err.count("\n") == 1 and "stdout" in err and "Traceback" not in err, err


# --- 3. no NaN or inf, reduced angles -----------------------------------------------------


def test_huge_wrenches_are_refused(capsys):
    one_line_error(capsys, ["statics", *HOME, "--force", "1e308", "1e308", "1e308"], "--force")


def test_ik_reduces_angles_and_refuses_absurd_ones(capsys):
    reduced, _ = json_out(capsys, ["ik", "0", "0", "1.7", "0", "0", repr(4 * math.pi), "--json"])
    plain, _ = json_out(capsys, ["ik", "0", "0", "1.7", "0", "0", "0", "--json"])
    np.testing.assert_allclose(reduced["actuators"], plain["actuators"], atol=1e-12)
    pose = dpra_pin.pose_from_xyzrpy(0, 0, 1.7, 0, 0, 3 * math.pi)  # -> pi, not -pi
    np.testing.assert_allclose(
        pose.rotation, dpra_pin.pose_from_xyzrpy(0, 0, 1.7, 0, 0, math.pi).rotation, atol=1e-15
    )
    one_line_error(capsys, ["ik", "0", "0", "1.7", "1e20", "0", "0"], "roll", "1000")


def test_an_empty_region_is_null_in_json(capsys):
    argv = ["workspace", "--step", "0.1", "--section-step", "0.05", "--angle-step", "0.08"]
    out, _ = json_out(capsys, [*argv, "--set", "sph45_cone_limit=0.001", "--json"])
    assert out["orientational_limits"]["area_rad2"] == 0
    assert out["orientational_limits"]["theta4_range"] is None
    assert out["conditioning"]["count"] == 0 and out["conditioning"]["median"] is None
    status, text, _ = run(capsys, [*argv, "--set", "sph45_cone_limit=0.001"])
    assert status == 0 and "nan" not in text.lower()


def test_non_finite_json_is_an_error_not_output(capsys):
    from dpra_pin.cli.output import emit_json

    with pytest.raises(NumericalError, match=r"a\.1\.b is not finite"):
        emit_json({"a": [0.0, {"b": math.nan}]})
    assert capsys.readouterr().out == ""


# --- 4. the round trip on the stroke limits ------------------------------------------------


@pytest.mark.slow
def test_dk_ik_round_trip_on_the_stroke_limits(params):
    """Every min/mid/max grid point that assembles within the joint limits comes back
    from ik(dk(a).pose) (issue 14: 531 of 648 failed by 1.55e-15 below the stroke)."""
    levels = [
        (lo, 0.5 * (lo + hi), hi)
        for lo, hi in zip(params.stroke_low, params.stroke_high, strict=True)
    ]
    tried = failed = 0
    for a in itertools.product(*levels):
        try:
            dk = dpra_pin.direct_kinematics(params, a)
        except NoAssemblyError:
            continue
        tried += 1
        try:
            ik = dpra_pin.inverse_kinematics(params, dk.pose)
        except OutOfStrokeError:
            failed += dk.within_limits
            continue
        assert np.all(ik.actuators >= params.stroke_low) and np.all(
            ik.actuators <= params.stroke_high
        )
        np.testing.assert_allclose(ik.actuators[:5], a[:5], atol=1e-11)
        roll = math.remainder(ik.actuators[5] - a[5], 2 * math.pi)  # -pi and pi: one angle
        assert abs(roll) < 1e-12
    assert tried > 600 and failed == 0


def test_the_slack_at_the_strokes_is_limit_tolerance(params):
    low = params.stroke_low
    a = low.copy()
    a[0] -= 0.5 * LIMIT_TOLERANCE
    clipped = dpra_pin.model.closed_loop.check_actuators(params, a)
    assert clipped[0] == low[0]
    a[0] = low[0] - 10 * LIMIT_TOLERANCE
    with pytest.raises(OutOfStrokeError, match="L1"):
        dpra_pin.model.closed_loop.check_actuators(params, a)


# --- 5. every library error rooted at DpraError --------------------------------------------


def _home(dm):
    return dpra_pin.home_actuators(dm=dm)


@pytest.mark.parametrize(
    ("call", "error", "base", "words"),
    [
        (
            lambda p, dm: dpra_pin.direct_kinematics(p, _home(dm), max_iter=1.5),
            InputTypeError,
            TypeError,
            "max_iter",
        ),
        (
            lambda p, dm: dpra_pin.direct_kinematics(p, _home(dm), tol=-1),
            InputError,
            ValueError,
            "tol",
        ),
        (
            lambda p, dm: dpra_pin.direct_kinematics(p, _home(dm), ftol=0.0),
            InputError,
            ValueError,
            "ftol",
        ),
        (
            lambda p, dm: dpra_pin.direct_kinematics(p, _home(dm) + 1e-3j),
            InputTypeError,
            TypeError,
            "complex",
        ),
        (
            lambda p, dm: dpra_pin.direct_kinematics_batch(p, [_home(dm) + 0j]),
            InputTypeError,
            TypeError,
            "complex",
        ),
        (
            lambda p, dm: dpra_pin.paper_jacobian(p, *_dk_joints(p, dm), threshold=-1),
            InputError,
            ValueError,
            "threshold",
        ),
        (
            lambda p, dm: dpra_pin.static_forces(
                dm, dpra_pin.home_configuration(dm).q, threshold=0.5
            ),
            InputError,
            ValueError,
            "threshold",
        ),
        (
            lambda p, dm: dpra_pin.solve_closed_loop(None, _home(dm)),
            InputTypeError,
            TypeError,
            "DpraModel",
        ),
        (
            lambda p, dm: dpra_pin.solve_closed_loop(dm, _home(dm), tol=-1),
            InputError,
            ValueError,
            "tol",
        ),
        (lambda p, dm: dpra_pin.load("x"), InputTypeError, TypeError, "Params"),
        (lambda p, dm: dpra_pin.load_params(5), ParameterError, ValueError, "path"),
        (
            lambda p, dm: dpra_pin.load_params("/dev/zero"),
            ParameterError,
            ValueError,
            "not a regular file",
        ),
        (lambda p, dm: p.replace(cp="x"), ParameterError, ValueError, "cp"),
        (lambda p, dm: p.replace(cp=math.inf), ParameterError, ValueError, "finite"),
        (
            lambda p, dm: dpra_pin.orientational_workspace(p, step=10),
            InputError,
            ValueError,
            "angle step",
        ),
        (lambda p, dm: dpra_pin.positional_workspace(p, step=10), InputError, ValueError, "step"),
        (
            lambda p, dm: dpra_pin.control.trajectory.read_actuator_csv(None),
            InputTypeError,
            TypeError,
            "CSV",
        ),
        (
            lambda p, dm: dpra_pin.viewer.demo_trajectory(p, _home(dm), dt=0),
            InputError,
            ValueError,
            "dt",
        ),
        (
            lambda p, dm: dpra_pin.viewer.demo_trajectory(p, _home(dm), dt=-1),
            InputError,
            ValueError,
            "dt",
        ),
        (lambda p, dm: dpra_pin.run_checks(dm, samples=0), InputError, ValueError, "samples"),
        (lambda p, dm: dpra_pin.run_checks(dm, samples=3, seed=-1), InputError, ValueError, "seed"),
        (
            lambda p, dm: dpra_pin.inverse_kinematics_batch(p, [[0, 0, 1.7]], [2 * np.eye(3)]),
            InputError,
            ValueError,
            "rotation",
        ),
        (
            lambda p, dm: dpra_pin.inverse_kinematics(p, ([0, 0, 1.7 + 1j], np.eye(3))),
            InputTypeError,
            TypeError,
            "complex",
        ),
        (lambda p, dm: dpra_pin.write_urdf("/proc/x", p), InputError, ValueError, "/proc/x"),
        (lambda p, dm: dpra_pin.simulate(p, period=2e-6), InputError, ValueError, "cycles"),
        (lambda p, dm: dpra_pin.home_actuators(5), InputTypeError, TypeError, "Params"),
        (lambda p, dm: dpra_pin.closure_distances(dm, None), InputTypeError, TypeError, "q"),
        (
            lambda p, dm: dpra_pin.closed_loop_jacobians(None, None),
            InputTypeError,
            TypeError,
            "DpraModel",
        ),
        (
            lambda p, dm: dpra_pin.static_forces(
                dm, dpra_pin.home_configuration(dm).q, force=[1e308] * 3
            ),
            InputError,
            ValueError,
            "force",
        ),
    ],
)
def test_library_errors_are_typed(call, error, base, words, params, dm):
    with pytest.raises(error) as exc:
        call(params, dm)
    assert isinstance(exc.value, DpraError) and isinstance(exc.value, base)
    assert not isinstance(exc.value, (NoAssemblyError, SingularityError))
    assert words in str(exc.value) and "\n" not in str(exc.value)


def _dk_joints(params, dm):
    r = dpra_pin.direct_kinematics(params, _home(dm))
    return r.central_joints, r.leg_joints


def test_near_singular_loads_warn(params, dm):
    dk = dpra_pin.direct_kinematics(params, [float(x) for x in NEAR_SINGULAR])
    q = dm.configuration(dk.central_joints, dk.leg_joints)
    with pytest.warns(IllConditionedWarning, match="condition number") as record:
        s = dpra_pin.static_forces(dm, q, force=[0, 0, 300], moment=[0, 0, 60], payload=50)
    assert record[0].message.condition_number > 1e3 and np.abs(s.tau_a).max() > 1e4
    home = dpra_pin.home_configuration(dm).q
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        dpra_pin.static_forces(dm, home, force=[0, 0, 300])  # well conditioned: silent


@pytest.mark.parametrize("command", ["statics", "jacobian"])
def test_cli_warns_once_near_a_singularity(command, capsys):
    status, out, err = run(capsys, [command, *NEAR_SINGULAR])
    assert status == 0 and out
    warned = [line for line in err.splitlines() if "condition number" in line]
    assert len(warned) == 1 and warned[0].startswith(f"dpra {command}: warning: near-singular")


# --- 6. interrupts and files ---------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("old", [None, "t,L1,L2,L3,L4,L5,theta6\n"])
def test_an_interrupted_simulation_leaves_no_partial_csv(tmp_path, old):
    csv = tmp_path / "traj.csv"
    if old is not None:
        csv.write_text(old)
    code = (
        "import sys; from dpra_pin.cli import main; print('ready', flush=True); "
        "sys.exit(main(sys.argv[1:]))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, "simulate", "--period", "2e-5", "--csv", str(csv)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    assert proc.stdout.readline() == "ready\n"
    time.sleep(1.0)  # well into the ~30 s simulation
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err == "dpra simulate: interrupted\n"
    if old is None:
        assert not csv.exists()
    else:
        assert csv.read_text() == old
    assert [p.name for p in tmp_path.iterdir()] == ([] if old is None else ["traj.csv"])


@pytest.mark.parametrize(
    ("cut", "words"),
    [
        (lambda text: text[:-7], "truncated"),  # an interrupted copy: the last line cut
        (lambda text: text.replace("0.", "x.", 1), "not a number"),
        (lambda text: text + "1,2,3\n", "columns"),
    ],
)
def test_view_refuses_a_truncated_or_malformed_trajectory(cut, words, tmp_path, capsys):
    csv = tmp_path / "traj.csv"
    assert main(["simulate", "--period", "0.05", "--csv", str(csv)]) == 0
    csv.write_text(cut(csv.read_text()))
    capsys.readouterr()
    one_line_error(capsys, ["view", "--animate", str(csv), "--no-wait"], words)


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (random.Random(25).randbytes(64) + b"\xff", "UTF-8"),  # the same on every xdist worker
        ("cp: 0.02".encode("utf-16"), "UTF-8"),
        (b"cp: 0.02\ncp: 0.03\n", "duplicate key"),
        (b"a: &x [1, 2]\nb: *x\n", "aliases"),
        (b"cp: [1,\n", "not valid YAML"),
    ],
)
def test_bad_parameter_files_are_one_line(content, words, tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_bytes(content)
    one_line_error(capsys, ["dk", *HOME, "--params", str(f)], words)


def test_exponent_floats_in_a_parameter_file_are_numbers(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("cp: 2e-2\n")
    status, _, err = run(capsys, ["dk", *HOME, "--params", str(f)])
    assert status == 0, err
