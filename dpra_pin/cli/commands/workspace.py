"""``dpra workspace``: positional and orientational workspaces, and the Stewart comparison."""

from __future__ import annotations

import argparse
import math
import sys
import time

from ...errors import InputError
from ...files import check_output_dir
from ...workspace.budget import MAX_QUICK_VOXELS, check_voxel_budget
from ...workspace.grid import (
    MAX_ANGLE_STEP,
    MAX_SECTION_STEP,
    MAX_STEP,
    MIN_ANGLE_STEP,
    MIN_SECTION_STEP,
    MIN_STEP,
)
from ..options import (
    add_flag,
    add_json_option,
    add_params_options,
    add_plots_option,
    add_real_option,
    number,
    params_from_args,
)
from ..output import emit_json, report_written
from ..progress import ProgressBar
from .workspace_tool import (
    MIN_DEFAULT_CONDITIONING_STEP,
    conditioning_report,
    conditioning_steps,
    conditioning_text,
)

DESCRIPTION = (
    "The DPRA's positional workspace (Platform-1 centres O3 reachable with "
    "L1..L3 in their strokes: volume by voxel counting, the section at height z, "
    "height and width), its orientational workspace (theta4, theta5 with L4, L5 in "
    "their strokes) and the same for a Stewart platform with the DPRA's leg "
    "parameters (paper, section 5). Each is reported with strokes only, with every "
    "joint limit (universal joints, spherical-joint cones, central axis) and "
    "interference-free (limits and no collision among the links, the paper's "
    "definition). SI units."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """The options of ``dpra workspace``."""
    add_real_option(
        parser,
        "--step",
        MIN_STEP,
        MAX_STEP,
        unit="m",
        default=0.01,
        metavar="M",
        help=f"voxel edge (m, {MIN_STEP:g} to {MAX_STEP:g})",
    )
    parser.add_argument(
        "--point",
        choices=("o3", "tool"),
        default="o3",
        help="the point whose positional workspace is swept: o3, Platform-1's centre (with "
        "the orientational workspace and the Stewart comparison), or tool, the tool point O6 "
        "at the fixed orientation --rpy",
    )
    parser.add_argument(
        "--rpy",
        type=number,
        nargs=3,
        metavar=("R", "P", "Y"),
        help="with --point tool: the tool orientation R6 = Rz(Y) Ry(P) Rx(R) (rad; default 0 0 0)",
    )
    parser.add_argument(
        "--z",
        type=number,
        metavar="M",
        help="height of the section (m; default 0.83 for o3, for tool the middle of the "
        "tool workspace's height within the limits)",
    )
    add_real_option(
        parser,
        "--section-step",
        MIN_SECTION_STEP,
        MAX_SECTION_STEP,
        unit="m",
        metavar="M",
        help=f"pixel edge of the sections (m, {MIN_SECTION_STEP:g} to {MAX_SECTION_STEP:g}; "
        f"default --step / {SECTION_PER_STEP:g}: 0.002 at 1 cm)",
    )
    add_real_option(
        parser,
        "--angle-step",
        MIN_ANGLE_STEP,
        MAX_ANGLE_STEP,
        unit="rad",
        metavar="RAD",
        help="pixel edge of the orientational grids (rad; default 0.25 deg per cm of "
        "--step: 0.004363 at 1 cm)",
    )
    for side, where in (("b", "base"), ("p", "platform")):
        add_real_option(
            parser,
            f"--beta-{side}",
            0.0,
            math.radians(60.0),
            unit="rad",
            default=math.radians(15.0),
            metavar="RAD",
            help=f"Stewart layout: half angle of a {where} anchor pair "
            "(rad; default 0.2618 = 15 deg)",
        )
    add_real_option(
        parser,
        "--conditioning-step",
        MIN_STEP,
        MAX_STEP,
        unit="m",
        metavar="M",
        help="voxel edge of the condition number's statistics (m; default the larger of "
        f"--step and {MIN_DEFAULT_CONDITIONING_STEP:g}); its section map has pixels of a "
        "quarter of it",
    )
    add_plots_option(parser, "write PNG and SVG plots to DIR")
    add_flag(
        parser,
        "--limits",
        "also the sections with the joint limits (the volumes and orientational "
        "workspaces with limits and interference-free are always reported)",
    )
    add_flag(
        parser,
        "--allow-long",
        f"sweep more than {MAX_QUICK_VOXELS:.0e} voxels (a step below about 6 mm): "
        "the run may take many minutes or hours",
    )
    add_flag(
        parser,
        "--no-interference",
        "skip the collision checks: the interference-free figures are null",
    )
    add_json_option(parser)
    add_params_options(parser)


#: The default pixel edge of the sections is ``--step`` divided by this.
SECTION_PER_STEP = 5.0
#: The default pixel edge of the orientational grids per metre of ``--step`` (rad/m):
#: 0.25 deg at 1 cm.
ANGLE_PER_STEP = math.radians(0.25) / 0.01


def grid_steps(step: float, section_step: float | None, angle_step: float | None):
    """The section and angle steps: those given, or the defaults that scale with the
    voxel ``step`` (clipped to their ranges)."""
    if section_step is None:
        section_step = min(max(step / SECTION_PER_STEP, MIN_SECTION_STEP), MAX_SECTION_STEP)
    if angle_step is None:
        angle_step = min(max(step * ANGLE_PER_STEP, MIN_ANGLE_STEP), MAX_ANGLE_STEP)
    return section_step, angle_step


def _pair(pair) -> list[float] | None:
    """A range as a list, or ``None`` (JSON null) for the range of an empty region."""
    return None if any(math.isnan(v) for v in pair) else list(pair)


def _deg(pair) -> list[float] | None:
    return None if _pair(pair) is None else [math.degrees(v) for v in pair]


def _range_text(pair, unit: str = "deg") -> str:
    """``"a .. b deg"``, or ``"empty"``."""
    return "empty" if pair is None else f"{pair[0]:.2f} .. {pair[1]:.2f} {unit}"


def _orient(o) -> dict:
    a, b = o.names
    return {
        f"{a}_range": _pair(o.a_range),
        f"{b}_range": _pair(o.b_range),
        f"{a}_range_deg": _deg(o.a_range),
        f"{b}_range_deg": _deg(o.b_range),
        "area_rad2": o.area,
        "half_square_rad": o.half_square,
        "half_square_deg": math.degrees(o.half_square),
        "at": list(o.at),
    }


def run(args: argparse.Namespace) -> int:
    """Compute and print (or emit as JSON) the workspace figures."""
    from ... import workspace as ws
    from ...workspace.dpra import (
        DEFAULT_THETA123,
        collision_model,
        compute_orientational_workspaces,
        compute_positional_workspace,
    )

    args.section_step, args.angle_step = grid_steps(args.step, args.section_step, args.angle_step)
    if args.point == "tool":
        from .workspace_tool import run_tool

        return run_tool(args)
    if args.rpy is not None:
        raise InputError("--rpy", args.rpy, "applies to --point tool only")
    step, z = args.step, 0.83 if args.z is None else args.z
    layout = ws.StewartLayout(beta_B=args.beta_b, beta_P=args.beta_p)
    if args.plots:
        check_output_dir(args.plots, "--plots")
    params = params_from_args(args)
    # each of the two sweeps (DPRA, Stewart) costs microseconds a voxel: refused now, not later
    check_voxel_budget(ws.positional_box(params), step, args.allow_long, "--step")

    interference = not args.no_interference
    section_step, angle_step = args.section_step, args.angle_step
    t0 = time.perf_counter()
    with ProgressBar("dpra workspace", enabled=not args.json) as bar:
        # one collision model for the positional and the orientational checks (the
        # options are checked: the trusting compute_* functions)
        collision = collision_model(params) if interference else None
        full, lim, *free = compute_positional_workspace(
            params, step, collision, bar.part(0.0, 0.55, "DPRA positional")
        )
        if full.sweep.counts[0] == 0:
            raise InputError(
                "params",
                "(the values given)",
                "the positional workspace is empty: no Platform-1 position has L1..L3 "
                "within their strokes",
            )
        # only the reported figures are kept of the sections and orientational grids
        # (their grids and lengths, tens of MiB each, are freed at once: the peak memory)
        bar.part(0.55, 0.6, "DPRA section")
        sec = ws.positional_section(params, z, section_step)
        sec_area, sec_step = sec.area, sec.step
        del sec
        bar.part(0.6, 0.7, "DPRA orientational")
        orient, lim_or, *free_or = map(
            _orient,
            compute_orientational_workspaces(params, DEFAULT_THETA123, angle_step, collision),
        )
        del collision
        sp_full, sp_lim, *sp_free = ws.stewart_positional_workspace(
            params,
            layout,
            step,
            progress=bar.part(0.7, 0.85, "Stewart positional"),
            allow_long=args.allow_long,
            interference=interference,
        )
        bar.part(0.85, 0.9, "Stewart section")
        sp_sec_area = ws.stewart_positional_section(params, layout, z, section_step).area
        bar.part(0.9, 0.93, "Stewart orientational")
        sp_orient, sp_lor, *sp_for = map(
            _orient,
            ws.stewart_orientational_workspaces(
                params, layout, step=angle_step, interference=interference
            ),
        )
        cond_step, map_step = conditioning_steps(step, args.conditioning_step)
        cond = conditioning_report(
            params, cond_step, z, map_step, "o3", None, bar.part(0.93, 1.0, "conditioning")
        )
        bar(1.0)
    # without the collision checks the interference-free figures are null
    free, free_or, sp_free, sp_for = (x[0] if x else None for x in (free, free_or, sp_free, sp_for))
    sweep = full.sweep

    def ratio(a, b):
        return a.volume / b.volume if a is not None and b.volume else None

    def attr(x, name):
        return None if x is None else getattr(x, name)

    out = {
        "positional_volume_m3": full.volume,
        "positional_volume_limits_m3": lim.volume,
        "positional_volume_interference_free_m3": attr(free, "volume"),
        "section": {"z": z, "area_m2": sec_area, "step_m": sec_step},
        "height_m": full.height,
        "width_m": full.width,
        "height_limits_m": lim.height,
        "width_limits_m": lim.width,
        "height_interference_free_m": attr(free, "height"),
        "width_interference_free_m": attr(free, "width"),
        "extent_lo_m": _pair(full.lo.tolist()),
        "extent_hi_m": _pair(full.hi.tolist()),
        "orientational": orient,
        "orientational_limits": lim_or,
        "orientational_interference_free": free_or,
        "stewart": {
            "positional_volume_m3": sp_full.volume,
            "positional_volume_limits_m3": sp_lim.volume,
            "positional_volume_interference_free_m3": attr(sp_free, "volume"),
            "section": {"z": z, "area_m2": sp_sec_area},
            "height_m": sp_full.height,
            "width_m": sp_full.width,
            "orientational": sp_orient,
            "orientational_limits": sp_lor,
            "orientational_interference_free": sp_for,
            "layout": layout.as_dict(),
            "volume_ratio_dpra_over_stewart": ratio(full, sp_full),
            "volume_ratio_limits_dpra_over_stewart": ratio(lim, sp_lim),
            "volume_ratio_interference_free_dpra_over_stewart": ratio(free, sp_free),
        },
        "step_m": step,
        "section_step_m": section_step,
        "angle_step_rad": angle_step,
        "interference": interference,
        "voxels": sweep.n_points,
        "time_s": sweep.elapsed,
        "points_per_second": sweep.points_per_second,
        "stewart_time_s": sp_full.sweep.elapsed,
        "conditioning": cond,
    }
    if args.limits:
        lim_sec = ws.positional_section(params, z, section_step, limits=True)
        out["section"]["area_limits_m2"] = lim_sec.area
    if args.plots:
        from ...workspace.plots import plot_all
        from ...workspace.plots_maps import plot_conditioning_section

        with ProgressBar("dpra workspace: plots", enabled=not args.json) as bar:
            written = plot_all(
                params,
                args.plots,
                layout=layout,
                z=z,
                section_step=section_step,
                angle_step=angle_step,
                progress=bar,
            )
            written += plot_conditioning_section(
                ws.conditioning_section(params, z, map_step),
                args.plots + "/dpra_conditioning",
            )
        out["plots"] = [str(p) for p in written]
        report_written(written)
    out["total_time_s"] = time.perf_counter() - t0
    if args.json:
        emit_json(out)
        return 0
    o, so = out["orientational"], out["stewart"]["orientational"]
    lines = [
        f"DPRA positional workspace (O3, L1..L3 in stroke), voxel step {step * 1e3:g} mm:",
        f"  volume   {full.volume:.4f} m^3    height {full.height:.3f} m    "
        f"width {full.width:.3f} m",
        f"  section z = {z:g} m: area {sec_area:.4f} m^2 (pixel {sec_step * 1e3:g} mm)",
        f"  sweep    {sweep.n_points} voxels in {sweep.elapsed:.2f} s "
        f"({sweep.points_per_second / 1e6:.2f} M points/s)",
        "DPRA orientational workspace (theta4, theta5; L4, L5 in stroke):",
        f"  theta4 {_range_text(o['theta4_range_deg'])}, "
        f"theta5 {_range_text(o['theta5_range_deg'])}",
        f"  area {o['area_rad2']:.4f} rad^2, largest centred square +-"
        f"{o['half_square_deg']:.2f} deg",
        f"Stewart platform (beta_B {math.degrees(layout.beta_B):.1f} deg, "
        f"beta_P {math.degrees(layout.beta_P):.1f} deg):",
        f"  volume   {sp_full.volume:.4f} m^3    section area {sp_sec_area:.4f} m^2",
        f"  alpha {_range_text(so['alpha_range_deg'])}, beta "
        f"{_range_text(so['beta_range_deg'])}, area {so['area_rad2']:.4f} rad^2",
    ]
    fo, sfo = (
        out["orientational_interference_free"],
        out["stewart"]["orientational_interference_free"],
    )
    if interference:
        lines += [
            "with every joint limit / interference-free (limits and no collision):",
            f"  DPRA volume {lim.volume:.4f} / {free.volume:.4f} m^3 (height "
            f"{free.height:.3f} m, width {free.width:.3f} m); theta4 "
            f"{_range_text(fo['theta4_range_deg'])}, centred square +-"
            f"{fo['half_square_deg']:.2f} deg",
            f"  Stewart volume {sp_lim.volume:.4f} / {sp_free.volume:.4f} m^3; beta "
            f"{_range_text(sfo['beta_range_deg'])}, centred square +-"
            f"{sfo['half_square_deg']:.2f} deg",
        ]
    else:
        lines += [
            "with every joint limit (collision checks skipped: --no-interference):",
            f"  DPRA volume {lim.volume:.4f} m^3, Stewart volume {sp_lim.volume:.4f} m^3",
        ]
    lines.append(conditioning_text(cond))
    if args.limits:
        lines.append(f"  DPRA section area with limits {out['section']['area_limits_m2']:.4f} m^2")
    if args.plots:
        lines.append("plots: " + ", ".join(out["plots"]))
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
