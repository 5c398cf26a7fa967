"""The conditioning map against the scalar condition numbers of
:func:`dpra_pin.jacobians.condition_numbers` (the paper's construction, Eq. 19-28, and an
SVD per point) and against the voxel counts of the positional sweeps."""

import math

import numpy as np
import pinocchio as pin
import pytest

from dpra_pin import workspace as ws
from dpra_pin.errors import InputError
from dpra_pin.jacobians import condition_numbers
from dpra_pin.kinematics import inverse_kinematics, leg_joints
from dpra_pin.workspace import conditioning as cond
from dpra_pin.workspace import tool


def _theta_o3(params, p):
    """Central joints of O3 with the second mechanism at rest (Eq. 7 inverted)."""
    x, y, z = p
    n = math.hypot(y, z)
    return np.array(
        [math.atan2(-y, z), math.atan2(x, n - params.cp), math.hypot(x, n - params.cp), 0, 0, 0]
    )


def _scalar(dm, params, theta):
    return condition_numbers(dm, theta, leg_joints(params, theta)).J


@pytest.mark.parametrize(
    ("point", "rpy", "z"), [("o3", None, 0.83), ("tool", (0.0, -0.3, 0.0), 1.6)]
)
def test_section_equals_scalar_condition_numbers(params, dm, rng, point, rpy, z):
    sec = cond.conditioning_section(params, z, 0.02, point=point, rpy=rpy)
    iy, ix = np.nonzero(sec.mask)
    assert iy.size > 50
    assert np.all(np.isnan(sec.condition[~sec.mask]))
    for k in rng.choice(iy.size, 15, replace=False):
        p = np.array([sec.x[ix[k]], sec.y[iy[k]], z])
        if point == "o3":
            th = _theta_o3(params, p)
        else:
            th = inverse_kinematics(params, (p, pin.rpy.rpyToMatrix(*rpy))).central_joints
        assert sec.condition[iy[k], ix[k]] == pytest.approx(_scalar(dm, params, th), rel=1e-9)


def test_section_mask_is_the_limits_mask(params):
    sec = cond.conditioning_section(params, 0.83, 0.02)
    ref = ws.positional_section(params, 0.83, 0.02, limits=True)
    assert np.array_equal(sec.mask, ref.mask)


@pytest.mark.slow
@pytest.mark.parametrize(("point", "rpy"), [("o3", None), ("tool", (0.0, 0.0, 0.0))])
def test_statistics(params, dm, point, rpy):
    step = 0.04
    st = cond.condition_statistics(params, step, point=point, rpy=rpy)
    # the voxels counted are those of the with-limits sweep
    if point == "o3":
        vol = ws.positional_workspace(params, step)[1].volume
    else:
        vol = tool.tool_workspace(params, rpy, step).with_limits.volume
    assert st.count * step**3 == pytest.approx(vol)
    v = st.values
    assert st.minimum == v.min() and st.maximum == v.max()
    assert st.median == pytest.approx(np.median(v))
    p = [st.minimum, *(st.percentiles[q] for q in cond.PERCENTILES), st.maximum]
    assert p == sorted(p) and st.minimum >= 1.0
    # the extremes, recomputed at their voxels by the scalar path
    for value, where in ((st.minimum, st.argmin), (st.maximum, st.argmax)):
        if point == "o3":
            th = _theta_o3(params, where)
        else:
            th = inverse_kinematics(params, (np.array(where), np.eye(3))).central_joints
        assert value == pytest.approx(_scalar(dm, params, th), rel=1e-9)
    d = st.as_dict()
    assert d["count"] == st.count and d["percentiles"]["p50"] == st.median


def test_batch_condition_numbers_equal_scalar(params, dm, rng):
    from dpra_pin.workspace.sampling import sample_central_joints

    theta = sample_central_joints(params, 20, rng)
    c = cond.jacobian_condition_numbers(params, theta)
    assert c == pytest.approx([_scalar(dm, params, t) for t in theta], rel=1e-9)


@pytest.mark.parametrize(
    "call",
    [
        lambda p: cond.conditioning_section(p, 0.83, 0.02, point="O6"),
        lambda p: cond.conditioning_section(p, math.nan, 0.02),
        lambda p: cond.conditioning_section(p, 1.6, 0.02, point="tool", rpy=(0, 0)),
        lambda p: cond.condition_statistics(p, 0.0),
        lambda p: cond.condition_statistics(p, 0.002),
        lambda p: cond.jacobian_condition_numbers(p, np.zeros((3, 5))),
    ],
)
def test_bad_arguments_raise_input_error(params, call):
    with pytest.raises(InputError):
        call(params)
