"""How often one command hashes a dataset's parts, and how long it takes: runs ``omnidex ARGS...`` (default
``validate DATASET``) in a fresh process per repeat, counting the sha256 passes over part files
(``omnidex_core.dataset.store._file_sum``). Prints the parts, the hashes (and hashes per part) and the command's
wall time (in process, after imports; median of the repeats). The dataset should be complete (an already validated
dataset: ``validate`` then only checks and summarises it, and writes nothing).

    python benchmarks/diagnostics/bench_dataset_hashing.py DATASET [--repeat 5] [-- dataset check DATASET --dry-run]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

_CHILD = r"""
import json, sys, time
import omnidex_core.dataset.store as store
from omnidex_core.cli.main import app

calls = []
real = store._file_sum
def counted(path):
    calls.append(str(path))
    return real(path)
store._file_sum = counted
t0 = time.perf_counter()
try:
    app(sys.argv[1:], standalone_mode=False)
except SystemExit:
    pass
seconds = time.perf_counter() - t0
print(json.dumps({"hashes": len(calls), "distinct": len(set(calls)), "seconds": seconds,
                  "module": store.__file__}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset", type=Path)
    ap.add_argument("--repeat", type=int, default=5)
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = ap.parse_args(argv[:split])
    command = argv[split + 1:] or ["validate", str(args.dataset)]  # after --: the omnidex arguments
    parts = sum(1 for p in args.dataset.glob("*/*.parquet") if not p.name.startswith((".", "_"))
                and p.parent.name != "objects")
    runs = []
    for _ in range(args.repeat):
        out = subprocess.run([sys.executable, "-c", _CHILD, *command], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"the command failed ({out.returncode}): {out.stderr.strip()[-2000:]}")
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    hashes = {r["hashes"] for r in runs}
    print(f"omnidex {' '.join(command)}  (store: {runs[0]['module']})")
    print(f"parts {parts}  hashes {sorted(hashes)}  ({max(hashes) / max(parts, 1):.2f} per part, "
          f"{runs[0]['distinct']} distinct parts hashed)")
    secs = [r["seconds"] for r in runs]
    print(f"wall {statistics.median(secs):.3f} s median of {len(secs)} (min {min(secs):.3f}, max {max(secs):.3f})")


if __name__ == "__main__":
    main()
