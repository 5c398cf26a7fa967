"""Hypothesis strategies for the fuzz suites: command lines and library arguments that
are mostly valid, near the edges of what is allowed (stroke ends, range bounds, a few
ulps inside or outside them), with some plain garbage.

Numbers are drawn as floats and written in every form a user (or the project's own JSON
output) may produce: ``repr``, ``%e``, ``%.3g``, negative exponents.
"""

from __future__ import annotations

import functools
import math
import re

import numpy as np
from helpers import reject_constant  # noqa: F401 (re-exported for the fuzz suites)
from hypothesis import strategies as st

from dpra_pin.params import load_params

P = load_params()
LOW = P.stroke_low.tolist()
HIGH = P.stroke_high.tolist()
HOME = [0.941, 0.941, 0.94124206, 0.71489817, 0.71489817, 0.0]

#: Words that are not finite numbers, or not numbers at all.
JUNK_NUMBERS = ("nan", "inf", "-inf", "1e400", "-1e400", "abc", "", "0x10", "1,5", "--", "١")

#: A stdout or JSON token that is NaN or infinite.
NON_FINITE = re.compile(r"(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)


def report(request, line: str) -> None:
    """Print ``line`` in pytest's terminal output (past the output capture)."""
    reporter = request.config.pluginmanager.getplugin("terminalreporter")
    capture = request.config.pluginmanager.getplugin("capturemanager")
    if reporter is None or capture is None:
        return
    with capture.global_and_fixture_disabled():
        reporter.write_line(line)


@st.composite
def written(draw, x: float, precise: bool = False) -> str:
    """``x`` as a command-line word, in one of the float forms (``precise``: only the
    forms that keep every digit)."""
    forms = ["repr", "g17"] if precise else ["repr", "e", "g3", "g17", "E", "int"]
    form = draw(st.sampled_from(forms))
    if form == "repr":
        return repr(float(x))
    if form == "e":
        return f"{x:e}"
    if form == "g3":
        return f"{x:.3g}"
    if form == "g17":
        return f"{x:.17g}"
    if form == "E":
        return f"{x:.6E}"
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


# Hypothesis favours the first element of a sampled list and the small integers, so the
# categories are weighted by repetition, the commonest first.
_KINDS = ("inside",) * 10 + ("end",) * 4 + ("near",) * 3 + ("mid",) * 2 + ("outside",) * 2
_JUNK = (False,) * 40 + (True,)


@st.composite
def value_near(draw, low: float, high: float) -> float:
    """A float in, on or just beyond ``[low, high]``: the ends, a few ulps or 1e-13 off
    them, 1e-11 off them (beyond the limit slack), the middle, anywhere inside, or well
    outside."""
    kind = draw(st.sampled_from(_KINDS))
    if kind == "end":
        return draw(st.sampled_from([low, high]))
    if kind == "near":
        end = draw(st.sampled_from([low, high]))
        off = draw(st.sampled_from([-1e-13, 1e-13, -3e-16, 3e-16, -1e-11, 1e-11]))
        return end + off
    if kind == "mid":
        return 0.5 * (low + high)
    if kind == "inside":
        return draw(st.floats(low, high, allow_nan=False))
    span = high - low
    return draw(
        st.sampled_from(
            [low - span, high + span, low - 0.01 * span, high + 0.01 * span, 1e308, -1e308, 1e-300]
        )
    )


@st.composite
def number_word(draw, low: float, high: float) -> str:
    """A command-line number near ``[low, high]``, rarely junk."""
    if draw(st.sampled_from(_JUNK)):
        return draw(st.sampled_from(JUNK_NUMBERS))
    return draw(written(draw(value_near(low, high))))


def _pools() -> tuple[np.ndarray, np.ndarray]:
    """Actuator vectors that assemble (seeded random ones within every limit, and stroke
    ends: the min/mid/max grid points the direct kinematics solves) and their tool poses
    ``(x, y, z, roll, pitch, yaw)``."""
    import itertools

    import pinocchio as pin

    from dpra_pin.kinematics import direct_kinematics, direct_kinematics_batch
    from dpra_pin.workspace.sampling import sample_actuators

    rng = np.random.default_rng(14)
    actuators = list(sample_actuators(P, 60, rng))
    levels = [(lo, 0.5 * (lo + hi), hi) for lo, hi in zip(LOW, HIGH, strict=True)]
    grid = list(itertools.product(*levels))
    picked = np.array([grid[k] for k in rng.choice(len(grid), size=120, replace=False)])
    # the batch's verdicts are the scalar solver's (tests/kinematics), its line searches
    # of the grid points that do not assemble run together
    assembles = direct_kinematics_batch(P, picked, method="paper").converged
    A = np.array([*actuators, *picked[assembles]])
    poses = []
    for a in A:
        pose = direct_kinematics(P, a).pose
        poses.append([*pose.translation, *pin.rpy.matrixToRpy(pose.rotation)])
    return A, np.array(poses)


pools = functools.cache(_pools)  # built when a fuzz suite first asks for them


def __getattr__(name: str):
    """``ACTUATOR_POOL`` and ``POSE_POOL``, built on first use (a module that imports
    only a helper from here does not pay for them)."""
    if name == "ACTUATOR_POOL":
        return pools()[0]
    if name == "POSE_POOL":
        return pools()[1]
    raise AttributeError(name)


@st.composite
def perturbed_words(
    draw, pool: np.ndarray, low: list, high: list, precise: bool = False
) -> list[str]:
    """A row of ``pool`` written as words; in a third of the draws one or two entries are
    moved near or beyond their range ``[low, high]`` (or replaced by junk)."""
    row = pool[draw(st.integers(0, len(pool) - 1))].tolist()
    if draw(st.sampled_from((False, False, True))):
        for j in draw(st.lists(st.integers(0, len(row) - 1), min_size=1, max_size=2)):
            if draw(st.sampled_from(_JUNK[-10:])):
                row[j] = draw(st.sampled_from(JUNK_NUMBERS))
            else:
                row[j] = draw(value_near(low[j], high[j]))
    return [v if isinstance(v, str) else draw(written(v, precise)) for v in row]


def actuator_words() -> st.SearchStrategy[list[str]]:
    """Six actuator values that assemble (some on stroke ends), sometimes perturbed."""
    return perturbed_words(pools()[0], LOW, HIGH)


def pose_words() -> st.SearchStrategy[list[str]]:
    """A reachable tool pose x, y, z (m), roll, pitch, yaw (rad), sometimes perturbed
    (angles up to several turns, a yaw of 4 pi, 1e20)."""
    low = [-0.8, -0.8, 1.2, -4 * math.pi, -4 * math.pi, -4 * math.pi]
    high = [0.8, 0.8, 2.2, 4 * math.pi, 4 * math.pi, 4 * math.pi]
    return st.one_of(
        perturbed_words(pools()[1], low, high, True),
        perturbed_words(pools()[1], low, high, True),
        perturbed_words(pools()[1], low, high, True),
        perturbed_words(pools()[1], low, high, True),
        perturbed_words(pools()[1], low, high, True).map(lambda w: [*w[:5], "1e20"]),
        perturbed_words(pools()[1], low, high, True).map(lambda w: [*w[:5], "12.566370614359172"]),
    )


#: ``--set`` overrides: near the defaults, at range ends, or malformed.
SET_WORDS = (
    "cp=0.03",
    "cp=0",
    "cp=7.5e-1",
    "h2=0.04",
    "h2=0",
    "d6=0",
    "d6=2e-1",
    "l2=0.72",
    "zeta1=0.4",
    "zeta2=1.5707963",
    "rB1=0.26",
    "rB1=1e300",
    "rB1=1e-300",
    "theta6_min=-3.1",
    "sph45_cone_limit=0.01",
    "leg_u_limit=0.05",
    "theta3_min=0.1",
    "screw_efficiency=1",
    "mass_tool=0",
    "cp=x",
    "nokey=1",
    "cp",
    "=1",
    "cp=nan",
    "cp=" + "9" * 400,
    "theta6_min=-6",
    "theta6_max=6.2",
)


def set_options() -> st.SearchStrategy[list[str]]:
    """Mostly no ``--set``; sometimes one or two."""
    return st.one_of(
        st.just([]),
        st.just([]),
        st.just([]),
        st.lists(st.sampled_from(SET_WORDS), min_size=1, max_size=2).map(
            lambda items: [w for item in items for w in ("--set", item)]
        ),
    )


def flag(name: str) -> st.SearchStrategy[list[str]]:
    return st.sampled_from([[], [name]])


def option(name: str, values: st.SearchStrategy) -> st.SearchStrategy[list[str]]:
    """``[]`` or ``[name, value...]``."""
    return st.one_of(
        st.just([]),
        values.map(lambda v: [name, *(v if isinstance(v, list) else [v])]),
    )


def vector_words(low: float, high: float, n: int = 3) -> st.SearchStrategy[list[str]]:
    return st.tuples(*(number_word(low, high) for _ in range(n))).map(list)


def output_path(base, kind: str = "file") -> st.SearchStrategy[str]:
    """An output path under ``base``: valid (new file, nested new folders) or not (a
    folder for a file, a path under a file, an unwritable place, a full device)."""
    good = [str(base / f"out.{kind}"), str(base / "new" / "deeper" / f"x.{kind}")]
    bad = [str(base), str(base / "a_file" / "x"), "/proc/dpra/x", "/dev/full", ""]
    # issue 25: '-', a line break, a name over 255 bytes, a device, a FIFO (``base/fifo``)
    bad += ["-", str(base / "a\nb"), str(base / ("x" * 300)), "/dev/null", str(base / "fifo")]
    if kind == "dir":
        good = [str(base / "plots"), str(base / "new" / "plots")]
        bad = [str(base / "a_file"), str(base / "a_file" / "sub"), "/proc/dpra", ""]
        bad += ["-", str(base / "p\nq"), str(base / ("p" * 300) / "x")]
    return st.sampled_from(good + good + good + bad)


def mixed_array(shape: tuple[int, ...], low: float, high: float) -> st.SearchStrategy:
    """An array argument: numbers near ``[low, high]`` (as a list or an array), rarely a
    complex array, a wrong shape, NaN, None or a string."""
    n = int(np.prod(shape))
    floats = st.lists(value_near(low, high), min_size=n, max_size=n).map(
        lambda v: np.array(v).reshape(shape)
    )
    return st.one_of(
        floats,
        floats,
        floats,
        floats,
        floats,
        floats.map(lambda a: a.tolist()),
        floats.map(lambda a: a + 1e-3j),
        floats.map(lambda a: a.ravel()[:-1]),
        floats.map(lambda a: np.where(a == a.flat[0], np.nan, a)),
        st.sampled_from([None, "abc", 1.0, [], [[1, 2], [3]], True]),
    )


def scalar(low: float, high: float, *, integer: bool = False) -> st.SearchStrategy:
    """A scalar argument near ``[low, high]``: floats (or ints), rarely of a bad type."""
    if integer:
        good = st.integers(int(low) - 2, int(high) + 2)
        bad = st.sampled_from([1.5, float(low), None, "3", True, 10**30, -1, np.int64(3)])
    else:
        good = value_near(low, high)
        bad = st.sampled_from([None, "1e-3", math.nan, math.inf, -math.inf, 1j, True, [1.0]])
    return st.one_of(good, good, good, good, good, good, bad)
