"""The benchmark suite: every suite benchmark in turn, each making the small data it needs, then one table of the
headline figures with their targets. ``make bench`` runs it (about 7 minutes on 2 shared CPU cores, most of it the
DataGen job).

    python benchmarks/suite.py            # the suite
    python benchmarks/suite.py --smoke    # each benchmark's smallest setting (what tests/benchmarks runs)
    python benchmarks/suite.py --only validation

A benchmark that fails is a row saying so and makes the exit status 1; a missed target is a figure, not a failure.
The benchmarks' own output (their detailed figures) is printed as they run. Diagnostics that explain a past
decision, and need a dataset, are in benchmarks/diagnostics/ (README there).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: (name, script, arguments): the suite, in the order it runs
SUITE: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("hand FK", "bench_hand_fk.py", ("--grad",)),
    ("objects / SDF", "bench_objects.py", ()),
    ("validation", "bench_validation.py", ()),
    ("DataGen end to end", "bench_datagen.py", ()),
    ("reasoner", "bench_reasoner.py", ()),
    ("graspnet", "bench_graspnet.py", ()),
)


def run_one(script: str, extra: tuple[str, ...], smoke: bool, out_json: Path) -> tuple[int, float]:
    cmd = [sys.executable, str(HERE / script), *extra, "--suite-json", str(out_json)] + (["--smoke"] if smoke else [])
    env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "1"),
           "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    t0 = time.perf_counter()
    rc = subprocess.run(cmd, env=env).returncode
    return rc, time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--smoke", action="store_true", help="each benchmark's smallest setting")
    ap.add_argument("--only", action="append", default=[], help="run only these (name or script; repeatable)")
    ap.add_argument("--json", action="store_true", help="print the table as JSON instead")
    args = ap.parse_args()
    chosen = [(n, s, a) for n, s, a in SUITE if not args.only or n in args.only or s in args.only]
    if not chosen:
        ap.error(f"--only matches nothing; the suite: {', '.join(n for n, _, _ in SUITE)}")
    rows, failed = [], []
    with tempfile.TemporaryDirectory(prefix="omnidex-suite-") as tmp:
        for name, script, extra in chosen:
            print(f"\n== {name}: benchmarks/{script} {' '.join(extra)}{' --smoke' if args.smoke else ''}", flush=True)
            out = Path(tmp) / f"{script}.json"
            rc, seconds = run_one(script, extra, args.smoke, out)
            if rc != 0 or not out.is_file():
                failed.append(name)
                rows.append({"benchmark": name, "figure": f"FAILED (exit status {rc})", "value": "-",
                             "target": "-", "met": None, "seconds": seconds})
                continue
            for fig in json.loads(out.read_text()):
                rows.append({**fig, "seconds": seconds})
    if args.json:
        print(json.dumps({"schema": 1, "smoke": args.smoke, "figures": rows}, indent=1))
    else:
        from rich.console import Console
        from rich.table import Table

        table = Table(title="OmniDex benchmarks" + (" (smoke: settings too small for the figures to mean anything)"
                                                    if args.smoke else ""))
        for col in ("benchmark", "figure", "value", "target", "met"):
            table.add_column(col)
        last = None
        for r in rows:
            met = {True: "[green]met[/]", False: "[red]not met[/]", None: ""}[r["met"]]
            table.add_row(r["benchmark"] if r["benchmark"] != last else "", r["figure"], r["value"], r["target"],
                          met)
            last = r["benchmark"]
        Console(width=max(120, Console().width)).print(table)
        total = sum({r["benchmark"]: r["seconds"] for r in rows}.values())
        print(f"{len(chosen)} benchmark(s) in {total:.0f} s" + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
