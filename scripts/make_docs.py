"""Regenerate the figures of docs/img and the measured figures the docs quote
(docs/measured.md), each section stamped with the date, the machine and the commit.

    make docs                                  # every default group (a few minutes)
    python scripts/make_docs.py --dry-run      # what would be computed and written
    python scripts/make_docs.py --only tool    # one group (comma-separated list)
    python scripts/make_docs.py --quick --out /tmp/d   # coarse steps, elsewhere (tests)

Groups (default: all but ``sweep_images``):

* ``workspace``: the O3 workspace at 40/20/10 mm (volumes, extents, CPU and wall time,
  points/s), the section at z = 830 mm, the orientational workspace, the Stewart
  platform, the conditioning of J over O3's workspace; every figure of
  docs/img/workspace (``plot_all`` and the conditioning map).
* ``tool``: the tool point O6's workspace at two orientations (volumes strokes only,
  with limits, interference-free, 2 cm voxels), its conditioning, and its figures.
* ``simulation``: ``dpra simulate`` at the paper's periods (docs/img/simulation).
* ``torques``: ``dpra torques`` at 0.2 and 0.5 m/s (docs/img/torques_*.png).
* ``sweep``: the cost of one design of ``dpra sweep`` at its default settings, with and
  without interference.
* ``bench``: ``dpra bench`` (the paper's Table 1 step by step, control cycles, Pinocchio
  baselines, the DK methods): the tables of docs/results.md.
* ``sweep_images`` (long, only when named): the 55-design grid of docs/sweep.md and its
  figures (docs/img/sweep/grid_*).

Timings are medians over ``--repeat`` runs of CPU time (``time.process_time``), with the
wall time beside; the machine is shared, so its load average is recorded too.
docs/measured.md is rewritten section by section: a group not run keeps its previous
section and stamp. Nothing in docs/measured.md is typed by hand.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GROUPS = ("workspace", "tool", "simulation", "torques", "sweep", "bench", "sweep_images")
DEFAULT_GROUPS = GROUPS[:-1]
#: The tool orientations of the ``tool`` group (rad).
TOOL_RPYS = ((0.0, 0.0, 0.0), (0.0, -0.3, 0.0))


def machine() -> str:
    """One line: OS, CPU model, cores, Python and library versions, load average."""
    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    import numpy
    import pinocchio

    load = ", ".join(f"{v:.2f}" for v in os.getloadavg()) if hasattr(os, "getloadavg") else "?"
    return (
        f"{platform.system()} {platform.release()}, {cpu}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, numpy {numpy.__version__}, "
        f"pinocchio {pinocchio.__version__}, load average {load}"
    )


def commit() -> str:
    """The commit of the code, ``+changes`` when files outside docs/ differ from it (what
    this script writes under docs/ does not count)."""

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(ROOT), *args], capture_output=True, text=True, check=True
        ).stdout.strip()

    try:
        rev = git("rev-parse", "--short", "HEAD")
        changed = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return rev + (" +changes" if changed else "")


def timed(fn: Callable[[], object], repeat: int) -> tuple[object, float, float]:
    """``(result of the last run, median CPU s, median wall s)`` over ``repeat`` runs."""
    cpu, wall, out = [], [], None
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        out = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return out, statistics.median(cpu), statistics.median(wall)


def cli(argv: list[str]) -> int:
    """``dpra ARGV`` in this process, its stdout discarded (``wrote`` lines pass)."""
    from dpra_pin.cli import main

    with contextlib.redirect_stdout(io.StringIO()):
        return main(argv)


def table(header: list[str], rows: list[list[object]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(str(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def f4(v: float) -> str:
    return f"{v:.4f}"


def ms(v: float) -> str:
    return f"{v:.3g}"


class Context:
    """What every group needs: the options, the output folders and the parameters."""

    def __init__(self, args: argparse.Namespace) -> None:
        from dpra_pin.params import load_params

        self.quick = args.quick
        self.repeat = 1 if args.quick else args.repeat
        self.docs = Path(args.out) if args.out else ROOT / "docs"
        self.img = self.docs / "img"
        self.params = load_params()
        self.written: list[Path] = []

    def steps(self, full: tuple, quick: tuple) -> tuple:
        return quick if self.quick else full


def group_workspace(ctx: Context) -> str:
    """O3 volumes at 40/20/10 mm, section, orientations, Stewart, conditioning;
    docs/img/workspace/{dpra,stewart}_*."""
    from dpra_pin import workspace as ws
    from dpra_pin.workspace.conditioning import compute_condition_statistics
    from dpra_pin.workspace.dpra import collision_model, compute_positional_workspace
    from dpra_pin.workspace.plots import plot_all
    from dpra_pin.workspace.plots_maps import plot_conditioning_section

    p = ctx.params
    steps = ctx.steps((0.04, 0.02, 0.01), (0.08,))
    rows = []
    for step in steps:
        (full, lim), cpu, wall = timed(lambda s=step: ws.positional_workspace(p, s), ctx.repeat)
        n = full.sweep.n_points
        rows.append(
            [
                f"{step * 1e3:g} mm",
                n,
                f4(full.volume),
                f4(lim.volume),
                f"{full.height:.3f}",
                f"{full.width:.3f}",
                ms(cpu),
                ms(wall),
                f"{n / cpu / 1e6:.2f} M" if cpu > 0 else "-",
            ]
        )
    step = steps[-1]
    coll = collision_model(p)
    res, cpu_f, wall_f = timed(lambda: compute_positional_workspace(p, step, coll), 1)
    free = res[2]
    z = 0.83
    sec_step = ctx.steps((0.002,), (0.02,))[0]
    sec, cpu_s, wall_s = timed(lambda: ws.positional_section(p, z, sec_step), ctx.repeat)
    sec_lim = ws.positional_section(p, z, sec_step, limits=True)
    angle = math.radians(ctx.steps((0.25,), (2.0,))[0])
    orient, lim_or, free_or = ws.orientational_workspaces(p, step=angle)
    layout = ws.StewartLayout()
    (sp_full, sp_lim, sp_free), cpu_sp, wall_sp = timed(
        lambda: ws.stewart_positional_workspace(p, layout, step, interference=True), 1
    )
    sp_or = ws.stewart_orientational_workspace(p, layout, step=angle, interference=True)
    cstats, cpu_c, wall_c = timed(lambda: compute_condition_statistics(p, step, "o3"), 1)
    deg = math.degrees
    out = [
        "### O3 positional workspace (voxel counting)",
        "",
        table(
            [
                "voxel step",
                "voxels",
                "volume (m^3)",
                "with joint limits (m^3)",
                "height (m)",
                "width (m)",
                "CPU (s)",
                "wall (s)",
                "points per CPU s",
            ],
            rows,
        ),
        "",
        f"Interference-free at {step * 1e3:g} mm: **{f4(free.volume)} m^3** "
        f"(height {free.height:.3f} m, width {free.width:.3f} m), the sweep with the "
        f"collision check {ms(cpu_f)} s CPU ({ms(wall_f)} s wall).",
        "",
        f"Section z = {z * 1e3:.0f} mm ({sec_step * 1e3:g} mm pixels): area "
        f"**{sec.area:.5f} m^2**, with limits {sec_lim.area:.5f} m^2, {ms(cpu_s)} s CPU "
        f"({ms(wall_s)} s wall).",
        "",
        f"Orientational workspace ({deg(angle):g} deg pixels) at theta1..3 = "
        f"{tuple(orient.at)}: area **{orient.area:.4f} rad^2**, theta4 "
        f"{deg(orient.a_range[0]):.2f} .. {deg(orient.a_range[1]):.2f} deg, theta5 "
        f"{deg(orient.b_range[0]):.2f} .. {deg(orient.b_range[1]):.2f} deg, centred square "
        f"+-{deg(orient.half_square):.2f} deg; with limits {lim_or.area:.4f} rad^2, "
        f"interference-free {free_or.area:.4f} rad^2.",
        "",
        f"### Stewart platform (beta_B = beta_P = 15 deg), {step * 1e3:g} mm voxels",
        "",
        table(
            ["set", "DPRA (m^3)", "Stewart (m^3)", "DPRA / Stewart"],
            [
                [name, f4(a.volume), f4(b.volume), f"{a.volume / b.volume:.2f}"]
                for name, a, b in (
                    ("strokes only", full, sp_full),
                    ("with every joint limit", lim, sp_lim),
                    ("interference-free", free, sp_free),
                )
            ],
        ),
        "",
        f"Stewart yaw-pitch workspace (limits, no interference): beta "
        f"{deg(sp_or.b_range[0]):.2f} .. {deg(sp_or.b_range[1]):.2f} deg, centred square "
        f"+-{deg(sp_or.half_square):.2f} deg. The Stewart sweep with interference: "
        f"{ms(cpu_sp)} s CPU ({ms(wall_sp)} s wall).",
        "",
        f"### Conditioning of J over O3's workspace within the limits ({step * 1e3:g} mm)",
        "",
        conditioning_table([("O3 (theta4 = theta5 = theta6 = 0)", cstats)]),
        "",
        f"({ms(cpu_c)} s CPU, {ms(wall_c)} s wall.)",
    ]
    folder = ctx.img / "workspace"
    kw = {}
    if ctx.quick:
        kw = {"section_step": 0.02, "angle_step": math.radians(2.0), "cloud_step": 0.08}
    ctx.written += plot_all(p, folder, **kw)
    csec = ws.conditioning_section(p, z, kw.get("section_step", 0.004))
    ctx.written += plot_conditioning_section(csec, folder / "dpra_conditioning")
    return "\n".join(out)


def conditioning_table(items) -> str:
    rows = []
    for name, s in items:
        pct = s.percentiles
        rows.append(
            [
                name,
                s.count,
                f"{s.minimum:.2f}",
                f"{pct[5]:.2f}",
                f"{pct[25]:.2f}",
                f"**{s.median:.2f}**",
                f"{pct[75]:.2f}",
                f"{pct[95]:.2f}",
                f"{s.maximum:.2f}",
                "(" + ", ".join(f"{v:.3f}" for v in s.argmax) + ")" if s.argmax else "-",
            ]
        )
    return table(
        ["point", "voxels", "min", "p05", "p25", "median", "p75", "p95", "max", "max at (m)"],
        rows,
    )


def rpy_tag(rpy) -> str:
    """The file-name tag of an orientation: ``(0, -0.3, 0)`` -> ``0_m0p3_0``."""
    return "_".join(f"{a:g}" for a in rpy).replace("-", "m").replace(".", "p")


def group_tool(ctx: Context) -> str:
    """O6 volumes at rpy (0, 0, 0) and (0, -0.3, 0) rad, conditioning; tool_* figures."""
    from dpra_pin.workspace.conditioning import (
        compute_condition_statistics,
        conditioning_section,
    )
    from dpra_pin.workspace.dpra import collision_model
    from dpra_pin.workspace.plots import plot_section
    from dpra_pin.workspace.plots_maps import plot_conditioning_section, plot_tool_cloud
    from dpra_pin.workspace.tool import compute_tool_workspace, tool_section

    p = ctx.params
    # 2 cm: the volumes agree with 1 cm to 1e-4 m^3, and the interference check of the
    # ~8x more inside voxels at 1 cm would make this group most of the run
    step = cstep = ctx.steps((0.02,), (0.08,))[0]
    coll = collision_model(p)
    rows, stats = [], []
    folder = ctx.img / "workspace"
    for rpy in TOOL_RPYS:
        w, cpu, wall = timed(lambda r=rpy: compute_tool_workspace(p, r, step, coll), 1)
        lim = w.with_limits
        deg = ", ".join(f"{math.degrees(a):.1f}" for a in rpy)
        rows.append(
            [
                f"({', '.join(f'{a:g}' for a in rpy)}) rad = ({deg}) deg",
                f4(w.strokes_only.volume),
                f4(lim.volume),
                f4(w.interference_free.volume),
                f"{lim.height:.3f}",
                f"{lim.width:.3f}",
                f"{0.5 * (lim.lo[2] + lim.hi[2]):.3f}",
                ms(cpu),
                ms(wall),
            ]
        )
        stats.append((f"O6 at ({deg}) deg", compute_condition_statistics(p, cstep, "tool", rpy)))
        z = round(0.5 * (lim.lo[2] + lim.hi[2]), 3)
        tag = rpy_tag(rpy)
        sec_step = ctx.steps((0.005,), (0.04,))[0]
        ctx.written += plot_section(
            tool_section(p, z, rpy, sec_step),
            folder / f"tool_section_{tag}",
            p.base1_anchors,
            "strokes only",
        )
        csec = conditioning_section(p, z, sec_step, point="tool", rpy=rpy)
        ctx.written += plot_conditioning_section(csec, folder / f"tool_conditioning_{tag}")
        ctx.written += plot_tool_cloud(
            p, rpy, folder / f"tool_workspace_3d_{tag}", ctx.steps((0.025,), (0.08,))[0]
        )
    return "\n".join(
        [
            f"### Tool point O6 at a fixed orientation ({step * 1e3:g} mm voxels)",
            "",
            table(
                [
                    "roll, pitch, yaw",
                    "strokes only (m^3)",
                    "with joint limits (m^3)",
                    "interference-free (m^3)",
                    "height (m)",
                    "width (m)",
                    "mid height (m)",
                    "CPU (s)",
                    "wall (s)",
                ],
                rows,
            ),
            "",
            f"Conditioning of J over each within the limits ({cstep * 1e3:g} mm voxels):",
            "",
            conditioning_table(stats),
        ]
    )


def group_simulation(ctx: Context) -> str:
    """dpra simulate at 7.64 ms (full J) and 4.3 ms (simplified); docs/img/simulation."""
    folder = ctx.img / "simulation"
    rows = []
    for jac, period in (("full", "0.00764"), ("simplified", "0.0043")):
        argv = ["simulate", "--jacobian", jac, "--period", period, "--plots", str(folder)]
        _, cpu, wall = timed(lambda a=argv: cli(a), 1)
        rows.append([f"`dpra {' '.join(argv[:5])}`", ms(cpu), ms(wall)])
    ctx.written += sorted(folder.glob("*.png"))
    return "### Velocity-control figures\n\n" + table(["run", "CPU (s)", "wall (s)"], rows)


def group_torques(ctx: Context) -> str:
    """dpra torques at 0.2 and 0.5 m/s; docs/img/torques_*.png."""
    rows = []
    for speed in ("0.2", "0.5"):
        argv = ["torques", "--speed", speed, "--plots", str(ctx.img)]
        _, cpu, wall = timed(lambda a=argv: cli(a), 1)
        rows.append([f"`dpra torques --speed {speed}`", ms(cpu), ms(wall)])
    ctx.written += sorted(ctx.img.glob("torques_*.png"))
    return "### Torque figures\n\n" + table(["run", "CPU (s)", "wall (s)"], rows)


def group_sweep(ctx: Context) -> str:
    """The cost of one sweep design, with and without interference."""
    from dpra_pin.sweep.evaluation import SweepSettings, evaluate_design

    rows = []
    for interference in (True, False):
        kw = {"interference": interference}
        if ctx.quick:
            kw.update(step=0.08, angle_step=math.radians(4.0), points=10)
        settings = SweepSettings(**kw)
        r, cpu, wall = timed(lambda s=settings: evaluate_design(0, {}, settings=s), ctx.repeat)
        rows.append(
            [
                "with interference" if interference else "`--no-interference`",
                f"{settings.step * 1e3:g} mm",
                ms(cpu),
                ms(wall),
                "ok" if not r.error else r.error,
            ]
        )
    return "### One design of `dpra sweep` (the paper's design)\n\n" + table(
        ["settings", "voxel step", "CPU (s)", "wall (s)", "result"], rows
    )


def group_sweep_images(ctx: Context) -> str:
    """(long, 55 designs) the grid sweep of docs/sweep.md; docs/img/sweep/grid_*."""
    import tempfile

    folder = ctx.img / "sweep"
    with tempfile.TemporaryDirectory(prefix="make_docs_sweep_") as name:
        return _sweep_grid(ctx, folder, Path(name))


def _sweep_grid(ctx: Context, folder: Path, tmp: Path) -> str:
    grid = ["--vary", "rB1=0.2:0.3:11", "--vary", "cp=0.0:0.04:5"]
    if ctx.quick:
        grid = ["--vary", "rB1=0.2:0.3:2", "--step", "0.08", "--points", "10"]
    argv = ["sweep", *grid, "-o", str(tmp / "grid.csv"), "--plots", str(tmp / "plots")]
    _, cpu, wall = timed(lambda: cli(argv), 1)
    folder.mkdir(parents=True, exist_ok=True)
    for png in sorted((tmp / "plots").glob("*.png")):
        target = folder / f"grid_{png.name}"
        png.replace(target)
        ctx.written.append(target)
    return "### The grid sweep of docs/sweep.md\n\n" + table(
        ["run", "CPU of this process (s)", "wall (s)"],
        [[f"`dpra {' '.join(argv[:5])}`", ms(cpu), ms(wall)]],
    )


METHOD_HEADER = ["method", "scalar cold (us)", "scalar warm (us)", "batch", "iterations"]


def group_bench(ctx: Context) -> str:
    """dpra bench: the paper's Table 1 step by step, control cycles, Pinocchio baselines."""
    import json

    from dpra_pin.cli import main as dpra

    buf = io.StringIO()
    argv = ["bench", "--json"] + (["--quick"] if ctx.quick else [])
    with contextlib.redirect_stdout(buf):
        dpra(argv)
    d = json.loads(buf.getvalue())
    rows = [
        [r["name"], f"{r['median_us']:.1f}", f"{r['paper_ms']:g}", f"{r['speedup']:.0f}x"]
        for r in d["rows"]
    ]
    cycles = [
        [name, f"{c['median_us']:.1f}", f"{c['p99_us']:.0f}"] for name, c in d["cycles"].items()
    ]
    pin_ = d["pinocchio"]
    methods = [
        [
            name,
            f"{m['dk_us']:.1f}",
            f"{m['dk_warm_us']:.1f}",
            f"{m['batch_solves_per_s'] / 1e6:.2f} M solves/s",
            "/".join(f"{v:g}" for v in m["iterations_median"]),
        ]
        for name, m in d["methods"].items()
    ]
    return "\n".join(
        [
            f"### The paper's Table 1 (`dpra {' '.join(argv)}`, medians)",
            "",
            table(["step", "this implementation (us)", "paper (ms)", "speed-up"], rows),
            "",
            "Whole control cycles (DK + Jacobian + velocity map):",
            "",
            table(["cycle", "median (us)", "p99 (us)"], cycles),
            "",
            f"Baselines in the same run: Pinocchio's closed-loop solve "
            f"{pin_['solve_warm_us']:.0f} us warm-started, {pin_['solve_cold_us']:.0f} us "
            f"cold; its closed-loop Jacobian {pin_['closed_loop_jacobian_us']:.0f} us; the "
            f"paper's DK {pin_['paper_dk_us']:.1f} us ({pin_['paper_dk_warm_us']:.1f} us warm).",
            "",
            f"Direct kinematics by method (batch of {d['batch_n']}):",
            "",
            table(
                ["method", "scalar cold (us)", "scalar warm (us)", "batch", "iterations"], methods
            ),
        ]
    )


RUNNERS = {
    "workspace": group_workspace,
    "tool": group_tool,
    "simulation": group_simulation,
    "torques": group_torques,
    "sweep": group_sweep,
    "bench": group_bench,
    "sweep_images": group_sweep_images,
}

HEADER = """# Measured figures (generated)

Written by `make docs` (`scripts/make_docs.py`); do not edit by hand. Each section has
its own stamp: the date (UTC), the machine and the commit of the run that made it. The
other pages quote these figures by pointing here; timings are medians of CPU time
(`time.process_time`) with the wall time beside, on a machine that other jobs share.
"""


def update_sections(path: Path, sections: dict[str, str]) -> None:
    """Replace (or add) each ``<!-- group:NAME -->`` section of ``path``, keep the rest."""
    old = path.read_text() if path.exists() else ""
    kept: dict[str, str] = {}
    for part in old.split("<!-- group:")[1:]:
        name, body = part.split(" -->", 1)
        kept[name] = body.split("<!-- /group -->", 1)[0].strip("\n")
    kept.update(sections)
    body = [HEADER]
    for name in GROUPS:
        if name in kept:
            body.append(f"<!-- group:{name} -->\n{kept[name]}\n<!-- /group -->\n")
    text = "\n".join(body)
    tmp = path.with_suffix(".md.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def parse(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated groups: " + ", ".join(GROUPS))
    ap.add_argument("--quick", action="store_true", help="coarse steps (for the tests)")
    ap.add_argument("--out", help="the docs folder to write (default: this repository's)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per timing (median)")
    ap.add_argument("--dry-run", action="store_true", help="print the plan, compute nothing")
    args = ap.parse_args(argv)
    groups = DEFAULT_GROUPS if not args.only else tuple(args.only.split(","))
    bad = [g for g in groups if g not in GROUPS]
    if bad:
        ap.error(f"unknown group {bad[0]!r} (one of {', '.join(GROUPS)})")
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    args.groups = groups
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    docs = Path(args.out) if args.out else ROOT / "docs"
    if args.dry_run:
        for g in args.groups:
            doc = (RUNNERS[g].__doc__ or "").strip()
            sys.stdout.write((f"{g}: {doc}" if doc else g) + "\n")
        sys.stdout.write(
            f"would write {docs / 'measured.md'} and the figures under {docs / 'img'}\n"
        )
        return 0
    ctx = Context(args)
    ctx.docs.mkdir(parents=True, exist_ok=True)
    stamp_commit = commit()
    sections = {}
    for g in args.groups:
        t0 = time.perf_counter()
        sys.stderr.write(f"make_docs: {g} ...\n")
        stamp_machine = machine()  # the load average as the group starts
        text = RUNNERS[g](ctx)
        when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
        quick = " (--quick: coarse steps, not for the docs)" if ctx.quick else ""
        sections[g] = (
            f"## {g}\n\n_Generated {when}{quick} on {stamp_machine}; commit {stamp_commit}; "
            f"the group took {time.perf_counter() - t0:.0f} s wall._\n\n{text}"
        )
    update_sections(ctx.docs / "measured.md", sections)
    for p in ctx.written:
        sys.stderr.write(f"wrote {p}\n")
    sys.stderr.write(f"wrote {ctx.docs / 'measured.md'}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
