"""OmniDexReasoner on the packaged labelled set (omnidex_core/reasoner/data/bench_labels.jsonl) with the offline
backend: milliseconds per grasp on one core (inputs H/O/C once, then the agents; rendering excluded: the offline
backend takes no images) and the paper's accuracies against the issue's targets.

    python benchmarks/bench_reasoner.py            # the full set, the default chain (multi + CoT + RAG)
    python benchmarks/bench_reasoner.py --ablate   # every row of the paper's table
    python benchmarks/bench_reasoner.py --smoke    # 12 grasps (seconds; the figures meaningless)

The accuracies are the same as ``omnidex reason bench`` prints, with the default chain's figures on the set's dev
and test halves; this script adds the time of the inputs.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

from _suite import Figure, add_suite_args, write_figures

#: (field, threshold, label): the reasoner issue's targets for the offline default
TARGETS = (("acc_coarse", 0.95, "ACC_coarse"), ("acc_fine", 0.85, "ACC_fine"), ("acc_contact", 0.95, "ACC_contact"),
           ("acc_func", 0.95, "ACC_func"))
MS_TARGET = 50.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ablate", action="store_true", help="all the paper's rows")
    add_suite_args(ap)
    args = ap.parse_args(argv)
    import torch

    torch.set_num_threads(1)
    from rich.console import Console

    from omnidex_core.reasoner.bench import bench_inputs, format_bench, format_splits, load_bench, run_bench

    rows = load_bench()
    if args.smoke:
        rows = rows[:12]
    bench_inputs(rows[:1])  # warm-up: hands, objects, the first FK
    t0 = time.perf_counter()
    inputs = bench_inputs(rows)
    ms_inputs = (time.perf_counter() - t0) * 1000 / len(rows)
    result = run_bench("offline", rows=rows, inputs=inputs, ablate=args.ablate)
    Console(width=140).print(format_bench(result))
    main_row = next(r for r in result if r.name == "multi + CoT + RAG")
    print(format_splits(main_row))  # the dev half (tuned on) and the test half (never)
    total = ms_inputs + main_row.ms_per_grasp
    print(f"{len(rows)} grasps: inputs {ms_inputs:.1f} ms/grasp + agents {main_row.ms_per_grasp:.1f} ms/grasp = "
          f"{total:.1f} ms/grasp on one core (target <= {MS_TARGET:g} ms)")
    figs = [Figure("reasoner", "agents ms/grasp (offline)", f"{main_row.ms_per_grasp:.1f}", f"<= {MS_TARGET:g}",
                   main_row.ms_per_grasp <= MS_TARGET),
            Figure("reasoner", "inputs + agents ms/grasp", f"{total:.1f}", "reported")]
    for field, thr, label in TARGETS:
        v = getattr(main_row, field).value
        met = v >= thr
        figs.append(Figure("reasoner", label, f"{v:.3f}", f">= {thr}", met))
        print(f"{label}: {v:.4f} (target >= {thr}) {'met' if met else 'NOT met'}")
    write_figures(args, figs)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(__file__))
    raise SystemExit(main())
