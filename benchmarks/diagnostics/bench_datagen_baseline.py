"""Time the DexGraspNet-style baseline (annealing on E_fc + 100 E_dis + 100 E_pen + 10 E_spen + E_joints) on LEAP:
B grasps on a built-in object for N steps, single-threaded, for each baseline row. Prints seconds per batch, per
100 steps, and the mean energy before/after.

    python benchmarks/diagnostics/bench_datagen_baseline.py [--batch 64] [--steps 100] [--object mug_000] [--device cpu]
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
import torch

from omnidex_core.datagen.baseline import (METHOD_SPECS, AnnealTrace, BaselineConfig, dexgraspnet_init,
                                           run_ablation)
from omnidex_core.datagen.configuration import f_config
from omnidex_core.datagen.optimize import object_geometry
from omnidex_core.plugins import registry


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--object", default="mug_000")
    ap.add_argument("--type", type=int, default=2, help="Feix id for f_config (intended part)")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--rows", default="dexgraspnet,dexgraspnet+ac,dexgraspnet+tax_dfc")
    args = ap.parse_args()
    torch.set_num_threads(1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hand = registry().create("hands", "leap", device=args.device) if args.device != "cpu" else \
            registry().create("hands", "leap")
    asset = registry().create("objects", "builtin").load(args.object)
    cfg = BaselineConfig(steps=args.steps)
    geom = object_geometry(asset, cfg.n_object_points, 0, cfg.sdf_resolution, hand.dtype, hand.device)
    config = f_config(args.type, hand, asset, np.random.default_rng(0))
    print(f"hand leap, object {args.object} (part {config.part}), B={args.batch}, steps={args.steps}, "
          f"device={hand.device}, threads={torch.get_num_threads()}")
    for row in args.rows.split(","):
        spec = METHOD_SPECS[row]
        rng = np.random.default_rng(0)
        init = None
        t0 = time.perf_counter()
        if spec.init == "dexgraspnet":
            init = dexgraspnet_init(hand, asset, args.batch, rng, cfg,
                                    part=config.part if spec.contacts == "affordance" else None, config=config)
        t_init = time.perf_counter() - t0
        tr = AnnealTrace()
        t0 = time.perf_counter()
        res = run_ablation(hand, asset, config, spec, args.batch, rng, cfg, init=init, geom=geom, trace=tr)
        if hand.device.type == "cuda":
            torch.cuda.synchronize()
        t = time.perf_counter() - t0
        B = res.q.shape[0]
        print(f"{row:22s} init {t_init:6.2f} s  run {t:7.2f} s  = {t / max(1, args.steps) * 100 * 64 / B:6.2f} s "
              f"per 64 grasps per 100 steps  E {np.mean(tr.energy_start):8.3f} -> {np.mean(tr.energy_end):8.3f}  "
              f"accept {tr.accept_rate:.2f}  pen_depth {res.energies['pen_depth'].mean() * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
