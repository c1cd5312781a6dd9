"""How well the part plan's prior (``datagen.planning``) predicts the realised affordance match, on datasets.

    python benchmarks/diagnostics/bench_vote_prior.py DATASET DATASET DATASET

For every unit of the datasets (first occurrence of each (object, type, intended part)), the sampler is re-run
with that unit's seed and size on its intended part, and the predicted share for the part (regions' rays,
relaxed vote, and their average, which the plan uses) is set against the share of the unit's grasps whose vote
went to the part. Prints the correlations over all units, within the parts one type could take on one object
(what the plan chooses between; weighted by units) and within the types planned on one part, the realised match
by bins of the prediction and where no start pose votes for the part (what ``PRIOR_FLOOR`` stands for), and
the seconds per prediction.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
import pandas as pd
import torch

from omnidex_core.datagen.units import unit_seed
from omnidex_core.datagen.planning import PRIOR_FLOOR, prior_components
from omnidex_core.dataset import GRASPS_TABLE, DatasetStore
from omnidex_core.objects.store import load_object
from omnidex_core.plugins import registry
from omnidex_core.taxonomy import get_grasp_type

COLS = ("rays", "relaxed", "average")


def _within(df: pd.DataFrame, by: list[str]) -> dict[str, float]:
    """Unit-weighted mean correlation inside groups with >= 2 units and some spread in the realised match."""
    out = {c: [] for c in COLS}
    weights = []
    for _, g in df.groupby(by):
        if len(g) < 2 or g.real.std() == 0:
            continue
        weights.append(len(g))
        for c in COLS:
            out[c].append(0.0 if g[c].std() == 0 else float(np.corrcoef(g[c], g.real)[0, 1]))
    return {c: float(np.average(v, weights=weights)) if v else float("nan") for c, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    torch.set_num_threads(1)
    rows, seen, assets, t_prior, n_prior = [], set(), {}, 0.0, 0
    for path in a.datasets:
        store = DatasetStore.open(path)
        params = store.manifest.params
        g = store.to_pandas(GRASPS_TABLE)
        hand = registry().shared("hands", str(g["hand"].iloc[0]))
        for (unit, obj, t, part), d in g.groupby(["unit", "object", "feix_id", "intended_part"]):
            if (obj, t, part) in seen:
                continue
            seen.add((obj, t, part))
            if (path, obj) not in assets:
                assets[(path, obj)] = load_object(store.objects_dir / obj)
            asset = assets[(path, obj)]
            if len(asset.part_names) < 2:
                continue
            t0 = time.perf_counter()
            both = prior_components(hand, asset, get_grasp_type(int(t)), part, unit_seed(params["seed"], unit),
                                    len(d), params.get("sampler", {}).get("contacts"),
                                    params.get("sampler", {}).get("initial"))
            t_prior, n_prior = t_prior + time.perf_counter() - t0, n_prior + 1
            if both is None:
                continue
            rays, relaxed = both[0].get(part, 0.0), both[1].get(part, 0.0)
            rows.append({"object": obj, "type": int(t), "part": part, "real": float(d.affordance_match.mean()),
                         "rays": rays, "relaxed": relaxed, "average": 0.5 * (rays + relaxed)})
    df = pd.DataFrame(rows)
    print(f"{len(df)} units; {t_prior / max(n_prior, 1):.3f} s per prediction (one core)")
    print("correlation with the realised match:")
    print("  all units           ", {c: round(float(np.corrcoef(df[c], df.real)[0, 1]), 3) for c in COLS})
    print("  one type's parts    ", {c: round(v, 3) for c, v in _within(df, ["object", "type"]).items()})
    print("  one part's types    ", {c: round(v, 3) for c, v in _within(df, ["object", "part"]).items()})
    none = df[df.relaxed <= PRIOR_FLOOR + 1e-9]  # no start pose voted for the part
    print(f"realised match where no start pose votes for the part: {none.real.mean():.2f} ({len(none)} units; "
          f"PRIOR_FLOOR = {PRIOR_FLOOR})")
    for c in ("rays", "average"):
        bins = pd.cut(df[c], [0, 0.5, 0.7, 0.85, 0.99, 1.0], include_lowest=True)
        print(f"realised match by predicted share ({c}):")
        print(df.groupby(bins, observed=True).real.agg(["size", "mean"]).round(2).to_string())

if __name__ == "__main__":
    main()
