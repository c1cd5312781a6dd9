#!/usr/bin/env python
"""Rebuild the reasoner's labelled benchmark set (omnidex_core/reasoner/data/bench_labels.jsonl).

    .venv/bin/omnidex generate --hand leap --objects mug_000,bottle_000,hammer_000,box_000,knife_000,drill_000 \\
        --types all --per-type 2 --out /tmp/reasoner-data/leap
    .venv/bin/omnidex generate --hand dlr_hit2 --objects cup_000,bowl_000,screwdriver_000,pan_000,kettle_000,spatula_000 \\
        --types all --per-type 1 --out /tmp/reasoner-data/dlr
    .venv/bin/omnidex generate --hand leap --objects marker_000,teapot_000,spray_bottle_000,bowl_001 \\
        --types all --per-type 1 --seed 3 --out /tmp/reasoner-data/leap2
    .venv/bin/python scripts/build_reasoner_bench.py /tmp/reasoner-data/leap /tmp/reasoner-data/dlr /tmp/reasoner-data/leap2

Every grasp is closed in MuJoCo (the fc protocol's squeeze) and labelled from what it realised by the knowledge
base's written definitions (omnidex_core.reasoner.labeller; the part touched: contacts.touched_part); grasps that
end with fewer than two hand links on the object (the closing lost it) are left out, and no label type keeps more
than --cap grasps. The generator's
intended type is stored as a hint (``intended_*``), never as the label. Labels a person gave from renders
(``human``, labeller "developer, from renders") are kept from the existing file for the same ``id``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections import Counter
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

DEFAULT_OUT = Path(__file__).resolve().parents[1] / "omnidex_core" / "reasoner" / "data" / "bench_labels.jsonl"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--cap", type=int, default=40, help="most grasps kept per label type")
    ap.add_argument("--min-links", type=int, default=2)
    args = ap.parse_args(argv)

    import torch

    torch.set_num_threads(1)
    from omnidex_core.dataset import DatasetStore, GraspRecord
    from omnidex_core.plugins import registry
    from omnidex_core.reasoner.labeller import label_realised
    from omnidex_core.sim.validate import dataset_object

    old = {}
    if args.out.is_file():
        for line in args.out.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                if r.get("human"):
                    old[r["id"]] = r["human"]
    rows = []
    for ds in args.datasets:
        store = DatasetStore.open(ds)
        df = store.to_pandas("grasps")
        for (hand_name, obj), grp in df.groupby(["hand", "object"], sort=True):
            hand = registry().create("hands", hand_name)
            asset = dataset_object(store, obj)
            recs = [GraspRecord.from_row(r) for r in grp.to_dict("records")]
            labs = label_realised(hand, asset, [r.states() for r in recs])
            for rec, lab in zip(recs, labs):
                if len(lab.contact_links) < args.min_links:
                    continue
                row = {"id": f"{hand_name}/{rec.grasp_id}", "hand": hand_name, "object": obj,
                       "source": ds.name, "source_grasp_id": rec.grasp_id, "labeller": "definitions",
                       **lab.to_json(), "intended_feix_id": rec.feix_id, "intended_coarse": rec.coarse,
                       "intended_part": rec.intended_part}
                rows.append(row)
            print(f"{ds.name} {obj}: {len(recs)} grasps, {sum(1 for r in rows if r['object'] == obj)} kept",
                  file=sys.stderr, flush=True)
    rows.sort(key=lambda r: r["id"])
    per_type: Counter = Counter()
    kept = []
    for r in rows:  # deterministic cap per label type, spread over objects by the sorted id order
        key = (r["hand"], r["feix_id"])
        if per_type[key] >= args.cap:
            continue
        per_type[key] += 1
        if r["id"] in old:
            r["human"] = old[r["id"]]
        kept.append(r)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(f".tmp-{args.out.name}")
    tmp.write_text("".join(json.dumps(r, sort_keys=True) + "\n" for r in kept))
    os.replace(tmp, args.out)
    types = Counter(r["feix_id"] for r in kept)
    print(f"{len(kept)} grasps -> {args.out}: hands {dict(Counter(r['hand'] for r in kept))}, "
          f"{len({r['object'] for r in kept})} objects, coarse {dict(Counter(r['coarse'] for r in kept))}, "
          f"{len(types)} fine types", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
