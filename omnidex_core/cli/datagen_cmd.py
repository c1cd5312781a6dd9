"""``omnidex generate``, ``omnidex metrics``, ``omnidex ablate``: grasp dataset generation and its evaluation."""

from __future__ import annotations

import importlib.util
import json
import math
import os
from pathlib import Path
from typing import Optional

import typer
from pydantic import ValidationError
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..config import SEED_MAX
from ..errors import OmniDexError, validation_message
from ..executors import EXECUTORS, check_ray_address
from ..taxonomy.vocab import OPPOSITIONS
from ._common import (MAX_WORKERS, UsageError, check_dataset_dir, check_output_dir, console,
                      err_console, print_json, state)


class GenerateError(UsageError):
    """Bad arguments to generate / ablate."""


def optim_settings(steps: int | None, weights: dict[str, float], settings: dict | None = None) -> dict:
    """GenerateConfig.optim of the CLI options (empty = the optimiser's defaults)."""
    out: dict = dict(settings or {})
    if steps is not None:
        out["steps"] = steps
    flat = {k: v for k, v in (weights or {}).items() if "." not in k}
    by_opp: dict[str, dict] = {}
    for k, v in (weights or {}).items():
        if "." in k:
            opp, name = k.split(".", 1)
            by_opp.setdefault(opp, {})[name] = v
    if flat:
        out["weights"] = flat
    if by_opp:
        out["weights_by_opposition"] = by_opp
    return out


def resolve_objects(spec: str) -> list[str]:
    from ..plugins import registry

    if spec.strip().lower() == "all":
        return registry().create("objects", "builtin").names()
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise GenerateError("--objects needs a comma-separated list of object names, or 'all'")
    return names


def _parse_fields(items: list[str] | None, model: type, option: str, example: str, fields: tuple[str, ...],
                  what: str) -> dict:
    """``["a=1", "b=2"]`` -> values over ``model``'s defaults, checked by ``model``; errors name the option."""
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise GenerateError(f"{option} {item!r}: expected NAME=VALUE, e.g. {option} {example}")
        if name not in fields:
            raise GenerateError(f"{option} {item!r}: unknown {what} {name!r}; known: {', '.join(fields)}")
        try:
            out[name] = float(value)
        except ValueError:
            raise GenerateError(f"{option} {item!r}: {value!r} is not a number") from None
        if not math.isfinite(out[name]):
            raise GenerateError(f"{option} {item!r}: must be a finite number")
    try:
        checked = model(**out)
    except ValidationError as e:
        raise GenerateError(validation_message(e, option, model=model)) from None
    return checked.model_dump(include=set(out))  # the fields' own types (vote_hold_designated=0 -> False)


def _split_by_opposition(items: list[str] | None, option: str, example: str
                         ) -> tuple[list[str], dict[str, list[str]]]:
    """``NAME=VALUE`` items and ``OPPOSITION.NAME=VALUE`` ones (the latter without their prefix, per opposition);
    an unknown opposition is an error naming the option."""
    plain: list[str] = []
    scoped: dict[str, list[str]] = {o: [] for o in OPPOSITIONS}
    for item in items or []:
        head, dot, _ = item.partition("=")[0].partition(".")
        if not dot:
            plain.append(item)
        elif head.strip() in scoped:
            scoped[head.strip()].append(item.split(".", 1)[1])
        else:
            raise GenerateError(f"{option} {item!r}: unknown opposition {head.strip()!r}; known: "
                                f"{', '.join(OPPOSITIONS)} (set per opposition as OPPOSITION.NAME=VALUE, e.g. "
                                f"{option} {example})")
    return plain, scoped


def parse_weights(items: list[str] | None) -> dict[str, float | bool]:
    """``["vote=1", "resist=10", "pad.normal=30"]`` -> energy weights over the defaults, checked against
    ``EnergyWeights``; ``OPPOSITION.NAME`` sets a weight for the grasps of one opposition only
    (``OptimConfig.weights_by_opposition``; ``optim_settings`` splits them off)."""
    from ..datagen.settings import EnergyWeights

    fields = tuple(EnergyWeights.model_fields)
    plain, scoped = _split_by_opposition(items, "--weight", "pad.normal=30")
    out = _parse_fields(plain, EnergyWeights, "--weight", "vote=1", fields, "energy term")
    for opp, its in scoped.items():
        out.update({f"{opp}.{k}": v for k, v in
                    _parse_fields(its, EnergyWeights, f"--weight ({opp} grasps)", "normal=30", fields,
                                  "energy term").items()})
    return out


def optim_fields() -> tuple[str, ...]:
    """The OptimConfig fields ``--optim`` may set: its numeric scalars (weights have ``--weight``)."""
    from ..datagen.settings import OptimConfig

    return tuple(n for n, f in OptimConfig.model_fields.items() if f.annotation in (int, float))


def parse_optim(items: list[str] | None) -> dict[str, float | int]:
    """``["vote_start=0.5", "lr_pos=0.003"]`` -> optimiser settings over the defaults, checked by ``OptimConfig``."""
    from ..datagen.settings import OptimConfig

    return _parse_fields(items, OptimConfig, "--optim", "vote_start=0.5", optim_fields(),
                         "optimiser setting")


def parse_contacts(items: list[str] | None) -> dict[str, float | int]:
    """``["clear_keep=0.5"]`` -> AC-Sampler settings over the defaults, checked by ``ContactSamplerConfig``
    (``GenerateConfig.sampler["contacts"]``)."""
    from ..datagen.settings import ContactSamplerConfig

    return _parse_fields(items, ContactSamplerConfig, "--contacts", "clear_keep=0.5",
                         tuple(ContactSamplerConfig.model_fields), "AC-Sampler setting")


def parse_initial(items: list[str] | None) -> dict[str, float | int]:
    """``["spread=3"]`` -> Tax-DFCSampler settings over the defaults, checked by ``InitialSamplerConfig``
    (``GenerateConfig.sampler["initial"]``; its numeric fields except ``batch``, which is the unit's size)."""
    from ..datagen.settings import InitialSamplerConfig

    fields = tuple(n for n, f in InitialSamplerConfig.model_fields.items()
                   if f.annotation in (int, float) and n != "batch")
    return _parse_fields(items, InitialSamplerConfig, "--initial", "spread=3", fields, "Tax-DFCSampler setting")


def sampler_settings(contacts: list[str] | None, initial: list[str] | None) -> dict:
    """``GenerateConfig.sampler`` from the ``--contacts`` and ``--initial`` items (only the sections given)."""
    out = {}
    if c := parse_contacts(contacts):
        out["contacts"] = c
    if i := parse_initial(initial):
        out["initial"] = i
    return out


def parse_states(items: list[str] | None) -> dict:
    """``["squeeze_force=6", "pad.squeeze_force=4"]`` -> pregrasp / squeeze settings over the defaults
    (``GenerateConfig.states``), checked by ``StatesConfig``: its numeric fields, and ``OPPOSITION.squeeze_force``
    for the grasps of one opposition (``StatesConfig.squeeze_force_by_opposition``)."""
    from ..datagen.settings import StatesConfig

    fields = tuple(n for n, f in StatesConfig.model_fields.items() if f.annotation in (int, float))
    plain, scoped = _split_by_opposition(items, "--states", "pad.squeeze_force=4")
    out = _parse_fields(plain, StatesConfig, "--states", "squeeze_force=6", fields, "pregrasp / squeeze setting")
    by = {}
    for opp, its in scoped.items():
        for item in its:
            name, _, value = item.partition("=")
            if name.strip() != "squeeze_force":
                raise GenerateError(f"--states '{opp}.{item}': only the squeeze force is set per opposition, as "
                                    f"{opp}.squeeze_force=VALUE")
            try:
                by[opp] = float(value)
            except ValueError:
                raise GenerateError(f"--states {opp}.{item}: {value!r} is not a number") from None
            if not math.isfinite(by[opp]):
                raise GenerateError(f"--states {opp}.{item}: must be a finite number")
    if by:
        try:
            StatesConfig(squeeze_force_by_opposition=by)
        except ValidationError as e:
            raise GenerateError(validation_message(e, "--states")) from None
        out["squeeze_force_by_opposition"] = by
    return out


def optim_from_text(steps: int | None, weights: str, settings: str) -> dict:
    """``optim_settings`` from comma-separated ``NAME=VALUE`` lists (the benchmarks' ``--weights`` / ``--optim``
    form), e.g. ``optim_from_text(None, "vote=0,resist=10", "vote_start=0.5")``."""
    items = lambda text: [kv for kv in text.split(",") if kv.strip()]  # noqa: E731
    return optim_settings(steps, parse_weights(items(weights)), parse_optim(items(settings)))


def resolve_types(spec: str, hand_name: str) -> list[int]:
    """Feix ids for ``spec`` ("all" = every type the hand can do); an explicitly named infeasible type is an error."""
    from ..taxonomy import assess_types, hand_finger_names, load_taxonomy

    kb = load_taxonomy()
    fingers = hand_finger_names(hand_name).fingers
    verdicts = {v.type.id: v for v in assess_types(fingers, hand_name)}
    if spec.strip().lower() == "all":
        return [i for i, v in verdicts.items() if v.feasible]
    if not [k for k in spec.split(",") if k.strip()]:
        raise GenerateError(f"--types {spec!r} names no grasp type; give Feix ids or names (e.g. 1,9,tripod) or "
                            "'all'")
    out = []
    for t in kb.resolve(spec):
        v = verdicts[t.id]
        if not v.feasible:
            raise GenerateError(f"--types: grasp type {t.id} ({t.name}) is not feasible for hand {hand_name!r}: "
                                f"{v.reason}")
        out.append(t.id)
    return out


def _job_config(out: Path, *, feasibility: bool = True, **fields):
    """The ``GenerateConfig`` of the CLI's values, checked (``datagen.checks.check_job``) before anything is written:
    an error names the flag; nothing is created. ``feasibility``: also load the hand and objects to check that some
    (object, type) pair can be grasped (once per job: ablate's rows share hand, objects and types)."""
    from ..datagen.checks import check_job
    from ..datagen.settings import GenerateConfig
    from ..objects.paths import CACHE_ENV, cache_root

    try:
        cfg = GenerateConfig(**fields)
    except ValidationError as e:
        raise GenerateError(validation_message(e, "generation job", model=GenerateConfig)) from None
    from ..dataset import DatasetStore

    DatasetStore.check_resume(out, seed=cfg.seed, stack={"hand": cfg.hand, "sim": cfg.sim},
                              params=cfg.model_dump(mode="json"), param_defaults=GenerateConfig.defaults())
    check_output_dir(cache_root(), f"${CACHE_ENV} (the cache directory)")
    check_job(cfg, out, feasibility=feasibility)
    return cfg


#: generate's flags that say how a job runs, not what it makes (the ones --from-manifest takes)
RUN_FLAGS = ("out", "workers", "executor", "ray_address", "group", "json", "from_manifest")


def _only_run_flags(ctx: typer.Context) -> None:
    """With --from-manifest the job is the manifest's: a job flag on the command line is an error naming it."""
    from .job_settings import setting_key

    given = [p.opts[0] for p in ctx.command.params if (k := setting_key(p)) and k not in RUN_FLAGS
             and getattr(ctx.get_parameter_source(p.name), "name", "") == "COMMANDLINE"]
    if given:
        raise GenerateError(f"--from-manifest reruns the recorded job; drop {', '.join(given)} (or --from-manifest)")


def _job_from_manifest(path: Path, out: Path):
    """The job a dataset manifest records (its ``params``: the resolved ``GenerateConfig``), checked as a job from
    flags is."""
    from ..dataset.store import MANIFEST_NAME, DatasetStore

    folder = path if path.is_dir() else path.parent
    if not path.is_dir() and path.name != MANIFEST_NAME:
        raise GenerateError(f"--from-manifest {path}: expected a dataset's {MANIFEST_NAME} (or its folder)")
    try:
        params = DatasetStore.open(folder).manifest.params
    except OmniDexError as exc:
        raise GenerateError(f"--from-manifest {path}: {exc}") from None
    if not params:
        raise GenerateError(f"--from-manifest {path}: the manifest records no generation job (params is empty)")
    return _job_config(out, **params)


def _progress_bar(label: str, disable: bool):
    return Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn(),
                    console=err_console, disable=disable)


def _run(out: Path, cfg, executor: str, workers: int, ray_address: Optional[str], quiet: bool, label: str,
         device: str = "cpu", group: int = 4):
    from ..datagen.pipeline import run_generate

    with _progress_bar(label, quiet) as bar:
        task = bar.add_task(label, total=None)
        return run_generate(out, cfg, executor=executor, workers=workers, ray_address=ray_address,
                            progress=lambda d, t: bar.update(task, completed=d, total=t), device=device,
                            group=group)


def _metrics(path: Path):
    from ..datagen.metrics import metrics_for_dataset

    return metrics_for_dataset(path)


def attach(app: typer.Typer) -> None:
    @app.command("generate")
    def generate(
        ctx: typer.Context,
        out: Path = typer.Option(..., "--out", "-o", help="Dataset directory (created, or resumed)."),
        hand: Optional[str] = typer.Option(None, "--hand", help="Hand plugin (default: the config's)."),
        objects: str = typer.Option("all", "--objects", help="Comma-separated object names, or 'all' (builtin)."),
        types: str = typer.Option("all", "--types", help="'all' feasible types, or Feix ids/names: 1,9,tripod."),
        per_type: int = typer.Option(8, "--per-type", min=1, help="Grasps per (object, grasp type)."),
        batch: int = typer.Option(8, "--batch", min=1, help="Grasps per work unit."),
        method: str = typer.Option("omnidex", "--method", help="omnidex | dexgraspnet | dexgraspnet+tax_dfc | "
                                                               "dexgraspnet+ac"),
        sim: Optional[str] = typer.Option(None, "--sim", help="Validator (default: the config's; 'none' = skip)."),
        protocol: str = typer.Option("fc", "--protocol", help="fc | gravity6"),
        executor: str = typer.Option("local", "--executor", help="local (process pool) | ray"),
        ray_address: Optional[str] = typer.Option(None, "--ray-address", help="Ray cluster (default: local Ray)."),
        workers: int = typer.Option(os.cpu_count() or 1, "--workers", "-w", min=1, max=MAX_WORKERS,
                                    help="Worker processes."),
        group: int = typer.Option(4, "--group", min=1, help="Units of one grasp type (on different objects) a "
                                  "worker optimises in one batch: the same grasps up to rounding, less time each."),
        seed: Optional[int] = typer.Option(None, "--seed", min=0, max=SEED_MAX,
                                           help="Job seed (default: the config's)."),
        steps: Optional[int] = typer.Option(None, "--steps", min=0, help="Optimisation steps (default: the "
                                            "method's: 300 ours, 6000 DexGraspNet)."),
        settle: bool = typer.Option(False, "--settle", help="Store each grasp as one closing in the validation "
                                    "simulator left it (fingers where they stopped, relative to where the object "
                                    "rests), unless that loses the object or an intended finger or part."),
        balance_parts: bool = typer.Option(True, "--balance-parts/--random-parts", help="Plan target parts so "
                                           "each object's feasible parts get grasps evenly, or draw one per unit."),
        part_plan: str = typer.Option("match", "--part-plan", help="With --balance-parts: 'match' balances the "
                                      "planned grasps per part and gives each part the types the sampler predicts "
                                      "to realise it; 'votes' balances the predicted votes; 'count' only the "
                                      "planned grasps."),
        object_sdf: str = typer.Option("mesh", "--object-sdf", help="What the samplers, optimiser and pregrasp "
                                       "search measure the object by: 'mesh' or 'collision' (the union of the "
                                       "convex pieces the simulators collide with)."),
        weight: Optional[list[str]] = typer.Option(None, "--weight", help="Energy weight over the defaults, "
                                                   "NAME=VALUE (repeatable), e.g. --weight vote=0 --weight resist=10 "
                                                   "(fields of datagen.settings.EnergyWeights); OPPOSITION.NAME=VALUE "
                                                   "for the grasps of one opposition (pad, side, palm), e.g. "
                                                   "--weight pad.normal=30."),
        optim: Optional[list[str]] = typer.Option(None, "--optim", help="Optimiser setting over the defaults, "
                                                  "NAME=VALUE (repeatable), e.g. --optim vote_start=0.5 (numeric "
                                                  "fields of datagen.settings.OptimConfig)."),
        contacts: Optional[list[str]] = typer.Option(None, "--contacts", help="AC-Sampler setting over the "
                                                     "defaults, NAME=VALUE (repeatable), e.g. --contacts "
                                                     "clear_keep=0.5 (fields of datagen.contacts."
                                                     "ContactSamplerConfig)."),
        initial: Optional[list[str]] = typer.Option(None, "--initial", help="Tax-DFCSampler setting over the "
                                                    "defaults, NAME=VALUE (repeatable), e.g. --initial spread=3 "
                                                    "(numeric fields of datagen.settings.InitialSamplerConfig)."),
        states: Optional[list[str]] = typer.Option(None, "--states", help="Pregrasp / squeeze setting over the "
                                                   "defaults, NAME=VALUE (repeatable; numeric fields of "
                                                   "datagen.settings.StatesConfig), OPPOSITION.squeeze_force=VALUE "
                                                   "for one opposition, e.g. --states pad.squeeze_force=4."),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary."),
        from_manifest: Optional[Path] = typer.Option(None, "--from-manifest", help="Rerun the job a dataset's "
                                                     "manifest.json records (hand, objects, types, seed, every "
                                                     "setting) into --out; only --out and the flags of how it "
                                                     "runs (--workers, --executor, --ray-address, --group, --json) "
                                                     "go with it."),
    ):
        """Generate a grasp dataset (resumable: re-running skips finished units)."""
        from ..datagen.settings import METHODS, PART_PLANS
        from ..objects.asset import SDF_GEOMETRIES

        st = state(ctx)
        stack = st.config()
        check_dataset_dir(out, "--out")
        if from_manifest is not None:
            _only_run_flags(ctx)
        hand = hand or stack.hand
        st.registry.get("hands", hand)
        if method not in METHODS:
            raise GenerateError(f"--method {method!r} is unknown; choose from {', '.join(METHODS)}")
        if executor not in EXECUTORS:
            raise GenerateError(f"--executor {executor!r} is unknown; choose {' or '.join(EXECUTORS)}")
        if executor == "ray" and importlib.util.find_spec("ray") is None:
            raise GenerateError("--executor ray needs Ray, which is not installed: pip install omnidex[ray]")
        if executor == "ray" and (why := check_ray_address(ray_address)) is not None:
            raise GenerateError(f"--ray-address {ray_address}: {why}")
        if part_plan not in PART_PLANS:
            raise GenerateError(f"--part-plan {part_plan!r} is unknown; choose from {', '.join(PART_PLANS)}")
        if object_sdf not in SDF_GEOMETRIES:
            raise GenerateError(f"--object-sdf {object_sdf!r} is unknown; choose from {', '.join(SDF_GEOMETRIES)}")
        sim = stack.sim if sim is None else (None if sim.lower() == "none" else sim)
        if sim is not None:
            st.registry.get("sims", sim)
        if settle and sim is None:
            raise GenerateError("--settle needs a simulator to settle the grasps in; drop --sim none (or --settle)")
        if from_manifest is not None:
            cfg = _job_from_manifest(from_manifest, out)
        else:
            cfg = _job_config(out, hand=hand, objects=resolve_objects(objects), types=resolve_types(types, hand),
                              per_type=per_type, batch=batch, seed=stack.seed if seed is None else seed,
                              method=method, sim=sim, protocol=protocol, settle=settle, balance_parts=balance_parts,
                              part_plan=part_plan, object_sdf=object_sdf,
                              optim=optim_settings(steps, parse_weights(weight), parse_optim(optim)),
                              sampler=sampler_settings(contacts, initial), states=parse_states(states))
        run = _run(out, cfg, executor, workers, ray_address, json_, "generating", stack.torch_device(), group)
        summary = {"schema": 1, "dataset": str(out), "units_done": run.units_done, "units_failed": run.failed_units,
                   "units_already_done": run.units_skipped_existing, "grasps": run.grasps,
                   "validated": run.validated, "elapsed_s": run.elapsed_s,
                   "grasps_per_s": run.grasps / run.elapsed_s if run.elapsed_s > 0 else None,
                   "stage_seconds": run.seconds,
                   "infeasible": [{"object": o, "feix_id": t, "reason": r} for o, t, r in run.infeasible or []]}
        if json_:
            print_json(summary)
            return
        console.print(f"{run.grasps} grasps in {run.units_done} units ({run.units_skipped_existing} already done) "
                      f"in {run.elapsed_s:.1f} s -> {out}")
        if run.infeasible:
            console.print(f"[dim]{len(run.infeasible)} (object, type) pairs skipped as infeasible[/]")

    @app.command("metrics")
    def metrics(path: Path = typer.Argument(..., help="Dataset directory."),
                by: Optional[str] = typer.Option(None, "--by", help="Also success, penetration and match rates "
                                                 "per group: type | opposition | object | part."),
                objects: Optional[str] = typer.Option(None, "--objects", help="Only these objects' grasps "
                                                      "(comma-separated)."),
                types: Optional[str] = typer.Option(None, "--types", help="Only these grasp types' grasps (Feix "
                                                    "ids or names, comma-separated)."),
                parts: Optional[str] = typer.Option(None, "--parts", help="Only the grasps planned on these parts "
                                                    "(object/part, or a part name for that part of every object; "
                                                    "comma-separated)."),
                json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
        """Diversity, semantics and physics metrics of a dataset (the paper's table + the benchmark's)."""
        from ..datagen.metrics import load_dataset_tables, metrics_for_dataset
        from ..datagen.report import DATASET_COLUMNS, format_breakdown, format_table
        from ..datagen.success import BREAKDOWNS, breakdown

        if by is not None and by not in BREAKDOWNS:
            raise GenerateError(f"--by {by!r}: expected one of {', '.join(BREAKDOWNS)}")
        tables = load_dataset_tables(path)  # read once for the metrics and the breakdown
        if objects is not None or types is not None or parts is not None:
            names = (lambda text: None if text is None else [x.strip() for x in text.split(",") if x.strip()])
            tables = tables.subset(objects=names(objects), parts=names(parts),
                                   types=None if types is None else resolve_types(types, tables.hand))
        data = metrics_for_dataset(path, tables=tables)
        groups = breakdown(tables.grasps, tables.validation, by) if by else None
        from ..reasoner.metrics import format_reasoning_metrics, reasoning_metrics

        reasoned = reasoning_metrics(path, target_parts=tables.targets)  # None without a reasoning table
        if json_:
            doc = {"schema": 1, "dataset": str(path), "metrics": data.model_dump(mode="json")}
            if groups is not None:
                doc["breakdown"] = {"by": by, "groups": [g.model_dump(mode="json") for g in groups]}
            if reasoned is not None:
                doc["reasoning"] = reasoned.model_dump(mode="json")
            print_json(doc)
            return
        console.print(format_table({path.name: data}, columns=DATASET_COLUMNS))
        if groups is not None:
            from rich.console import Console

            # piped or redirected output is not cut to 80 columns (the type names and seven rates need ~90)
            (console if console.is_terminal else Console(width=120)).print(format_breakdown(groups, by))
        if reasoned is not None:
            from rich.console import Console

            (console if console.is_terminal else Console(width=140)).print(format_reasoning_metrics(reasoned))

    @app.command("ablate")
    def ablate(
        ctx: typer.Context,
        out: Path = typer.Option(..., "--out", "-o", help="Directory; one dataset per method under it."),
        hand: Optional[str] = typer.Option(None, "--hand"),
        objects: str = typer.Option("all", "--objects"),
        types: str = typer.Option("all", "--types"),
        per_type: int = typer.Option(4, "--per-type", min=1),
        batch: int = typer.Option(8, "--batch", min=1),
        workers: int = typer.Option(os.cpu_count() or 1, "--workers", "-w", min=1, max=MAX_WORKERS),
        seed: Optional[int] = typer.Option(None, "--seed", min=0, max=SEED_MAX),
        steps: int = typer.Option(300, "--steps", min=1, help="Optimisation steps, the same for every row."),
        weight: Optional[list[str]] = typer.Option(None, "--weight", help="Energy weight of the omnidex row's "
                                                   "optimiser, NAME=VALUE (repeatable; the DexGraspNet-style rows "
                                                   "keep DexGraspNet's energy)."),
        optim: Optional[list[str]] = typer.Option(None, "--optim", help="Optimiser setting of the omnidex row, "
                                                  "NAME=VALUE (repeatable), as for generate."),
        balance_parts: bool = typer.Option(True, "--balance-parts/--random-parts", help="omnidex row: plan "
                                           "target parts evenly, or draw one per unit (as for generate)."),
        json_: bool = typer.Option(False, "--json"),
    ):
        """The paper's dataset table: baseline, + Tax-DFCSampler, + AC-Sampler, ours; same objects, grasp budget,
        optimisation steps and seed."""
        from ..datagen.report import format_table
        from ..datagen.settings import METHODS

        st = state(ctx)
        stack = st.config()
        check_output_dir(out, "--out")
        hand = hand or stack.hand
        st.registry.get("hands", hand)
        base = dict(hand=hand, objects=resolve_objects(objects), types=resolve_types(types, hand), per_type=per_type,
                    batch=batch, seed=stack.seed if seed is None else seed, sim=stack.sim, balance_parts=balance_parts)
        ours = optim_settings(steps, parse_weights(weight), parse_optim(optim))
        device = stack.torch_device()
        cfgs = {}
        for method in METHODS:  # every row checked before the first is written
            sub = out / method.replace("+", "_")
            check_dataset_dir(sub, "--out")
            cfgs[method] = _job_config(sub, method=method, optim=ours if method == "omnidex" else {"steps": steps},
                                       feasibility=not cfgs, **base)
        rows = {}
        for method, cfg in cfgs.items():
            sub = out / method.replace("+", "_")
            _run(sub, cfg, "local", workers, None, json_, method, device)
            rows[method] = _metrics(sub)
        dumped = {k: v.model_dump(mode="json") for k, v in rows.items()}
        (out / "ablation.json").write_text(json.dumps(dumped, indent=2))
        if json_:
            print_json({"schema": 1, "out": str(out), "rows": dumped})
            return
        console.print(format_table(rows))
