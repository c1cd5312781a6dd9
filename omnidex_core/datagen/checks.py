"""Checks of a generation job made before anything is written: a job that cannot run, or has nothing to do,
leaves no dataset directory behind (so the corrected command is not refused as a resume of another job).

:func:`check_job` is called by ``omnidex generate`` and ``omnidex ablate`` with the job's config and output folder;
every message names the flag and what is allowed.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ..errors import OmniDexError

__all__ = ["JobCheckError", "check_job", "MAX_UNITS_PER_OBJECT", "MAX_UNITS"]

#: Work units on one object at most: the part planner compares an object's units pairwise, so its time grows with
#: the square of them (benchmarks/diagnostics/bench_part_plan_size.py) and a job far beyond this would plan for
#: hours before its first unit (raise ``--batch`` or split the job).
MAX_UNITS_PER_OBJECT = 2048
#: Work units of one job at most (each is one Parquet part per table).
MAX_UNITS = 200_000


class JobCheckError(OmniDexError):
    """A generation job's parameters cannot make a dataset (unknown names, an empty or unbounded job)."""


def _asset(name: str, out: Path | None):
    """The job's object ``name``: the dataset's stored copy when resuming, else from the object sources."""
    from ..objects.source import find_object

    folder = None if out is None else out / "objects" / name
    if folder is not None and folder.is_dir():
        from ..objects.store import load_object

        return load_object(folder)
    return find_object(name)


def check_job(cfg: Any, out: Path | None = None, *, feasibility: bool = True) -> None:
    """Raise a :class:`JobCheckError` (or the error naming the unknown thing) unless the job ``cfg`` (a
    ``GenerateConfig``) can run: its simulator and protocol exist, its size is bounded, every object exists and
    at least one (object, grasp type) pair is feasible (``feasibility``; loads the hand and the objects)."""
    from ..plugins import registry
    from ..sim.protocols import PROTOCOLS

    reg = registry()
    if cfg.sim is not None:
        entry = reg.get("sims", cfg.sim)
        if not entry.available:
            raise JobCheckError(f"--sim {cfg.sim!r} is unavailable: {entry.reason}")
    if cfg.protocol not in PROTOCOLS:
        raise JobCheckError(f"--protocol {cfg.protocol!r} is unknown; choose from {', '.join(PROTOCOLS)}")
    if not cfg.types:
        raise JobCheckError("--types names no grasp type; give Feix ids or names (e.g. 1,9,tripod) or 'all'")
    if not cfg.objects:
        raise JobCheckError("--objects names no object; give object names or 'all'")
    per_pair = math.ceil(cfg.per_type / cfg.batch)
    per_object = per_pair * len(cfg.types)
    if per_object > MAX_UNITS_PER_OBJECT:
        raise JobCheckError(f"--per-type {cfg.per_type} with --batch {cfg.batch} and {len(cfg.types)} grasp type(s) "
                            f"is {per_object} work units per object; at most {MAX_UNITS_PER_OBJECT} (raise --batch, "
                            "fewer --types, or split the job)")
    total = per_object * len(cfg.objects)
    if total > MAX_UNITS:
        raise JobCheckError(f"the job has {total} work units ({len(cfg.objects)} objects x {len(cfg.types)} types x "
                            f"{per_pair}); at most {MAX_UNITS} (fewer --objects or --types, a larger --batch, or "
                            "split the job)")
    assets = {name: _asset(name, out) for name in cfg.objects}  # an unknown name fails here, naming the sources
    if not feasibility:
        return
    from ..taxonomy import get_grasp_type
    from .configuration import feasible_parts

    hand = reg.shared("hands", cfg.hand)
    for name, asset in assets.items():
        for t in cfg.types:
            if feasible_parts(get_grasp_type(t), asset, hand):
                return
    raise JobCheckError(f"nothing to generate: no part of {', '.join(cfg.objects)} suits grasp type(s) "
                        f"{', '.join(map(str, cfg.types))} on hand {cfg.hand!r} (see `omnidex objects show` and "
                        "`omnidex taxonomy list --hand`)")
