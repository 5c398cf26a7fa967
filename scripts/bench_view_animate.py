"""The cost of ``dpra view --animate TRAJ.csv --html PAGE`` by keyframe rate.

    python scripts/bench_view_animate.py              # 3 rounds, the simulated trajectory
    python scripts/bench_view_animate.py --rounds 5 --period 0.01

Writes the trajectory of ``dpra simulate --period P --csv`` (default 0.0043 s: 1420
rows) into a temporary folder, then runs, in turn in each round so that all see the same
load of the machine, ``dpra view --html`` (no animation: the floor), ``dpra view
--animate`` at the default ``--fps`` (60) and with ``--fps 1000`` (every row recorded,
as before ``--fps`` existed). Reports, for each, the median over the rounds of the CPU
time (user + sys of the command and its meshcat server, ``resource.getrusage`` of the
children) with the wall time beside, the ratio of the CPU time to the every-row run's,
and the page's size.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DPRA = [sys.executable, "-m", "dpra_pin"]


def _run(argv: list[str]) -> tuple[float, float]:
    """CPU (user + sys, s) and wall time (s) of one command, its children included."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - w0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--period", default="0.0043", help="dpra simulate --period (s)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        csv = folder / "traj.csv"
        subprocess.run(
            [*DPRA, "simulate", "--period", args.period, "--csv", str(csv)],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        rows = sum(1 for _ in csv.open()) - 1
        variants = {
            "no animation": [],
            "--fps 60 (default)": ["--animate", str(csv)],
            "--fps 1000 (every row)": ["--animate", str(csv), "--fps", "1000"],
        }
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in variants}
        sizes: dict[str, int] = {}
        for _ in range(args.rounds):
            for k, (name, extra) in enumerate(variants.items()):
                page = folder / f"page{k}.html"
                page.unlink(missing_ok=True)
                times[name].append(_run([*DPRA, "view", *extra, "--html", str(page)]))
                sizes[name] = page.stat().st_size
    base = statistics.median(c for c, _ in times["--fps 1000 (every row)"])
    lines = [
        f"dpra view --html, a {rows}-row trajectory (--period {args.period} s), "
        f"medians of {args.rounds} rounds",
        f"{'':24} {'CPU s':>7} {'wall s':>7} {'CPU ratio':>9} {'page MB':>8}",
    ]
    for name, samples in times.items():
        cpu = statistics.median(c for c, _ in samples)
        wall = statistics.median(w for _, w in samples)
        lines.append(f"{name:24} {cpu:7.2f} {wall:7.2f} {cpu / base:9.2f} {sizes[name] / 1e6:8.2f}")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
