#!/usr/bin/env bash
# Every benchmark in benchmarks/, one after another (each prints its own figures).
set -euo pipefail
PY=${PY:-.venv/bin/python}
for b in benchmarks/bench_*.py; do
  echo "== $b"
  "$PY" "$b"
done
