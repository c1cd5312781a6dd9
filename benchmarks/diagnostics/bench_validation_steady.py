"""The fc protocol with and without ``steady_stop`` on every grasp of a dataset: verdict agreement and speed.

    python benchmarks/diagnostics/bench_validation_steady.py out/demo            # after `make demo`; MuJoCo, one thread

``steady_stop`` ends a direction, passed, once the object rests under the load (FCProtocol docs); this prints how
many grasps get a different verdict from the full 2 s hold and the validations per second of each. Plain figures,
no asserts.
"""

from __future__ import annotations

import os
import sys
import time
import warnings

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main() -> None:
    import torch

    torch.set_num_threads(1)
    from omnidex_core.dataset.records import GRASPS_TABLE, GraspRecord
    from omnidex_core.dataset.store import DatasetStore
    from omnidex_core.sim import FCProtocol
    from omnidex_core.sim.validate import SceneCache, dataset_object

    warnings.simplefilter("ignore")
    path = sys.argv[1] if len(sys.argv) > 1 else "out/demo"
    sim = sys.argv[2] if len(sys.argv) > 2 else "mujoco"
    store = DatasetStore.open(path)
    records = [GraspRecord.from_row(r) for r in store.read(GRASPS_TABLE).to_pylist()]
    full, steady = FCProtocol(), FCProtocol(steady_stop=True)
    scenes = SceneCache(sim, full.physics, lambda name: dataset_object(store, name))
    t_full = t_steady = 0.0
    differ: list[str] = []
    held = 0
    for rec in records:
        backend, scene = scenes.get(rec)
        t0 = time.perf_counter()
        a = full.run(backend, scene, rec.states())
        t1 = time.perf_counter()
        b = steady.run(backend, scene, rec.states())
        t_steady += time.perf_counter() - t1
        t_full += t1 - t0
        held += a.success
        if a.success != b.success:
            differ.append(rec.grasp_id)
    scenes.close()
    n = len(records)
    print(f"{path}: {n} grasps on {sim}, {held} hold under the full protocol")
    print(f"verdicts that differ with steady_stop: {len(differ)} {differ[:5]}")
    print(f"full hold {n / t_full:.2f} validations/s, steady_stop {n / t_steady:.2f} validations/s (one thread)")


if __name__ == "__main__":
    main()
