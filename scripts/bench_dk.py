"""Timings of the direct kinematics, scalar and batch, optionally against another install.

    python scripts/bench_dk.py                              # this install alone
    python scripts/bench_dk.py --against OTHER/bin/python   # interleaved with another one

With ``--against`` both interpreters run this file as workers (``--worker``); the driver
asks them in turn for one round each, so that both see the same load of the machine, and
reports the medians over the rounds of the CPU time (``time.process_time``) with the wall
time beside, and the ratio of this install to the other. Each round times the scalar
``direct_kinematics`` (the paper's method, per call) over the same 500 actuator vectors
and ``direct_kinematics_batch`` (its default method) over 50 000 of them. The actuators
are drawn uniformly in the strokes (seeded) and kept where the batch solves them without
the fallback, with the default parameters.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

SCALAR_N = 500
BATCH_N = 50_000


def _samples():
    import numpy as np

    from dpra_pin import direct_kinematics_batch, load_params

    p = load_params()
    rng = np.random.default_rng(2024)
    A = rng.uniform(p.stroke_low, p.stroke_high, size=(4000, 6))
    b = direct_kinematics_batch(p, A)
    A = A[b.converged & ~b.fallback]
    return p, [a.copy() for a in A[:SCALAR_N]], np.resize(A, (BATCH_N, 6))


def _round(p, scalar, batch) -> dict[str, float]:
    from dpra_pin import direct_kinematics, direct_kinematics_batch

    c0, w0 = time.process_time(), time.perf_counter()
    for a in scalar:
        direct_kinematics(p, a)
    c1, w1 = time.process_time(), time.perf_counter()
    direct_kinematics_batch(p, batch)
    c2, w2 = time.process_time(), time.perf_counter()
    return {
        "scalar_cpu_us": (c1 - c0) / len(scalar) * 1e6,
        "scalar_wall_us": (w1 - w0) / len(scalar) * 1e6,
        "batch_cpu_us": (c2 - c1) / len(batch) * 1e6,
        "batch_wall_us": (w2 - w1) / len(batch) * 1e6,
    }


def worker() -> None:
    p, scalar, batch = _samples()
    _round(p, scalar, batch)  # warm up
    sys.stdout.write("ready\n")
    sys.stdout.flush()
    for line in sys.stdin:
        if line.strip() != "go":
            break
        sys.stdout.write(json.dumps(_round(p, scalar, batch)) + "\n")
        sys.stdout.flush()


def _start(python: str) -> subprocess.Popen:
    proc = subprocess.Popen(
        [python, __file__, "--worker"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    if proc.stdout.readline().strip() != "ready":
        raise SystemExit(f"the worker of {python} did not start")
    return proc


def _ask(proc: subprocess.Popen) -> dict[str, float]:
    proc.stdin.write("go\n")
    proc.stdin.flush()
    return json.loads(proc.stdout.readline())


def _medians(rows: list[dict[str, float]]) -> dict[str, float]:
    return {key: statistics.median(r[key] for r in rows) for key in rows[0]}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", metavar="PYTHON", help="the interpreter of the other install")
    ap.add_argument("--rounds", type=int, default=15, help="rounds per install (default 15)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        worker()
        return
    pythons = [sys.executable] + ([args.against] if args.against else [])
    procs = [_start(py) for py in pythons]
    rows: list[list[dict[str, float]]] = [[] for _ in procs]
    for r in range(args.rounds):
        order = range(len(procs)) if r % 2 == 0 else reversed(range(len(procs)))
        for i in order:
            rows[i].append(_ask(procs[i]))
    for proc in procs:
        proc.stdin.close()
        proc.wait()
    meds = [_medians(r) for r in rows]
    names = ["this"] + (["other"] if args.against else [])
    lines = [f"medians over {args.rounds} interleaved rounds (CPU time, wall time in brackets)"]
    for name, m in zip(names, meds, strict=True):
        lines.append(
            f"  {name:5}  scalar DK {m['scalar_cpu_us']:7.2f} us/call ({m['scalar_wall_us']:.2f})"
            f"   batch DK {1 / m['batch_cpu_us']:6.3f} M/s ({1 / m['batch_wall_us']:.3f})"
        )
    if args.against:
        a, b = meds
        lines.append(
            f"  ratio this/other: scalar {a['scalar_cpu_us'] / b['scalar_cpu_us']:.3f} "
            f"({a['scalar_wall_us'] / b['scalar_wall_us']:.3f}), batch time "
            f"{a['batch_cpu_us'] / b['batch_cpu_us']:.3f} "
            f"({a['batch_wall_us'] / b['batch_wall_us']:.3f})"
        )
    sys.stdout.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
