"""``dpra workspace --point tool``: the tool point O6's workspace at a fixed orientation,
and the conditioning figures that both points of ``dpra workspace`` report (not a command
of its own: a part of :mod:`.workspace`)."""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable

import numpy as np

from ...errors import InputError
from ...files import check_output_dir
from ...workspace.budget import check_voxel_budget
from ..options import params_from_args
from ..output import emit_json, report_written
from ..progress import ProgressBar

__all__ = [
    "MAP_PIXELS_PER_STEP",
    "MIN_DEFAULT_CONDITIONING_STEP",
    "conditioning_report",
    "conditioning_steps",
    "conditioning_text",
    "run_tool",
]


#: The section map of the conditioning has pixels of ``--conditioning-step`` / this.
MAP_PIXELS_PER_STEP = 4.0
#: The default ``--conditioning-step`` is the larger of ``--step`` and this (m): the
#: condition number is a smooth field, whose statistics a 2 cm grid gives (see
#: docs/workspace.md), at an eighth of the CPU of the 1 cm one.
MIN_DEFAULT_CONDITIONING_STEP = 0.02


def conditioning_steps(step: float, conditioning_step: float | None) -> tuple[float, float]:
    """The voxel edge of the conditioning statistics and the pixel of its section map (m):
    ``--conditioning-step`` (default: the larger of ``step`` and
    :data:`MIN_DEFAULT_CONDITIONING_STEP`) and a quarter of it."""
    c = max(step, MIN_DEFAULT_CONDITIONING_STEP) if conditioning_step is None else conditioning_step
    return c, c / MAP_PIXELS_PER_STEP


def conditioning_report(
    params,
    step: float,
    z: float,
    map_step: float,
    point: str,
    rpy,
    progress: Callable[[float], None] | None = None,
) -> dict:
    """The JSON block ``conditioning``: statistics over the workspace within the limits
    at ``step`` and those of the section at ``z`` on pixels of ``map_step`` (checked
    arguments)."""
    from ...workspace.conditioning import compute_condition_statistics, conditioning_section

    stats = compute_condition_statistics(params, step, point, rpy, progress)
    out = stats.as_dict()
    sec = conditioning_section(params, z, map_step, point=point, rpy=rpy)
    v = sec.condition[sec.mask]
    out["section"] = {
        "z_m": z,
        "step_m": sec.step,
        "pixels": int(v.size),
        "min": float(v.min()) if v.size else None,
        "median": float(np.median(v)) if v.size else None,
        "max": float(v.max()) if v.size else None,
    }
    return out


def conditioning_text(c: dict) -> str:
    """One line: the condition number's statistics (dimensionless)."""
    if not c["count"]:
        return "condition number of J: no voxel within the limits"
    p = c["percentiles"]
    return (
        f"condition number of J within the limits ({c['count']} voxels): min {c['min']:.2f}, "
        f"p05 {p['p05']:.2f}, median {c['median']:.2f}, p95 {p['p95']:.2f}, "
        f"max {c['max']:.2f} (dimensionless)"
    )


def _region(w, name: str) -> dict:
    """The region's figures (m, m^3) under keys ending in ``_name``; null when it was not
    computed (``--no-interference``)."""
    suffix = f"_{name}" if name else ""
    if w is None:
        keys = ("volume", "height", "width", "extent_lo", "extent_hi")
        return {f"{k}{suffix}_{'m3' if k == 'volume' else 'm'}": None for k in keys}
    empty = w.sweep.counts[0] == 0 if name == "" else False
    return {
        f"volume{suffix}_m3": w.volume,
        f"height{suffix}_m": w.height,
        f"width{suffix}_m": w.width,
        f"extent_lo{suffix}_m": None if math.isnan(w.lo[0]) or empty else w.lo.tolist(),
        f"extent_hi{suffix}_m": None if math.isnan(w.hi[0]) or empty else w.hi.tolist(),
    }


def _plots(args: argparse.Namespace, params, sec, z: float, rpy) -> list:
    """Write the tool section, its conditioning map and the 3-D cloud into ``--plots``
    ("wrote FILE" on stderr for each); return the paths."""
    from ... import workspace as ws
    from ...workspace.plots import plot_section
    from ...workspace.plots_maps import plot_conditioning_section, plot_tool_cloud

    with ProgressBar("dpra workspace: plots", enabled=not args.json) as bar:
        written = plot_section(
            sec, f"{args.plots}/tool_section", params.base1_anchors, "strokes only"
        )
        bar(0.3)
        map_step = conditioning_steps(args.step, args.conditioning_step)[1]
        csec = ws.conditioning_section(params, z, map_step, point="tool", rpy=rpy)
        written += plot_conditioning_section(csec, f"{args.plots}/tool_conditioning")
        bar(0.6)
        written += plot_tool_cloud(params, rpy, f"{args.plots}/tool_workspace_3d")
        bar(1.0)
    report_written(written)
    return written


def run_tool(args: argparse.Namespace) -> int:
    """The tool point's workspace, section, conditioning and plots (``--point tool``)."""
    from ... import workspace as ws
    from ...workspace.dpra import collision_model
    from ...workspace.tool import check_rpy, compute_tool_workspace, tool_box, tool_section

    rpy = check_rpy([0.0, 0.0, 0.0] if args.rpy is None else args.rpy)
    R = ws.tool_rotation(rpy)
    step = args.step
    if args.plots:
        check_output_dir(args.plots, "--plots")
    params = params_from_args(args)
    check_voxel_budget(tool_box(params, R), step, args.allow_long, "--step")
    t0 = time.perf_counter()
    with ProgressBar("dpra workspace", enabled=not args.json) as bar:
        collision = None if args.no_interference else collision_model(params)
        w = compute_tool_workspace(
            params, rpy, step, collision, bar.part(0.0, 0.6, "tool positional")
        )
        lim = w.with_limits
        if w.strokes_only.sweep.counts[0] == 0:
            raise InputError("--rpy", list(rpy), "the tool workspace is empty at this orientation")
        if args.z is None:
            src = lim if lim.sweep.counts[1] else w.strokes_only
            z = round(0.5 * (src.lo[2] + src.hi[2]), 3)
        else:
            z = args.z
        bar.part(0.6, 0.7, "tool section")
        sec = tool_section(params, z, rpy, args.section_step)
        cond_step, map_step = conditioning_steps(step, args.conditioning_step)
        cond = conditioning_report(
            params, cond_step, z, map_step, "tool", rpy, bar.part(0.7, 1.0, "conditioning")
        )
        bar(1.0)
    sweep = w.strokes_only.sweep
    out = {
        "point": "tool",
        "rpy_rad": list(rpy),
        "rpy_deg": [math.degrees(a) for a in rpy],
        "rotation": R.tolist(),
        **_region(w.strokes_only, ""),
        **_region(w.with_limits, "limits"),
        **_region(w.interference_free, "interference_free"),
        "section": {"z": z, "area_m2": sec.area, "step_m": sec.step},
        "conditioning": cond,
        "step_m": step,
        "voxels": sweep.n_points,
        "time_s": sweep.elapsed,
        "points_per_second": sweep.points_per_second,
    }
    if args.limits:
        out["section"]["area_limits_m2"] = tool_section(
            params, z, rpy, args.section_step, limits=True
        ).area
    if args.plots:
        out["plots"] = [str(p) for p in _plots(args, params, sec, z, rpy)]
    out["total_time_s"] = time.perf_counter() - t0
    if args.json:
        emit_json(out)
        return 0
    deg = ", ".join(f"{v:.2f}" for v in out["rpy_deg"])
    free = w.interference_free
    lines = [
        f"DPRA tool-point workspace (O6 at roll, pitch, yaw = {deg} deg), voxel step "
        f"{step * 1e3:g} mm:",
        f"  volume   {w.strokes_only.volume:.4f} m^3 strokes only, {lim.volume:.4f} m^3 with "
        "every joint limit, "
        + (
            "interference not checked (--no-interference)"
            if free is None
            else f"{free.volume:.4f} m^3 interference-free"
        ),
        f"  height {lim.height:.3f} m, width {lim.width:.3f} m (within the limits)",
        f"  section z = {z:g} m: area {sec.area:.4f} m^2 (pixel {sec.step * 1e3:g} mm)",
        f"  sweep    {sweep.n_points} voxels in {sweep.elapsed:.2f} s",
        conditioning_text(cond),
    ]
    if args.plots:
        lines.append("plots: " + ", ".join(out["plots"]))
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
