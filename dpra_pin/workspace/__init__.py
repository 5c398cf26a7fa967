"""Workspaces of the DPRA (paper, section 5, Fig. 7-12) and of a comparable Stewart platform.

* Positional workspace (Fig. 7, 11): the set of Platform-1 centres ``O3`` that legs 1-3
  reach with ``L1..L3`` inside their strokes. ``O3 -> (theta1, theta2, theta3)`` is closed
  form (:func:`central_from_platform1_batch`); the leg lengths are those of
  :func:`~dpra_pin.kinematics.leg_lengths_batch`. Its volume is counted on voxels
  (:func:`voxel_count`, generic in the predicate), its sections at a height ``z`` on
  pixels (:func:`positional_section`), with the curves ``S_i min`` / ``S_i max`` where
  ``L_i`` equals a stroke end.
* Orientational workspace (Fig. 8, 12): the ``(theta4, theta5)`` region that legs 4-5
  reach with ``L4, L5`` in their strokes (:func:`orientational_workspace`). Legs 4-5
  live in {2} and {5}, so the region does not depend on where Platform-1 is.
* A Stewart platform (Fig. 9, 10): six legs between Base-1 and Platform-1 with the same
  radii, offset and strokes and no central axis, in the layout of :class:`StewartLayout`.

Definitions (also in ``docs/workspace.md``):

* A point ``O3`` is *inside* the DPRA's positional workspace when ``O3_z > 0`` (so
  ``|theta1| < 90 deg``), ``sqrt(O3_y^2 + O3_z^2) > cp`` (``|theta2| < 90 deg``), every leg
  1-3 has its second universal-joint angle inside ``(-90, 90) deg`` (the positive root of
  ``L(d)``, as in :func:`~dpra_pin.kinematics.inverse_kinematics`) and
  ``L13_min <= L_i <= L13_max``. With ``limits=True`` the passive joint limits of
  :class:`~dpra_pin.params.Params` are required as well: ``|theta1|, |theta2| <=
  theta12_limit``, ``theta3_min <= theta3 <= theta3_max``, ``|leg{i}_u1|, |leg{i}_u2| <=
  leg_u_limit``.
* The orientational workspace is the set of ``(theta4, theta5)`` with ``|theta4|,
  |theta5| < 90 deg``, the second universal-joint angle of legs 4-5 inside ``(-90, 90)
  deg`` and ``L45_min <= L4, L5 <= L45_max``; with ``limits=True`` also ``|theta4|,
  |theta5| <= theta45_limit`` and ``|leg{i}_u1|, |leg{i}_u2| <= leg_u_limit``.
* The Stewart platform's orientation is ``R = Rz(alpha) Ry(beta)``: yaw ``alpha`` about
  the base z axis, then pitch ``beta`` about the rotated y axis.

All lengths are in m, angles in rad, volumes in m^3, areas in m^2 or rad^2.

* The tool-point workspace (:mod:`.tool`): the tool points O6 reachable with the tool
  frame at one fixed orientation (the batch inverse kinematics, strokes, limits and
  interference).
* The conditioning map (:mod:`.conditioning`): the condition number of the paper's
  Jacobian over section planes and its statistics over the workspace.

The modules: :mod:`.grid` (voxel, pixel and angle grids), :mod:`.regions` (the result
types and what both mechanisms share), :mod:`.dpra`, :mod:`.stewart`, :mod:`.tool` and
:mod:`.conditioning`.
"""

from __future__ import annotations

from . import stewart
from .conditioning import (
    ConditionSection,
    ConditionStatistics,
    condition_statistics,
    conditioning_section,
    jacobian_condition_numbers,
)
from .dpra import (
    central_from_platform1_batch,
    orientational_workspace,
    orientational_workspaces,
    positional_mask,
    positional_section,
    positional_workspace,
)
from .grid import (
    CHUNK_POINTS,
    DEFAULT_ANGLE_STEP,
    DEFAULT_SECTION_STEP,
    DEFAULT_STEP,
    MAX_ANGLE_STEP,
    MAX_POINTS,
    MAX_SECTION_STEP,
    MAX_STEP,
    MIN_ANGLE_STEP,
    MIN_SECTION_STEP,
    MIN_STEP,
    Box,
    VoxelCount,
    cell_centres,
    voxel_count,
    voxel_volume,
)
from .regions import OrientationalWorkspace, PositionalWorkspace, Section, positional_box
from .stewart import *  # noqa: F403 (the Stewart platform: every name of its module)
from .tool import ToolWorkspace, tool_box, tool_mask, tool_rotation, tool_section, tool_workspace

__all__ = [
    "CHUNK_POINTS",
    "DEFAULT_ANGLE_STEP",
    "DEFAULT_SECTION_STEP",
    "DEFAULT_STEP",
    "MAX_ANGLE_STEP",
    "MAX_POINTS",
    "MAX_SECTION_STEP",
    "MAX_STEP",
    "MIN_ANGLE_STEP",
    "MIN_SECTION_STEP",
    "MIN_STEP",
    "Box",
    "ConditionSection",
    "ConditionStatistics",
    "OrientationalWorkspace",
    "PositionalWorkspace",
    "Section",
    "ToolWorkspace",
    "VoxelCount",
    "cell_centres",
    "central_from_platform1_batch",
    "condition_statistics",
    "conditioning_section",
    "jacobian_condition_numbers",
    "orientational_workspace",
    "orientational_workspaces",
    "positional_box",
    "positional_mask",
    "positional_section",
    "positional_workspace",
    "tool_box",
    "tool_mask",
    "tool_rotation",
    "tool_section",
    "tool_workspace",
    "voxel_count",
    "voxel_volume",
]
__all__ = sorted([*__all__, *stewart.__all__])
