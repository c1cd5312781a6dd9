#!/usr/bin/env bash
# The benchmark suite (benchmarks/suite.py): hand FK, objects / SDF, validation per simulator, DataGen end to end,
# each making the small data it needs, then one table of the figures and their targets. Arguments go to the suite
# (--smoke: each benchmark's smallest setting; --only NAME).
set -euo pipefail
PY=${PY:-.venv/bin/python}
exec "$PY" benchmarks/suite.py "$@"
