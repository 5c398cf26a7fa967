"""``dpra workspace``: positional and orientational workspaces, and the Stewart comparison."""

from __future__ import annotations

import argparse
import math
import sys
import time

from ..errors import InputError
from ..progress import ProgressBar
from ._options import add_params_options, emit_json, params_from_args


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``workspace`` subcommand."""
    parser = sub.add_parser(
        "workspace",
        help="workspace volume, section, orientation ranges; Stewart comparison",
        description="The DPRA's positional workspace (Platform-1 centres O3 reachable with "
        "L1..L3 in their strokes: volume by voxel counting, the section at height z, "
        "height and width), its orientational workspace (theta4, theta5 with L4, L5 in "
        "their strokes) and the same for a Stewart platform with the DPRA's leg "
        "parameters (paper, section 5). Each is reported with strokes only, with every "
        "joint limit (universal joints, spherical-joint cones, central axis) and "
        "interference-free (limits and no collision among the links, the paper's "
        "definition). SI units.",
    )
    parser.add_argument("--step", type=float, default=0.01, metavar="M", help="voxel edge (m)")
    parser.add_argument(
        "--z", type=float, default=0.83, metavar="M", help="height of the section (m)"
    )
    parser.add_argument(
        "--section-step",
        type=float,
        default=0.002,
        metavar="M",
        help="pixel edge of the sections (m)",
    )
    parser.add_argument(
        "--angle-step",
        type=float,
        default=math.radians(0.25),
        metavar="RAD",
        help="pixel edge of the orientational grids (rad; default 0.004363 = 0.25 deg)",
    )
    parser.add_argument(
        "--beta-b",
        type=float,
        default=math.radians(15.0),
        metavar="RAD",
        help="Stewart layout: half angle of a base anchor pair (rad; default 0.2618 = 15 deg)",
    )
    parser.add_argument(
        "--beta-p",
        type=float,
        default=math.radians(15.0),
        metavar="RAD",
        help="Stewart layout: half angle of a platform anchor pair (rad; default 0.2618 = 15 deg)",
    )
    parser.add_argument("--plots", metavar="DIR", help="write PNG and SVG plots to DIR")
    parser.add_argument(
        "--limits",
        action="store_true",
        help="also the sections with the joint limits (the volumes and orientational "
        "workspaces with limits and interference-free are always reported)",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_params_options(parser)
    parser.set_defaults(func=run)


def _deg(pair) -> list[float]:
    return [math.degrees(v) for v in pair]


def _orient(o) -> dict:
    a, b = o.names
    return {
        f"{a}_range": list(o.a_range),
        f"{b}_range": list(o.b_range),
        f"{a}_range_deg": _deg(o.a_range),
        f"{b}_range_deg": _deg(o.b_range),
        "area_rad2": o.area,
        "half_square_rad": o.half_square,
        "half_square_deg": math.degrees(o.half_square),
        "at": list(o.at),
    }


def run(args: argparse.Namespace) -> int:
    """Compute and print (or emit as JSON) the workspace figures."""
    from .. import workspace as ws

    step = ws.check_step(args.step, "--step")
    if step > 0.25:
        raise InputError("--step", step, "is too coarse (must be <= 0.25 m)")
    z = args.z
    if not math.isfinite(z):
        raise InputError("--z", z, "must be finite")
    ws.check_step(args.section_step, "--section-step", minimum=2e-4)
    ws.check_step(args.angle_step, "--angle-step", minimum=math.radians(0.01))
    layout = ws.StewartLayout(beta_B=args.beta_b, beta_P=args.beta_p)
    params = params_from_args(args)

    t0 = time.perf_counter()
    with ProgressBar("dpra workspace", enabled=not args.json) as bar:
        full, lim, free = ws.positional_workspace(
            params, step, progress=bar.part(0.0, 0.55, "DPRA positional"), interference=True
        )
        bar.part(0.55, 0.6, "DPRA section")
        sec = ws.positional_section(params, z, args.section_step)
        bar.part(0.6, 0.7, "DPRA orientational")
        orient, lim_or, free_or = ws.orientational_workspaces(params, step=args.angle_step)
        sp_full, sp_lim, sp_free = ws.stewart_positional_workspace(
            params,
            layout,
            step,
            progress=bar.part(0.7, 0.85, "Stewart positional"),
            interference=True,
        )
        bar.part(0.85, 0.9, "Stewart section")
        sp_sec = ws.stewart_positional_section(params, layout, z, args.section_step)
        bar.part(0.9, 1.0, "Stewart orientational")
        sp_orient, sp_lor, sp_for = ws.stewart_orientational_workspaces(
            params, layout, step=args.angle_step
        )
        bar(1.0)
    sweep = full.sweep

    def ratio(a, b):
        return a.volume / b.volume if b.volume else None

    out = {
        "positional_volume_m3": full.volume,
        "positional_volume_limits_m3": lim.volume,
        "positional_volume_interference_free_m3": free.volume,
        "section": {"z": z, "area_m2": sec.area, "step_m": sec.step},
        "height_m": full.height,
        "width_m": full.width,
        "height_limits_m": lim.height,
        "width_limits_m": lim.width,
        "height_interference_free_m": free.height,
        "width_interference_free_m": free.width,
        "extent_lo_m": full.lo.tolist(),
        "extent_hi_m": full.hi.tolist(),
        "orientational": _orient(orient),
        "orientational_limits": _orient(lim_or),
        "orientational_interference_free": _orient(free_or),
        "stewart": {
            "positional_volume_m3": sp_full.volume,
            "positional_volume_limits_m3": sp_lim.volume,
            "positional_volume_interference_free_m3": sp_free.volume,
            "section": {"z": z, "area_m2": sp_sec.area},
            "height_m": sp_full.height,
            "width_m": sp_full.width,
            "orientational": _orient(sp_orient),
            "orientational_limits": _orient(sp_lor),
            "orientational_interference_free": _orient(sp_for),
            "layout": layout.as_dict(),
            "volume_ratio_dpra_over_stewart": ratio(full, sp_full),
            "volume_ratio_limits_dpra_over_stewart": ratio(lim, sp_lim),
            "volume_ratio_interference_free_dpra_over_stewart": ratio(free, sp_free),
        },
        "step_m": step,
        "voxels": sweep.n_points,
        "time_s": sweep.elapsed,
        "points_per_second": sweep.points_per_second,
        "stewart_time_s": sp_full.sweep.elapsed,
    }
    if args.limits:
        lim_sec = ws.positional_section(params, z, args.section_step, limits=True)
        out["section"]["area_limits_m2"] = lim_sec.area
    if args.plots:
        from ..workspace_plots import plot_all

        with ProgressBar("dpra workspace: plots", enabled=not args.json) as bar:
            written = plot_all(
                params,
                args.plots,
                layout=layout,
                z=z,
                section_step=args.section_step,
                angle_step=args.angle_step,
                progress=bar,
            )
        out["plots"] = [str(p) for p in written]
        for path in written:
            sys.stderr.write(f"wrote {path}\n")
    out["total_time_s"] = time.perf_counter() - t0
    if args.json:
        emit_json(out)
        return 0
    o, so = out["orientational"], out["stewart"]["orientational"]
    lines = [
        f"DPRA positional workspace (O3, L1..L3 in stroke), voxel step {step * 1e3:g} mm:",
        f"  volume   {full.volume:.4f} m^3    height {full.height:.3f} m    "
        f"width {full.width:.3f} m",
        f"  section z = {z:g} m: area {sec.area:.4f} m^2 (pixel {sec.step * 1e3:g} mm)",
        f"  sweep    {sweep.n_points} voxels in {sweep.elapsed:.2f} s "
        f"({sweep.points_per_second / 1e6:.2f} M points/s)",
        "DPRA orientational workspace (theta4, theta5; L4, L5 in stroke):",
        "  theta4 {:.2f} .. {:.2f} deg, theta5 {:.2f} .. {:.2f} deg".format(
            *o["theta4_range_deg"], *o["theta5_range_deg"]
        ),
        f"  area {o['area_rad2']:.4f} rad^2, largest centred square +-"
        f"{o['half_square_deg']:.2f} deg",
        f"Stewart platform (beta_B {math.degrees(layout.beta_B):.1f} deg, "
        f"beta_P {math.degrees(layout.beta_P):.1f} deg):",
        f"  volume   {sp_full.volume:.4f} m^3    section area {sp_sec.area:.4f} m^2",
        "  alpha {:.2f} .. {:.2f} deg, beta {:.2f} .. {:.2f} deg, area {:.4f} rad^2".format(
            *so["alpha_range_deg"], *so["beta_range_deg"], so["area_rad2"]
        ),
    ]
    fo, sfo = (
        out["orientational_interference_free"],
        out["stewart"]["orientational_interference_free"],
    )
    lines += [
        "with every joint limit / interference-free (limits and no collision):",
        f"  DPRA volume {lim.volume:.4f} / {free.volume:.4f} m^3 (height {free.height:.3f} m, "
        f"width {free.width:.3f} m); theta4 {fo['theta4_range_deg'][0]:.2f} .. "
        f"{fo['theta4_range_deg'][1]:.2f} deg, centred square +-{fo['half_square_deg']:.2f} deg",
        f"  Stewart volume {sp_lim.volume:.4f} / {sp_free.volume:.4f} m^3; beta "
        f"{sfo['beta_range_deg'][0]:.2f} .. {sfo['beta_range_deg'][1]:.2f} deg, centred "
        f"square +-{sfo['half_square_deg']:.2f} deg",
    ]
    if args.limits:
        lines.append(f"  DPRA section area with limits {out['section']['area_limits_m2']:.4f} m^2")
    if args.plots:
        lines.append("plots: " + ", ".join(out["plots"]))
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
