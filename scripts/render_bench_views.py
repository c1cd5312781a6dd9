#!/usr/bin/env python
"""Render grasps of the reasoner's labelled set for labelling by eye: four views (320x240, fingers coloured) per
grasp on one picture, captioned blind (hand, object and the finger colours only; no label, no intended type).

    .venv/bin/python scripts/render_bench_views.py --n 64 --out /tmp/reasoner-renders

writes ``NNN.png`` and ``index.json`` (picture number -> the set's ``id``). The sample spreads over hands and label
types: rows taken round-robin over (hand, label type), in the set's order. A person's labels from these pictures
go into the set as ``human`` (``labeller: "developer, from renders"``); scripts/build_reasoner_bench.py keeps them.
"""

from __future__ import annotations

import argparse
import json
import os
from collections import defaultdict
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")


def sample(rows: list[dict], n: int) -> list[dict]:
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r["hand"], r["feix_id"])].append(r)
    out, k = [], 0
    keys = sorted(groups)
    while len(out) < n and any(len(groups[g]) > k for g in keys):
        for g in keys:
            if len(groups[g]) > k and len(out) < n:
                out.append(groups[g][k * 7 % len(groups[g])] if k else groups[g][0])
        k += 1
    return list({r["id"]: r for r in out}.values())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=64)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    import numpy as np
    from PIL import Image

    from omnidex_core.objects.source import find_object
    from omnidex_core.plugins import registry
    from omnidex_core.reasoner.bench import load_bench
    from omnidex_core.render.grasp import FINGER_COLOURS, compose_views, render_grasp_views

    names = {FINGER_COLOURS[0]: "red", FINGER_COLOURS[1]: "green", FINGER_COLOURS[2]: "blue",
             FINGER_COLOURS[3]: "purple", FINGER_COLOURS[4]: "teal"}
    rows = sample(load_bench(), args.n)
    args.out.mkdir(parents=True, exist_ok=True)
    hands, index = {}, {}
    for i, r in enumerate(rows):
        hand = hands.get(r["hand"]) or hands.setdefault(r["hand"], registry().create("hands", r["hand"]))
        asset = find_object(r["object"])
        views = render_grasp_views(hand, asset, r["realised_qpos"], n_views=4, width=320, height=240)
        legend = ", ".join(f"{f} {names[FINGER_COLOURS[j % 5]]}" for j, f in enumerate(hand.fingers))
        pic = compose_views(views, f"#{i:03d}  {r['hand']} on {r['object']}  ({legend}; palm grey)", columns=2)
        Image.fromarray(np.asarray(pic)).save(args.out / f"{i:03d}.png")
        index[f"{i:03d}"] = r["id"]
    (args.out / "index.json").write_text(json.dumps(index, indent=1))
    print(f"{len(rows)} pictures -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
