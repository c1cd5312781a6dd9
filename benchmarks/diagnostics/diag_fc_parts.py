"""Where a dataset's grasps sit relative to the object's centre of mass, and how the fc test fails the ones on
parts far from it. Diagnostic only: the fc protocol's constants stay the benchmark's.

    python benchmarks/diagnostics/diag_fc_parts.py DATASET [--parts teapot_000/spout,mug_000/handle,...] [--n 80]
        [--seed 0] [--squeeze 1.5,2,3] [--kp 3,10]

Prints (1) fc success by the distance from the wrist to the object's centre of mass (grasp state, object frame),
per opposition, from the stored verdicts; (2) for a fixed random sample of N failing grasps on the named parts,
rerun in MuJoCo: how many lose the object while the hand closes (pregrasp -> grasp -> squeeze), within 1 s after
it without any push, or hold until a push; of those that hold until a push, how many fail the pre-filter and which
limit and direction the others fail by; then how many of them hold with the squeeze's joint offsets scaled by S
(`--squeeze`: S times the force), or with every joint K times as stiff at the same force (`--kp`).
"""

from __future__ import annotations

import argparse
import collections

import numpy as np

from diag_fc_pinch import load_records, squeeze_scaled, uniform_gains  # this folder is on sys.path as a script

FAR_PARTS = ("teapot_000/spout,teapot_000/lid,kettle_000/handle,mug_000/handle,pan_000/body,bowl_000/rim,"
             "screwdriver_000/shaft,hammer_000/claw,hammer_000/head")
EDGES = (0.0, 0.06, 0.08, 0.10, 0.12, 0.15, np.inf)


def _by_distance(recs, verdict, store) -> None:
    from omnidex_core.sim.validate import dataset_object

    com = {o: np.asarray(dataset_object(store, o).center_mass) for o in {r.object for r in recs}}
    d = np.array([np.linalg.norm(np.asarray(r.grasp_qpos[:3]) - com[r.object]) for r in recs])
    ok = np.array([verdict[r.grasp_id] for r in recs], float)
    opp = np.array([r.opposition for r in recs])
    print("fc by wrist distance from the centre of mass (success, grasps):")
    for o in ("all", "pad", "side", "palm"):
        sel = np.ones(len(recs), bool) if o == "all" else opp == o
        cells = []
        for lo, hi in zip(EDGES[:-1], EDGES[1:]):
            k = sel & (d >= lo) & (d < hi)
            label = f"{100 * lo:.0f}-{100 * hi:.0f} cm" if np.isfinite(hi) else f">= {100 * lo:.0f} cm"
            cells.append(f"{label} {100 * ok[k].mean():.0f} % ({k.sum()})" if k.any() else f"{label} -")
        print(f"  {o:4s} " + " | ".join(cells))


def main() -> None:
    import torch

    from omnidex_core.dataset.store import DatasetStore
    from omnidex_core.sim import FCProtocol
    from omnidex_core.sim.backend import PhysicsSettings
    from omnidex_core.sim.validate import SceneCache, dataset_object

    torch.set_num_threads(1)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--parts", default=FAR_PARTS, help="object/part pairs whose failing grasps are traced")
    ap.add_argument("--n", type=int, default=80)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--squeeze", default="1.5,2,3", help="squeeze offset scales")
    ap.add_argument("--kp", default="3,10", help="joint stiffness scales (same squeeze force)")
    args = ap.parse_args()
    store = DatasetStore.open(args.run)
    recs, verdict = load_records(args.run)
    _by_distance(recs, verdict, store)

    parts = {tuple(p.split("/", 1)) for p in args.parts.split(",") if p.strip()}
    fail = [r for r in recs if (r.object, r.intended_part) in parts and not verdict[r.grasp_id]]
    rng = np.random.default_rng(args.seed)
    fail = [fail[i] for i in sorted(rng.choice(len(fail), min(args.n, len(fail)), replace=False))]
    proto = FCProtocol()
    scenes = SceneCache("mujoco", proto.physics, lambda name: dataset_object(store, name))
    split, held = collections.Counter(), []
    for r in fail:
        b, _ = scenes.get(r)
        start = proto.close(b, r.states())
        if proto.moved_too_far(start, b.object_pose()):
            split["lost while closing"] += 1
            continue
        b.step(int(round(1.0 / proto.physics.timestep)))
        if proto.moved_too_far(start, b.object_pose()):
            split["lost within 1 s, no push"] += 1
        else:
            split["held until a push"] += 1
            held.append(r)
    print(f"{len(fail)} failing grasps on {len(parts)} parts (seed {args.seed}): {dict(split)}")
    how = collections.Counter()
    for r in held:
        b, scene = scenes.get(r)
        res = proto.run(b, scene, r.states())
        if not res.directions:
            how["pre-filter"] += 1
            continue
        d = res.directions[-1]
        how[("rotation" if d.rotation_deg >= proto.max_rotation_deg else "translation")
            + f" by {d.time_s:.1f} s"] += 1
    print(f"  of the {len(held)} held until a push: {dict(how)}")
    for s in [float(x) for x in args.squeeze.split(",") if x.strip()]:
        ok = sum(proto.run(*scenes.get(r), squeeze_scaled(r, s)).success for r in held)
        print(f"  squeeze x{s:g}: {ok} of {len(held)} hold")
    scenes.close()
    if held and args.kp.strip():
        kp, kd = uniform_gains(held[0].hand)
        for k in [float(x) for x in args.kp.split(",") if x.strip()]:
            stiff = FCProtocol(physics_settings=PhysicsSettings(joint_kp=kp * k, joint_kd=kd * k))
            sc = SceneCache("mujoco", stiff.physics, lambda name: dataset_object(store, name))
            ok = sum(stiff.run(*sc.get(r), squeeze_scaled(r, 1.0 / k)).success for r in held)
            sc.close()
            print(f"  joints x{k:g} as stiff, same squeeze force: {ok} of {len(held)} hold")


if __name__ == "__main__":
    main()
