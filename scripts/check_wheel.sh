#!/usr/bin/env bash
# The package as a wheel delivers it (to a Ray worker, to the GPU check): build the wheel from the working tree,
# install it NON-editable in a fresh venv with the core dependencies (+ the objects extra), import every subpackage from there and
# run a tiny `omnidex generate` (one object, one type, one grasp, no simulator). An editable install imports from
# the source tree and hides a folder the wheel leaves out; this does not. CI (.ci/run) calls it.
#   scripts/check_wheel.sh            (PYTHON=python3.11 to pick the interpreter; KEEP=1 keeps the scratch folder)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PYTHON=${PYTHON:-python3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/omnidex-wheel.XXXXXX")
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$WORK"' EXIT
step() { echo "check_wheel: $*"; }

# Build from a copy of what a checkout holds (tracked and untracked-but-not-ignored files): an in-tree build would
# reuse a stale build/ folder and ship files deleted since.
step "copy the source tree"
mkdir -p "$WORK/src"
git ls-files -z --cached --others --exclude-standard | while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done \
  | tar -c --null -T - -f - | tar -x -C "$WORK/src"

# The core dependencies and the `objects` extra (the built-in objects are built with manifold3d, trimesh's queries
# need rtree); no simulator, LMM or learning stack.
step "fresh venv: torch==2.13.0, then the wheel with its core dependencies and [objects] (-c constraints.txt)"
"$PYTHON" -m venv "$WORK/venv"
V="$WORK/venv/bin"
"$V/python" -m pip install -q torch==2.13.0
"$V/python" -m pip wheel -q --no-deps "$WORK/src" -w "$WORK/dist"
WHEEL=$(ls "$WORK"/dist/omnidex-*.whl)
"$V/python" -m pip install -q -c "$ROOT/constraints.txt" "$WHEEL[objects]"

# From outside the repository, so nothing imports from the source tree.
cd "$WORK"
step "import every subpackage from the installed wheel"
"$V/python" - "$WORK/src" <<'EOF'
import importlib, pathlib, pkgutil, sys

src = pathlib.Path(sys.argv[1])
expected = set()
for top, name in (("omnidex_core", "omnidex_core"), ("plugins", "omnidex_plugins")):
    for py in (src / top).rglob("*.py"):
        expected.add(".".join((name, *py.parent.relative_to(src / top).parts)))
import omnidex_core, omnidex_plugins  # noqa: E401

for mod in (omnidex_core, omnidex_plugins):
    where = pathlib.Path(mod.__file__).resolve()
    if src.resolve() in where.parents:
        sys.exit(f"check_wheel: {mod.__name__} imports from the source tree ({where}), not the wheel")
found = {"omnidex_core", "omnidex_plugins"}
for mod in (omnidex_core, omnidex_plugins):
    found |= {m.name for m in pkgutil.walk_packages(mod.__path__, mod.__name__ + ".") if m.ispkg}
missing = sorted(expected - found)
if missing:
    sys.exit(f"check_wheel: the wheel lacks these packages: {missing}")
optional = []
for name in sorted(found):
    try:
        importlib.import_module(name)
    except ModuleNotFoundError as e:  # an optional extra's library is fine; a missing piece of ours is not
        if (e.name or "").split(".")[0] in ("omnidex_core", "omnidex_plugins"):
            raise
        optional.append(f"{name} (needs {e.name})")
print(f"check_wheel: {len(found)} packages imported" + (f"; without optional extras: {', '.join(optional)}"
                                                          if optional else ""))
EOF

step "a tiny omnidex generate"
"$V/omnidex" generate --objects mug_000 --types 9 --per-type 1 --batch 1 --steps 10 --sim none --workers 1 \
  --out "$WORK/ds"
"$V/python" - "$WORK/ds" <<'EOF'
import sys

from omnidex_core.dataset.store import DatasetStore

n = DatasetStore.open(sys.argv[1]).row_count("grasps")
if n != 1:
    sys.exit(f"check_wheel: the tiny generate wrote {n} grasps, not 1")
print("check_wheel: the wheel generates (1 grasp)")
EOF
step "ok (${SECONDS} s)"
