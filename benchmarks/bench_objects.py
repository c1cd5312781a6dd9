"""Objects benchmarks: library build, SDF accuracy and speed, point-cloud generation, coacd timings.

Run (CPU, one thread):
    python benchmarks/bench_objects.py                 # build, SDF, point clouds (about a minute)
    python benchmarks/bench_objects.py --coacd         # + fresh coacd decomposition of every built-in object
    python benchmarks/bench_objects.py --device cuda   # SDF queries on the GPU too
    python benchmarks/bench_objects.py --smoke         # the smallest setting (one object, few repeats)

Caches go to a temporary folder, so every figure is a fresh computation. Prints plain figures, no asserts.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

from _suite import Figure, add_suite_args, write_figures  # noqa: E402


def fidelity(asset, pieces, n=20000, seed=0):
    """(extra, missing): volume fractions (of the object's volume) that the union of convex pieces adds / misses,
    estimated from uniform samples in the bounding box."""
    import numpy as np

    rng = np.random.default_rng(seed)
    lo, hi = asset.bounds
    pts = rng.uniform(lo, hi, size=(n, 3))
    inside = asset.mesh.contains(pts)
    in_hull = np.zeros(n, bool)
    for p in pieces:
        offs = -(p.face_normals * p.triangles[:, 0]).sum(1)
        in_hull |= (pts @ p.face_normals.T + offs <= 1e-9).all(1)
    vol_frac = (hi - lo).prod() / asset.volume / n
    return (in_hull & ~inside).sum() * vol_frac, (~in_hull & inside).sum() * vol_frac


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--coacd", action="store_true", help="time a fresh coacd decomposition of every object")
    ap.add_argument("--coacd-threshold", type=float, default=None, help="override CoacdParams.threshold")
    ap.add_argument("--skip-sdf", action="store_true")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--sdf-objects", default="marker_000,knife_000,mug_000,drill_000,kettle_000,pan_000")
    add_suite_args(ap)
    args = ap.parse_args()
    reps = 2 if args.smoke else 20
    if args.smoke:
        args.sdf_objects = "mug_000"
    figures: list[Figure] = []
    sdf_rows = []
    os.environ["OMNIDEX_CACHE"] = tempfile.mkdtemp(prefix="omnidex-bench-")

    import numpy as np
    import torch

    torch.set_num_threads(1)
    from omnidex_core.objects.pointcloud import partial_point_cloud
    from omnidex_core.objects.sdf import SDFGrid, exact_signed_distance
    from omnidex_core.plugins import registry

    src = registry().create("objects", "builtin")
    print(f"python {sys.version.split()[0]}, torch {torch.__version__}, device {args.device}")

    # -- library build -------------------------------------------------------------------------------------
    from omnidex_plugins.objects.builtin.source import build_object

    build_object.cache_clear()
    t = time.perf_counter()
    assets = [src.load(n) for n in src.names()[:3 if args.smoke else None]]
    dt = time.perf_counter() - t
    figures.append(Figure("objects / SDF", f"library: {len(assets)} objects built", f"{dt:.1f} s"))
    print(f"\n[library] {len(assets)} objects built in {dt:.2f} s ({dt / len(assets) * 1e3:.1f} ms each), "
          f"all watertight: {all(a.is_watertight for a in assets)}")

    # -- SDF -----------------------------------------------------------------------------------------------
    print("\n[sdf] grid build, error vs trimesh (exact), query speed (batch of 100k points)")
    print(f"{'object':14s} {'grid':>15s} {'voxel mm':>8s} {'build s':>7s} {'|e| mean':>9s} {'|e|<1cm max':>11s} "
          f"{'|e| p99':>8s} {'|e| max':>8s} {'sign err':>8s} {'Mq/s':>6s} {'Mq/s+grad':>9s}")
    for name in ([] if args.skip_sdf else args.sdf_objects.split(",")):
        a = src.load(name)
        t = time.perf_counter()
        grid = SDFGrid.build(a.mesh)
        t_build = time.perf_counter() - t
        rng = np.random.default_rng(0)
        lo, hi = a.bounds
        s = a.sample_surface(2000, seed=1)
        pts = np.concatenate([rng.uniform(lo - 0.02, hi + 0.02, size=(2000, 3)),
                              s.points + rng.normal(0, 0.005, size=(2000, 1)) * s.normals])
        exact = exact_signed_distance(a.mesh, pts)
        got = grid(torch.tensor(pts, dtype=torch.float32)).distance.numpy()
        err = np.abs(got - exact)
        near = np.abs(exact) < 0.01
        sign_err = ((got < 0) != (exact < 0)) & (np.abs(exact) > 0.5 * grid.voxel)
        g = grid.to(args.device)
        q = torch.tensor(rng.uniform(lo - 0.01, hi + 0.01, size=(100_000, 3)), dtype=torch.float32,
                         device=args.device)
        g(q)
        sync = torch.cuda.synchronize if args.device.startswith("cuda") else (lambda: None)
        sync()
        t = time.perf_counter()
        for _ in range(reps):
            g(q)
        sync()
        qps = reps * len(q) / (time.perf_counter() - t)
        qg = q.clone().requires_grad_(True)
        t = time.perf_counter()
        for _ in range(reps):
            qg.grad = None
            g.distance(qg).sum().backward()
        sync()
        qps_g = reps * len(q) / (time.perf_counter() - t)
        print(f"{name:14s} {'x'.join(map(str, grid.shape)):>15s} {grid.voxel * 1e3:8.2f} {t_build:7.2f} "
              f"{err.mean() * 1e3:7.3f}mm {err[near].max() * 1e3:9.3f}mm {np.quantile(err, 0.99) * 1e3:6.3f}mm "
              f"{err.max() * 1e3:6.3f}mm {int(sign_err.sum()):8d} {qps / 1e6:6.1f} {qps_g / 1e6:9.1f}")
        sdf_rows.append((err.mean(), err[near].max(), qps))
    print("(error over 4000 points: 2000 uniform in the box + 2 cm, 2000 within ~5 mm of the surface; "
          "sign err counts points further than half a voxel from the surface)")

    if sdf_rows:
        span = lambda vals, f: f"{f(min(vals))}-{f(max(vals))}" if len(vals) > 1 else f(vals[0])  # noqa: E731
        n = len(sdf_rows)
        figures.append(Figure("objects / SDF", f"SDF queries/s, batch of 100k points ({n} objects)",
                              span([r[2] / 1e6 for r in sdf_rows], lambda v: f"{v:.1f}") + " M/s"))
        worst = max(r[1] for r in sdf_rows)
        figures.append(Figure("objects / SDF", "SDF error within 1 cm of the surface, max (mean)",
                              f"{worst * 1e3:.2f} mm ({max(r[0] for r in sdf_rows) * 1e3:.3f} mm)", "< 1 mm",
                              bool(worst < 1e-3)))

    # -- point clouds --------------------------------------------------------------------------------------
    print("\n[pointcloud] partial point cloud generation (embree ray casting)")
    clouds = [("mug_000", 1, 2048)] if args.smoke else [("mug_000", 1, 2048), ("kettle_000", 4, 4096),
                                                         ("drill_000", 8, 8192)]
    for name, views, n in clouds:
        a = src.load(name)
        partial_point_cloud(a, n_points=256, n_views=1)
        t = time.perf_counter()
        pc = partial_point_cloud(a, n_points=n, n_views=views, seed=0, noise_std=0.001)
        ms = (time.perf_counter() - t) * 1e3
        print(f"{name:12s} views {views}  points {n:5d}  {ms:7.1f} ms  "
              f"parts seen {len(set(pc.labels.tolist()))}/{len(a.parts)}")
        figures.append(Figure("objects / SDF", f"partial point cloud: {n} points from {views} view(s)", f"{ms:.0f} ms"))

    # -- coacd ---------------------------------------------------------------------------------------------
    if args.coacd:
        from omnidex_core.objects.convex import CoacdParams, decompose_convex

        p = CoacdParams() if args.coacd_threshold is None else CoacdParams(threshold=args.coacd_threshold)
        print(f"\n[coacd] fresh decomposition with the default CoacdParams: {p}")
        print(f"{'object':16s} {'faces':>6s} {'seconds':>8s} {'pieces':>6s} {'extra vol':>9s} {'missed vol':>10s}")
        total = 0.0
        for a in assets:
            dec = decompose_convex(a, p)
            extra, missing = fidelity(a, dec.pieces)
            total += dec.seconds
            print(f"{a.name:16s} {len(a.faces):6d} {dec.seconds:8.2f} {len(dec.pieces):6d} {extra:9.3f} "
                  f"{missing:10.3f}")
        print(f"total {total:.1f} s for {len(assets)} objects; 'extra'/'missed': volume the convex pieces add / "
              f"miss, as a fraction of the object's volume (hollow vessels: the pieces partly fill the cavity)")
        t = time.perf_counter()
        decompose_convex(assets[0], p)
        print(f"cache hit: {(time.perf_counter() - t) * 1e3:.1f} ms")
    write_figures(args, figures)


if __name__ == "__main__":
    main()
