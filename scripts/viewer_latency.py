"""Latency of ``dpra view --interactive``: a slider move to the redrawn scene (a benchmark).

Starts ``dpra view --interactive --port 0`` as a user would, opens its page in headless
Chromium (Playwright, the browser found by ``dpra view --screenshot``), presses the arrow
keys on slider L1 (one move at a time, each waited for) and reads the page's own samples
(``window.dpra.latencies``, ``performance.now()``): from the input event to the frame that
shows the new configuration, split into the request (the server's direct kinematics,
scene and readout, whose CPU and wall times it reports in ``Server-Timing``) and the
scene's replay and rendering. The rendering of one frame alone (meshcat's
``viewer.render()`` and a pixel read) is timed beside it, as a baseline of the same run.

Usage: python scripts/viewer_latency.py [--moves 50] [--size 1280 800] [--json]
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import select
import signal
import subprocess
import sys
import tempfile

import numpy as np

from dpra_pin.viewer import CHROMIUM_FLAGS, find_chromium

RENDER_ONCE = """(n) => {
  const v = window.dpra.viewer, gl = v.renderer.getContext(), out = [];
  for (let i = 0; i < n; i++) {
    const t = performance.now();
    v.render();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    out.push(performance.now() - t);
  }
  return out;
}"""


def _server_timing(header: str) -> dict[str, float]:
    return {m[0]: float(m[1]) for m in re.findall(r"(\w+);dur=([\d.]+)", header or "")}


def _start_viewer() -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "dpra_pin", "view", "--interactive", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tempfile.gettempdir(),  # the installed package, not a source tree in the cwd
    )
    ready, _, _ = select.select([proc.stdout], [], [], 120)
    line = proc.stdout.readline().decode().strip() if ready else ""
    if not line.startswith("http://127.0.0.1:"):
        proc.kill()
        raise SystemExit(f"dpra view --interactive did not print its URL: {line!r}")
    return proc, line


def measure(moves: int, size: tuple[int, int], warmup: int = 3) -> dict:
    """Run the benchmark: ``moves`` slider moves after ``warmup`` discarded ones."""
    from playwright.sync_api import sync_playwright

    proc, url = _start_viewer()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(
                executable_path=find_chromium(),
                args=[f for f in CHROMIUM_FLAGS if f != "--headless"],
            )
            page = browser.new_page(viewport={"width": size[0], "height": size[1]})
            page.goto(url)
            page.wait_for_function("window.dpra && window.dpra.ready", timeout=120_000)
            page.locator('input[name="L1"]').focus()
            for k in range(warmup + moves):
                page.keyboard.press("ArrowRight" if (k // 5) % 2 == 0 else "ArrowLeft")
                page.wait_for_function(f"window.dpra.latencies.length > {k}", timeout=60_000)
            samples = page.evaluate("window.dpra.latencies")[warmup:]
            render = page.evaluate(RENDER_ONCE, moves)
            browser.close()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
    timing = [_server_timing(s["server"]) for s in samples]
    return {
        "moves": len(samples),
        "viewport": list(size),
        "latency_ms": [s["ms"] for s in samples],
        "request_ms": [s["answered"] - s["input"] for s in samples],
        "scene_and_draw_ms": [s["drawn"] - s["answered"] for s in samples],
        "server_cpu_ms": [t.get("cpu", np.nan) for t in timing],
        "server_wall_ms": [t.get("move", np.nan) for t in timing],
        "render_only_ms": render,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=50, help="slider moves timed (default 50)")
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 800), metavar=("W", "H"))
    parser.add_argument("--json", action="store_true", help="print the samples as JSON")
    args = parser.parse_args(argv)
    if not 1 <= args.moves <= 10_000:
        parser.error("--moves: 1 to 10000")
    result = measure(args.moves, tuple(args.size))
    if args.json:
        sys.stdout.write(json.dumps(result) + "\n")
        return 0
    sys.stdout.write(
        f"dpra view --interactive, {result['moves']} slider moves, viewport "
        f"{args.size[0]}x{args.size[1]}, {platform.processor() or platform.machine()}\n"
    )
    rows = (
        ("slider move -> redrawn scene", "latency_ms"),
        ("  request (input -> answer)", "request_ms"),
        ("    server, CPU (thread time)", "server_cpu_ms"),
        ("    server, wall", "server_wall_ms"),
        ("  scene replay and frame", "scene_and_draw_ms"),
        ("one frame alone (baseline)", "render_only_ms"),
    )
    sys.stdout.write(f"{'':34} {'median':>8} {'p10':>8} {'p90':>8}  ms\n")
    for label, key in rows:
        v = np.asarray(result[key], dtype=float)
        p10, med, p90 = np.nanpercentile(v, [10, 50, 90])
        sys.stdout.write(f"{label:34} {med:8.1f} {p10:8.1f} {p90:8.1f}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
