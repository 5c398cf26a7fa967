"""The conditioning map: the 2-norm condition number of the paper's Jacobian ``J`` (Eq.
28, the tool twist ``(v_O6, w)`` to ``da/dt``, SI units: m/s and rad/s) over the
workspace, on section planes and as statistics over its voxels.

``J`` is that of :func:`~dpra_pin.jacobians.velocity.velocity_jacobian` evaluated for N
configurations at once (the same formulas, :func:`velocity_jacobian_terms` over numpy
arrays), its condition number ``sigma_max / sigma_min`` by a batched SVD: the value
``dpra jacobian`` reports as ``J`` (:class:`~dpra_pin.jacobians.ConditionNumbers`). ``J``
mixes units (rows of m/s and rad/s), so the number depends on them: it is compared
across the workspace of one design, not across unit systems.

The points are either Platform-1's centre O3 with the second mechanism at ``theta4 =
theta5 = theta6 = 0`` (the configurations of the positional workspace, :mod:`.dpra`) or
the tool point O6 at a fixed orientation (:mod:`.tool`); only points within every joint
limit are counted (a point outside them is not a configuration the machine takes).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..jacobians.velocity import velocity_jacobian_terms
from ..kinematics.geometry import constants
from ..kinematics.xp import ARRAY
from ..params import Params
from ..validation import as_matrix, check_bool, check_params, check_real
from .budget import check_voxel_budget
from .dpra import central_from_platform1, compute_positional_masks
from .grid import DEFAULT_SECTION_STEP, DEFAULT_STEP, MAX_STEP, MIN_STEP, cell_centres
from .regions import positional_box, section_points
from .tool import check_rpy, compute_tool_masks, tool_box, tool_rotation

__all__ = [
    "PERCENTILES",
    "POINTS",
    "ConditionSection",
    "ConditionStatistics",
    "compute_condition_numbers",
    "compute_points_conditioning",
    "condition_statistics",
    "conditioning_section",
    "jacobian_condition_numbers",
]

#: The points a map is drawn for: Platform-1's centre or the tool point.
POINTS = ("o3", "tool")
#: Points evaluated at a time: the Jacobians' temporaries (36 arrays and a batched SVD)
#: of a chunk stay in tens of MiB.
_CHUNK = 1 << 16
#: The percentiles reported by :class:`ConditionStatistics` (%).
PERCENTILES = (5, 25, 50, 75, 95)


def compute_condition_numbers(params: Params, theta: np.ndarray) -> np.ndarray:
    """2-norm condition numbers of ``J`` at checked central joints (N, 6); ``inf`` where
    ``J`` is not finite (``J_c`` singular)."""
    N = theta.shape[0]
    if N == 0:
        return np.empty(0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        _, _, entries = velocity_jacobian_terms(ARRAY, constants(params), list(theta.T), True)
        J = np.empty((N, 36))
        for i, e in enumerate(entries):
            J[:, i] = e
    J = J.reshape(N, 6, 6)
    out = np.full(N, math.inf)
    good = np.all(np.isfinite(J), axis=(1, 2))
    if good.any():
        s = np.linalg.svd(J[good], compute_uv=False)
        with np.errstate(divide="ignore"):
            out[good] = np.where(s[:, -1] > 0.0, s[:, 0] / s[:, -1], math.inf)
    return out


def jacobian_condition_numbers(params: Params, theta: object) -> np.ndarray:
    """The 2-norm condition number of the paper's ``J`` (Eq. 28) at N configurations.

    Args:
        params: Design parameters.
        theta: Central joints theta1..theta6 (rad, rad, m, rad, rad, rad), shape (N, 6).

    Returns:
        Shape (N,); ``inf`` where ``J_c`` is singular.

    Raises:
        InputError: Wrong shape or non-finite values.
    """
    check_params(params)
    return compute_condition_numbers(params, as_matrix(theta, 6, "theta"))


def _check_point(point: object) -> str:
    if point not in POINTS:
        raise InputError("point", point, "must be 'o3' or 'tool'")
    return point


def compute_points_conditioning(
    params: Params, points: np.ndarray, point: str, rotation: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """``(inside, condition)`` for checked points (N, 3): ``inside`` within every limit,
    ``condition`` the condition number there (NaN outside)."""
    if point == "o3":
        inside = compute_positional_masks(params, points)[:, 1]
        theta = np.zeros((int(inside.sum()), 6))
        theta[:, :3] = central_from_platform1(params, points[inside])[0]
    else:
        masks, theta_all = compute_tool_masks(params, points, rotation, want_theta=True)
        inside = masks[:, 1]
        theta = theta_all[inside]
    cond = np.full(points.shape[0], np.nan)
    cond[inside] = compute_condition_numbers(params, theta)
    return inside, cond


def _rotation(point: str, rpy) -> tuple[tuple[float, ...] | None, np.ndarray | None]:
    if point == "o3":
        return None, None
    rpy = check_rpy((0.0, 0.0, 0.0) if rpy is None else rpy)
    return rpy, tool_rotation(rpy)


@dataclass(frozen=True, eq=False)
class ConditionSection:
    """The condition number of ``J`` on a horizontal plane (height ``z`` of the point).

    Attributes:
        z: Height (m).
        step: Pixel edge (m).
        x, y: Pixel centres (m), shapes (nx,), (ny,).
        mask: Pixels within every limit, (ny, nx).
        condition: Condition number, (ny, nx), NaN outside ``mask``.
        point: ``"o3"`` or ``"tool"``.
        rpy: The tool orientation (rad) for ``"tool"``, else ``None``.
    """

    z: float
    step: float
    x: np.ndarray
    y: np.ndarray
    mask: np.ndarray
    condition: np.ndarray = field(repr=False)
    point: str = "o3"
    rpy: tuple[float, float, float] | None = None


def conditioning_section(
    params: Params,
    z: float,
    step: float = DEFAULT_SECTION_STEP,
    *,
    point: str = "o3",
    rpy: Sequence[float] | None = None,
    half_width: float | None = None,
) -> ConditionSection:
    """The conditioning map on the plane at height ``z`` (m) of O3 or of O6.

    Raises:
        InputError: A bad ``z``, ``step``, ``point``, ``rpy`` or ``half_width``.
    """
    check_params(params)
    point = _check_point(point)
    rpy, R = _rotation(point, rpy)
    if half_width is None:
        box = positional_box(params) if R is None else tool_box(params, R)
        half_width = max(-box.lo[0], box.hi[0], -box.lo[1], box.hi[1])
    z, step, xs, ys, P = section_points(params, z, step, half_width)
    inside = np.zeros(P.shape[0], dtype=bool)
    cond = np.full(P.shape[0], np.nan)
    for lo in range(0, P.shape[0], _CHUNK):
        sl = slice(lo, min(P.shape[0], lo + _CHUNK))
        inside[sl], cond[sl] = compute_points_conditioning(params, P[sl], point, R)
    shape = (ys.size, xs.size)
    return ConditionSection(z, step, xs, ys, inside.reshape(shape), cond.reshape(shape), point, rpy)


@dataclass(frozen=True, eq=False)
class ConditionStatistics:
    """The condition number of ``J`` over the voxels of the workspace within the limits.

    Attributes:
        count: Voxels counted.
        step: Voxel edge (m).
        minimum, maximum, mean: Of the condition numbers.
        percentiles: ``{p: value}`` for :data:`PERCENTILES`.
        argmin, argmax: The voxel centres (m) where the extremes are.
        point, rpy: As :class:`ConditionSection`.
        values: Every condition number (count,), for histograms.
    """

    count: int
    step: float
    minimum: float
    maximum: float
    mean: float
    percentiles: dict
    argmin: tuple[float, float, float] | None
    argmax: tuple[float, float, float] | None
    point: str = "o3"
    rpy: tuple[float, float, float] | None = None
    values: np.ndarray = field(default=None, repr=False)

    @property
    def median(self) -> float:
        return self.percentiles[50]

    def as_dict(self) -> dict:
        """The statistics for JSON; those of an empty region (``count`` 0) are ``null``."""

        def value(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        return {
            "jacobian": "J (paper Eq. 28: tool twist (v_O6, w) -> da/dt, SI units)",
            "norm": "2-norm condition number sigma_max / sigma_min",
            "over": "voxels within every joint limit",
            "point": self.point,
            "rpy_rad": None if self.rpy is None else list(self.rpy),
            "step_m": self.step,
            "count": self.count,
            "min": value(self.minimum),
            "median": value(self.median),
            "mean": value(self.mean),
            "max": value(self.maximum),
            "percentiles": {f"p{p:02d}": value(v) for p, v in self.percentiles.items()},
            "argmin_m": None if self.argmin is None else list(self.argmin),
            "argmax_m": None if self.argmax is None else list(self.argmax),
        }


def condition_statistics(
    params: Params,
    step: float = DEFAULT_STEP,
    *,
    point: str = "o3",
    rpy: Sequence[float] | None = None,
    progress: Callable[[float], None] | None = None,
    allow_long: bool = False,
) -> ConditionStatistics:
    """Statistics of the condition number of ``J`` over the workspace's voxels.

    Args:
        params: Design parameters.
        step: Voxel edge (m).
        point: ``"o3"`` or ``"tool"``.
        rpy: The tool orientation for ``"tool"`` (rad); default ``(0, 0, 0)``.
        progress: Called with the fraction done.
        allow_long: Sweep more than :data:`~.budget.MAX_QUICK_VOXELS` voxels.

    Raises:
        InputError: Bad arguments or a step beyond the voxel budget.
    """
    check_params(params)
    point = _check_point(point)
    step = check_real(step, "step", MIN_STEP, MAX_STEP)
    rpy, R = _rotation(point, rpy)
    box = positional_box(params) if R is None else tool_box(params, R)
    check_voxel_budget(box, step, check_bool(allow_long, "allow_long"))
    return compute_condition_statistics(params, step, point, rpy, progress)


def compute_condition_statistics(
    params: Params,
    step: float,
    point: str = "o3",
    rpy: tuple[float, float, float] | None = None,
    progress: Callable[[float], None] | None = None,
) -> ConditionStatistics:
    """:func:`condition_statistics` for checked arguments (``rpy`` checked or ``None``)."""
    R = None if point == "o3" else tool_rotation(rpy)
    box = positional_box(params) if R is None else tool_box(params, R)
    xs, ys, zs = (cell_centres(a, b, step) for a, b in zip(box.lo, box.hi, strict=True))
    X, Y = np.meshgrid(xs, ys)
    layer = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    values, where = [], []
    for k, z in enumerate(zs):
        layer[:, 2] = z
        for lo in range(0, layer.shape[0], _CHUNK):
            P = layer[lo : lo + _CHUNK]
            inside, cond = compute_points_conditioning(params, P, point, R)
            values.append(cond[inside])
            where.append(P[inside])
        if progress is not None:
            progress((k + 1) / zs.size)
    v = np.concatenate(values)
    pts = np.concatenate(where)
    if v.size == 0:
        nan = math.nan
        pct = {p: nan for p in PERCENTILES}
        return ConditionStatistics(0, step, nan, nan, nan, pct, None, None, point, rpy, v)
    pct = {p: float(x) for p, x in zip(PERCENTILES, np.percentile(v, PERCENTILES), strict=True)}
    i, j = int(np.argmin(v)), int(np.argmax(v))
    return ConditionStatistics(
        int(v.size),
        step,
        float(v[i]),
        float(v[j]),
        float(np.mean(v)),
        pct,
        tuple(float(c) for c in pts[i]),
        tuple(float(c) for c in pts[j]),
        point,
        rpy,
        v,
    )
