"""How far a dataset's pose spread (the metrics' STD trans / rot / joint) moves under resampling: for each dataset,
the value, its bootstrap standard deviation (grasps resampled with replacement within each object, so every object
keeps its count) and the per-object values. Two rows whose difference is within about their bootstrap SDs are not
told apart by that many grasps.

    python benchmarks/diagnostics/bootstrap_pose_std.py DATASET DATASET
        [--draws 200] [--seed 0]
"""

from __future__ import annotations

import argparse

import numpy as np


def main() -> None:
    from omnidex_core.datagen.diversity import pose_std
    from omnidex_core.datagen.metrics import load_dataset_tables

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+")
    ap.add_argument("--draws", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    fields = (("trans (cm)", "translation_cm"), ("rot (rad)", "orientation_rad"), ("joint (rad)", "joint_rad"))
    for path in args.datasets:
        df = load_dataset_tables(path).grasps.reset_index(drop=True)
        objs = df["object"].to_numpy()
        rows = {o: np.flatnonzero(objs == o) for o in dict.fromkeys(objs.tolist())}
        rng = np.random.default_rng(args.seed)
        full = pose_std(df)
        draws = []
        for _ in range(args.draws):
            idx = np.concatenate([rng.choice(r, len(r)) for r in rows.values()])
            draws.append(pose_std(df.iloc[idx].reset_index(drop=True)))
        print(f"{path}: {len(df)} grasps on {len(rows)} objects")
        for label, name in fields:
            v = getattr(full, name)
            if v is None:
                continue
            sd = float(np.std([getattr(d, name) for d in draws]))
            per = ", ".join(f"{o} {getattr(pose_std(df.iloc[r]), name):.3f}" for o, r in rows.items()
                            if len(r) >= 2)
            print(f"  STD {label}: {v:.3f} (bootstrap SD {sd:.3f}); per object: {per}")


if __name__ == "__main__":
    main()
