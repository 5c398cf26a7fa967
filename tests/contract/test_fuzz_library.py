"""Property-based fuzzing of the public functions (``dpra_pin.__all__``).

Each function gets arguments that are mostly valid and near the edges (stroke ends,
range bounds, a few ulps off them), with some of the wrong type, shape or value (None,
strings, complex arrays, NaN, floats for integers). Whatever they are, the call either
returns or raises a :class:`~dpra_pin.errors.DpraError`; it never raises anything else
and never lets numpy warn (a ``RuntimeWarning`` is an overflow or an invalid operation
the function did not guard). Results are finite, except where a function documents NaN
(the batch solvers' unsolved rows, an empty region's extents).

Seeded (``derandomize``, no database); the number of calls is printed at the end.
"""

from __future__ import annotations

import contextlib
import math
import re
import time
import warnings
from collections import Counter

import numpy as np
import pinocchio as pin
import pytest
from fuzz_inputs import ACTUATOR_POOL, HIGH, LOW, POSE_POOL, mixed_array, report, scalar
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import dpra_pin
from dpra_pin.errors import DpraError
from dpra_pin.kinematics import leg_joints

#: The library fuzz suite takes 10-20 s of CPU: in ``make test``, not in ``make quick``.
pytestmark = pytest.mark.slow

FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    print_blob=True,
)

DM = dpra_pin.load()
P = DM.params
HOME_Q = dpra_pin.home_configuration(DM).q
THETA_POOL = np.array([dpra_pin.direct_kinematics(P, a).central_joints for a in ACTUATOR_POOL])

STATS: Counter = Counter()


@pytest.fixture(scope="module", autouse=True)
def _report(request):
    t0 = time.perf_counter()
    yield
    report(
        request,
        f"library fuzz: {STATS['calls']} calls, {STATS['raised']} raised a DpraError, "
        f"{STATS['returned']} returned, in {time.perf_counter() - t0:.1f} s",
    )


def _finite_parts(value: object, depth: int = 0):
    """The numeric arrays inside a result (arrays, SE3, dataclass fields, tuples)."""
    if depth > 3:
        return
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            yield value
    elif isinstance(value, float):
        yield np.array(value)
    elif isinstance(value, pin.SE3):
        yield value.homogeneous
    elif isinstance(value, (tuple, list)):
        for v in value[:50]:
            yield from _finite_parts(v, depth + 1)
    elif hasattr(value, "__dataclass_fields__"):
        for name in value.__dataclass_fields__:
            yield from _finite_parts(getattr(value, name), depth + 1)


def call(fn, *args, nan_ok: bool = False, **kwargs):
    """``fn(*args, **kwargs)``: returns its result, or ``None`` after a DpraError."""
    STATS["calls"] += 1
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        warnings.simplefilter("ignore", dpra_pin.errors.DpraWarning)
        try:
            result = fn(*args, **kwargs)
        except DpraError as exc:
            STATS["raised"] += 1
            assert str(exc) and "\n" not in str(exc), repr(exc)
            return None
    STATS["returned"] += 1
    if not nan_ok:
        for part in _finite_parts(result):
            assert np.all(np.isfinite(part)), (fn.__name__, args, kwargs, result)
    return result


# --- argument strategies ---------------------------------------------------------------

PARAMS = st.sampled_from([P] * 24 + [None, "params", 5, {}])
MODEL = st.sampled_from([DM] * 24 + [None, P, "dm"])


@st.composite
def actuators(draw):
    """An actuator vector: one that assembles, on stroke ends or moved near them; or a
    wrong shape, type or value."""
    a = ACTUATOR_POOL[draw(st.integers(0, len(ACTUATOR_POOL) - 1))].copy()
    if draw(st.sampled_from((False, False, True))):
        j = draw(st.integers(0, 5))
        a[j] = draw(
            st.sampled_from(
                [LOW[j], HIGH[j], LOW[j] - 1e-13, HIGH[j] + 1e-13, LOW[j] - 1e-9, HIGH[j] + 1e-3]
            )
        )
    return draw(
        st.sampled_from(
            [a] * 12 + [a.tolist(), tuple(a), a + 0j, a + 1e-3j, a[:5], np.nan * a, None, "a"]
        )
    )


@st.composite
def actuator_batches(draw):
    n = draw(st.integers(0, 4))
    rows = ACTUATOR_POOL[
        draw(st.lists(st.integers(0, len(ACTUATOR_POOL) - 1), min_size=n, max_size=n))
    ]
    A = np.array(rows).reshape(n, 6)
    if n and draw(st.booleans()):
        A[0, draw(st.integers(0, 5))] += draw(st.sampled_from([1e-13, -1e-13, 0.5, np.nan]))
    return draw(st.sampled_from([A] * 5 + [A.tolist(), A + 1j, A[:, :5], A.ravel(), None]))


@st.composite
def poses(draw):
    """A tool pose: a reachable one (an SE3 or a (p, R) pair), moved, or malformed."""
    x = POSE_POOL[draw(st.integers(0, len(POSE_POOL) - 1))]
    R = pin.rpy.rpyToMatrix(*x[3:])
    p = x[:3] + draw(st.sampled_from([0.0, 0.0, 1e-13, 0.05, 5.0, -3.0]))
    return draw(
        st.sampled_from(
            [pin.SE3(R, p)] * 4
            + [(p, R), (p.tolist(), R.tolist()), (p, 2 * R), (p, -R), (p + 1j, R), (p,), None, "x"]
        )
    )


@st.composite
def configurations(draw):
    """A configuration q (21,): home, a closed one from the pool, moved, or malformed."""
    theta = THETA_POOL[draw(st.integers(0, len(THETA_POOL) - 1))]
    q = draw(st.sampled_from([HOME_Q, DM.configuration(theta, leg_joints(P, theta))]))
    q = q + draw(st.sampled_from([0.0, 0.0, 1e-9, 1e-3]))
    return draw(
        st.sampled_from([q] * 12 + [q.tolist(), q[:20], q + 1j, np.nan * q, None, 1e300 * q])
    )


@st.composite
def central_joints(draw):
    theta = THETA_POOL[draw(st.integers(0, len(THETA_POOL) - 1))].copy()
    if draw(st.booleans()):
        theta[draw(st.integers(0, 5))] += draw(st.sampled_from([1e-12, 0.3, 2.0, 1e300]))
    return draw(st.sampled_from([theta] * 5 + [theta.tolist(), theta[:5], theta + 1j, None]))


TOL = scalar(1e-15, 1e-3)
MAX_ITER = scalar(1, 100, integer=True)
THRESHOLD = scalar(1.0, 1e10)
BOOL = st.sampled_from([True, False] * 4 + [1, "yes", None])
METHOD = st.sampled_from(["paper", "newton"] * 4 + ["exact", None, 1])


# --- the functions -------------------------------------------------------------------


@settings(FUZZ, max_examples=150)
@given(params=PARAMS, a=actuators(), tol=TOL, ftol=TOL, max_iter=MAX_ITER, method=METHOD)
def test_fuzz_direct_kinematics(params, a, tol, ftol, max_iter, method):
    r = call(
        dpra_pin.direct_kinematics, params, a, tol=tol, ftol=ftol, max_iter=max_iter, method=method
    )
    if r is not None:  # the round trip through the inverse kinematics holds on the limits
        ik = call(dpra_pin.inverse_kinematics, P, r.pose)
        if r.within_limits and tol <= 1e-12 and ftol <= 1e-12:  # solved to full precision
            assert ik is not None, a
            np.testing.assert_allclose(ik.actuators, r.actuators, atol=1e-9)


@settings(FUZZ, max_examples=60)
@given(params=PARAMS, A=actuator_batches(), max_iter=MAX_ITER, method=METHOD, check=BOOL)
def test_fuzz_direct_kinematics_batch(params, A, max_iter, method, check):
    call(
        dpra_pin.direct_kinematics_batch,
        params,
        A,
        max_iter=max_iter,
        method=method,
        check_strokes=check,
        nan_ok=True,
    )


@settings(FUZZ, max_examples=120)
@given(params=PARAMS, pose=poses(), check=BOOL)
def test_fuzz_inverse_kinematics(params, pose, check):
    call(dpra_pin.inverse_kinematics, params, pose, check_strokes=check)


@settings(FUZZ, max_examples=40)
@given(row=st.integers(0, 59), low=st.floats(-6.2, 6.0), width=st.floats(0.2, 12.6))
def test_fuzz_inverse_kinematics_roll_in_any_stroke(row, low, width):
    """Scalar and batch IK of a DK pose, with the roll stroke anywhere: the roll given
    back inside the stroke (or the other value named), both paths alike."""
    p = call(P.replace, theta6_min=low, theta6_max=min(low + width, 2 * math.pi))
    a = ACTUATOR_POOL[row].copy()
    a[5] = 0.5 * (p.theta6_min + p.theta6_max)
    pose = call(dpra_pin.direct_kinematics, p, a).pose
    one = call(dpra_pin.inverse_kinematics, p, pose)
    many = call(
        dpra_pin.inverse_kinematics_batch, p, [pose.translation], [pose.rotation], nan_ok=True
    )  # other_roll: NaN where the stroke holds one value
    assert many.in_stroke[0] and abs(many.actuators[0, 5] - one.actuators[5]) < 1e-12
    assert p.theta6_min - 1e-12 <= one.actuators[5] <= p.theta6_max + 1e-12
    other = math.nan if one.other_roll is None else one.other_roll
    assert abs(one.actuators[5] - a[5]) < 1e-9 or abs(other - a[5]) < 1e-9


@settings(FUZZ, max_examples=40)
@given(
    params=PARAMS,
    positions=mixed_array((3, 3), -1.0, 2.0),
    rotations=st.sampled_from(
        [np.tile(np.eye(3), (3, 1, 1)), np.tile(2 * np.eye(3), (3, 1, 1)), np.zeros((3, 3, 3))]
    ),
)
def test_fuzz_inverse_kinematics_batch(params, positions, rotations):
    call(dpra_pin.inverse_kinematics_batch, params, positions, rotations, nan_ok=True)


@settings(FUZZ, max_examples=80)
@given(xyzrpy=st.lists(scalar(-10.0, 10.0), min_size=6, max_size=6))
def test_fuzz_pose_from_xyzrpy(xyzrpy):
    call(dpra_pin.pose_from_xyzrpy, *xyzrpy)


@settings(FUZZ, max_examples=60)
@given(
    params=PARAMS,
    theta=central_joints(),
    threshold=THRESHOLD,
    kind=st.sampled_from(["full", "simplified", "x"]),
)
def test_fuzz_kinematic_jacobians(params, theta, threshold, kind):
    call(dpra_pin.kin_center, params, theta)
    legs = None
    with contextlib.suppress(DpraError):
        legs = leg_joints(P, theta)
    call(dpra_pin.paper_jacobian, params, theta, legs, threshold=threshold)
    call(dpra_pin.simplified_jacobian, params, theta, legs, threshold=threshold)
    call(dpra_pin.velocity_jacobian, params, theta, kind, threshold=threshold)


@settings(FUZZ, max_examples=60)
@given(
    dm=MODEL, a=actuators(), q0=st.one_of(st.none(), configurations()), tol=TOL, max_iter=MAX_ITER
)
def test_fuzz_solve_closed_loop(dm, a, q0, tol, max_iter):
    call(dpra_pin.solve_closed_loop, dm, a, q0, tol=tol, max_iter=max_iter)


@settings(FUZZ, max_examples=80)
@given(
    dm=MODEL,
    q=configurations(),
    force=mixed_array((3,), -1e7, 1e7),
    moment=mixed_array((3,), -100.0, 100.0),
    payload=scalar(0.0, 1e4),
    gravity=BOOL,
    threshold=THRESHOLD,
)
def test_fuzz_statics_and_closed_loop_jacobians(dm, q, force, moment, payload, gravity, threshold):
    call(dpra_pin.closure_distances, dm, q)
    call(dpra_pin.closed_loop_jacobians, dm, q, threshold=threshold)
    call(
        dpra_pin.static_forces,
        dm,
        q,
        force=force,
        moment=moment,
        payload=payload,
        gravity=gravity,
        threshold=threshold,
    )


@settings(FUZZ, max_examples=30)
@given(dm=MODEL, params=PARAMS)
def test_fuzz_home(dm, params):
    call(dpra_pin.home_actuators, params)
    call(dpra_pin.home_actuators, dm=dm)
    call(dpra_pin.home_configuration, dm)


@settings(FUZZ, max_examples=40)
@given(
    params=PARAMS,
    path=st.sampled_from([None, None, "path", 1]),
    speed=scalar(1e-4, 0.3),
    accel=scalar(1e-4, 1.0),
    jacobian=st.sampled_from(["full", "simplified", "x"]),
    period=st.one_of(scalar(0.02, 0.1), st.sampled_from([2e-6, 1e-7, 0.0, -1.0])),
    delay=BOOL,
)
def test_fuzz_line_path_and_simulate(params, path, speed, accel, jacobian, period, delay):
    line = call(dpra_pin.LinePath, speed=speed, accel_time=accel)
    if line is not None and line.duration / 0.02 < 5000:
        path = line
    call(dpra_pin.simulate, params, path, jacobian=jacobian, period=period, delay=delay)


@settings(FUZZ, max_examples=30)
@given(
    dm=MODEL,
    points=scalar(3, 6, integer=True),
    force=mixed_array((3,), -300.0, 300.0),
    payload=scalar(0.0, 100.0),
)
def test_fuzz_torques_along_path(dm, points, force, payload):
    call(dpra_pin.torques_along_path, dm, points=points, force=force, payload=payload)


@settings(FUZZ, max_examples=20)
@given(
    dm=MODEL,
    n=st.integers(1, 6),
    points=scalar(3, 6, integer=True),
    speed=st.one_of(st.none(), scalar(1e-4, 0.3)),
    jitter=st.sampled_from([0.0, 0.0, 1e-13, 0.5]),
)
def test_fuzz_torques_along_trajectory(dm, n, points, speed, jitter):
    home = dpra_pin.home_actuators(P)
    t = np.linspace(0.0, 1.0, n)
    A = home + np.outer(np.sin(np.pi * t), [0.01, -0.01, 0.005, 0.01, 0.0, 0.2]) + jitter
    call(dpra_pin.torques_along_trajectory, dm, t, A, points=points, speed=speed)


@settings(FUZZ, max_examples=40)
@given(
    params=PARAMS,
    step=st.one_of(scalar(0.02, 0.0872), st.sampled_from([10.0, 1.0, 1e-9])),
    theta123=st.sampled_from([(0.0, 0.0, 0.9), (0.1, -0.1, 0.8), (0.0, 0.0, 1e300), (0, 0), None]),
    limits=BOOL,
)
def test_fuzz_orientational_workspace(params, step, theta123, limits):
    call(
        dpra_pin.orientational_workspace,
        params,
        theta123,
        step=step,
        limits=limits,
        nan_ok=True,
    )


@settings(FUZZ, max_examples=15)
@given(params=PARAMS, step=st.one_of(scalar(0.1, 0.25), st.sampled_from([10.0, 1e-9, 1e-3])))
def test_fuzz_positional_workspace(params, step):
    call(dpra_pin.positional_workspace, params, step, nan_ok=True)


OVERRIDES = [None, {}, {"cp": 0.03}, {"cp": "x"}, {"cp": 1j}, {"cp": math.inf}, 5, {"nokey": 1}]
OVERRIDES += [{"cp": 10**400}, {"cp": -(10**5000)}, {(1, 2): 3}]  # huge ints, a tuple key
WRITER_PATHS = ["out.urdf", "", "/proc/dpra/x", None, 5, "/dev/full", "sub/dir/x.xml"]
WRITER_PATHS += ["-", "a\nb.urdf", "x" * 300, "/dev/null", "y" * 251 + ".xml"]


@settings(FUZZ, max_examples=40)
@given(
    path=st.sampled_from(
        [None, 5, "", "/proc/dpra/x", "/dev/full", b"x.yaml", "missing.yaml", "/dev/zero", "-"]
    ),
    overrides=st.sampled_from(OVERRIDES),
)
def test_fuzz_load_params(path, overrides):
    call(dpra_pin.load_params, path, overrides)


def _param_changes():
    """One to three parameters moved to their range ends, just beyond, or to junk."""
    import dataclasses

    fields = [f for f in dataclasses.fields(dpra_pin.Params)]

    @st.composite
    def changes(draw):
        out = {}
        for f in draw(st.lists(st.sampled_from(fields), min_size=1, max_size=3, unique=True)):
            meta, value = f.metadata, getattr(P, f.name)
            low, high = meta["low"], meta["high"]
            out[f.name] = draw(
                st.sampled_from(
                    [
                        value * 1.01,
                        value * 0.99,
                        value,
                        low,
                        high,
                        np.nextafter(high, -math.inf),
                        np.nextafter(low, math.inf),
                        high * 2 + 1,
                        10**400,
                        "x",
                        None,
                        math.nan,
                    ]
                )
            )
        return out

    return changes()


@settings(FUZZ, max_examples=80)
@given(changes=_param_changes())
def test_fuzz_params_and_what_uses_them(changes):
    """Parameters anywhere in their ranges: building them, the home configuration, the
    URDF, the model, the kinematics at home either work or raise a DpraError."""
    p = call(P.replace, **changes)
    if p is None:
        return
    home = call(dpra_pin.home_actuators, p)
    if home is None:
        return
    dk = call(dpra_pin.direct_kinematics, p, home)
    if dk is not None:
        call(dpra_pin.inverse_kinematics, p, dk.pose)
        call(dpra_pin.paper_jacobian, p, dk.central_joints, dk.leg_joints)
    call(dpra_pin.urdf_string, p)


@settings(FUZZ, max_examples=12)
@given(changes=_param_changes())
def test_fuzz_params_model(changes):
    p = call(P.replace, **changes)
    if p is not None:
        dm = call(dpra_pin.load, p)
        if dm is not None:
            call(dpra_pin.home_configuration, dm)


@settings(FUZZ, max_examples=6)
@given(
    dm=MODEL,
    samples=st.sampled_from([1, 2, 0, -1, 1.5, 10**9, None]),
    seed=st.sampled_from([0, 3, -1, 2**70, 1.5, "0"]),
)
def test_fuzz_run_checks(dm, samples, seed):
    call(dpra_pin.run_checks, dm, samples, seed, nan_ok=True)


@settings(FUZZ, max_examples=15)
@given(
    path=st.sampled_from(WRITER_PATHS),
    params=PARAMS,
    payload=scalar(0.0, 1e4),
    kind=st.sampled_from(["position", "motor", "x"]),
)
def test_fuzz_writers(tmp_path_factory, path, params, payload, kind):
    base = tmp_path_factory.mktemp("writers")
    target = base / path if isinstance(path, str) and path and not path.startswith("/") else path
    call(dpra_pin.write_urdf, target, params)
    call(dpra_pin.urdf_string, params)
    call(dpra_pin.mjcf_string, params, payload=payload, actuators=kind)


@settings(FUZZ, max_examples=25)
@given(
    dm=MODEL,
    payload=scalar(0.0, 100.0),
    q=configurations(),
    da=mixed_array((6,), -0.1, 0.1),
    tau=mixed_array((6,), -100.0, 100.0),
)
def test_fuzz_dynamics(dm, payload, q, da, tau):
    dyn = call(dpra_pin.closed_loop_dynamics, dm, payload=payload)
    if dyn is None:
        dyn = dpra_pin.closed_loop_dynamics(DM)
    a = None if not isinstance(q, np.ndarray) or q.shape != (21,) else q[DM.actuated_idx]
    state = call(dpra_pin.closed_loop_state, dyn, a, da, da)
    if state is not None:
        call(dpra_pin.inverse_dynamics, dyn, state)
        call(dpra_pin.tool_state, dyn, state.tool_pose, state.tool_twist, np.zeros(6))
    dq = np.zeros(21) if not isinstance(da, np.ndarray) or da.shape != (6,) else None
    call(dpra_pin.forward_dynamics, dyn, q, dq if dq is not None else np.zeros(21), tau)
    call(dpra_pin.simulate_dynamics, dyn, q, np.zeros(21), tau, 0.003, dt=1e-3)


@settings(FUZZ, max_examples=12)
@given(
    designs=st.sampled_from(
        [
            [{"cp": 0.02}, {"cp": 0.03}],
            [{"cp": 0.02}, {"h2": 0.05}],
            [{"cp": "x"}],
            [{"nokey": 1.0}],
            [{"rB1": 1e300}],
            [],
            None,
            [5],
        ]
    ),
    base=PARAMS,
    workers=st.sampled_from([0, 0, 0, -1, 1.5, "0"]),
    points=scalar(1, 3, integer=True),
)
def test_fuzz_run_sweep(designs, base, workers, points):
    from dpra_pin.sweep.evaluation import SweepSettings

    fast = call(
        SweepSettings,
        step=0.25,
        angle_step=math.radians(10.0),
        points=points,
        interference=False,
    )
    if fast is not None:
        call(dpra_pin.run_sweep, designs, base, fast, workers=workers, nan_ok=True)


@settings(FUZZ, max_examples=8)
@given(
    path=st.sampled_from(
        ["m.xml", "", "/proc/dpra/x", None, "/dev/full", "a/b/m.xml", "z" * 300 + "/m.xml"]
    ),
    payload=scalar(0.0, 1e4),
    timestep=scalar(1e-6, 0.1),
)
def test_fuzz_write_mjcf(tmp_path_factory, path, payload, timestep):
    from dpra_pin.mjcf import MujocoSettings

    base = tmp_path_factory.mktemp("mjcf")
    target = base / path if isinstance(path, str) and path and not path.startswith("/") else path
    mj = call(MujocoSettings, timestep=timestep)
    if mj is not None:
        call(dpra_pin.write_mjcf, target, P, payload=payload, settings=mj)


#: Result types in ``__all__``: built by the library, not from user input.
RESULT_TYPES = {
    "ClosedLoopDynamics",
    "ClosedLoopSolution",
    "DirectKinematicsResult",
    "DpraModel",
    "InverseKinematicsResult",
    "PaperJacobian",
}


def test_every_public_function_is_fuzzed():
    """Each callable of ``dpra_pin.__all__`` (but the result types and the exceptions)
    has a fuzz test above that calls it."""
    import inspect

    source = inspect.getsource(inspect.getmodule(test_every_public_function_is_fuzzed))
    source = source.split("def test_every_public_function_is_fuzzed", 1)[0]
    public = [
        n
        for n in dpra_pin.__all__
        if callable(getattr(dpra_pin, n))
        and not (
            isinstance(getattr(dpra_pin, n), type)
            and issubclass(getattr(dpra_pin, n), BaseException | Warning)
        )
        and n not in RESULT_TYPES
    ]
    missing = [n for n in public if not re.search(rf"dpra_pin\.{n}\b", source) and n != "Params"]
    assert missing == [], missing
    assert "P.replace" in source  # Params: built through replace / from_mapping
