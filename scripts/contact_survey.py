"""Which link pairs touch within the joint limits: the evidence behind the SRDF.

    python scripts/contact_survey.py                 # 5000 configurations, seed 0
    python scripts/contact_survey.py -n 20000 --seed 3 --json

Draws configurations within every joint limit (``sample_central_joints``, seeded), asks
Pinocchio and coal (``pin.computeDistances``) for the distance of *every* pair of links,
the SRDF's disabled ones included, and reports per pair the smallest and the largest
distance over the sample. A disabled pair is honest when its smallest distance is <= 0
(it does touch); the smallest distance of the enabled pairs is the model's clearance
within the limits (docs/geometry.md, section 8).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import xml.etree.ElementTree as ET

SEARCH_STARTS = 30  # the closest samples of a pair the local search starts from
SEARCH_ROUNDS = 300  # perturbations of every start; the step shrinks 0.3x every 100


def local_search(dm, theta, pair: tuple[str, str], seed: int) -> tuple[float, list[float]]:
    """Smallest distance of ``pair`` near the samples ``theta`` (n, 6), within the limits.

    A random search from the :data:`SEARCH_STARTS` closest samples: each start takes a
    normal step in theta (0.02 rad, 0.4 mm on theta3, shrinking), kept when it stays
    within every joint limit and brings the pair closer (batch distances, checked against
    coal in tests/model/test_contacts.py). An upper bound of the true minimum.
    """
    import numpy as np

    from dpra_pin.kinematics import leg_joints_batch
    from dpra_pin.kinematics.limits import compute_within_limits
    from dpra_pin.model.collision import BatchCollision

    p = dm.params
    b = BatchCollision(dm, [pair])
    d = b.link_distances(dm.configuration(theta, leg_joints_batch(p, theta)))[:, 0]
    best = np.argsort(d)[:SEARCH_STARTS]
    cur, dcur = theta[best].copy(), d[best].copy()
    rng = np.random.default_rng(seed)
    step = 0.02 * np.array([1.0, 1.0, 0.02, 1.0, 1.0, 1.0])
    for it in range(SEARCH_ROUNDS):
        cand = cur + rng.normal(size=cur.shape) * step
        legs = leg_joints_batch(p, cand)
        ok = compute_within_limits(p, cand, legs)
        dc = np.full(len(cand), np.inf)
        if ok.any():
            dc[ok] = b.link_distances(dm.configuration(cand[ok], legs[ok]))[:, 0]
        better = dc < dcur
        cur[better], dcur[better] = cand[better], dc[better]
        if it % 100 == 99:
            step = step * 0.3
    k = int(np.argmin(dcur))
    return float(dcur[k]), cur[k].tolist()


def survey(n: int, seed: int, search: int = 0) -> dict:
    import numpy as np
    import pinocchio as pin

    from dpra_pin.kinematics import leg_joints_batch
    from dpra_pin.model.collision import GJK_TOLERANCE
    from dpra_pin.model.description import srdf_string
    from dpra_pin.model.robot import load
    from dpra_pin.workspace.sampling import sample_central_joints

    dm = load()
    theta = sample_central_joints(dm.params, n, np.random.default_rng(seed))
    q = dm.configuration(theta, leg_joints_batch(dm.params, theta))
    gm = dm.collision_model.copy()
    gm.removeAllCollisionPairs()
    objs = gm.geometryObjects
    # every pair of geometries on two links, rigidly joined ones too (base_2, platform_1)
    for i in range(len(objs)):
        for j in range(i + 1, len(objs)):
            if objs[i].parentFrame != objs[j].parentFrame:
                gm.addCollisionPair(pin.CollisionPair(i, j))
    gd = pin.GeometryData(gm)
    for request in gd.distanceRequests:
        request.gjk_tolerance = GJK_TOLERANCE
    data = dm.model.createData()

    def link(gid: int) -> str:
        return dm.model.frames[gm.geometryObjects[gid].parentFrame].name

    keys = []
    for cp in gm.collisionPairs:
        a, b = link(cp.first), link(cp.second)
        keys.append((a, b) if a < b else (b, a))
    pairs = sorted(set(keys))
    col = {p: k for k, p in enumerate(pairs)}
    cols = np.array([col[k] for k in keys])
    D = np.full((n, len(pairs)), math.inf)
    for i in range(n):
        pin.computeDistances(dm.model, data, gm, gd, q[i])
        d = np.array([r.min_distance for r in gd.distanceResults])
        np.minimum.at(D[i], cols, d)
    disabled = {
        tuple(sorted((e.get("link1"), e.get("link2")))): e.get("reason")
        for e in ET.fromstring(srdf_string()).iter("disable_collisions")
    }
    out_disabled, out_enabled = {}, {}
    for p, k in col.items():
        row = {"min_m": float(D[:, k].min()), "max_m": float(D[:, k].max())}
        name = " - ".join(p)
        if p in disabled:
            row["reason"] = disabled[p]
            out_disabled[name] = row
        else:
            out_enabled[name] = row
    enabled_cols = [col[p] for p in pairs if p not in disabled]
    E = D[:, enabled_cols]
    best = float(E.min())
    n_best, k_best = np.unravel_index(int(np.argmin(E)), E.shape)
    closest = sorted(out_enabled.items(), key=lambda kv: kv[1]["min_m"])[:12]
    for name, row in closest[:search]:
        pair = tuple(name.split(" - "))
        row["searched_min_m"], row["searched_theta"] = local_search(dm, theta, pair, seed)
    return {
        "samples": n,
        "seed": seed,
        "disabled": out_disabled,
        "disabled_not_touching": sorted(k for k, v in out_disabled.items() if v["min_m"] > 0),
        "smallest_clearance_m": best,
        "smallest_clearance_pair": " - ".join(pairs[enabled_cols[k_best]]),
        "smallest_clearance_theta": theta[n_best].tolist(),
        "colliding_samples": int(np.sum(E.min(axis=1) <= 0.0)),
        "enabled_closest": dict(closest),
    }


def _out(line: str) -> None:
    sys.stdout.write(line + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=5000, help="configurations (default 5000)")
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    ap.add_argument(
        "--search", type=int, default=0, help="local search on the N closest enabled pairs"
    )
    ap.add_argument("--json", action="store_true", help="machine-readable output")
    args = ap.parse_args(argv)
    r = survey(args.n, args.seed, args.search)
    if args.json:
        sys.stdout.write(json.dumps(r, indent=2) + "\n")
        return 0
    _out(f"{r['samples']} configurations within the limits (seed {r['seed']})")
    _out("disabled pairs (SRDF): smallest / largest distance over the sample, mm")
    for name, v in r["disabled"].items():
        flag = "" if v["min_m"] <= 0 else "   NEVER TOUCHES"
        _out(f"  {name:<36}{v['min_m'] * 1e3:9.2f}{v['max_m'] * 1e3:9.2f}  {v['reason']}{flag}")
    _out(
        f"smallest clearance of the enabled pairs: {r['smallest_clearance_m'] * 1e3:.2f} mm"
        f" ({r['smallest_clearance_pair']}); colliding samples: {r['colliding_samples']}"
    )
    for name, v in r["enabled_closest"].items():
        found = v.get("searched_min_m")
        more = "" if found is None else f"   local search {found * 1e3:.2f} mm"
        _out(f"  {name:<36}{v['min_m'] * 1e3:9.2f} mm{more}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
