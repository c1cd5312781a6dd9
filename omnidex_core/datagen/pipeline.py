"""DataGen jobs: running a job locally or on Ray, resumably, into a dataset.

A job (``settings.GenerateConfig``) is split into work units (``units``: object x type x batch index), each
generated from its own seed by a worker (``worker.generate_units``), so any worker produces the same grasps for the
same unit, and a re-run skips units already in the dataset: nothing is lost or duplicated.
A unit's grasps are written first, then its validation results; a unit whose validation is missing (a crash in
between) is validated on the next run.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..dataset.records import GRASPS_TABLE, grasp_schema, validation_table
from ..dataset.store import DatasetStore
from ..errors import OmniDexError
from ..executors import Executor, run_tasks
from .settings import GenerateConfig
from .units import WorkUnit, plan_units, unit_key, unit_seed
from .worker import UnitResult, generate_units, validate_only

__all__ = ["run_generate", "GenerateRun", "FAILURES_TABLE"]

#: Units that could not be generated, with the error (their grasps unit is written empty, so it is not retried).
FAILURES_TABLE = "failures"


@dataclass
class GenerateRun:
    units_done: int = 0
    units_skipped_existing: int = 0
    failed_units: int = 0
    grasps: int = 0
    validated: int = 0
    infeasible: list[tuple[str, int, str]] | None = None
    elapsed_s: float = 0.0
    seconds: dict[str, float] | None = None


def run_generate(path: str | os.PathLike[str], cfg: GenerateConfig, *, executor: Executor = "local",
                 workers: int = 1, ray_address: str | None = None,
                 progress: Callable[[int, int], None] | None = None, stack: dict[str, Any] | None = None,
                 device: str = "cpu", group: int = 4) -> GenerateRun:
    """Run (or resume) a generation job into dataset ``path``; ``progress(units_done, units_total)``.

    ``device``: where the workers synthesise (``cpu`` or ``cuda``, e.g. ``StackConfig.torch_device()``); it is
    not a job parameter, so a job may resume on another device (its new units then round as that device does).
    ``group``: units of one grasp type (on different objects) that a worker optimises in one batch
    (:func:`generate_units`; the grasps of one at a time, up to rounding, fewer seconds per grasp); not a job parameter
    either. A crash loses at most the units of the groups in flight."""
    if group < 1:
        raise ValueError(f"group must be >= 1, got {group}")
    from ..objects.source import find_object
    from ..objects.store import load_object, save_object
    from .configuration import feasible_parts
    from ..taxonomy import get_grasp_type

    from ..plugins import registry

    store = DatasetStore.create(path, seed=cfg.seed, stack=stack or {"hand": cfg.hand, "sim": cfg.sim},
                                params=cfg.model_dump(mode="json"), param_defaults=GenerateConfig.defaults())
    hand = registry().shared("hands", cfg.hand)
    assets = {}
    for name in cfg.objects:
        folder = store.objects_dir / name
        if not folder.is_dir():
            save_object(find_object(name), folder)
        assets[name] = load_object(folder).with_sdf_geometry(cfg.object_sdf)  # the plan's prior samples too

    def parts(obj: str, t: int) -> list[str]:
        return feasible_parts(get_grasp_type(t), assets[obj], hand)

    def feasible(obj: str, t: int) -> str:
        return "" if parts(obj, t) else f"no part of {obj} suits grasp type {t}"

    priors: dict[tuple[str, int, str], dict[str, float] | None] = {}

    def prior(obj: str, t: int, part: str) -> dict[str, float] | None:
        """The sampler's predicted votes for (object, type, part), from the type's first unit's seed and size."""
        if (obj, t, part) not in priors:
            from .planning import vote_prior

            priors[(obj, t, part)] = vote_prior(hand, assets[obj], get_grasp_type(t), part,
                                                unit_seed(cfg.seed, unit_key(obj, t, 0)), min(cfg.batch, cfg.per_type),
                                                cfg.sampler.get("contacts"), cfg.sampler.get("initial"))
        return priors[(obj, t, part)]

    units, skipped = plan_units(cfg, feasible)  # the keys; the parts are planned below unless all are done
    if not units:
        raise OmniDexError("nothing to generate: every (object, grasp type) pair is infeasible")
    keys = [u.key for u in units]
    store.set_plan(GRASPS_TABLE, keys)
    vtable = validation_table(cfg.sim, cfg.protocol) if cfg.sim else None
    if vtable:
        store.set_plan(vtable, keys)
    done = store.completed_units(GRASPS_TABLE)
    vdone = store.completed_units(vtable) if vtable else set()
    # parts are planned per object, so only the objects with unfinished units need it (the same plan as the first
    # run's: deterministic); finished units are not generated again and keep part=None here
    pending = [o for o in cfg.objects if any(u.object == o and u.key not in done for u in units)]
    planned, t_plan = bool(pending), time.perf_counter()
    if planned:
        replanned = {u.key: u for u in plan_units(cfg.model_copy(update={"objects": pending}), feasible, parts,
                                                  prior)[0]}
        units = [replanned.get(u.key, u) for u in units]
    t_plan = time.perf_counter() - t_plan
    tasks: list[tuple[Callable, tuple]] = []
    todo = [u for u in units if u.key not in done]
    by_type: dict[int, list[WorkUnit]] = {}
    for u in todo:  # the plan's order within a type: objects side by side, one group after another
        by_type.setdefault(u.feix_id, []).append(u)
    for us in by_type.values():  # even groups (15 units in groups of at most 4: 4 + 4 + 4 + 3)
        k = math.ceil(len(us) / group)
        for j in range(k):
            tasks.append((generate_units, (str(store.root), cfg, us[j * len(us) // k:(j + 1) * len(us) // k],
                                           device)))
    n_units = len(todo)
    for u in units:
        if u.key in done and vtable and u.key not in vdone:
            tasks.append((validate_only, (str(store.root), cfg, u.key)))
            n_units += 1
    run = GenerateRun(units_skipped_existing=len(units) - n_units, infeasible=skipped,
                      seconds={"plan": t_plan} if planned else {})
    t0 = time.perf_counter()
    if progress:
        progress(0, n_units)
    for _, out in run_tasks(tasks, executor, workers, ray_address):
        for result in (out if isinstance(out, list) else [out]):
            _store_result(store, cfg, vtable, result, run)
            if progress:
                progress(run.units_done, n_units)
    run.elapsed_s = time.perf_counter() - t0 + t_plan  # the planning is part of the job's time
    return run


def _store_result(store: DatasetStore, cfg: GenerateConfig, vtable: str | None, result: UnitResult,
                  run: GenerateRun) -> None:
    """Write one finished unit (grasps, validation, or its failure) and count it in ``run``."""
    from ..sim.validate import validation_schema

    if result.error is not None:
        if not store.has_unit(FAILURES_TABLE, result.key):  # a crash may have come between the two writes
            store.write_unit(FAILURES_TABLE, result.key, [{"unit": result.key, "error": result.error}])
        run.failed_units += 1
    if result.grasps or result.error is not None:
        store.write_unit(GRASPS_TABLE, result.key, result.grasps, schema=grasp_schema())
        run.grasps += len(result.grasps)
    if vtable and result.validation is not None:
        store.write_unit(vtable, result.key, result.validation, schema=validation_schema(cfg.protocol))
        run.validated += len(result.validation)
    for k, v in result.seconds.items():
        run.seconds[k] = run.seconds.get(k, 0.0) + v
    run.units_done += 1
