"""Evaluate a GraspNet checkpoint on held-out objects, beside its baselines (the paper's table "Semantic
information-guided grasping generation").

    omnidex graspnet eval CKPT --data DATA [--objects a,b] [--rows 40] [--skip-rows 0] [--n 4] [--refine 600]
                                  [--candidates 4] [--critic F] [--json]

Trials: each evaluated row of ``DATA``'s test split (a validated grasp on a held-out object, its instruction the
first of its descriptions) asks each method for ``n`` grasps on a fresh partial cloud of the object:

``graspnet``   the checkpoint with the instruction (classifier-free guidance);
``no_text``    the same network with the null text (no language);
``retrieval``  the training grasps of the ``n`` training instructions nearest the instruction (MiniLM cosine),
               moved onto the object (wrist offset from the object's bounding-box centre kept; GraspGPT-like);
``datagen``    DataGen's optimiser from scratch with the same semantics: every grasp the source dataset planned
               on the evaluated objects (validated or not), its intended fingers, part and type; measured from the
               dataset's own tables (no new optimisation).

The learned methods get the same ``--refine`` steps of DataGen's optimiser from their grasps, then DataGen's
pregrasp and squeeze (``infer.refine`` -> ``refine.optimise_from``): under the grasp type and part the instruction
names for ``graspnet`` and ``retrieval``; ``no_text`` has no instruction, so each of its grasps is refined as the
type and part it realises. With ``--candidates k`` (> 1) each learned method draws ``k * n`` grasps (``retrieval``:
the ``k * n`` nearest instructions' grasps), refines them all and keeps the ``n`` the grasp critic
(``critic.py``) rates likeliest to hold (``infer.refine_ranked``); the time per grasp counts all ``k``. Per
method:
GSR (fc protocol in the simulator), ACC_FC (realised contact fingers = the instructed set), ACC_GT (the
Reasoner's classifier on the realised grasp gives the instructed Feix type), ACC_FA (the affordance vote is the
instructed part), mean penetration (mm), diversity (mean pairwise distance of the normalised poses of one
condition's grasps), the accuracies over all trials and over the successful ones, and GSR by the number of
instructed contact fingers.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch

from ..errors import GraspNetError
from ..stats import wilson
from . import GUIDANCE, SAMPLER_STEPS
from .data import load_data
from .pose import DecodedGrasps, PoseCodec

__all__ = ["evaluate", "summarise", "pick_rows", "METHODS", "format_table", "markdown_table"]

METHODS = ("graspnet", "no_text", "retrieval", "datagen")


def _bucket(n: int) -> str:
    return "4+" if n >= 4 else str(n)


def summarise(trials: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Rates of a list of trial dicts (success, fc, gt, fa, penetration_mm, n_fingers)."""
    n = len(trials)
    if not n:
        return {"trials": 0}
    ok = [t for t in trials if t["success"]]

    def rate(ts, key):
        vals = [t[key] for t in ts if t.get(key) is not None]
        return float(np.mean(vals)) if vals else None

    pen = [t["penetration_mm"] for t in trials if t.get("penetration_mm") is not None]
    by = {}
    for b in sorted({_bucket(t["n_fingers"]) for t in trials}):
        ts = [t for t in trials if _bucket(t["n_fingers"]) == b]
        by[b] = {"trials": len(ts), "gsr": float(np.mean([t["success"] for t in ts]))}
    return {"trials": n, "successful": len(ok), "gsr": len(ok) / n, "gsr_ci95": list(wilson(len(ok), n)),
            "acc_fc": rate(trials, "fc"), "acc_gt": rate(trials, "gt"), "acc_fa": rate(trials, "fa"),
            "acc_fc_success": rate(ok, "fc"), "acc_gt_success": rate(ok, "gt"), "acc_fa_success": rate(ok, "fa"),
            "penetration_mm": float(np.mean(pen)) if pen else None, "gsr_by_fingers": by}


def _diversity(codec: PoseCodec, g: DecodedGrasps) -> float | None:
    if len(g.grasp) < 2:
        return None
    x = codec.encode(g.pregrasp, g.grasp, g.squeeze, torch.zeros(len(g.grasp), 3, dtype=g.grasp.dtype))
    x = x[:, :codec.slices["joints"].stop]  # the grasp itself: translation, rotation, joints
    d = torch.cdist(x, x)
    return float(d.sum() / (len(x) * (len(x) - 1)))


def _trials(hand, asset, states: DecodedGrasps, row, sem, verdicts, classify) -> list[dict[str, Any]]:
    out = []
    want_f = set(row["contact_fingers"])
    labels = classify(hand, asset, states.grasp.tolist()) if row["feix_id"] >= 0 else None
    for i in range(len(states.grasp)):
        gt = None if labels is None else bool(labels[i].feix_id == row["feix_id"])
        pen = sem[i]["penetration_m"]
        out.append({"object": row["object"], "grasp_id": row["grasp_id"], "success": bool(verdicts[i]["success"]),
                    "fc": set(sem[i]["contact_fingers"]) == want_f, "gt": gt,
                    "fa": (sem[i]["part"] == row["part"]) if row["part"] else None,
                    "penetration_mm": None if pen is None else 1000 * pen, "n_fingers": int(row["n_fingers"])})
    return out


def _align(train_rows, train_centres: dict[str, np.ndarray], centre: np.ndarray) -> DecodedGrasps:
    """Training grasps moved so their wrist keeps its offset from the object's bounding-box centre."""
    states = []
    for col in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
        q = torch.as_tensor(np.stack([np.asarray(r[col], np.float64) for r in train_rows]))
        shift = torch.as_tensor(np.stack([centre - train_centres[r["object"]] for r in train_rows]))
        q[:, :3] = q[:, :3] + shift
        states.append(q)
    return DecodedGrasps(*states)


def pick_rows(n_test: int, rows: int, seed: int, skip_rows: int = 0) -> np.ndarray:
    """The evaluated test rows, sorted: the seeded order's first ``rows`` (all with ``rows`` 0) after its first
    ``skip_rows`` (the ones ``rows=skip_rows`` evaluates), so tuning rows stay apart from an evaluation's."""
    if skip_rows >= n_test:
        raise GraspNetError(f"--skip-rows {skip_rows}: the test split has only {n_test} rows")
    order = np.random.default_rng(seed).permutation(n_test)
    return np.sort(order[skip_rows:skip_rows + rows if rows else None])


def _bbox_centre(asset) -> np.ndarray:
    lo, hi = asset.bounds
    return (np.asarray(lo) + np.asarray(hi)) / 2


def evaluate(ckpt: str | Path, data_dir: str | Path | None = None, *, objects: Sequence[str] | None = None,
             rows: int = 40, n: int = 4, refine_steps: int | None = None, sim: str = "mujoco", seed: int = 0,
             steps: int = SAMPLER_STEPS, guidance: float = GUIDANCE, methods: Sequence[str] = METHODS,
             candidates: int = 1, critic: str | Path | None = None, skip_rows: int = 0,
             progress: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    from ..dataset import DatasetStore
    from ..plugins import registry
    from ..sim.validate import dataset_object
    from .infer import generate, instructed_fingers, object_cloud, realised, refine, refine_ranked, validate
    from . import REFINE_STEPS
    from .train import load_checkpoint

    refine_steps = REFINE_STEPS if refine_steps is None else refine_steps

    unknown = sorted(set(methods) - set(METHODS))
    if unknown:
        raise GraspNetError(f"--methods: unknown {', '.join(unknown)}; choose from {', '.join(METHODS)}")
    if candidates < 1:
        raise GraspNetError(f"--candidates {candidates}: give 1 or more")
    if skip_rows < 0:
        raise GraspNetError(f"--skip-rows {skip_rows}: give 0 or more")
    if candidates > 1 and refine_steps <= 0:
        raise GraspNetError("--candidates > 1 ranks refined grasps: give --refine > 0 (or --candidates 1)")
    model, codec, info = load_checkpoint(ckpt)
    hand = registry().create("hands", model.cfg.hand)
    grasp_critic = None
    if candidates > 1:
        from .critic import default_critic, load_critic

        grasp_critic = load_critic(critic or default_critic(hand.name), hand=hand.name)[0]
    data_dir = data_dir or info.get("data_dir")
    if not data_dir:
        raise GraspNetError(f"{ckpt}: the checkpoint names no data directory; give --data")
    data = load_data(data_dir)
    test = data.split("test")
    objects = list(objects) if objects else sorted(set(test["object"]))
    trained = set(data.meta["objects"].get("train", []))
    seen = sorted(set(objects) & trained)
    if seen:
        raise GraspNetError(f"--objects: {', '.join(seen)} were trained on; evaluate on held-out objects "
                            f"({', '.join(sorted(set(data.grasps['object']) - trained)) or 'none in the data'})")
    test = test[test["object"].isin(objects)].reset_index(drop=True)
    missing = sorted(set(objects) - set(test["object"]))
    if missing:
        raise GraspNetError(f"--objects: no test rows for {', '.join(missing)} in {data_dir}")
    stores = {p: DatasetStore.open(p) for p in set(data.grasps["dataset"])}
    assets = {o: dataset_object(stores[test.loc[test["object"] == o, "dataset"].iloc[0]], o) for o in objects}
    test = test.iloc[pick_rows(len(test), rows, seed, skip_rows)].reset_index(drop=True)
    from ..reasoner import classify_states as classify  # ACC_GT: the Reasoner's type classifier

    train_df = data.split("train")
    trials: dict[str, list] = {m: [] for m in methods}
    diversity: dict[str, list] = {m: [] for m in methods if m != "datagen"}
    seconds: dict[str, float] = {m: 0.0 for m in methods}
    if "retrieval" in methods:
        texts = [ins for ins in train_df["instructions"]]
        flat = [(i, t) for i, ts in enumerate(texts) for t in ts]
        bank = model.text.encode([t for _, t in flat]).pooled
        bank_rows = [i for i, _ in flat]
        train_centres = {o: _bbox_centre(dataset_object(stores[train_df.loc[train_df["object"] == o, "dataset"]
                                                               .iloc[0]], o)) for o in set(train_df["object"])}
    total = len(test) * len([m for m in methods if m != "datagen"])
    done = 0
    for ri, row in test.iterrows():
        asset = assets[row["object"]]
        cloud = object_cloud(asset, seed=seed * 7919 + ri)
        text = row["instructions"][0]
        for m in methods:
            if m == "datagen":
                continue
            t0 = time.perf_counter()
            k = n * candidates
            if m in ("graspnet", "no_text"):
                st = generate(model, codec, cloud, text if m == "graspnet" else None, k, steps=steps,
                              guidance=guidance, seed=seed * 1009 + ri)
            else:
                q = model.text.encode([text]).pooled
                order = torch.argsort(bank @ q[0], descending=True).tolist()
                chosen: list[int] = []
                for j in order:
                    if bank_rows[j] not in chosen:
                        chosen.append(bank_rows[j])
                    if len(chosen) == k:
                        break
                st = _align([train_df.iloc[j] for j in chosen], train_centres, _bbox_centre(asset))
            if grasp_critic is not None:
                st, _ = refine_ranked(hand, st, asset=asset, critic=grasp_critic, keep=n,
                                      text=None if m == "no_text" else text, steps=refine_steps,
                                      seed=seed * 1009 + ri)
            else:
                st = refine(hand, st, cloud=cloud, asset=asset, text=None if m == "no_text" else text,
                            fingers=instructed_fingers(text, hand.fingers) or None, steps=refine_steps,
                            seed=seed * 1009 + ri)
            seconds[m] += time.perf_counter() - t0
            sem = realised(hand, st.grasp, asset=asset)
            verdicts = validate(hand.name, asset, st, sim=sim)
            trials[m] += _trials(hand, asset, st, row, sem, verdicts, classify)
            diversity[m].append(_diversity(codec, st))
            done += 1
            if progress:
                progress(done, total)
    if "datagen" in methods:
        trials["datagen"] = _datagen_trials(stores, objects, hand, assets, classify, sim)
    out = {"schema": 1, "checkpoint": str(ckpt), "hand": hand.name, "data": str(data_dir), "objects": objects,
           "rows": len(test), "skip_rows": skip_rows, "n": n, "candidates": candidates, "refine_steps": refine_steps, "sim": sim,
           "sampler_steps": steps,
           "guidance": guidance, "methods": {}}
    for m in methods:
        s = summarise(trials[m])
        if m in diversity:
            vals = [v for v in diversity[m] if v is not None]
            s["diversity"] = float(np.mean(vals)) if vals else None
            s["seconds_per_grasp"] = seconds[m] / max(1, len(trials[m]))
        out["methods"][m] = s
    return out


def _datagen_trials(stores, objects, hand, assets, classify, sim: str) -> list[dict[str, Any]]:
    """Every grasp the source datasets planned on ``objects``: the DataGen row of the table."""
    out = []
    for store in stores.values():
        g = store.read("grasps").to_pandas()
        vt = f"validation.{sim}.fc"
        if vt not in store.tables():
            continue
        v = store.read(vt, columns=["grasp_id", "success"]).to_pandas()
        ok = dict(zip(v["grasp_id"], v["success"].fillna(False).astype(bool)))
        g = g[g["object"].isin(objects) & g["grasp_id"].isin(ok)]
        recs = g.to_dict("records")
        realised_type: dict[str, int | None] = {}  # grasp_id -> the classifier's Feix type, one batch per object
        for obj in sorted({r["object"] for r in recs}):
            rows = [r for r in recs if r["object"] == obj and r.get("feix_id") is not None]
            for r, lab in zip(rows, classify(hand, assets[obj], [list(r["grasp_qpos"]) for r in rows])):
                realised_type[r["grasp_id"]] = lab.feix_id
        for r in recs:
            want = list(r["intended_fingers"])
            gt = None
            if r.get("feix_id") is not None:
                gt = bool(realised_type[r["grasp_id"]] == int(r["feix_id"]))
            pen = r.get("max_penetration_m")
            out.append({"object": r["object"], "grasp_id": r["grasp_id"], "success": bool(ok[r["grasp_id"]]),
                        "fc": set(r["contact_fingers"]) == set(want), "gt": gt,
                        "fa": (r["affordance_vote"] == r["intended_part"]) if r["intended_part"] else None,
                        "penetration_mm": None if pen is None or pen != pen else 1000 * pen,
                        "n_fingers": len(want)})
    return out


_COLS = [("GSR", "gsr"), ("GSR 95 %", "gsr_ci95"), ("ACC_FC", "acc_fc"), ("ACC_GT", "acc_gt"),
         ("ACC_FA", "acc_fa"), ("FC|ok", "acc_fc_success"), ("GT|ok", "acc_gt_success"), ("FA|ok", "acc_fa_success"),
         ("pen mm", "penetration_mm"), ("diversity", "diversity")]


def _fmt(v, key: str) -> str:
    if v is None:
        return "–"
    if key == "gsr_ci95":
        return f"{v[0]:.2f}-{v[1]:.2f}"
    return f"{v:.1f}" if key == "penetration_mm" else f"{v:.2f}" if key == "diversity" else f"{v:.3f}"


def format_table(result: dict[str, Any]):
    from rich.table import Table

    t = Table(title=f"GraspNet on {', '.join(result['objects'])} ({result['rows']} instructions x {result['n']})")
    t.add_column("method")
    t.add_column("trials")
    for name, _ in _COLS:
        t.add_column(name)
    buckets = sorted({b for s in result["methods"].values() for b in s.get("gsr_by_fingers", {})})
    for b in buckets:
        t.add_column(f"GSR {b}f")
    for m, s in result["methods"].items():
        by = s.get("gsr_by_fingers", {})
        t.add_row(m, str(s.get("trials", 0)), *[_fmt(s.get(k), k) for _, k in _COLS],
                  *[_fmt(by[b]["gsr"], "gsr") + f" ({by[b]['trials']})" if b in by else "–" for b in buckets])
    return t


def markdown_table(result: dict[str, Any]) -> str:
    buckets = sorted({b for s in result["methods"].values() for b in s.get("gsr_by_fingers", {})})
    head = ["method", "trials", *[n for n, _ in _COLS], *[f"GSR {b}f" for b in buckets]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m, s in result["methods"].items():
        by = s.get("gsr_by_fingers", {})
        lines.append("| " + " | ".join([m, str(s.get("trials", 0)), *[_fmt(s.get(k), k) for _, k in _COLS],
                                        *[_fmt(by[b]["gsr"], "gsr") if b in by else "–" for b in buckets]]) + " |")
    return "\n".join(lines)
