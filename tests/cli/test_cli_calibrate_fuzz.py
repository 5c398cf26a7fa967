"""``dpra calibrate`` fuzzed (issue 20: its own module, marked slow as a whole, so that a
quick run does not import hypothesis): whatever the file and the options, exit 0 with the
file written or exit 2 with one line and nothing written."""

import contextlib
import io
import json

import pytest
from calibration_data import COLUMNS, measurement_rows, synthetic_data, synthetic_truth, write_csv
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dpra_pin.cli.main import main

pytestmark = pytest.mark.slow

CELLS = ["nan", "inf", "-inf", "x", "", "1e308", "0.754", "1.128", "0.7539999", "-0"]


def _reject(name):
    raise AssertionError(f"{name} in JSON")


@pytest.fixture(scope="module")
def data():
    return synthetic_data(synthetic_truth())


@settings(
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=40,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(draw=st.data())
def test_fuzz_calibrate(draw, data, tmp_path_factory):
    """Whatever the file and the options: exit 0 with the file written, or exit 2 with one
    line and nothing written; never a traceback, strict JSON."""
    root = tmp_path_factory.mktemp("fuzz")
    header = draw.draw(
        st.one_of(
            st.sampled_from([COLUMNS, COLUMNS, COLUMNS[:9]]),
            st.lists(st.sampled_from([*COLUMNS, "w"]), min_size=0, max_size=13),
        )
    )
    rows = [r[: len(header)] + ["0"] * (len(header) - len(r)) for r in measurement_rows(data, 14)]
    rows = rows[: draw.draw(st.integers(0, 14))]
    for _ in range(draw.draw(st.sampled_from([0, 0, 0, 1, 2]))):
        if rows and header:
            r, c = (
                draw.draw(st.integers(0, len(rows) - 1)),
                draw.draw(st.integers(0, len(header) - 1)),
            )
            rows[r][c] = draw.draw(st.sampled_from(CELLS))
    src = write_csv(root / "m.csv", header, rows) if header else root / "m.csv"
    if not header:
        src.write_text("")
    out = root / "out.yaml"
    options = draw.draw(
        st.lists(
            st.sampled_from(
                [
                    ["--json"],
                    ["--json"],
                    ["--sigma-position", "1e-4"],
                    ["--sigma-orientation", "1e-4"],
                    ["--sigma-position", "0"],
                    ["--sigma-orientation", "-1"],
                    ["--max-evaluations", "0"],
                    ["--max-evaluations", "3"],
                    ["--plan", "7", "--pool", "30"],
                    ["--plan", "3"],
                    ["--pool", "5", "--plan", "6"],
                    ["--set", "leg2_offset=0.001"],
                    ["--set", "leg2_offset=0.5"],
                ]
            ),
            max_size=3,
        )
    )
    argv = ["calibrate", str(src), "-o", str(out), *[w for o in options for w in o]]
    if any(o[0] == "--plan" for o in options) and draw.draw(st.booleans()):
        argv.remove(str(src))
    captured = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(captured[0]), contextlib.redirect_stderr(captured[1]):
        status = main(argv)
    err = captured[1].getvalue()
    assert "Traceback" not in err and status in (0, 2), (argv, err)
    if status == 2:
        assert err.count("\n") == 1 and err.startswith("dpra calibrate: error: "), (argv, err)
        assert not out.exists(), argv
    else:
        assert out.exists() and f"wrote {out}" in err, (argv, err)
        if "--json" in argv:
            json.loads(captured[0].getvalue(), parse_constant=_reject)
