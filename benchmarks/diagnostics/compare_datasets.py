"""Paired comparison of two datasets generated from the same job (same objects, types, seeds), by grasp id.

    python benchmarks/diagnostics/compare_datasets.py DATASET DATASET [--sim mujoco] [--protocol fc]

Prints, over the grasp ids both datasets hold: each one's success rate, how many grasps the second gains and
loses against the first, the same for the affordance match of all grasps, how many stored grasp states differ
(e.g. the ones a physics settle changed), per opposition (pad / side / palm) the realised fingers, affordance
match, success and the simulator's hand-hand penetration at the grasp state (palm types: also palm contact),
the grasps whose pregrasp the simulator finds inside the object (>= 0.5 mm) and how often they hold, those
failing the protocol's pre-filter (pregrasp penetration > 1 cm, hand-object or hand-hand), and the
realised fingers / affordance match of each one's kept grasps. This is where the README's "N gained,
M lost" figures come from.

``--by-part`` adds, for each dataset, per (object, intended part): the grasps planned on it, the share of them
whose vote went to it and the votes it got (``--by-part OBJECT``: that object, per part and grasp type). Parts
planned differently (``--part-plan``) are compared this way, not by grasp id.
"""

from __future__ import annotations

import argparse

import numpy as np

from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, validation_table


PREGRASP_INSIDE_M = 5e-4


def _load(path: str, sim: str, protocol: str) -> dict[str, dict]:
    store = DatasetStore.open(path)
    grasps = {g["grasp_id"]: g for g in store.read(GRASPS_TABLE).to_pylist()}
    val = store.read(validation_table(sim, protocol)).to_pydict()
    none = [None] * len(val["grasp_id"])
    hand_hand = val.get("pen_grasp_hand_hand_m", none)
    pregrasp = val.get("pen_pregrasp_hand_object_m", none)
    pregrasp_self = val.get("pen_pregrasp_hand_hand_m", none)
    prefilter = val.get("prefilter_passed", [True] * len(val["grasp_id"]))
    for gid, ok, hh, pre, pre_hh, passed in zip(val["grasp_id"], val["success"], hand_hand, pregrasp, pregrasp_self,
                                                prefilter):
        if gid in grasps:
            grasps[gid]["success"] = bool(ok)
            grasps[gid]["hand_hand_m"] = hh
            grasps[gid]["pregrasp_depth_m"] = pre
            grasps[gid]["pregrasp_self_m"] = pre_hh
            grasps[gid]["prefilter_passed"] = bool(passed)
    return {k: g for k, g in grasps.items() if "success" in g}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("first")
    ap.add_argument("second")
    ap.add_argument("--sim", default="mujoco")
    ap.add_argument("--protocol", default="fc")
    ap.add_argument("--by-part", nargs="?", const="", default=None, metavar="OBJECT")
    a = ap.parse_args()
    A, B = _load(a.first, a.sim, a.protocol), _load(a.second, a.sim, a.protocol)
    ids = sorted(set(A) & set(B))
    if not ids:
        raise SystemExit("the datasets share no validated grasp id")
    sa = np.array([A[i]["success"] for i in ids])
    sb = np.array([B[i]["success"] for i in ids])
    changed = sum(not np.allclose(A[i]["grasp_qpos"], B[i]["grasp_qpos"]) for i in ids)
    print(f"{len(ids)} shared grasps ({len(A)} / {len(B)} validated); stored grasp states differ for {changed}")
    print(f"success: {sa.mean():.1%} -> {sb.mean():.1%}  ({int((~sa & sb).sum())} gained, "
          f"{int((sa & ~sb).sum())} lost)")
    fa = np.array([bool(A[i]["affordance_match"]) for i in ids])
    fb = np.array([bool(B[i]["affordance_match"]) for i in ids])
    print(f"affordance match (all grasps): {fa.mean():.1%} -> {fb.mean():.1%}  ({int((~fa & fb).sum())} gained, "
          f"{int((fa & ~fb).sum())} lost)")
    for opp in ("pad", "side", "palm"):  # per opposition (the palm and finger terms act on palm types only)
        sel = [i for i in ids if A[i].get("opposition") == opp]
        if not sel:
            continue
        rate = lambda d, key: np.mean([bool(d[i][key]) for i in sel])  # noqa: E731
        depth = lambda d: np.mean([d[i]["hand_hand_m"] or 0.0 for i in sel]) * 1e3  # noqa: E731
        palm = (f"palm contact {rate(A, 'palm_contact'):.1%} -> {rate(B, 'palm_contact'):.1%}, "
                if opp == "palm" else "")
        print(f"{opp} types ({len(sel)} grasps): {palm}realised fingers {rate(A, 'fingers_match'):.1%} -> "
              f"{rate(B, 'fingers_match'):.1%}, affordance {rate(A, 'affordance_match'):.1%} -> "
              f"{rate(B, 'affordance_match'):.1%}, success {rate(A, 'success'):.1%} -> {rate(B, 'success'):.1%}, "
              f"hand-hand penetration at the grasp state {depth(A):.2f} -> {depth(B):.2f} mm (mean)")
    for name, d in (("first", A), ("second", B)):  # the fc test starts at the pregrasp: inside the object there
        inside = np.array([(d[i]["pregrasp_depth_m"] or 0.0) >= PREGRASP_INSIDE_M for i in ids])
        ok = np.array([d[i]["success"] for i in ids])
        if inside.any():
            print(f"{name}: pregrasp inside the object (simulator depth >= {PREGRASP_INSIDE_M * 1e3:.1f} mm) "
                  f"{int(inside.sum())} grasps ({inside.mean():.1%}), success {ok[inside].mean():.1%} "
                  f"(the others {ok[~inside].mean():.1%})")
    for name, d in (("first", A), ("second", B)):  # the protocol's pre-filter (1 cm at the pregrasp)
        failed = [i for i in ids if not d[i]["prefilter_passed"]]
        if failed:
            selfp = sum((d[i]["pregrasp_self_m"] or 0.0) > (d[i]["pregrasp_depth_m"] or 0.0) for i in failed)
            print(f"{name}: pregrasp pre-filter failed for {len(failed)} grasps ({len(failed) / len(ids):.1%}; "
                  f"deepest hand-hand rather than hand-object: {selfp})")
    for name, d, s in (("first", A, sa), ("second", B, sb)):
        kept = [d[i] for i, ok in zip(ids, s) if ok]
        if kept:
            fm = np.mean([bool(g["fingers_match"]) for g in kept])
            am = np.mean([bool(g["affordance_match"]) for g in kept])
            print(f"{name}: kept {len(kept)}, realised fingers {fm:.1%}, affordance {am:.1%}")
    if a.by_part is not None:
        for name, d in (("first", A), ("second", B)):
            print(f"{name}: intended part -> grasps planned, realised, votes received"
                  + (f" ({a.by_part}, by type)" if a.by_part else ""))
            for line in _by_part(list(d.values()), a.by_part):
                print("  " + line)


def _by_part(grasps: list[dict], obj: str) -> list[str]:
    rows = [g for g in grasps if not obj or g["object"] == obj]
    keys = sorted({(g["object"], g["intended_part"]) for g in rows})
    out = []
    for o, p in keys:
        on = [g for g in rows if g["object"] == o and g["intended_part"] == p]
        votes = sum(g["object"] == o and g["affordance_vote"] == p for g in rows)
        out.append(f"{o} {p}: {len(on)}, {np.mean([bool(g['affordance_match']) for g in on]):.0%}, {votes}")
        if obj:
            for t in sorted({g["feix_id"] for g in on}):
                tg = [g for g in on if g["feix_id"] == t]
                out.append(f"    type {t} {tg[0]['feix_name']}: {len(tg)}, "
                           f"{np.mean([bool(g['affordance_match']) for g in tg]):.0%}")
    return out


if __name__ == "__main__":
    main()
