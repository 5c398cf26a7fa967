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
    option("--method", st.sampled_from(["paper", "pinocchio"] * 3 + ["exact"])),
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


def test_the_generators_reach_both_sides():
    """The generated command lines are neither all refused nor all accepted."""
    if STATS["inputs"] < 100:
        pytest.skip("run with the whole module")
    assert STATS["refused"] > 0.15 * STATS["inputs"]
    assert STATS["ran"] > 0.25 * STATS["inputs"]
