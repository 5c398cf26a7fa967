"""Property-based fuzzing of the command line: every subcommand through ``main([...])``.

The argument lists are mostly valid and near the edges (stroke ends, range bounds, a
few ulps inside or outside them, every float form), with some garbage. Whatever the
input, the run either works (exit 0, or 1 for a failed check) or is refused with exit
status 2 and exactly one line on stderr; never a traceback, never NaN or inf on stdout,
and ``--json`` output is strict JSON.

Seeded (``derandomize``, no example database), so CI runs the same inputs every time;
each example is kept small (few samples, coarse steps). The counts of inputs run and
refused are printed at the end of the module.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import signal
import time
from collections import Counter

import pytest
from fuzz_inputs import (
    NON_FINITE,
    actuator_words,
    flag,
    number_word,
    option,
    output_path,
    pose_words,
    reject_constant,
    report,
    set_options,
    vector_words,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dpra_pin.cli import main

#: The CLI fuzz suite takes 10-20 s of CPU: in ``make test``, not in ``make quick``.
pytestmark = pytest.mark.slow

FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    print_blob=True,
)

STATS: Counter = Counter()


@pytest.fixture(scope="module", autouse=True)
def _report(request):
    t0 = time.perf_counter()
    yield
    report(
        request,
        f"CLI fuzz: {STATS['inputs']} command lines, {STATS['refused']} refused (exit 2, "
        f"one line), {STATS['ran']} ran, in {time.perf_counter() - t0:.1f} s",
    )


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    (root / "a_file").write_text("not a folder\n")
    os.mkfifo(root / "fifo")  # no writer: reading or writing it would block
    return root


#: Longest a fuzzed command may run (s): every input is bounded, so none may hang.
TIME_LIMIT = 60


class Hung(BaseException):
    """A command ran past :data:`TIME_LIMIT` (a BaseException: nothing catches it)."""


def _hung(signum, frame):
    raise Hung(f"ran for more than {TIME_LIMIT} s")


def run(argv: list[str]) -> tuple[int, str, str]:
    """``main(argv)`` with stdout and stderr captured, stopped after TIME_LIMIT."""
    out, err = io.StringIO(), io.StringIO()
    previous = signal.signal(signal.SIGALRM, _hung)
    signal.alarm(TIME_LIMIT)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main(argv)
    except Hung as exc:
        raise AssertionError(f"{argv}: {exc}") from None
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    return status, out.getvalue(), err.getvalue()


def check_outcome(argv: list[str], status: int, out: str, err: str) -> None:
    """The contract of every ``dpra`` run."""
    STATS["inputs"] += 1
    assert "Traceback" not in err, (argv, err)
    assert status in (0, 1, 2), (argv, status, err)
    if status == 2:
        STATS["refused"] += 1
        lines = err.splitlines()
        assert len(lines) == 1, (argv, err)
        assert lines[0].startswith("dpra") and "error:" in lines[0], (argv, err)
        return
    STATS["ran"] += 1
    for line in err.splitlines():  # warnings and "wrote FILE" only: one line each
        assert not line.startswith(("  ", "\t")) and ".py:" not in line, (argv, err)
    if "--json" in argv:
        json.loads(out, parse_constant=reject_constant)
    else:
        assert not NON_FINITE.search(out), (argv, NON_FINITE.search(out), out[-500:])


def fuzz(argv: list[str]) -> None:
    check_outcome(argv, *run(argv))


def _join(*parts: st.SearchStrategy[list[str]]) -> st.SearchStrategy[list[str]]:
    return st.tuples(*parts).map(lambda ps: [w for p in ps for w in p])


def _cmd(name: str, *parts: st.SearchStrategy[list[str]]) -> st.SearchStrategy[list[str]]:
    return _join(st.just([name]), *parts)


DK = _cmd(
    "dk",
    actuator_words(),
    option("--method", st.sampled_from(["paper", "newton", "pinocchio"] * 3 + ["exact"])),
    flag("--json"),
    set_options(),
)
IK = _cmd("ik", pose_words(), flag("--json"), set_options())
CLEARANCE = _cmd("clearance", actuator_words(), flag("--json"))
JACOBIAN = _cmd(
    "jacobian",
    actuator_words(),
    option("--kind", st.sampled_from(["full", "simplified", "pinocchio"])),
    flag("--json"),
)
STATICS = _cmd(
    "statics",
    actuator_words(),
    option("--force", vector_words(-1e7, 1e7)),
    option("--moment", vector_words(-100.0, 100.0)),
    option("--payload", number_word(0.0, 1e4)),
    flag("--no-gravity"),
    flag("--json"),
)


@settings(FUZZ, max_examples=70)
@given(argv=DK)
def test_fuzz_dk(argv):
    fuzz(argv)


@settings(FUZZ, max_examples=50)
@given(argv=IK)
def test_fuzz_ik(argv):
    fuzz(argv)


@settings(FUZZ, max_examples=25)
@given(argv=CLEARANCE)
def test_fuzz_clearance(argv):
    fuzz(argv)


@settings(FUZZ, max_examples=40)
@given(argv=JACOBIAN)
def test_fuzz_jacobian(argv):
    fuzz(argv)


@settings(FUZZ, max_examples=50)
@given(argv=STATICS)
def test_fuzz_statics(argv):
    fuzz(argv)


@settings(FUZZ, max_examples=20)
@given(data=st.data())
def test_fuzz_urdf_mjcf(base, data):
    name = data.draw(st.sampled_from(["urdf", "urdf", "mjcf"]))
    parts = [option("-o", output_path(base, "xml")), set_options()]
    if name == "mjcf":
        parts += [
            option("--actuators", st.sampled_from(["position", "motor"] * 3 + ["servo"])),
            option("--payload", number_word(0.0, 1e4)),
            option("--timestep", number_word(1e-6, 0.1)),
        ]
    fuzz(data.draw(_cmd(name, *parts)))


@settings(FUZZ, max_examples=30)
@given(data=st.data())
def test_fuzz_simulate(base, data):
    argv = data.draw(
        _cmd(
            "simulate",
            option(
                "--period",
                st.one_of(number_word(0.02, 0.1), st.sampled_from(["2e-6", "1e-9", "measured?"])),
            ),
            option("--jacobian", st.sampled_from(["full", "simplified"] * 3 + ["exact"])),
            flag("--delay"),
            option("--csv", output_path(base, "csv")),
            option("--speed", number_word(0.05, 0.3)),  # slower: minutes of cycles
            option(
                "--end",
                st.tuples(
                    number_word(-0.6, 0.6), number_word(-0.2, 0.2), number_word(1.5, 1.9)
                ).map(list),
            ),
            option("--accel-time", number_word(0.05, 1.0)),
            option("--profile", st.sampled_from(["trapezoid", "s-curve"] * 3 + ["sine"])),
            flag("--json"),
        )
    )
    if "--period" not in argv:  # the default 1 ms period takes a few seconds: keep it fast
        argv += ["--period", "0.05"]
    fuzz(argv)


@settings(FUZZ, max_examples=20)
@given(data=st.data())
def test_fuzz_workspace(base, data):
    argv = data.draw(
        _cmd(
            "workspace",
            st.tuples(st.just("--step"), number_word(0.1, 0.25)).map(list),
            option("--z", number_word(0.0, 1.3)),
            st.tuples(st.just("--section-step"), number_word(0.02, 0.05)).map(list),
            st.tuples(st.just("--angle-step"), number_word(0.04, 0.0872)).map(list),
            option("--beta-b", number_word(0.0, 1.0471975511965976)),
            flag("--limits"),
            flag("--json"),
            st.sampled_from([[], [], [], ["--set", "sph45_cone_limit=0.01"]]),
        )
    )
    fuzz(argv)


@settings(FUZZ, max_examples=30)
@given(data=st.data())
def test_fuzz_torques(data):
    argv = data.draw(
        _cmd(
            "torques",
            st.tuples(
                st.just("--points"), st.sampled_from(["3", "5", "4", "3", "1e1", "2", "x"])
            ).map(list),
            option("--speed", number_word(1e-4, 0.3)),
            option(
                "--start",
                st.tuples(
                    number_word(-0.6, 0.6), number_word(-0.2, 0.2), number_word(1.5, 1.9)
                ).map(list),
            ),
            option("--accel-time", number_word(0.05, 1.0)),
            option("--profile", st.sampled_from(["trapezoid", "s-curve"] * 3 + ["sine"])),
            option("--force", vector_words(-300.0, 300.0)),
            option("--payload", number_word(0.0, 100.0)),
            flag("--json"),
        )
    )
    fuzz(argv)


@settings(FUZZ, max_examples=6)
@given(data=st.data())
def test_fuzz_check_and_bench(data):
    argv = data.draw(
        st.one_of(
            _cmd(
                "check",
                st.tuples(st.just("--samples"), st.sampled_from(["1", "3", "0", "-1", "1e12"])).map(
                    list
                ),
                option("--seed", st.sampled_from(["0", "7", "-1", "1e3", "9" * 30])),
                option("--cond-threshold", number_word(1.0, 1e4)),
                flag("--json"),
            ),
            _cmd(
                "bench",
                st.just(["--quick"]),
                option("--seed", st.sampled_from(["1", "-1", "x"])),
                flag("--json"),
            ),
        )
    )
    fuzz(argv)


@settings(FUZZ, max_examples=10)
@given(data=st.data())
def test_fuzz_view(base, data):
    where = data.draw(
        st.one_of(
            st.just([]),
            actuator_words().map(lambda a: ["--actuators", *a]),
            pose_words().map(lambda p: ["--pose", *p]),
        )
    )
    argv = data.draw(
        _cmd(
            "view",
            st.just(where),
            st.sampled_from([["--no-wait"], ["--html", str(base / "v.html")]]),
            option("--html", output_path(base, "html")),
            option("--animate", st.sampled_from(["demo", "demo", "demo", str(base / "no.csv")])),
            option("--dt", number_word(0.05, 10.0)),
            option(
                "--size",
                st.lists(
                    st.sampled_from(["64", "16", "4096", "15", "1e2"]), min_size=2, max_size=2
                ),
            ),
            flag("--collisions"),
            flag("--no-frames"),
        )
    )
    fuzz(argv)


@settings(FUZZ, max_examples=12)
@given(data=st.data())
def test_fuzz_sweep(base, data):
    argv = data.draw(
        _cmd(
            "sweep",
            st.sampled_from(
                [
                    ["--vary", "cp=0.01:0.03:2"],
                    ["--vary", "h2=0.04:0.06:2", "--vary", "cp=0.02:0.02:1"],
                    ["--vary", "cp=0.01:0.03", "--samples", "2"],
                    ["--vary", "cp=0.01:0.03:0"],
                    ["--vary", "cp=x"],
                    ["--vary", "nokey=1:2:2"],
                    [],
                ]
            ),
            st.tuples(st.just("--step"), number_word(0.15, 0.25)).map(list),
            st.tuples(st.just("--angle-step"), number_word(0.1, 0.1745)).map(list),
            st.tuples(st.just("--points"), st.sampled_from(["3", "2", "0", "1e6", "x"])).map(list),
            option("--seed", st.sampled_from(["1", "-1", "1e3"])),
            st.just(["--workers", "0", "--no-interference", "--no-plots"]),
            st.tuples(st.just("-o"), output_path(base, "csv")).map(list),
            flag("--json"),
        )
    )
    fuzz(argv)


# --- issue 25: repeated options, the roll's strokes, parameter files, resumed tables ------

#: Commands with an option that takes one value, and two values for it.
REPEATED = [
    (["urdf"], "--params", ["a.yaml", "b.yaml"]),
    (
        ["dk", *map(str, (0.941, 0.941, 0.94124206, 0.71489817, 0.71489817, 0.0))],
        "--method",
        ["paper", "pinocchio"],
    ),
    (["simulate"], "--period", ["0.05", "0.02"]),
    (["workspace"], "--step", ["0.2", "0.25"]),
    (["sweep", "--vary", "cp=0:0.04:2"], "-o", ["a.csv", "b.csv"]),
    (["view", "--no-wait"], "--dt", ["0.1", "0.2"]),
    (["torques"], "--points", ["3", "4"]),
    (["statics", "0.9", "0.9", "0.9", "0.7", "0.7", "0"], "--payload", ["1", "2"]),
]


@settings(FUZZ, max_examples=16)
@given(case=st.sampled_from(REPEATED), same=st.booleans(), late=st.booleans())
def test_fuzz_repeated_options(case, same, late):
    """An option that takes one value, given twice (the same value or not, next to each
    other or apart): refused, never the last one silently."""
    head, option, (first, second) = case
    twice = [option, first, *(["--json"] if late and head[0] != "view" else []), option]
    argv = [*head, *twice, first if same else second]
    status, out, err = run(argv)
    check_outcome(argv, status, out, err)
    assert status == 2 and "given twice" in err, (argv, err)


@settings(FUZZ, max_examples=25)
@given(
    row=st.integers(0, 59),
    low=st.floats(-2 * math.pi, 2 * math.pi - 0.2),
    width=st.floats(0.2, 4 * math.pi),
    at=st.floats(0.0, 1.0),
)
def test_fuzz_ik_roll_in_any_stroke(row, low, width, at):
    """dk then ik with the same roll stroke anywhere in [-2 pi, 2 pi]: ik gives back the
    roll dk was given (its value inside the stroke; in a stroke of more than one turn,
    the roll or the other value it names), every other actuator too."""
    from fuzz_inputs import ACTUATOR_POOL

    high = min(low + width, 2 * math.pi)
    a = ACTUATOR_POOL[row].copy()
    a[5] = low + at * (high - low)
    strokes = ["--set", f"theta6_min={low!r}", "--set", f"theta6_max={high!r}"]
    status, out, err = run(["dk", *(repr(float(x)) for x in a), *strokes, "--json"])
    check_outcome(["dk", "--json"], status, out, err)
    assert status == 0, err
    dk = json.loads(out)
    pose = [repr(v) for v in (*dk["position"], *dk["rpy"])]
    status, out, err = run(["ik", *pose, *strokes, "--json"])
    check_outcome(["ik", "--json"], status, out, err)
    assert status == 0, (a, low, high, err)
    ik = json.loads(out)
    got, other = ik["actuators"], ik["other_roll"]
    assert max(abs(g - x) for g, x in zip(got[:5], a[:5], strict=True)) < 1e-9, (a, got)
    assert low - 1e-12 <= got[5] <= high + 1e-12
    assert abs(got[5] - a[5]) < 1e-9 or (other is not None and abs(other - a[5]) < 1e-9)


PARAM_FILES = [
    b"cp: 0.021\n",
    b"cp: " + b"9" * 400 + b"\n",
    b"cp: " + b"9" * 5000 + b"\n",
    b"cp: -" + b"1" * 40 + b"\n",
    b"[1, 2]: 3\n",
    b"{a: 1}: 3\n",
    b"? [cp, h2]\n: 1\n",
    b"cp: [0.02]\n",
    b"cp: {x: 1}\n",
    b"1: 2\n",
    b"\xff\xfe\x00",
    b"cp: 0.02\ncp: 0.03\n",
    b"a: &x 1\nb: *x\n",
    b"[" * 200 + b"]" * 200 + b"\n",
    b"",
    b"null\n",
]


@settings(FUZZ, max_examples=30)
@given(
    content=st.sampled_from([*PARAM_FILES, "fifo", "dir", "/dev/zero", "missing", ""]),
    command=st.sampled_from(["dk", "urdf"]),
)
def test_fuzz_parameter_files(base, content, command):
    """Any parameter file, or a FIFO, a folder, a device: one line or a result, at once."""
    if isinstance(content, bytes):
        path = base / "p.yaml"
        path.write_bytes(content)
    else:
        path = {"fifo": base / "fifo", "dir": base, "missing": base / "nope.yaml"}.get(
            content, content
        )
    head = ["dk", "0.941", "0.941", "0.94124206", "0.71489817", "0.71489817", "0"]
    fuzz([*(head if command == "dk" else ["urdf"]), "--params", str(path)])


TABLE_ARGS = ["sweep", "--vary", "cp=0.01:0.03:3", "--no-plots", "--workers", "0"]
TABLE_ARGS += ["--step", "0.25", "--angle-step", "0.17", "--points", "5", "--no-interference"]


@pytest.fixture(scope="module")
def full_table(tmp_path_factory):
    path = tmp_path_factory.mktemp("table") / "full.csv"
    assert main([*TABLE_ARGS, "-o", str(path)]) == 0
    return path.read_bytes()


def _results(raw: bytes) -> list[list[str]]:
    import csv

    rows = list(csv.reader(io.StringIO(raw.decode())))
    drop = rows[0].index("time_s")
    return [r[:drop] + r[drop + 1 :] for r in rows]


@settings(FUZZ, max_examples=15)
@given(
    cut=st.integers(1, 400),
    extra=st.sampled_from([b"", b"", b"", b"\xff\n", b"2," + b"7" * 200_000 + b"\n", b"x,y\n"]),
)
def test_fuzz_resumed_tables(base, full_table, cut, extra):
    """A table cut anywhere in its last rows (as a crash leaves it), sometimes with a bad
    line after: --resume completes it to the table of one uninterrupted sweep, or (bytes
    that are not UTF-8) refuses it in one line and keeps it."""
    out = base / "resumed.csv"
    damaged = full_table[: max(len(full_table) - cut, full_table.index(b"\n") + 1)] + extra
    out.write_bytes(damaged)
    argv = [*TABLE_ARGS, "-o", str(out), "--resume"]
    status, text, err = run(argv)
    check_outcome(argv, status, text, err)
    if status == 2:
        assert "UTF-8" in err and out.read_bytes() == damaged, err
    else:
        assert _results(out.read_bytes()) == _results(full_table)


def test_the_generators_reach_both_sides():
    """The generated command lines are neither all refused nor all accepted."""
    if STATS["inputs"] < 100:
        pytest.skip("run with the whole module")
    assert STATS["refused"] > 0.15 * STATS["inputs"]
    assert STATS["ran"] > 0.25 * STATS["inputs"]


@settings(FUZZ, max_examples=40)
@given(data=st.data())
def test_fuzz_kinematics_tables(base, data):
    """``dpra dk|ik --csv IN -o OUT`` on fuzzed rows: solved and written, or refused in
    one line with nothing written."""
    command = data.draw(st.sampled_from(["dk", "ik"]))
    header = data.draw(
        st.sampled_from(
            [
                "L1,L2,L3,L4,L5,theta6" if command == "dk" else "x,y,z,roll,pitch,yaw",
                "",
                "L1,L2,L3",
                "# comment",
            ]
        )
    )
    rows = data.draw(
        st.lists(actuator_words() if command == "dk" else pose_words(), min_size=0, max_size=4)
    )
    text = "\n".join([header, *(",".join(r) for r in rows)]) + data.draw(
        st.sampled_from(["\n", "", "\n\n", "\n,,,\n"])
    )
    src = base / f"table_{command}.csv"
    src.write_text(text)
    out = base / f"table_{command}_out.csv"
    out.unlink(missing_ok=True)
    argv = [command, "--csv", str(src), "-o", str(out)]
    argv += data.draw(
        st.sampled_from(
            [[], ["--json"], ["--method", "newton"]] if command == "dk" else [[], ["--json"]]
        )
    )
    status, stdout, err = run(argv)
    check_outcome(argv, status, stdout, err)
    assert out.exists() is (status == 0), (argv, err)
