"""CPU time, wall time and peak memory of the issue-20 jobs, for one or two installs.

Runs each job as a child process and samples its process tree every 20 ms (psutil):
the CPU time is the user + system time of every process of the tree (the command and
the Dask workers it starts, which the command does not always wait for, so that its
own resource usage would miss them), the peak memory the largest sum of the tree's
resident sets. A benchmark, not a test. Usage::

    python scripts/cpu_budget.py [--before VENV] [--after VENV] [--repeats N] [--job NAME]

Each figure is the median of ``--repeats`` runs; with both installs, before and after
alternate so that both see the same load.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil

OUT = ["--no-plots", "--overwrite", "-o", "{tmp}/s.csv"]
JOBS = {
    "workspace": ["workspace", "--json"],
    "sweep": ["sweep", "--vary", "rB1=0.25:0.25:1", *OUT],
    "sweep-noint": ["sweep", "--vary", "rB1=0.25:0.25:1", "--no-interference", *OUT],
    "check": ["check"],
    "bench": ["bench"],
    "bench-quick": ["bench", "--quick"],
}


def _cpu(p: psutil.Process) -> float:
    t = p.cpu_times()
    return t.user + t.system


def run_once(dpra: str, args: list[str], tmp: str) -> tuple[float, float, float, int]:
    """``(CPU s, wall s, peak MiB, exit status)`` of one run of ``dpra args``."""
    argv = [dpra, *(a.format(tmp=tmp) for a in args)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    root = psutil.Process(proc.pid)
    cpu: dict[int, float] = {}
    peak = 0
    while proc.poll() is None:
        try:
            tree = [root, *root.children(recursive=True)]
        except psutil.NoSuchProcess:
            break
        rss = 0
        for p in tree:
            try:
                cpu[p.pid] = _cpu(p)
                rss += p.memory_info().rss
            except psutil.NoSuchProcess:
                continue
        peak = max(peak, rss)
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    total = sum(cpu.values())
    return total, wall, peak / 2**20, proc.returncode


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--before")
    ap.add_argument("--after", default=str(Path(sys.executable).parent.parent))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--job", action="append", choices=sorted(JOBS))
    a = ap.parse_args()
    venvs = [("before", a.before)] if a.before else []
    venvs.append(("after", a.after))
    jobs = a.job or list(JOBS)
    out = sys.stdout
    out.write(f"{'job':12s} {'install':7s} {'CPU s':>7s} {'wall s':>7s} {'peak MiB':>9s}  rc\n")
    with tempfile.TemporaryDirectory() as tmp:
        for job in jobs:
            got: dict[str, list] = {name: [] for name, _ in venvs}
            for _ in range(a.repeats):
                for name, venv in venvs:
                    got[name].append(run_once(os.path.join(venv, "bin", "dpra"), JOBS[job], tmp))
            for name, runs in got.items():
                cpu = statistics.median(r[0] for r in runs)
                wall = statistics.median(r[1] for r in runs)
                rss = max(r[2] for r in runs)
                rcs = sorted({r[3] for r in runs})
                out.write(f"{job:12s} {name:7s} {cpu:7.2f} {wall:7.2f} {rss:9.0f}  {rcs}\n")
                out.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
