"""End-to-end DataGen on the built-in library against the issue's targets.

    python benchmarks/bench_datagen_targets.py --hand leap --per-type 2 --workers 2 --out runs/targets-leap

Runs `omnidex generate` (sampling + optimisation + MuJoCo fc validation, every feasible type of the hand) on all
built-in objects, then prints throughput, the dataset metrics, and each target with PASS/MISS. Resumable: re-run
the same command to finish an interrupted run (throughput is then only for the units done in this run).
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

TARGETS = [  # (metric, comparison, threshold, label)
    ("success_rate", ">=", 0.75, "fc success of optimised grasps (before filtering)"),
    ("mean_penetration_mm", "<", 1.0, "mean penetration (mm)"),
    ("kl_type", "<=", 0.05, "KL(type)"),
    ("kl_affordance", "<=", 0.06, "KL(affordance)"),
    ("fingers_match_rate_kept", ">=", 0.90, "realised fingers match intended (kept)"),
    ("affordance_match_rate_kept", ">=", 0.90, "realised affordance matches intended (kept)"),
]


def _items(text: str) -> list[str]:
    return [kv for kv in text.split(",") if kv.strip()]


def main() -> None:
    import torch
    from rich.console import Console

    from omnidex_core.cli.datagen_cmd import (optim_from_text, parse_states, resolve_objects, resolve_types,
                                              sampler_settings)
    from omnidex_core.config import DEVICES, resolve_device
    from omnidex_core.datagen.metrics import metrics_for_dataset
    from omnidex_core.datagen.pipeline import run_generate
    from omnidex_core.datagen.report import DATASET_COLUMNS, format_table
    from omnidex_core.datagen.settings import PART_PLANS, GenerateConfig
    from omnidex_core.objects.asset import SDF_GEOMETRIES

    torch.set_num_threads(1)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hand", default="leap")
    ap.add_argument("--objects", default="all")
    ap.add_argument("--types", default="all")
    ap.add_argument("--per-type", type=int, default=2)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--group", type=int, default=4, help="units of one type optimised in one batch (1: one at a "
                    "time, as before session 19; the same grasps up to rounding)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=None)
    ap.add_argument("--weights", default="", help="energy weights over the defaults, e.g. 'vote=1,resist=10' "
                    "(EnergyWeights fields)")
    ap.add_argument("--optim", default="", help="optimiser settings over the defaults, e.g. 'vote_start=0.67' "
                    "(numeric OptimConfig fields)")
    ap.add_argument("--random-parts", action="store_true", help="draw each unit's target part at random instead of "
                    "planning them evenly (GenerateConfig.balance_parts=False)")
    ap.add_argument("--part-plan", default="match", choices=PART_PLANS, help="how planned parts "
                    "use the sampler's predicted votes (GenerateConfig.part_plan)")
    ap.add_argument("--contacts", default="", help="AC-Sampler settings over the defaults, e.g. 'clear_keep=1' "
                    "(numeric ContactSamplerConfig fields; GenerateConfig.sampler['contacts'])")
    ap.add_argument("--initial", default="", help="Tax-DFCSampler settings over the defaults, e.g. 'spread=3' "
                    "(numeric InitialSamplerConfig fields; GenerateConfig.sampler['initial'])")
    ap.add_argument("--states", default="", help="pregrasp / squeeze settings over the defaults, e.g. "
                    "'pad.squeeze_force=4' (as omnidex generate --states; GenerateConfig.states)")
    ap.add_argument("--device", default="cpu", choices=DEVICES, help="where the workers synthesise "
                    "(the stack config's device setting; the simulators run on the CPU)")
    ap.add_argument("--object-sdf", default="mesh", choices=SDF_GEOMETRIES, help="what the samplers and the "
                    "optimiser measure the object by (GenerateConfig.object_sdf)")
    ap.add_argument("--settle", action="store_true", help="physics settle in MuJoCo before validation "
                    "(GenerateConfig.settle, datagen/settle.py)")
    args = ap.parse_args()
    out = args.out or f"runs/targets-{args.hand}"
    optim = optim_from_text(None, args.weights, args.optim)
    cfg = GenerateConfig(hand=args.hand, objects=resolve_objects(args.objects), types=resolve_types(args.types,
                         args.hand), per_type=args.per_type, batch=args.batch, seed=args.seed, optim=optim,
                         balance_parts=not args.random_parts, part_plan=args.part_plan, settle=args.settle,
                         object_sdf=args.object_sdf,
                         sampler=sampler_settings(_items(args.contacts), _items(args.initial)),
                         states=parse_states(_items(args.states)))
    device = resolve_device(args.device)
    t0 = time.perf_counter()
    run = run_generate(out, cfg, workers=args.workers, device=device, group=args.group)
    wall = time.perf_counter() - t0
    m = metrics_for_dataset(out)
    console = Console(width=120)
    where = "CPU" if device == "cpu" else f"{torch.cuda.get_device_name()} (synthesis)"
    console.print(f"hand {args.hand}: {run.grasps} grasps ({run.validated} validated) in {wall:.0f} s on "
                  f"{args.workers} worker(s), {where}: {run.validated / wall if wall else 0:.2f} validated grasps/s; "
                  f"{run.failed_units} unit(s) failed, {len(run.infeasible or [])} (object, type) pairs infeasible")
    console.print(f"stage seconds (summed over workers; 'plan': the parent's): {json.dumps({k: round(v, 1) for k, v in (run.seconds or {}).items()})}")
    console.print(format_table({args.hand: m}, columns=DATASET_COLUMNS))
    if m.sim_mean_self_penetration_mm is not None:
        console.print(f"simulator's penetration at the grasp state (mm, mean/max): hand-object "
                      f"{m.sim_mean_penetration_mm:.2f}/{m.sim_max_penetration_mm:.2f}, hand-hand "
                      f"{m.sim_mean_self_penetration_mm:.2f}/{m.sim_max_self_penetration_mm:.2f}")
    data = m.model_dump()
    for key, op, thr, label in TARGETS:
        v = data.get(key)
        ok = v is not None and {"<=": v <= thr, "<": v < thr, ">=": v >= thr}[op]
        console.print(f"{'PASS' if ok else 'MISS'}  {label}: {v if v is None else round(v, 4)} (target {op} {thr})")


if __name__ == "__main__":
    main()
