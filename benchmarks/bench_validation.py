"""Validation speed: fc (and optionally gravity6) validations per second per simulator, on one CPU core.

Run:
    python benchmarks/bench_validation.py                       # fc, all installed simulators, 5 repeats
    python benchmarks/bench_validation.py --sims mujoco --repeats 20 --protocol gravity6
    python benchmarks/bench_validation.py --sims mujoco --steady-stop   # fc ending directions at rest

Grasps: the known-good LEAP power grasp around a 4 cm cylinder (tests/sim/sim_scenes.py; all six directions are
simulated, 6 x 2.8 s of simulated time for fc) and a failing one (the same grasp with the hand opened; fails in
the first direction after 0.2 s of load). One backend per simulator is loaded once (load time printed apart) and
reused for every validation, as `omnidex validate` does per worker. Prints plain figures, no asserts.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "sim"))

from _suite import Figure, add_suite_args, write_figures  # noqa: E402

#: the Simulation issue's speed target: MuJoCo fc validations per second per core
MUJOCO_TARGET_PER_S = 20.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sims", nargs="+", default=["mujoco", "pybullet", "sapien"])
    ap.add_argument("--protocol", default="fc", choices=["fc", "gravity6"])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steady-stop", action="store_true", help="fc: end a direction once the object rests under "
                    "the load (FCProtocol.steady_stop, an approximation of the full hold)")
    add_suite_args(ap)
    args = ap.parse_args()
    if args.smoke:
        args.repeats = 1

    import importlib.util

    import torch

    torch.set_num_threads(1)
    from sim_scenes import cylinder, make_leap, make_power_grasp

    from omnidex_core.plugins import registry
    from omnidex_core.sim import GraspStates, HandPose, SimScene, get_protocol

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hand = make_leap()
        good = make_power_grasp(hand)
    q_open = hand.pose("open").numpy()
    bad = GraspStates(*(HandPose(s.wrist_pos, s.wrist_quat, q_open) for s in (good.pregrasp, good.grasp, good.squeeze)))
    protocol = get_protocol(args.protocol)
    if args.steady_stop:
        protocol = protocol.model_copy(update={"steady_stop": True})
    scene = SimScene(hand, "cylinder", [cylinder()], protocol.physics)

    rows = []
    for sim in args.sims:
        if importlib.util.find_spec(sim) is None:
            print(f"{sim}: not installed, skipped")
            continue
        backend = registry().create("sims", sim)
        t0 = time.perf_counter()
        backend.load(scene)
        load_s = time.perf_counter() - t0
        figures = {}
        for label, grasp in (("good", good), ("failing", bad)):
            protocol.run(backend, scene, grasp)  # warm-up
            n = args.repeats if label == "good" or args.smoke else args.repeats * 10
            t0 = time.perf_counter()
            for _ in range(n):
                res = protocol.run(backend, scene, grasp)
            dt = (time.perf_counter() - t0) / n
            sim_time = sum(d.time_s for d in res.directions)
            figures[label] = (1.0 / dt, res.success, dt, sim_time)
        backend.close()
        rows.append((sim, load_s, figures))

    mode = " (steady stop)" if args.steady_stop else ""
    print(f"\nprotocol {args.protocol}{mode}, LEAP power grasp on a cylinder, 1 thread "
          f"({os.cpu_count()} CPUs on this machine, shared)")
    print(f"{'sim':10s} {'load s':>7s} | {'good /s':>8s} {'ok':>5s} {'s each':>7s} | "
          f"{'failing /s':>10s} {'ok':>5s} {'s each':>7s}")
    figures = []
    for sim, load_s, f in rows:
        g, b = f["good"], f["failing"]
        print(f"{sim:10s} {load_s:7.2f} | {g[0]:8.2f} {str(g[1]):>5s} {g[2]:7.3f} | "
              f"{b[0]:10.2f} {str(b[1]):>5s} {b[2]:7.3f}")
        target = (f">= {MUJOCO_TARGET_PER_S:g} /s per core", bool(g[0] >= MUJOCO_TARGET_PER_S)) \
            if sim == "mujoco" else ("reported", None)
        figures.append(Figure("validation", f"{sim}: {args.protocol} validations/s, a grasp that holds (1 core)",
                              f"{g[0]:.2f} /s", *target))
        figures.append(Figure("validation", f"{sim}: the same, a grasp that fails", f"{b[0]:.0f} /s"))
    write_figures(args, figures)


if __name__ == "__main__":
    main()
