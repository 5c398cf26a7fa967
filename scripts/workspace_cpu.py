"""CPU time and peak memory of ``dpra workspace``, this install against another one.

    python scripts/workspace_cpu.py --before OTHER_VENV [--rounds 3] [ARGS ...]

Runs ``dpra workspace --json ARGS`` with this interpreter's ``dpra`` and with
``OTHER_VENV/bin/dpra`` in turn, ``--rounds`` times each (so that both see the same
load of the machine), and reports per install the medians of the CPU time of the whole
process (user + system, from ``os.wait4``), of the wall time and the largest peak
resident set, and whether the two JSON outputs agree on every figure (times aside).
Several argument sets may be given, separated by ``--``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path


def _run(dpra: Path, args: list[str]) -> tuple[float, float, float, dict]:
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [str(dpra), "workspace", "--json", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{dpra} workspace {' '.join(args)} failed")
    return usage.ru_utime + usage.ru_stime, wall, usage.ru_maxrss / 1024.0, json.loads(out)


def _figures(d: dict, prefix: str = "") -> dict:
    flat = {}
    for k, v in d.items():
        if isinstance(v, dict):
            flat.update(_figures(v, prefix + k + "."))
        elif "time" not in k and "per_second" not in k:
            flat[prefix + k] = v
    return flat


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--before", type=Path, required=True, help="the other venv")
    parser.add_argument("--rounds", type=int, default=3)
    opts, rest = parser.parse_known_args()
    sets, cur = [], []
    for a in rest:
        if a == "--":
            sets.append(cur)
            cur = []
        else:
            cur.append(a)
    sets.append(cur)
    installs = {
        "before": opts.before / "bin" / "dpra",
        "after": Path(sys.executable).parent / "dpra",
    }
    for args in sets:
        res = {name: [] for name in installs}
        for _ in range(opts.rounds):
            for name, dpra in installs.items():
                res[name].append(_run(dpra, args))
        a, b = _figures(res["before"][0][3]), _figures(res["after"][0][3])
        same = all(b.get(k) == v for k, v in a.items())
        line = {"args": " ".join(args) or "(defaults)", "identical_figures": same}
        for name, runs in res.items():
            line[name] = {
                "cpu_s": round(statistics.median(r[0] for r in runs), 2),
                "wall_s": round(statistics.median(r[1] for r in runs), 2),
                "peak_mib": round(max(r[2] for r in runs)),
                "cpu_all_s": [round(r[0], 2) for r in runs],
            }
        line["cpu_ratio_after_over_before"] = round(
            line["after"]["cpu_s"] / line["before"]["cpu_s"], 3
        )
        sys.stdout.write(json.dumps(line) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
