"""How often one command hashes a dataset's parts, and how long it takes: runs ``omnidex ARGS...`` (default
``validate DATASET``) in a fresh process per repeat, counting the sha256 passes over part files
(``omnidex_core.dataset.store._file_sum``). Prints the parts it checked, the hashes of them (and per part; the
writer's hash of a part it writes is counted apart), how often it parsed the parts that have no recorded sum, and
the command's wall time (in process, after imports; median of the repeats). On an already validated dataset
``validate`` only checks and summarises it and writes nothing, so repeats are alike; a command that writes
(``validate COPY --protocol gravity6`` on a copy) takes ``--repeat 1``. ``--baseline DIR``: another
``omnidex_core`` tree (``git archive REV omnidex_core | tar -x -C DIR``), run in turn with this one, so that a
shared machine's load falls on both alike.

    python benchmarks/diagnostics/bench_dataset_hashing.py DATASET [--repeat 5] [--baseline DIR] [-- ARGS...]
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
parses = []  # the check of a part without a recorded sum parses it whole (read_table(path), no options)
read_table = store.pq.read_table
store.pq.read_table = lambda path, **kw: (kw or parses.append(str(path)), read_table(path, **kw))[1]
t0 = time.perf_counter()
try:
    app(sys.argv[1:], standalone_mode=False)
except SystemExit:
    pass
seconds = time.perf_counter() - t0
checks = [c for c in calls if not c.rsplit("/", 1)[-1].startswith(".tmp-")]  # not the writer's own hash
print(json.dumps({"hashes": len(checks), "distinct": len(set(checks)), "written": len(calls) - len(checks),
                  "parses": len(parses), "parsed": len(set(parses)),
                  "seconds": seconds, "module": store.__file__}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset", type=Path)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline", type=Path, help="another omnidex_core tree, run in turn with this one")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = ap.parse_args(argv[:split])
    command = argv[split + 1:] or ["validate", str(args.dataset.resolve())]  # after --: the omnidex arguments
    trees = {"this tree": Path(__file__).resolve().parents[2]}  # `python -c` imports from its working folder first
    if args.baseline is not None:
        trees["baseline"] = args.baseline.resolve()
    runs: dict[str, list[dict]] = {name: [] for name in trees}
    for _ in range(args.repeat):
        for name, tree in trees.items():
            out = subprocess.run([sys.executable, "-c", _CHILD, *command], capture_output=True, text=True, cwd=tree)
            if out.returncode != 0:
                sys.exit(f"{name}: the command failed ({out.returncode}): {out.stderr.strip()[-2000:]}")
            runs[name].append(json.loads(out.stdout.strip().splitlines()[-1]))
    print(f"omnidex {' '.join(command)}")
    for name, rs in runs.items():
        hashes = sorted({r["hashes"] for r in rs})
        parts = rs[0]["distinct"]
        secs = [r["seconds"] for r in rs]
        print(f"{name} (store: {rs[0]['module']}): parts checked {parts}, hashes of parts {hashes} "
              f"({max(hashes) / max(parts, 1):.2f} per part; {rs[0]['written']} more by the writer for the parts it "
              f"wrote)" + (f"; parts without a recorded sum {rs[0]['parsed']}, parsed {rs[0]['parses']} times"
                           if rs[0]["parses"] else ""))
        print(f"  wall {statistics.median(secs):.3f} s median of {len(secs)} (min {min(secs):.3f}, "
              f"max {max(secs):.3f})")

if __name__ == "__main__":
    main()
