"""DataGen jobs: work units, one unit's generation, and running a job locally or on Ray, resumably.

A job = hand x objects x grasp types x ``per_type`` grasps, split into work units of at most ``batch`` grasps
(object x type x batch index). Each unit is generated from its own seed (derived from the job seed and the unit
key), so any worker produces the same grasps for the same unit, and a re-run skips units already in the dataset:
nothing is lost or duplicated. A unit's grasps are written first, then its validation results; a unit whose
validation is missing (a crash in between) is validated on the next run.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, NamedTuple

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..dataset.records import GRASPS_TABLE, GraspRecord, grasp_schema, validation_table
from ..dataset.store import DatasetStore
from ..errors import OmniDexError
from ..executors import run_tasks
from .settings import METHODS, PART_PLANS, EnergyWeights, GenerateConfig, OptimConfig, StatesConfig

__all__ = ["GenerateConfig", "WorkUnit", "plan_units", "generate_unit", "run_generate", "unit_seed", "METHODS"]

#: Units that could not be generated, with the error (their grasps unit is written empty, so it is not retried).
FAILURES_TABLE = "failures"


@dataclass(frozen=True)
class WorkUnit:
    key: str
    object: str
    feix_id: int
    index: int  # batch index within (object, type)
    size: int  # grasps in this unit
    part: str | None = None  # planned target part (tried first; None = drawn by f_config)


def unit_key(obj: str, feix_id: int, index: int) -> str:
    return f"{obj}|t{feix_id:02d}|b{index:03d}"


def unit_seed(job_seed: int, key: str) -> int:
    """A per-unit seed: the same for the same job seed and unit, independent of scheduling."""
    digest = hashlib.sha256(f"{job_seed}:{key}".encode()).digest()
    return int.from_bytes(digest[:8], "little") & 0x7FFF_FFFF_FFFF_FFFF


def plan_units(cfg: GenerateConfig, feasible: Callable[[str, int], str] | None = None,
               parts: Callable[[str, int], Sequence[str]] | None = None,
               prior: Callable[[str, int, str], dict[str, float] | None] | None = None
               ) -> tuple[list[WorkUnit], list[tuple[str, int, str]]]:
    """All work units of a job, and the (object, type, reason) pairs skipped as infeasible.

    ``parts(object, type)``: the parts that type may target on that object; given (and ``cfg.balance_parts``),
    each unit is planned a part by :func:`balance_parts` (with ``prior``: by the votes it predicts)."""
    units, skipped = [], []
    n_batches = math.ceil(cfg.per_type / cfg.batch)
    for obj in cfg.objects:
        for t in cfg.types:
            if feasible is not None:
                reason = feasible(obj, t)
                if reason:
                    skipped.append((obj, t, reason))
                    continue
            for b in range(n_batches):
                size = min(cfg.batch, cfg.per_type - b * cfg.batch)
                units.append(WorkUnit(unit_key(obj, t, b), obj, t, b, size))
    if parts is not None and cfg.balance_parts and cfg.method == "omnidex":
        units = balance_parts(units, parts, cfg.seed, prior, cfg.part_plan)
    return units, skipped


def balance_parts(units: Sequence[WorkUnit], parts: Callable[[str, int], Sequence[str]], seed: int = 0,
                  prior: Callable[[str, int, str], dict[str, float] | None] | None = None,
                  mode: str = "match") -> list[WorkUnit]:
    """Plan a target part per unit so that each object's parts get grasps as evenly as possible.

    Greedy, most constrained first: per object, the units whose type can target the fewest parts choose first, each
    the feasible part with the fewest grasps planned so far, ties broken by a hash of the job seed, unit and part
    (so the plan is the same on every run and resume). Units keep their order; a unit with no feasible part keeps
    ``part=None``.

    ``prior(object, type, part)``: the predicted vote shares of that type's grasps on that part
    (:func:`~.planning.vote_prior`; None: the sampler finds no start there, so the part is planned only when no
    other is). With it (``mode`` "match" or "votes") the plan minimises sum(grasps per part ^ 2) + sum(size^2 *
    (1 - share)) over the units, the share being that of the unit's grasps predicted to vote for its part:
    "match" counts the grasps planned per part, so the balance comes first and among equally balanced plans
    each part goes to the types predicted to realise it (a mug's handle to the pinches, its body to the wraps
    that would touch the body from the handle); "votes" counts the grasps predicted to vote for each part, which
    balances the realised parts at the price of planning more types on parts they are predicted to miss. The
    greedy takes that cost unit by unit, then a local search (`_PartPlan.improve`) moves or swaps units while it
    falls. "count" (or no prior): the plain rule above."""
    if mode not in PART_PLANS:
        raise ValueError(f"mode must be one of {PART_PLANS}, got {mode!r}")
    if prior is None:
        mode = "count"
    planned: dict[str, str] = {}
    by_obj: dict[str, list[WorkUnit]] = {}
    for u in units:
        by_obj.setdefault(u.object, []).append(u)
    for obj, group in by_obj.items():
        options, shares = {}, {}
        for u in group:
            opts = list(parts(obj, u.feix_id))
            # a unit with one part has no choice: its prior is needed only to count its votes
            ask = mode != "count" and (len(opts) > 1 or mode == "votes")
            pr = {p: prior(obj, u.feix_id, p) if ask else {p: 1.0} for p in opts}
            # parts the sampler cannot start on: only when nothing else is left
            options[u.key] = [p for p in opts if pr[p] is not None] or opts
            shares[u.key] = {p: pr[p] or {p: 1.0} for p in opts}
        plan = _PartPlan(shares, planned, votes=mode == "votes")
        for u in sorted(group, key=lambda u: (len(options[u.key]), u.feix_id, u.index)):
            if options[u.key]:
                plan.place(u, min(options[u.key], key=lambda p: (round(plan.delta(u, p), 9),
                                                                 unit_seed(seed, f"{u.key}|{p}"))))
        if mode != "count":
            plan.improve([u for u in group if options[u.key]], options)
    return [dataclasses.replace(u, part=planned.get(u.key)) for u in units]


class _PartPlan:
    """One object's plan and its cost, sum over parts of counted grasps^2 + sum over units of size^2 * (1 - share
    of its grasps predicted to vote for its part) (:func:`balance_parts`)."""

    def __init__(self, shares: dict[str, dict[str, dict[str, float]]], planned: dict[str, str], votes: bool):
        self.shares, self.planned, self.votes = shares, planned, votes
        self.counts: dict[str, float] = {}

    def _counted(self, u: WorkUnit, p: str) -> dict[str, float]:
        return {q: u.size * s for q, s in self.shares[u.key][p].items()} if self.votes else {p: float(u.size)}

    def _miss(self, u: WorkUnit, p: str) -> float:
        return u.size ** 2 * (1.0 - self.shares[u.key][p].get(p, 0.0))

    def _shift(self, add: dict[str, float], sub: dict[str, float]) -> float:
        """Change of sum(counts^2) when ``add`` is counted and ``sub`` no longer is."""
        keys = set(add) | set(sub)
        return sum((self.counts.get(q, 0.0) + add.get(q, 0.0) - sub.get(q, 0.0)) ** 2 - self.counts.get(q, 0.0) ** 2
                   for q in keys)

    def _apply(self, add: dict[str, float], sub: dict[str, float]) -> None:
        for q in set(add) | set(sub):
            self.counts[q] = self.counts.get(q, 0.0) + add.get(q, 0.0) - sub.get(q, 0.0)

    def delta(self, u: WorkUnit, p: str) -> float:
        """Cost added by planning the (unplanned) unit ``u`` on ``p``."""
        return self._shift(self._counted(u, p), {}) + self._miss(u, p)

    def place(self, u: WorkUnit, p: str) -> None:
        self._apply(self._counted(u, p), {})
        self.planned[u.key] = p

    def improve(self, group: list[WorkUnit], options: dict[str, list[str]], max_passes: int = 50) -> None:
        """Local search: move a unit to another of its parts, or swap two units' parts, while the cost falls. The
        greedy alone is order-bound: a wrap planned on a handle before the pinches that realise it better would
        stay there."""
        for _ in range(max_passes):
            improved = False
            for u in group:
                old = self.planned[u.key]
                for p in options[u.key]:
                    if p == old:
                        continue
                    add, sub = self._counted(u, p), self._counted(u, old)
                    if self._shift(add, sub) + self._miss(u, p) - self._miss(u, old) < -1e-9:
                        self._apply(add, sub)
                        self.planned[u.key], improved, old = p, True, p
            for i, u in enumerate(group):
                for v in group[i + 1:]:
                    pu, pv = self.planned[u.key], self.planned[v.key]
                    if pu == pv or pv not in options[u.key] or pu not in options[v.key]:
                        continue
                    add = _merged(self._counted(u, pv), self._counted(v, pu))
                    sub = _merged(self._counted(u, pu), self._counted(v, pv))
                    gain = (self._shift(add, sub) + self._miss(u, pv) + self._miss(v, pu) - self._miss(u, pu)
                            - self._miss(v, pv))
                    if gain < -1e-9:
                        self._apply(add, sub)
                        self.planned[u.key], self.planned[v.key], improved = pv, pu, True
            if not improved:
                return


def _merged(a: dict[str, float], b: dict[str, float]) -> dict[str, float]:
    out = dict(a)
    for q, v in b.items():
        out[q] = out.get(q, 0.0) + v
    return out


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


def _check_hint(hand, where: str, model: type, values: dict[str, Any]) -> None:
    """A hand annotation's ``datagen.<where>`` values checked by ``model``; what it rejects is an error naming the
    hand and the field."""
    from pydantic import ValidationError

    from .configuration import DataGenError

    try:
        model(**values)
    except ValidationError as e:
        why = "; ".join(f"{'.'.join(map(str, err['loc']))}: {err['msg']}" for err in e.errors())
        raise DataGenError(f"hand {hand.name!r}: annotation datagen.{where}: {why}") from None


def optim_config(settings: dict[str, Any], hand) -> OptimConfig:
    """The optimiser's settings for ``hand``: the job's ``settings`` (GenerateConfig.optim) over the hand
    annotation's ``datagen`` hints over the defaults. Per opposition the order is defaults < hand ``weights`` < hand
    ``weights_by_opposition`` < job ``weights`` < job ``weights_by_opposition``: a weight the job names replaces the
    hand's in every opposition. Weights that EnergyWeights rejects (an unknown name, a negative value) are an error
    naming the hand."""
    hints = hand.annotation.datagen
    hinted = dict(hints.weights)
    for where, w in [("weights", hinted)] + [(f"weights_by_opposition.{o}", dict(v))
                                             for o, v in hints.weights_by_opposition.items()]:
        _check_hint(hand, where, EnergyWeights, w)
    if not hinted and not hints.weights_by_opposition:
        return OptimConfig(**settings)
    job = settings.get("weights") or {}
    job = job.model_dump(exclude_unset=True) if isinstance(job, EnergyWeights) else dict(job)
    job_opp = dict(settings.get("weights_by_opposition") or {})
    by_opp = {o: {k: x for k, x in v.items() if k not in job} for o, v in hints.weights_by_opposition.items()}
    for o, v in job_opp.items():
        by_opp[o] = {**by_opp.get(o, {}), **dict(v)}
    return OptimConfig(**{**settings, "weights": {**hinted, **job},
                          "weights_by_opposition": {o: v for o, v in by_opp.items() if v}})


def states_config(settings: dict[str, Any], hand) -> StatesConfig:
    """The pregrasp / squeeze settings for ``hand``: the job's ``settings`` (GenerateConfig.states) over the hand
    annotation's ``datagen.states`` over the defaults. ``squeeze_force_by_opposition`` entries merge per
    opposition, and a ``squeeze_force`` the job sets replaces the hand's per-opposition ones (as for the energy
    weights, ``optim_config``). Settings that StatesConfig rejects are an error naming the hand."""
    hinted = dict(hand.annotation.datagen.states)
    _check_hint(hand, "states", StatesConfig, hinted)
    key = "squeeze_force_by_opposition"
    by_opp = {} if "squeeze_force" in settings else dict(hinted.get(key) or {})
    by_opp.update(settings.get(key) or {})
    return StatesConfig(**{**hinted, **settings, key: by_opp})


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


def _validate_only(dataset: str, cfg: GenerateConfig, key: str) -> UnitResult:
    from ..sim.validate import ValidationJob, validate_unit

    return UnitResult(key=key, grasps=[], validation=validate_unit(ValidationJob(dataset, key, cfg.sim,
                                                                                  cfg.protocol)))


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


def run_generate(path: str | os.PathLike[str], cfg: GenerateConfig, *, executor: Literal["local", "ray"] = "local",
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
            tasks.append((_validate_only, (str(store.root), cfg, u.key)))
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
