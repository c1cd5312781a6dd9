"""How far each object's collision geometry (the union of its convex pieces, what the simulators collide with) lies
from its mesh (what the optimiser measures by default), and what that does to a dataset's grasps in the simulator.

    python benchmarks/diagnostics/bench_collision_geometry.py DATASET [--objects bowl_000,pan_000] [--sim mujoco]

Per object: the convex pieces; of points on the pieces' outer surface (area samples of each piece not inside
another), the share more than 1 mm outside the mesh and the 90th / 99th percentile of that distance (the mesh's
SDF); how deep the mesh's own surface samples lie inside the union (1st percentile of the collision SDF); the
seconds to build the union and its grid from the pieces (without the disk cache); and, from the
dataset's stored validation, the simulator's hand-object depth at the grasp state (mean, failing / holding grasps)
and the grasps that failed the protocol's pregrasp pre-filter.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _outer_surface(pieces, n: int = 1000) -> np.ndarray:
    import trimesh

    pts = []
    for i, p in enumerate(pieces):
        s, _ = trimesh.sample.sample_surface(p, n, seed=0)
        inside = np.zeros(len(s), bool)
        for j, q in enumerate(pieces):
            if j != i:
                inside |= q.contains(s)
        pts.append(s[~inside])
    return np.concatenate(pts)


def main() -> None:
    import torch

    from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, validation_table
    from omnidex_core.objects.sdf import SDFGrid
    from omnidex_core.sim.validate import dataset_object

    torch.set_num_threads(1)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset")
    ap.add_argument("--objects", default="", help="comma-separated (default: every object of the dataset)")
    ap.add_argument("--sim", default="mujoco")
    ap.add_argument("--protocol", default="fc")
    args = ap.parse_args()
    store = DatasetStore.open(args.dataset)
    objects = {g["grasp_id"]: g["object"] for g in store.read(GRASPS_TABLE).select(["grasp_id", "object"]).to_pylist()}
    val = store.read(validation_table(args.sim, args.protocol)).select(
        ["grasp_id", "success", "prefilter_passed", "pen_grasp_hand_object_m"]).to_pylist()
    names = [o for o in args.objects.split(",") if o.strip()] or sorted(set(objects.values()))
    print(f"{args.dataset}: {args.sim} {args.protocol}; depth = the simulator's hand-object depth at the grasp state")
    for name in names:
        asset = dataset_object(store, name)
        pieces = asset.convex_pieces()
        out = asset.sdf().distance(torch.as_tensor(_outer_surface(pieces), dtype=torch.float32)).numpy()
        t = time.perf_counter()
        inside = SDFGrid.for_asset(asset, cache=False, geometry="collision")  # the union is built in this process
        build = time.perf_counter() - t
        s = asset.sample_surface(4000, seed=1)
        depth_in = inside.distance(torch.as_tensor(s.points, dtype=torch.float32)).numpy()
        rows = [r for r in val if objects.get(r["grasp_id"]) == name]
        fail = [r["pen_grasp_hand_object_m"] for r in rows if not r["success"] and r["prefilter_passed"]]
        hold = [r["pen_grasp_hand_object_m"] for r in rows if r["success"]]
        pre = sum(not r["prefilter_passed"] for r in rows)
        mm = (lambda v: f"{1000 * float(np.mean(v)):.2f}" if v else "-")
        print(f"{name:18s} pieces {len(pieces):3d} | pieces' surface > 1 mm outside the mesh "
              f"{100 * float((out > 1e-3).mean()):4.1f} % (p90 {1000 * np.percentile(out, 90):.2f}, p99 "
              f"{1000 * np.percentile(out, 99):.2f} mm) | mesh samples inside the union p1 "
              f"{-1000 * np.percentile(depth_in, 1):.2f} mm | union + grid {build:.1f} s | depth failing / holding "
              f"{mm(fail)} / {mm(hold)} mm | pre-filter failed {pre} of {len(rows)}")


if __name__ == "__main__":
    main()
