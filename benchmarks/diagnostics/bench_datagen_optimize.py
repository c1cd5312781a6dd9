"""Time the DataGen optimiser (+ derive_states + realised_semantics) on LEAP: a batch of B pinch grasps on a
built-in object for the default number of steps, single-threaded. Prints seconds per batch and per grasp.

    python benchmarks/diagnostics/bench_datagen_optimize.py [--batch 64] [--object screwdriver_001] [--steps N] [--profile]
        [--count-ops] [--weights vote=1,...] [--vote-local N] [--device cpu|cuda]

``--count-ops``: Python-level tensor calls per steady-state step (a ``TorchFunctionMode`` over 8 and 40 steps
with the vote term on from the start, the difference / 32; backward not included), by the project function
that made them. At 8 grasps most of a step's cost is per call, not per element.

The pinches target the part "body": on an object with such a part and another one (mug_000, bottle_000) the
affordance-vote term is active, on others (the screwdriver: handle / shaft) it is skipped.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "datagen"))

from optim_scenes import make_leap, pinch_init  # noqa: E402

from omnidex_core.cli.datagen_cmd import optim_from_text  # noqa: E402
from omnidex_core.config import DEVICES, resolve_device  # noqa: E402
from omnidex_core.datagen.optimize import OptimConfig, object_geometry, optimise  # noqa: E402
from omnidex_core.datagen.semantics import realised_semantics  # noqa: E402
from omnidex_core.datagen.states import derive_states  # noqa: E402
from omnidex_core.plugins import registry  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--object", default="screwdriver_001")
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--device", default="cpu", choices=DEVICES)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--count-ops", action="store_true")
    ap.add_argument("--weights", default="", help="energy weights over the defaults, e.g. 'vote=1'")
    ap.add_argument("--optim", default="", help="optimiser settings over the defaults, e.g. 'vote_start=0,"
                    "vote_local=128' (numeric OptimConfig fields)")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    hand = make_leap()
    asset = registry().create("objects", "builtin").load(a.object)
    c = asset.center_mass
    init = pinch_init(hand, asset, [c[0], c[1], c[2]], [0, 1, 0], [0, 0, -1], batch=a.batch, noise=0.005)
    device = resolve_device(a.device)
    if device != "cpu":  # the scene is built on the CPU, then hand and starts move
        hand.to(device)
        init = dataclasses.replace(init, **{f.name: getattr(init, f.name).to(device) for f in dataclasses.fields(init)
                                            if isinstance(getattr(init, f.name), torch.Tensor)})
    sync = torch.cuda.synchronize if device == "cuda" else (lambda: None)
    cfg = OptimConfig(**optim_from_text(a.steps, a.weights, a.optim))
    geom = object_geometry(asset, cfg.n_object_points, device=device)
    optimise(hand, asset, init, OptimConfig(steps=2), geom)  # warm-up
    if a.profile:
        from torch.profiler import ProfilerActivity, profile

        with profile(activities=[ProfilerActivity.CPU]) as prof:
            optimise(hand, asset, init, OptimConfig(steps=20), geom)
        print(prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=25))
    if a.count_ops:
        count_ops(hand, asset, init, geom)
    sync()
    t0 = time.perf_counter()
    res = optimise(hand, asset, init, cfg, geom)
    sync()
    t1 = time.perf_counter()
    batch = derive_states(hand, asset, res)
    sync()
    t2 = time.perf_counter()
    realised_semantics(hand, asset, batch)
    sync()
    t3 = time.perf_counter()
    B = a.batch
    where = torch.cuda.get_device_name() if device == "cuda" else "cpu"
    print(f"hand=leap object={a.object} batch={B} steps={cfg.steps} threads={a.threads} device={where}")
    print(f"optimise: {t1 - t0:.2f} s/batch  {(t1 - t0) / B * 1000:.1f} ms/grasp  "
          f"{(t1 - t0) / cfg.steps * 1000:.1f} ms/step")
    print(f"derive_states: {(t2 - t1) / B * 1000:.1f} ms/grasp   realised_semantics: {(t3 - t2) / B * 1000:.1f} ms/grasp")
    e = res.energies
    print(f"mean pen_depth {e['pen_depth'].mean() * 1000:.3f} mm  mean touch/region "
          f"{e['touch'].mean() / len(init.target_regions) * 1000:.2f} mm")


def count_ops(hand, asset, init, geom) -> None:
    import collections
    import traceback

    from torch.overrides import TorchFunctionMode

    calls: collections.Counter = collections.Counter()

    class Count(TorchFunctionMode):
        def __torch_function__(self, func, types, args=(), kwargs=None):
            frames = [f for f in traceback.extract_stack(limit=4)[:-1] if "omnidex_core" in f.filename]
            if frames:
                calls[f"{Path(frames[-1].filename).name}:{frames[-1].name}"] += 1
            return func(*args, **(kwargs or {}))

    per_steps = {}
    for steps in (8, 40):
        calls.clear()
        with Count():
            optimise(hand, asset, init, OptimConfig(steps=steps, vote_start=0), geom)
        per_steps[steps] = calls.copy()
    diff = per_steps[40]
    diff.subtract(per_steps[8])
    print(f"tensor calls per step (steady state, forward): {sum(diff.values()) / 32:.0f}")
    for name, n in diff.most_common(10):
        print(f"  {n / 32:7.1f}  {name}")


if __name__ == "__main__":
    main()
