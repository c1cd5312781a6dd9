"""MuJoCo ``fc`` success of optimised grasps from the full sampler chain (f_config -> AC-Sampler ->
Tax-DFCSampler -> optimise -> derive_states), before any filtering, on LEAP (or ``HAND``). Fixed seeds per
(object, type).

    OBJS=bottle_001,mug_000 TYPES='[1,3,7,9,11,12,14,16,19,27,32]' B=4 python benchmarks/diagnostics/bench_datagen_fc.py
    OC='dict(steps=200)' SC='dict(squeeze_mode="depth")' ...   # OptimConfig / StatesConfig overrides
    HAND=leap_hifi ...                                            # another registered hand (default leap)
    HS='dict(edge_spacing=0.004)' ...                             # the hand annotation's surface_samples

The optimiser runs with what ``omnidex generate`` uses for the hand (``pipeline.optim_config``: ``OC`` over the hand
annotation's ``datagen`` weights over the defaults; LEAP: ``normal`` 5 and 30 for pad types, DLR-HIT II:
``finger`` 1000). ``OC='dict(weights_by_opposition=dict(pad=dict(normal=30)))'`` sets a weight per opposition.
The states likewise (``pipeline.states_config``: ``SC`` over the annotation's ``datagen.states``), e.g.
``SC='dict(squeeze_force_by_opposition=dict(pad=4))'``.

Per row: fc successes, one char per grasp ('.' held, 'P' pregrasp prefilter failed, else the first failing
direction), mean optimised penetration (hand samples in the object SDF), mean |sdf| per designated region and
how many grasps realise the intended fingers.
At the end: MuJoCo's contact depth at the grasp state, how many failures already moved the object past the
protocol's limits during pregrasp -> grasp -> squeeze (before any disturbance), and success by the grasps'
friction-cone wrench residual (``energies["wrench"]``).
"""

from __future__ import annotations

import os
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
from omnidex_core.datagen.hand_settings import optim_config, states_config  # noqa: E402
from omnidex_core.datagen.semantics import realised_semantics  # noqa: E402
from omnidex_core.datagen.states import derive_states  # noqa: E402
from omnidex_core.plugins import registry  # noqa: E402
from omnidex_core.sim import GraspStates, HandPose, SimScene, get_protocol  # noqa: E402
from omnidex_core.taxonomy import get_grasp_type  # noqa: E402


def main() -> None:
    hand = registry().create("hands", os.environ.get("HAND", "leap"))
    if os.environ.get("HS"):  # the hand annotation's surface_samples, e.g. HS='dict(edge_spacing=0.004)'
        n_area = hand.n_surface_samples
        hand = hand.with_annotation(surface_samples=eval(os.environ["HS"]))
        print(f"hand surface samples: {n_area} -> {hand.n_surface_samples} (HS={os.environ['HS']})")
    lib = registry().create("objects", "builtin")
    objs = os.environ.get("OBJS", "bottle_001,mug_000").split(",")
    types = eval(os.environ.get("TYPES", "[1,3,7,9,11,12,14,16,19,27,32]"))
    B = int(os.environ.get("B", 4))
    oc, sc = eval(os.environ.get("OC", "{}")), eval(os.environ.get("SC", "{}"))
    optim, states_cfg = optim_config(oc, hand), states_config(sc, hand)
    proto = get_protocol("fc")
    tot = ok = match = 0
    pens: list[float] = []
    t_opt = 0.0
    mj_depth: list[float] = []
    squeeze_moved = squeeze_shifted = fails = 0
    by_residual: list[tuple[float, bool]] = []
    by_opp: dict[str, list[tuple[bool, bool]]] = {}
    for on in objs:
        asset = lib.load(on)
        scene = SimScene(hand, asset.name, asset.convex_pieces(), proto.physics)
        geom = object_geometry(asset, optim.n_object_points)
        backend = registry().create("sims", "mujoco")
        backend.load(scene)
        for tid in types:
            rng = np.random.default_rng(zlib.crc32(f"{on}{tid}".encode()))
            try:
                cfg = f_config(get_grasp_type(tid), hand, asset, rng)
                contacts = sample_primary_contacts(asset, cfg, B, rng)
                init = sample_initial_poses(hand, asset, cfg, contacts, rng, batch=B)
            except Exception:  # type not applicable to this object
                continue
            t0 = time.perf_counter()
            res = optimise(hand, asset, init, optim, geom)
            t_opt += time.perf_counter() - t0
            batch = derive_states(hand, asset, res, states_cfg)
            sem = realised_semantics(hand, asset, batch)
            marks = []
            row_match = 0
            for i in range(batch.grasp.shape[0]):
                states = GraspStates(*(HandPose.from_qpos(x[i].numpy()) for x in
                                       (batch.pregrasp, batch.grasp, batch.squeeze)))
                r = proto.run(backend, scene, states)
                ok += r.success
                mj_depth.append(r.penetration_grasp.hand_object if r.penetration_grasp else float("nan"))
                if "wrench" in res.energies:
                    by_residual.append((float(res.energies["wrench"][i]), bool(r.success)))
                if not r.success and r.prefilter_passed:  # replay the closing alone: did it move the object?
                    fails += 1
                    start = proto.close(backend, states)
                    now = backend.object_pose()
                    squeeze_moved += proto.moved_too_far(start, now)
                    squeeze_shifted += proto.model_copy(update=dict(max_translation_m=0.01, max_rotation_deg=10.0)
                                                        ).moved_too_far(start, now)
                fm = set(sem.contact_fingers[i]) == set(cfg.active_fingers)
                match += fm
                row_match += fm
                by_opp.setdefault(cfg.opposition, []).append((bool(r.success), bool(fm)))
                marks.append("P" if not r.prefilter_passed else "." if r.success else r.directions[-1].direction)
            tot += len(marks)
            e = res.energies
            pens += e["pen_depth"].tolist()
            print(f"{on:16s} {cfg.feix_name:22s} fc {marks.count('.')}/{len(marks)} {''.join(marks):10s} "
                  f"pen {1000 * e['pen_depth'].mean():.2f} mm  touch/region "
                  f"{1000 * (e['touch'] / len(init.target_regions)).mean():.1f} mm  fingers {row_match}/{len(marks)}",
                  flush=True)
        backend.close()
    print(f"TOTAL fc {ok}/{tot} = {ok / max(tot, 1):.2f}  mean pen {1000 * np.mean(pens):.3f} mm  "
          f"realised fingers == intended {match / max(tot, 1):.2f}  optimise {1000 * t_opt / max(tot, 1):.0f} ms/grasp "
          f"(batches of {B})")
    print("by opposition: " + "  ".join(
        f"{o} fc {sum(s for s, _ in v)}/{len(v)} fingers {sum(f for _, f in v)} (held {sum(f for s, f in v if s)}"
        f"/{sum(s for s, _ in v)})" for o, v in sorted(by_opp.items())))
    print(f"MuJoCo contact depth at the grasp state: mean {1000 * np.nanmean(mj_depth):.2f} mm; failures whose "
          f"closing alone (no disturbance) moved the object > 1 cm or > 10 deg: {squeeze_shifted}/{fails}, past the "
          f"limits (5 cm / 15 deg): {squeeze_moved}/{fails}")
    if by_residual:
        res_arr = np.array(by_residual)
        bins = [0, 1e-4, 1e-3, 1e-2, 1e-1, 1.01]
        print("success by wrench residual: " + "  ".join(
            f"[{lo:g},{hi:g}) {int(m.sum())}: {res_arr[m, 1].mean():.2f}" for lo, hi in zip(bins, bins[1:])
            for m in [(res_arr[:, 0] >= lo) & (res_arr[:, 0] < hi)] if m.any()))


if __name__ == "__main__":
    main()
