"""Time ``derive_states`` (pregrasp search, squeeze) on optimised LEAP grasps, at the defaults and under StatesConfig
overrides, on the same grasps; prints ms per unit and how many pregrasps each override changes.

    python benchmarks/diagnostics/bench_datagen_states.py
    python benchmarks/diagnostics/bench_datagen_states.py --states 'dict(path_checks=(0.33, 0.67), self_points_k=0, keep_joints_fallback=False)'

The default units are six hard ones for the pregrasp search (thin walls, pinches on a box edge, side types):
pan, bowl, mug, box, hammer, spatula; one unit of ``--batch`` grasps each, fixed seeds. The optimisation runs
once per unit (not timed); each configuration is then timed ``--repeat`` times, interleaved.
"""

from __future__ import annotations

import argparse
import time
import warnings
import zlib

import numpy as np
import torch

warnings.simplefilter("ignore")
torch.set_num_threads(1)

from omnidex_core.datagen.configuration import f_config  # noqa: E402
from omnidex_core.datagen.contacts import sample_primary_contacts  # noqa: E402
from omnidex_core.datagen.initial import sample_initial_poses  # noqa: E402
from omnidex_core.datagen.optimize import object_geometry, optimise  # noqa: E402
from omnidex_core.datagen.hand_settings import optim_config  # noqa: E402
from omnidex_core.datagen.states import StatesConfig, derive_states  # noqa: E402
from omnidex_core.plugins import registry  # noqa: E402
from omnidex_core.taxonomy import get_grasp_type  # noqa: E402

UNITS = "pan_000:1,bowl_000:18,mug_000:9,box_000:8,hammer_000:32,spatula_000:5"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--units", default=UNITS, help="object:feix_id,... (default: %(default)s)")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--states", action="append", default=[], help="a StatesConfig override as a Python dict "
                    "expression (repeatable); the defaults are always timed first")
    a = ap.parse_args()
    hand, lib = registry().create("hands", "leap"), registry().create("objects", "builtin")
    configs = [("defaults", StatesConfig())] + [(text, StatesConfig(**eval(text))) for text in a.states]
    oc = optim_config({}, hand)
    runs = []
    for spec in a.units.split(","):
        name, tid = spec.split(":")
        asset = lib.load(name)
        rng = np.random.default_rng(zlib.crc32(f"{name}{tid}".encode()))
        cfg = f_config(get_grasp_type(int(tid)), hand, asset, rng)
        init = sample_initial_poses(hand, asset, cfg, sample_primary_contacts(asset, cfg, a.batch, rng), rng,
                                    batch=a.batch)
        runs.append((asset, optimise(hand, asset, init, oc, object_geometry(asset, oc.n_object_points))))
    seconds = {label: 0.0 for label, _ in configs}
    pregrasps: dict[str, list[torch.Tensor]] = {label: [] for label, _ in configs}
    for asset, res in runs:
        for label, sc in configs:
            pregrasps[label].append(derive_states(hand, asset, res, sc).pregrasp)  # warm-up, and the result
        for _ in range(a.repeat):
            for label, sc in configs:
                t = time.perf_counter()
                derive_states(hand, asset, res, sc)
                seconds[label] += time.perf_counter() - t
    for label, _ in configs:
        changed = sum(int((x - y).abs().amax(-1).gt(1e-6).sum()) for x, y in
                      zip(pregrasps[label], pregrasps["defaults"]))
        print(f"{1000 * seconds[label] / (a.repeat * len(runs)):7.0f} ms per unit of {a.batch}  "
              f"pregrasps differing from the defaults' {changed:3d} / {a.batch * len(runs)}  {label}")


if __name__ == "__main__":
    main()
