#!/usr/bin/env bash
# Run HERE (a machine with the package registries), from the repository root, right before a GPU check: downloads
# benchmarks/gpu/wheels.txt as Python 3.12 x86-64 wheels into .whl/ (git-ignored through .git/info/exclude) and
# builds this project's own wheel there (its entry points register the built-in plugins), ~45 MB in all. Then call
# the device tool with carry [".whl"] and the command `bash benchmarks/gpu/check.sh`.
set -euo pipefail
grep -qx '/.whl/' .git/info/exclude 2>/dev/null || echo '/.whl/' >> .git/info/exclude
rm -rf .whl && mkdir -p .whl
PY=${PYTHON:-.venv/bin/python}
grep -v '^#' benchmarks/gpu/wheels.txt | grep -v '^$' | while read -r req; do
  "$PY" -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
    --platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_24_x86_64 \
    --platform manylinux_2_17_x86_64 --platform manylinux2014_x86_64 --platform manylinux1_x86_64 -d .whl "$req"
done
rm -rf build  # a stale build/lib would carry deleted modules into the wheel
"$PY" -m pip wheel -q --no-deps --no-build-isolation -w .whl .
ls .whl && du -sh .whl
