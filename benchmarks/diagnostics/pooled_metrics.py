"""The dataset metrics of several datasets pooled as one (e.g. one job split over objects into two runs).

    python benchmarks/diagnostics/pooled_metrics.py DATASET DATASET [--protocol fc] [--json]

Measured exactly as ``omnidex metrics`` measures one dataset (``metrics.metrics_for_dataset`` with a list of
directories). Each unit's seed depends only on the job seed and its key, and parts are planned per object, so a
job over objects A + B gives the same grasps as two jobs over A and over B: pooling those reproduces the single
job's metrics (the README's `--part-plan count` row of the 15-object run comes from two such runs).
"""

from __future__ import annotations

import argparse

from rich.console import Console

from omnidex_core.datagen.metrics import metrics_for_dataset
from omnidex_core.datagen.report import DATASET_COLUMNS, format_table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", nargs="+")
    ap.add_argument("--protocol", default="fc")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    m = metrics_for_dataset(a.datasets, protocol=a.protocol)
    if a.json:
        print(m.model_dump_json(indent=1))
    else:
        Console(width=120).print(format_table({"pooled": m}, columns=DATASET_COLUMNS))


if __name__ == "__main__":
    main()
