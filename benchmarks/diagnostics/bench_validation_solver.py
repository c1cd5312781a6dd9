"""MuJoCo fc validation with the solver's settings changed: speed and verdicts against the protocol's settings.

    python benchmarks/diagnostics/bench_validation_solver.py out/demo 30        # after `make demo`; first 30 grasps, one thread

Each grasp is validated with the protocol's physics (reference/validation_protocols.md, section A; MuJoCo's
Newton solver with its default iteration limits) and then with each variant below, on the same loaded model, so
load on the machine affects all columns alike. Prints validations per second, the speed-up, the success rate,
how many verdicts differ from the reference and the agreement with it (percent and Cohen's kappa, as
``omnidex validate`` prints between simulators). Variants that change a constant of the protocol (noslip
iterations) are listed for what they would buy, not used. The sparse constraint Jacobian (``jacobian=1``; MuJoCo
picks the dense one for this model) and a tighter tolerance compute the same physics with other rounding: their
agreement is MuJoCo's agreement with itself, the floor under any cross-simulator agreement. Plain figures, no
asserts.
"""

from __future__ import annotations

import os
import sys
import time
import warnings

os.environ.setdefault("OMP_NUM_THREADS", "1")

#: mjData.timer entries printed for the protocol's settings (POS_COLLISION = broad + narrow phase)
TIMERS = ("STEP", "POSITION", "POS_COLLISION", "COL_NARROW", "CONSTRAINT", "VELOCITY", "ACTUATION")

#: model.opt attributes changed per variant (mjtSolver: 0 PGS, 1 CG, 2 Newton)
VARIANTS: list[dict] = [
    {"tolerance": 1e-6}, {"iterations": 20}, {"ls_tolerance": 0.1}, {"ls_iterations": 10},
    {"solver": 1}, {"solver": 0}, {"noslip_iterations": 0}, {"jacobian": 1}, {"tolerance": 1e-9},
]


def main() -> None:
    import mujoco
    import numpy as np
    import torch

    torch.set_num_threads(1)
    from omnidex_core.dataset.records import GRASPS_TABLE, GraspRecord
    from omnidex_core.dataset.store import DatasetStore
    from omnidex_core.sim import FCProtocol
    from omnidex_core.sim.validate import SceneCache, cohen_kappa, dataset_object

    warnings.simplefilter("ignore")
    path = sys.argv[1] if len(sys.argv) > 1 else "out/demo"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    store = DatasetStore.open(path)
    records = [GraspRecord.from_row(r) for r in store.read(GRASPS_TABLE).to_pylist()][:n]
    proto = FCProtocol()
    rows = [{}] + VARIANTS
    seconds = np.zeros(len(rows))
    verdicts: list[list[bool]] = [[] for _ in rows]
    scenes = SceneCache("mujoco", proto.physics, lambda name: dataset_object(store, name))
    timers = {t: 0.0 for t in TIMERS}
    steps = 0
    for rec in records:
        backend, scene = scenes.get(rec)
        reference = {k: getattr(backend.model.opt, k) for v in VARIANTS for k in v}
        for i, variant in enumerate(rows):
            for k, v in {**reference, **variant}.items():
                setattr(backend.model.opt, k, v)
            timer = backend.data.timer
            for t in range(len(timer)):
                timer[t].duration, timer[t].number = 0.0, 0
            t0 = time.perf_counter()
            verdicts[i].append(proto.run(backend, scene, rec.states()).success)
            seconds[i] += time.perf_counter() - t0
            if i == 0:  # where the protocol's steps spend their time (mjData.timer, seconds summed over steps)
                steps += timer[mujoco.mjtTimer.mjTIMER_STEP].number
                for t in TIMERS:
                    timers[t] += timer[getattr(mujoco.mjtTimer, f"mjTIMER_{t}")].duration
        for k, v in reference.items():
            setattr(backend.model.opt, k, v)
    scenes.close()
    print(f"{len(records)} grasps of {path}, MuJoCo fc, one thread")
    print(f"protocol settings: {steps} steps, {1e6 * seconds[0] / max(steps, 1):.0f} us per step in all; inside "
          "mj_step: " + ", ".join(f"{t.lower()} {1e6 * v / max(steps, 1):.0f} us" for t, v in timers.items()))
    for i, variant in enumerate(rows):
        differ = sum(a != b for a, b in zip(verdicts[0], verdicts[i]))
        kappa = cohen_kappa(np.asarray(verdicts[0]), np.asarray(verdicts[i]))
        label = ", ".join(f"{k}={v}" for k, v in variant.items()) or "protocol settings"
        print(f"{label:28s} {len(records) / seconds[i]:6.2f} validations/s  x{seconds[0] / seconds[i]:5.2f}  "
              f"success {np.mean(verdicts[i]):.3f}  verdicts differing {differ}  agreement "
              f"{100 * (1 - differ / len(records)):.1f} % (kappa {kappa:.2f})")


if __name__ == "__main__":
    main()
