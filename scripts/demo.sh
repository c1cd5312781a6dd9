#!/usr/bin/env bash
# The default stack end to end (LEAP hand, builtin objects, MuJoCo validation, offline everything):
# generate a small semantic grasp dataset, validate it, print its metrics, render a hand and an object.
set -euo pipefail
OUT=${1:-out}
OMNIDEX=${OMNIDEX:-.venv/bin/omnidex}
mkdir -p "$OUT"
"$OMNIDEX" plugins
"$OMNIDEX" generate --objects mug_000,bottle_000,hammer_000 --types all --per-type 2 --out "$OUT/demo"
"$OMNIDEX" metrics "$OUT/demo"
"$OMNIDEX" dataset info "$OUT/demo"
"$OMNIDEX" hands render leap --pose power_pregrasp --out "$OUT/leap_power_pregrasp.png"
"$OMNIDEX" objects render mug_000 --out "$OUT/mug_000_parts.png"
echo "dataset: $OUT/demo  images: $OUT/*.png"
