"""One worker's share of a DataGen job: work units generated (and validated, if the job says so), no files touched.

:func:`generate_units` samples, optimises (the units of one grasp type in one batch), derives the grasp states,
measures the realised semantics and, with ``GenerateConfig.sim``, validates; it returns one :class:`UnitResult`
per unit for the job's driver (``pipeline.run_generate``) to write. Objects and hands are loaded once per worker.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..dataset.records import GraspRecord
from ..dataset.store import DatasetStore
from ..errors import OmniDexError
from .hand_settings import optim_config, states_config
from .settings import GenerateConfig
from .units import WorkUnit, unit_seed

__all__ = ["UnitResult", "generate_unit", "generate_units", "validate_only"]


class UnitResult(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True)

    key: str
    grasps: list[dict[str, Any]]
    validation: list[dict[str, Any]] | None = None
    seconds: dict[str, float] = Field(default_factory=dict)
    error: str | None = None  # the unit could not be generated (deterministically: a re-run would fail again)


_OBJECTS: dict[tuple[str, str], Any] = {}


def _object(dataset: str, name: str, sdf_geometry: str = "mesh"):
    """The dataset's object, loaded once per worker (its SDF grids and convex pieces are memoised on it), whose
    ``sdf()`` is of ``sdf_geometry`` (``GenerateConfig.object_sdf``)."""
    if (dataset, name) not in _OBJECTS:
        from ..sim.validate import dataset_object

        _OBJECTS[(dataset, name)] = dataset_object(DatasetStore.open(dataset), name)
    return _OBJECTS[(dataset, name)].with_sdf_geometry(sdf_geometry)


def _synthesise_baseline(cfg: GenerateConfig, hand, asset, gtype, unit: WorkUnit, rng: np.random.Generator,
                         timings: dict[str, float]):
    """A DexGraspNet-style method's unit: configuration -> its sampler and optimiser. Returns (config, res)."""
    from .baseline import run_baseline
    from .configuration import f_config

    t = time.perf_counter()
    config = f_config(gtype, hand, asset, rng)
    timings["sample"] = time.perf_counter() - t
    t = time.perf_counter()
    res = run_baseline(hand, asset, config, cfg.method, unit.size, rng, **cfg.optim)
    timings["optimise"] = time.perf_counter() - t
    return config, res


_DEVICE_HANDS: dict[tuple[str, str], Any] = {}


def _hand_on(name: str, device: str):
    """The job's hand model for synthesis in this worker: the registry's shared instance on the CPU, else a copy
    moved to ``device`` (the shared instance stays on the CPU for the simulators, which pass it numpy joints)."""
    from ..plugins import registry

    if device == "cpu":
        return registry().shared("hands", name)
    if (name, device) not in _DEVICE_HANDS:
        _DEVICE_HANDS[(name, device)] = registry().create("hands", name).to(device)
    return _DEVICE_HANDS[(name, device)]


def generate_unit(dataset: str, cfg: GenerateConfig, unit: WorkUnit, device: str = "cpu") -> UnitResult:
    """Generate (and validate, if the job says so) one work unit. Runs in a worker; touches no files.

    ``device``: the torch device of sampling, optimisation, states and semantics (a resolved name, ``cpu`` or
    ``cuda``); the simulators always run on the CPU. Another device rounds differently, so a unit generated on it
    ends in other grasps than on the CPU (from the same plan)."""
    return generate_units(dataset, cfg, [unit], device)[0]


class _Sampled(NamedTuple):
    """An omnidex unit sampled in :func:`generate_units` and waiting for its batch's optimisation."""

    unit: WorkUnit
    asset: Any
    gtype: Any
    config: Any
    init: Any
    timings: dict[str, float]


def generate_units(dataset: str, cfg: GenerateConfig, units: Sequence[WorkUnit], device: str = "cpu"
                   ) -> list[UnitResult]:
    """Generate (and validate) several work units in one worker, one :class:`UnitResult` per unit, in order.

    With the omnidex method, the units of one grasp type (on different objects) are optimised in one batch
    (``optimise_many``: the grasps of one unit at a time, to the bit on LEAP, at a lower cost per grasp; a hand
    with mesh collision shapes can round a few grasps differently); each unit keeps its own
    seed, sampling, states, semantics and validation. Units of other types, or whose configurations differ, are
    optimised in separate batches."""
    import torch

    from ..taxonomy import get_grasp_type

    torch.set_num_threads(1)
    hand = _hand_on(cfg.hand, device)
    results: dict[str, UnitResult] = {}
    ready: list[_Sampled] = []
    for unit in units:
        seed = unit_seed(cfg.seed, unit.key)
        rng = np.random.default_rng(seed)
        torch.manual_seed(seed)
        asset, gtype = _object(dataset, unit.object, cfg.object_sdf), get_grasp_type(unit.feix_id)
        timings: dict[str, float] = {}
        try:
            if cfg.method == "omnidex":
                config, init = _sample(cfg, hand, asset, gtype, unit, rng, timings)
                ready.append(_Sampled(unit, asset, gtype, config, init, timings))
            else:
                config, res = _synthesise_baseline(cfg, hand, asset, gtype, unit, rng, timings)
                results[unit.key] = _finish_unit(cfg, unit, hand, asset, gtype, config, res, timings)
        except OmniDexError as exc:  # e.g. no initial pose passed the collision filter: record it, go on
            results[unit.key] = UnitResult(key=unit.key, grasps=[], validation=[] if cfg.sim else None,
                                           seconds=timings, error=f"{type(exc).__name__}: {exc}")
    if ready:
        from .optimize import batch_key, optimise_many

        buckets: dict[tuple, list[int]] = {}
        for i, r in enumerate(ready):
            buckets.setdefault(batch_key(r.init), []).append(i)
        for rows in buckets.values():
            t = time.perf_counter()
            optimised = optimise_many(hand, [(ready[i].asset, ready[i].init) for i in rows],
                                      optim_config(cfg.optim, hand))
            spent = time.perf_counter() - t
            total = sum(ready[i].init.q.shape[0] for i in rows)
            for i, res in zip(rows, optimised):
                unit, asset, gtype, config, init, timings = ready[i]
                timings["optimise"] = spent * init.q.shape[0] / total  # the batch's time, shared by grasps
                results[unit.key] = _finish_unit(cfg, unit, hand, asset, gtype, config, res, timings)
    return [results[u.key] for u in units]


def _sample(cfg: GenerateConfig, hand, asset, gtype, unit: WorkUnit, rng: np.random.Generator,
            timings: dict[str, float]):
    """f_config + AC-Sampler + Tax-DFCSampler (falling back to the object's other feasible parts) -> (config,
    initial poses)."""
    from .initial import sample_starts

    t = time.perf_counter()
    config, _, init = sample_starts(hand, asset, gtype, unit.size, rng, prefer=unit.part,
                                    contacts=cfg.sampler.get("contacts"), initial=cfg.sampler.get("initial"))
    timings["sample"] = time.perf_counter() - t
    return config, init


def _finish_unit(cfg: GenerateConfig, unit: WorkUnit, hand, asset, gtype, config, res,
                 timings: dict[str, float]) -> UnitResult:
    """Optimised grasps of one unit -> states, realised semantics, records and (if the job says so) validation."""
    from ..plugins import registry
    from .semantics import intent_realised, realised_semantics
    from .states import derive_states

    t = time.perf_counter()
    batch = derive_states(hand, asset, res, states_config(cfg.states, hand))
    sem = realised_semantics(hand, asset, batch)
    if cfg.settle and cfg.sim:
        from ..sim import FCProtocol, SimScene
        from .settle import keep_settled, select_grasps, settle_batch

        t_settle = time.perf_counter()
        closing = FCProtocol()
        with registry().create("sims", cfg.sim) as backend:
            backend.load(SimScene(_hand_on(cfg.hand, "cpu"), unit.object, asset.convex_pieces(), closing.physics))
            settled, _ = settle_batch(batch, backend, closing, limits=(hand.lower, hand.upper))
        timings["settle"] = time.perf_counter() - t_settle
        t += timings["settle"]
        sem_settled = realised_semantics(hand, asset, settled)
        keep = keep_settled(sem, sem_settled, config.active_fingers, config.part)
        batch, sem = select_grasps(keep, (settled, sem_settled), (batch, sem))
    timings["semantics"] = time.perf_counter() - t
    energies = {k: v.detach().cpu().numpy() for k, v in res.energies.items()}
    pre, grasp, squeeze = (x.detach().cpu().double().numpy() for x in (batch.pregrasp, batch.grasp, batch.squeeze))
    intended_links = sorted({link for links in config.contact_links.values() for link in links})
    records = []
    for i in range(grasp.shape[0]):
        fingers = sorted(sem.contact_fingers[i])
        fingers_match, affordance_match = intent_realised(sem, i, config.active_fingers, config.part)
        records.append(GraspRecord(
            grasp_id=f"{unit.key}/{i}", unit=unit.key, hand=cfg.hand, object=unit.object,
            object_category=asset.category, object_scale=float(asset.scale),
            pregrasp_qpos=pre[i].tolist(), grasp_qpos=grasp[i].tolist(), squeeze_qpos=squeeze[i].tolist(),
            feix_id=gtype.id, feix_name=gtype.name, coarse=str(gtype.coarse), opposition=str(gtype.opposition),
            intended_fingers=sorted(config.active_fingers), intended_links=intended_links,
            intended_part=config.part, intended_affordance=config.affordance,
            contact_links=sorted(sem.contact_links[i]), contact_fingers=fingers, palm_contact=bool(sem.palm_contact[i]),
            part_contact_counts={k: int(v) for k, v in sem.part_counts[i].items()},
            affordance_vote=sem.affordance_vote[i],
            fingers_match=fingers_match, affordance_match=affordance_match,
            energies={k: float(v[i]) for k, v in energies.items()},
            max_penetration_m=float(sem.max_penetration[i]), method=cfg.method, seed=cfg.seed))
    out = UnitResult(key=unit.key, grasps=[r.to_row() for r in records], seconds=timings)
    if cfg.sim:
        from ..sim.validate import validate_records

        t = time.perf_counter()
        out.validation = validate_records(records, cfg.sim, cfg.protocol, lambda name: asset)
        out.seconds["validate"] = time.perf_counter() - t
    return out


def validate_only(dataset: str, cfg: GenerateConfig, key: str) -> UnitResult:
    from ..sim.validate import ValidationJob, validate_unit

    return UnitResult(key=key, grasps=[], validation=validate_unit(ValidationJob(dataset, key, cfg.sim,
                                                                                  cfg.protocol)))
