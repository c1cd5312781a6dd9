"""By how many contact samples the kept grasps that miss their planned part lose the affordance vote.

    python benchmarks/diagnostics/diag_vote_lead.py DATASET [--protocol fc] [--top 12]

The realised vote (``semantics.affordance_votes``) is the part with the most object samples within 3 mm of the
hand; the optimiser's vote term asks the planned part to lead by ``EnergyWeights.vote_margin`` samples of a soft
count. For the kept grasps (those that passed ``--protocol``) whose vote is another part, this prints how many
there are, and per (object, planned part), most first: the grasps, the parts they voted for and the deficit of
each (samples on the winning part minus samples on the planned one; small deficits are near-ties on a part's
border, which a larger lead turns round: docs/experiments.md).
"""

from __future__ import annotations

import argparse
import collections
import json


def main() -> None:
    from omnidex_core.datagen.metrics import load_dataset_tables

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset")
    ap.add_argument("--protocol", default="fc")
    ap.add_argument("--top", type=int, default=12, help="(object, part) rows to print")
    a = ap.parse_args()
    t = load_dataset_tables(a.dataset, protocol=a.protocol)
    if t.validation is None:
        raise SystemExit(f"{a.dataset}: no {a.protocol} validation table")
    ok = set(t.validation.loc[t.validation["success"].fillna(False).astype(bool), "grasp_id"])
    kept = t.grasps[t.grasps["grasp_id"].isin(ok)]
    rows: dict[tuple[str, str], list[tuple[str, int]]] = collections.defaultdict(list)
    for g in kept.itertuples():
        if not g.intended_part or g.affordance_vote == g.intended_part:
            continue
        counts = g.part_contact_counts
        counts = json.loads(counts) if isinstance(counts, str) else dict(counts or {})
        rows[(g.object, g.intended_part)].append(
            (g.affordance_vote or "-", counts.get(g.affordance_vote, 0) - counts.get(g.intended_part, 0)))
    missed = sum(len(v) for v in rows.values())
    print(f"{a.dataset}: {len(kept)} kept grasps, {missed} vote for another part than planned "
          f"(affordance match (kept) {100 * (1 - missed / max(len(kept), 1)):.1f} %)")
    for (obj, part), v in sorted(rows.items(), key=lambda kv: -len(kv[1]))[:a.top]:
        deficits = sorted(d for _, d in v)
        votes = dict(collections.Counter(w for w, _ in v))
        print(f"  {obj}/{part}: {len(v)} -> {votes}; deficit (samples) {deficits}")


if __name__ == "__main__":
    main()
