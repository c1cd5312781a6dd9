"""Seconds the part planner (``datagen.units.balance_parts``, ``--part-plan match``) takes for one object as its
number of work units grows: the bound ``datagen.checks.MAX_UNITS_PER_OBJECT`` is chosen from these figures.

    python benchmarks/diagnostics/bench_part_plan_size.py [--units 500,1000,2000,4000]

A synthetic plan (29 grasp types, two or three parts each, one prior shared by every type) isolates the
planner's own cost, which grows with the square of the units (its local search compares them pairwise).
"""

from __future__ import annotations

import argparse
import math
import time

from omnidex_core.datagen.checks import MAX_UNITS_PER_OBJECT
from omnidex_core.datagen.units import WorkUnit, balance_parts, unit_key


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--units", default="500,1000,2000,4000", help="units per object, comma-separated")
    ap.add_argument("--types", type=int, default=29)
    args = ap.parse_args()
    parts = lambda obj, t: ["a", "b", "c"] if t % 2 else ["a", "b"]  # noqa: E731
    prior = lambda obj, t, p: {"a": 0.5, "b": 0.3, "c": 0.2}  # noqa: E731
    print(f"bound: MAX_UNITS_PER_OBJECT = {MAX_UNITS_PER_OBJECT}")
    for n in (int(x) for x in args.units.split(",")):
        per = math.ceil(n / args.types)
        units = [WorkUnit(unit_key("obj", t, b), "obj", t, b, 8) for t in range(1, args.types + 1) for b in range(per)]
        t0 = time.perf_counter()
        balance_parts(units, parts, 0, prior, "match")
        print(f"{len(units):6d} units on one object: {time.perf_counter() - t0:7.2f} s")


if __name__ == "__main__":
    main()
