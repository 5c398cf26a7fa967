"""Which links collide when the joint limits are opened to 89 deg (docs/workspace.md).

    python scripts/wide_limit_contacts.py            # 1 cm voxels, about a minute

Opens every angular limit of the universal joints and the spherical-joint cones to
89 deg, sweeps the positional workspace on the voxel grid of ``dpra workspace`` and
counts, among the voxels within those limits, the ones that collide, and per link pair
the voxels where that pair touches (batch distances <= 0).
"""

from __future__ import annotations

import argparse
import collections
import math
import sys


def main(argv: list[str] | None = None) -> int:
    import numpy as np

    from dpra_pin import workspace as ws
    from dpra_pin.kinematics import leg_joints_batch
    from dpra_pin.model.collision import BatchCollision
    from dpra_pin.model.robot import load
    from dpra_pin.params import load_params
    from dpra_pin.workspace.grid import cell_centres

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--step", type=float, default=0.01, help="voxel edge (m, default 0.01)")
    args = ap.parse_args(argv)
    a = math.radians(89.0)
    names = ("theta12_limit", "leg_u_limit", "sph13_cone_limit", "sph45_cone_limit")
    wide = load_params(overrides=dict.fromkeys(names, a))
    dm = load(wide)
    bc = BatchCollision(dm)
    box = ws.positional_box(wide)
    xs, ys, zs = (cell_centres(box.lo[i], box.hi[i], args.step) for i in range(3))
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    count: collections.Counter = collections.Counter()
    limited = colliding = 0
    for z in zs:
        P = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z)])
        m = ws.positional_mask(wide, P, both=True, collision=bc)
        limited += int(m[:, 1].sum())
        hit = np.flatnonzero(m[:, 1] & ~m[:, 2])
        if hit.size == 0:
            continue
        colliding += hit.size
        th = np.zeros((hit.size, 6))
        th[:, :3] = ws.central_from_platform1_batch(wide, P[hit])[0]
        D = bc.link_distances(dm.configuration(th, leg_joints_batch(wide, th)))
        for k in np.flatnonzero((D <= 0).any(axis=0)):
            count[bc.pairs[k]] += int((D[:, k] <= 0).sum())
    share = 100.0 * colliding / max(limited, 1)
    lines = [f"voxels within the 89 deg limits: {limited}; colliding: {colliding} ({share:.2f} %)"]
    lines += [f"  {' - '.join(p):<36}{c:8d} voxels" for p, c in count.most_common()]
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
