"""Wall time of one ``omnidex`` command line from a fresh process (interpreter start, imports, the command), and
what it imported: the plugin registry, the plugin modules, torch. Default: ``omnidex generate --help``.
``--baseline DIR``: another ``omnidex_core`` tree (``git archive REV omnidex_core | tar -x -C DIR``), run in turn
with this one, so that a shared machine's load falls on both alike.

    python benchmarks/diagnostics/bench_cli_startup.py [--repeat 10] [--baseline DIR] [-- validate --help]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

_CHILD = r"""
import json, sys
from omnidex_core import plugins
from omnidex_core.cli.main import main

sys.argv = ["omnidex", *sys.argv[1:]]
try:
    main()
except SystemExit:
    pass
tops = {m.split(".")[0] for m in sys.modules}
sys.stderr.write("\n" + json.dumps({"registry": plugins._registry is not None, "plugin_modules":
    sum(m.startswith("omnidex_plugins.") for m in sys.modules), "torch": "torch" in tops, "modules": len(sys.modules),
    "core": plugins.__file__}) + "\n")
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--baseline", type=Path, help="another omnidex_core tree, run in turn with this one")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = ap.parse_args(argv[:split])
    command = argv[split + 1:] or ["generate", "--help"]  # after --: the omnidex arguments
    trees = {"this tree": Path(__file__).resolve().parents[2]}  # `python -c` imports from its working folder first
    if args.baseline is not None:
        trees["baseline"] = args.baseline.resolve()
    walls: dict[str, list[float]] = {name: [] for name in trees}
    info: dict[str, dict] = {}
    for _ in range(args.repeat):
        for name, tree in trees.items():
            t0 = time.perf_counter()
            out = subprocess.run([sys.executable, "-c", _CHILD, *command], capture_output=True, text=True, cwd=tree)
            walls[name].append(time.perf_counter() - t0)
            if out.returncode != 0 and not out.stderr.strip():
                sys.exit(f"{name}: the command failed ({out.returncode})")
            info[name] = json.loads(out.stderr.strip().splitlines()[-1])
    print(f"omnidex {' '.join(command)}")
    for name, w in walls.items():
        i = info[name]
        print(f"{name} ({i['core']}): wall {statistics.median(w):.3f} s median of {len(w)} (min {min(w):.3f}, max "
              f"{max(w):.3f}); registry built: {i['registry']}, plugin modules imported: {i['plugin_modules']}, "
              f"torch imported: {i['torch']}, modules: {i['modules']}")

if __name__ == "__main__":
    main()
