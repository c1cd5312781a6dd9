#!/usr/bin/env bash
# The default stack end to end (LEAP hand, builtin objects, MuJoCo validation, offline everything):
# generate a small semantic grasp dataset (validated as it is made), print its metrics, write its report, render a
# hand, an object and, last, one of the generated grasps on its object.
set -euo pipefail
OUT=${1:-out}
OMNIDEX=${OMNIDEX:-.venv/bin/omnidex}
mkdir -p "$OUT"
"$OMNIDEX" plugins
"$OMNIDEX" generate --objects mug_000,bottle_000,hammer_000 --types all --per-type 2 --out "$OUT/demo"
"$OMNIDEX" metrics "$OUT/demo"
"$OMNIDEX" dataset info "$OUT/demo"
"$OMNIDEX" report "$OUT/demo" --out "$OUT/report.html"
"$OMNIDEX" hands render leap --pose power_pregrasp --out "$OUT/leap_power_pregrasp.png"
"$OMNIDEX" objects render mug_000 --out "$OUT/mug_000_parts.png"
"$OMNIDEX" grasps render "$OUT/demo" --object mug_000 --held --out "$OUT/mug_000_grasp.png"
echo "dataset: $OUT/demo  report: $OUT/report.html  images: $OUT/*.png (a grasp: $OUT/mug_000_grasp.png)"
