"""Sampler figures: time per 64 initial poses and acceptance rates (AC-Sampler + Tax-DFCSampler).

    python benchmarks/diagnostics/bench_datagen_sampler.py                 # a few (object, type) pairs on LEAP and DLR-HIT II
    python benchmarks/diagnostics/bench_datagen_sampler.py --sweep         # every built-in object x feasible type, batch 16

Prints one line per (hand, object, type): part, contact acceptance (valid DFC / candidates), initial-pose acceptance
(kept / candidates, after the best of the rolls), rounds, and milliseconds for f_config + contacts + 64 poses.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

PAIRS = [("mug_000", 9), ("mug_000", 3), ("bottle_000", 1), ("spray_bottle_000", 24), ("hammer_000", 16),
         ("drill_000", 2), ("box_000", 7), ("marker_000", 29), ("cup_000", 11), ("spatula_000", 14)]


def run(hand, asset, type_id, batch, seed=0, repeats=1):
    from omnidex_core.datagen.configuration import f_config
    from omnidex_core.datagen.contacts import sample_primary_contacts
    from omnidex_core.datagen.initial import sample_initial_poses

    times = []
    for r in range(repeats):
        rng = np.random.default_rng(seed + r)
        t0 = time.perf_counter()
        cfg = f_config(type_id, hand, asset, rng)
        t1 = time.perf_counter()
        pc = sample_primary_contacts(asset, cfg, batch, rng)
        t2 = time.perf_counter()
        init = sample_initial_poses(hand, asset, cfg, pc, rng, batch=batch)
        t3 = time.perf_counter()
        times.append((t1 - t0, t2 - t1, t3 - t2))
    med = [statistics.median(x[i] for x in times) * 1000 for i in range(3)]
    return cfg, pc, init, med


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sweep", action="store_true")
    ap.add_argument("--hands", default="leap,dlr_hit2")
    ap.add_argument("--batch", type=int, default=64)
    args = ap.parse_args()
    torch.set_num_threads(1)
    from omnidex_core.datagen.configuration import feasible_parts
    from omnidex_core.plugins import registry
    from omnidex_core.taxonomy import feasible_types

    src = registry().create("objects", "builtin")
    for hn in args.hands.split(","):
        hand = registry().create("hands", hn)
        if args.sweep:
            ids = [ft.type.id for ft in feasible_types(hand.meta.fingers, hn)]
            pairs = [(o, t) for o in src.names() for t in ids]
            batch = min(args.batch, 16)
        else:
            pairs, batch = PAIRS, args.batch
        acc, fails, skipped, ms = [], [], 0, []
        for obj, t in pairs:
            asset = src.load(obj)
            asset.sdf()  # build / load the cached grid outside the timing
            if not feasible_parts(t, asset, hand):
                skipped += 1
                continue
            try:
                run(hand, asset, t, batch, seed=99)  # warm-up (caches per hand/object)
                cfg, pc, init, med = run(hand, asset, t, batch, repeats=1 if args.sweep else 3)
            except Exception as e:  # noqa: BLE001 - a benchmark reports and goes on
                fails.append((obj, t, f"{type(e).__name__}: {e}"))
                print(f"{hn:8s} {obj:18s} {t:2d} FAILED {type(e).__name__}: {str(e)[:160]}")
                continue
            acc.append(init.stats["acceptance"])
            ms.append(med[2])
            print(f"{hn:8s} {obj:18s} {t:2d} {cfg.feix_name:22s} part={cfg.part:8s} "
                  f"contacts_acc={pc.stats['acceptance']:.2f} init_acc={init.stats['acceptance']:.2f} "
                  f"kept={int(init.stats['returned'])}/{batch} rounds={int(init.stats['rounds'])} "
                  f"ms: config={med[0]:.1f} contacts={med[1]:.1f} initial={med[2]:.0f}")
        if acc:
            print(f"== {hn}: {len(acc)} pairs, {skipped} infeasible pairs skipped, {len(fails)} failures; "
                  f"initial-pose acceptance mean {np.mean(acc):.2f} min {np.min(acc):.2f}; "
                  f"ms per {batch} poses median {np.median(ms):.0f} max {np.max(ms):.0f}")


if __name__ == "__main__":
    main()
