"""What the fc test does to the grasps of a dataset's pinch and side types: a fixed random sample of N failing and
N holding grasps (by the dataset's stored MuJoCo fc verdicts) rerun in MuJoCo under variants of the physics that a
generator cannot change, to tell which property of the contact the failures lack. Diagnostic only: the fc
protocol's constants stay the benchmark's.

    python benchmarks/diagnostics/diag_fc_pinch.py DATASET [--types 8,9,20,23,24] [--n 30] [--seed 0]
        [--trace] [--kp 0.5,3,10] [--friction 0.6:0.02,1.5:0.02,0.6:0.2,1.5:0.2]

``--trace``: the object's displacement from its pose at the pregrasp reset (rotation in degrees, translation in mm)
at the end of the approach (pregrasp -> grasp), of the squeeze (grasp -> squeeze) and 1 s later without any push,
and how many hand links touch the object (within 0.5 mm) after the approach and after the squeeze, medians per
group. ``--kp S``: every joint S times stiffer (and damped) with the squeeze's joint offset divided by S, so the
fingers press with the same force as stiff or soft springs. ``--friction T:R``: tangential and torsional friction
of every contact instead of the protocol's 0.6 / 0.02. Each variant prints how many of the failing and of the
holding grasps hold under it.
"""

from __future__ import annotations

import argparse
import glob
import statistics
from pathlib import Path

import numpy as np


def load_records(run: str, keep=lambda row: True):
    """The dataset's grasp records (those the row filter keeps and that have a stored MuJoCo fc verdict) and the
    verdicts by grasp id."""
    import pyarrow.parquet as pq

    from omnidex_core.dataset.records import GraspRecord

    verdict = {r["grasp_id"]: bool(r["success"])
               for f in glob.glob(str(Path(run) / "validation.mujoco.fc" / "*.parquet"))
               for r in pq.read_table(f, columns=["grasp_id", "success"]).to_pylist()}
    recs = [GraspRecord.from_row(r) for f in sorted(glob.glob(str(Path(run) / "grasps" / "*.parquet")))
            for r in pq.read_table(f).to_pylist() if r["grasp_id"] in verdict and keep(r)]
    return recs, verdict


def _sample(run: str, types: set[int], n: int, seed: int):
    recs, verdict = load_records(run, lambda row: row["feix_id"] in types)
    fail = [r for r in recs if not verdict[r.grasp_id]]
    hold = [r for r in recs if verdict[r.grasp_id]]
    rng = np.random.default_rng(seed)
    k = min(n, len(fail), len(hold))
    pick = (lambda rs: [rs[i] for i in sorted(rng.choice(len(rs), k, replace=False))])
    return pick(fail), pick(hold)


def _holds(run: str, groups, protocol, states_of=lambda r: r.states()) -> list[int]:
    from omnidex_core.dataset.store import DatasetStore
    from omnidex_core.sim.validate import SceneCache, dataset_object

    store = DatasetStore.open(run)
    scenes = SceneCache("mujoco", protocol.physics, lambda name: dataset_object(store, name))
    try:
        out = []
        for group in groups:
            ok = 0
            for r in group:
                backend, scene = scenes.get(r)
                ok += bool(protocol.run(backend, scene, states_of(r)).success)
            out.append(ok)
        return out
    finally:
        scenes.close()


def squeeze_scaled(r, scale: float):
    """A grasp record's states with the squeeze's joint offsets from the grasp times ``scale`` (the wrist as
    stored)."""
    from omnidex_core.sim.types import GraspStates, HandPose

    g, s = np.asarray(r.grasp_qpos), np.asarray(r.squeeze_qpos)
    st = r.states()
    return GraspStates(st.pregrasp, st.grasp, HandPose.from_qpos(np.concatenate([s[:7], g[7:] + (s[7:] - g[7:])
                                                                                 * scale]).tolist()))


def uniform_gains(hand_name: str) -> tuple[float, float]:
    """The hand's one (kp, kd) for every joint; exits naming the hand when its joints' gains differ (the stiffness
    override, PhysicsSettings.joint_kp, sets one value for every joint)."""
    from omnidex_core.plugins import registry

    hand = registry().shared("hands", hand_name)
    gains = {(g.kp, g.kd) for g in (hand.annotation.gains_for(j) for j in hand.joint_names)}
    if len(gains) != 1:
        raise SystemExit(f"--kp: hand {hand_name!r} has per-joint gains {sorted(gains)}; the override "
                         "(PhysicsSettings.joint_kp) sets one value for every joint")
    (kp, kd), = gains
    return kp, kd


def _trace(run: str, groups, protocol) -> None:
    from omnidex_core.dataset.store import DatasetStore
    from omnidex_core.sim.protocols import displacement
    from omnidex_core.sim.validate import SceneCache, dataset_object

    store = DatasetStore.open(run)
    scenes = SceneCache("mujoco", protocol.physics, lambda name: dataset_object(store, name))
    touching = (lambda b: len({c.hand_link for c in b.contacts(0.0005) if c.other == "object"}))
    try:
        for label, group in zip(("failing", "holding"), groups):
            rows = []
            for r in group:
                backend, _ = scenes.get(r)
                g = r.states()
                start = protocol.approach(backend, g)
                a, na = displacement(start, backend.object_pose()), touching(backend)
                protocol.squeeze(backend, g)
                b, nb = displacement(start, backend.object_pose()), touching(backend)
                backend.step(int(round(1.0 / protocol.physics.timestep)))
                c = displacement(start, backend.object_pose())
                rows.append((a, b, c, na, nb))
            med = statistics.median
            rot = [round(med(x[k][1] for x in rows), 1) for k in range(3)]
            mm = [round(1000 * med(x[k][0] for x in rows), 1) for k in range(3)]
            print(f"{label} ({len(rows)}): rotation deg approach / squeeze / +1 s {rot}, translation mm {mm}; links "
                  f"touching after the approach {med(x[3] for x in rows)}, after the squeeze {med(x[4] for x in rows)}")
    finally:
        scenes.close()


def main() -> None:
    import torch

    from omnidex_core.sim import FCProtocol
    from omnidex_core.sim.backend import PhysicsSettings

    torch.set_num_threads(1)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--types", default="8,9,20,23,24", help="Feix ids (default: the two-contact pinch and side types)")
    ap.add_argument("--n", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--trace", action="store_true")
    ap.add_argument("--kp", default="", help="stiffness scales, e.g. 0.5,3,10")
    ap.add_argument("--friction", default="", help="tangential:torsional pairs, e.g. 1.5:0.02,0.6:0.2")
    args = ap.parse_args()
    groups = _sample(args.run, {int(t) for t in args.types.split(",")}, args.n, args.seed)
    n = len(groups[0])
    print(f"{args.run}: {n} failing and {n} holding grasps of types {args.types} (seed {args.seed})")
    base = FCProtocol()
    if args.trace:
        _trace(args.run, groups, base)
    fails, holds = _holds(args.run, groups, base)
    print(f"the protocol: failing {fails}/{n} hold, holding {holds}/{n}")
    scales = [float(x) for x in args.kp.split(",") if x.strip()]
    if scales:
        kp, kd = uniform_gains(groups[0][0].hand)
    for s in scales:
        settings = PhysicsSettings(joint_kp=kp * s, joint_kd=kd * s)
        fails, holds = _holds(args.run, groups, FCProtocol(physics_settings=settings),
                              lambda r, s=s: squeeze_scaled(r, 1.0 / s))
        print(f"joints x{s:g} as stiff, same squeeze force: failing {fails}/{n} hold, holding {holds}/{n}")
    for pair in [p for p in args.friction.split(",") if p.strip()]:
        t, r = (float(v) for v in pair.split(":"))
        fails, holds = _holds(args.run, groups, FCProtocol(physics_settings=PhysicsSettings(friction=(t, r))))
        print(f"friction {t:g} / torsional {r:g}: failing {fails}/{n} hold, holding {holds}/{n}")


if __name__ == "__main__":
    main()
