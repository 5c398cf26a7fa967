"""The interference check's work per voxel, exact path against grouped verdicts.

    python scripts/workspace_evaluations.py [--step 0.01]

For the default design, Base-2 in Platform-1's plane (``h2 = 0``) and the joint limits
opened to 89 deg, sweeps the DPRA's positional workspace twice at ``--step``: with the
exact path of :class:`~dpra_pin.model.collision.BatchCollision` (every pair that the
link spheres do not clear computed, as before issue 20; its golden-section searches
counted at their full 64 evaluations) and with the grouped verdicts of the sweep. Prints
per design the voxel counts of both (which must be equal), and per checked voxel the
capsule-capsule and capsule-plate distances, the golden-section evaluations, the
representatives and the relative bounds, with the CPU time of each sweep.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from helpers import wide_limits

from dpra_pin.params import load_params
from dpra_pin.workspace.dpra import collision_model, compute_positional_masks
from dpra_pin.workspace.grid import GROUP_VOXELS, cell_chunk, voxel_count
from dpra_pin.workspace.regions import positional_box

FULL_SEARCH = 64  # evaluations of a golden-section search without early exit (2 + 60 + 2)


def designs(params):
    return {"default": params, "h2=0": params.replace(h2=0.0), "89deg": wide_limits(params)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--step", type=float, default=0.01)
    step = parser.parse_args().step
    for name, d in designs(load_params()).items():
        bc = collision_model(d)
        box = positional_box(d)
        row = {"design": name, "step": step}
        for kind, cell in (("exact", None), ("grouped", GROUP_VOXELS * step)):
            bc.stats.clear()
            t = time.process_time()
            sweep = voxel_count(
                lambda p, d=d, bc=bc, c=cell: compute_positional_masks(d, p, bc, c),
                box,
                step,
                chunk_points=cell_chunk(box, step),
            )
            cpu = time.process_time() - t
            s, n = dict(bc.stats), max(bc.stats.get("configurations", 0), 1)
            golden = s.get("golden", 0)
            if cell is None:  # before issue 20 every search ran to its end
                golden = FULL_SEARCH * s.get("golden_searches", 0)
            row[kind] = {
                "voxels": [int(c) for c in sweep.counts],
                "cpu_s": round(cpu, 2),
                "checked": s.get("configurations", 0),
                "per_voxel": {
                    "capsule_capsule": round(s.get("capsule_capsule", 0) / n, 2),
                    "capsule_plate": round(s.get("capsule_plate", 0) / n, 2),
                    "golden_evaluations": round(golden / n, 1),
                    "representatives": round(s.get("representatives", 0) / n, 4),
                    "relative_bounds": round(s.get("relative_bounds", 0) / n, 2),
                    "exact_pairs_of_members": round(s.get("exact_pairs", 0) / n, 5),
                },
            }
        row["identical"] = row["exact"]["voxels"] == row["grouped"]["voxels"]
        sys.stdout.write(json.dumps(row) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
