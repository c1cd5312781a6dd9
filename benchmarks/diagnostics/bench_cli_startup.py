"""Wall time of one ``omnidex`` command line from a fresh process (interpreter start, imports, the command), and
what it imported: the plugin registry, the plugin modules, torch. Default: ``omnidex generate --help``.

    python benchmarks/diagnostics/bench_cli_startup.py [--repeat 10] [-- validate --help]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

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
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = ap.parse_args(argv[:split])
    command = argv[split + 1:] or ["generate", "--help"]  # after --: the omnidex arguments
    walls, info = [], {}
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", _CHILD, *command], capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
        info = json.loads(out.stderr.strip().splitlines()[-1])
    print(f"omnidex {' '.join(command)}  ({info['core']})")
    print(f"wall {statistics.median(walls):.3f} s median of {len(walls)} (min {min(walls):.3f}, max {max(walls):.3f}); "
          f"registry built: {info['registry']}, plugin modules imported: {info['plugin_modules']}, "
          f"torch imported: {info['torch']}, modules: {info['modules']}")


if __name__ == "__main__":
    main()
