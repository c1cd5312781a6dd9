"""The ``reasoning`` table: one row per grasp of a dataset, written unit by unit (the grasps table's units), so a
killed run resumes where it stopped and a finished unit is never written twice.

Schema (GraspNet reads it): ``grasp_id`` (the grasps table's id), ``backend``, ``model``, ``agents``, ``coarse``,
``feix_id`` (int), ``feix_name``, ``contact_fingers`` / ``contact_links`` (list<string>), ``palm_contact``,
``flexion`` (list<float>, one per hand finger in the hand's order), ``affordance`` (one of the 16 classes), ``part``,
``human_like``, ``descriptions`` (list<string>, >= 3), ``latency_s``, ``error`` (null when answered).
The run's settings, and its tokens and cost, are kept in ``<table>/_run.json`` beside the parts; the tokens and
cost also in the dataset manifest's ``usage`` (``DatasetStore.record_usage``).
"""

from __future__ import annotations

import json
import os
import time
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pyarrow as pa

from ..dataset.records import GRASPS_TABLE
from ..dataset.store import DatasetStore
from ..errors import ReasonerError
from ..fileio import atomic_write_text
from .backend import ReasoningBackend, Usage
from .cache import ResponseCache
from .inputs import compute_inputs
from .kb import cache_dir
from .pipeline import GraspReasoning, Reasoner, ReasonOptions

__all__ = ["REASONING_TABLE", "reasoning_schema", "reason_dataset", "make_backend", "ReasonRun"]

REASONING_TABLE = "reasoning"
RUN_FILE = "_run.json"


def reasoning_schema() -> pa.Schema:
    s, lst = pa.string(), pa.list_
    return pa.schema([
        ("grasp_id", s), ("backend", s), ("model", s), ("agents", s), ("coarse", s), ("feix_id", pa.int64()),
        ("feix_name", s), ("contact_fingers", lst(s)), ("contact_links", lst(s)), ("palm_contact", pa.bool_()),
        ("flexion", lst(pa.float64())), ("affordance", s), ("part", s), ("human_like", pa.bool_()),
        ("descriptions", lst(s)), ("latency_s", pa.float64()), ("error", s),
    ])


def make_backend(name: str, **kwargs: Any) -> ReasoningBackend:
    """A reasoning backend by plugin name (``llms`` kind); kwargs go to its factory (model, api_base, ...)."""
    from ..plugins import registry

    return registry().create("llms", name, **{k: v for k, v in kwargs.items() if v is not None})


class ReasonRun:
    """What :func:`reason_dataset` did."""

    def __init__(self):
        self.units_done = 0
        self.units_skipped = 0
        self.grasps = 0
        self.failed = 0
        self.usage = Usage()
        self.elapsed_s = 0.0

    def to_json(self) -> dict[str, Any]:
        return {"units_done": self.units_done, "units_skipped_existing": self.units_skipped, "grasps": self.grasps,
                "failed": self.failed, "usage": self.usage.to_json(), "elapsed_s": round(self.elapsed_s, 3)}


def _write_run(path: Path, doc: dict[str, Any]) -> None:
    atomic_write_text(path, json.dumps(doc, indent=2))


def reason_dataset(path: str | os.PathLike[str], backend: str | ReasoningBackend = "offline", *,
                   options: ReasonOptions | None = None, model: str | None = None, api_base: str | None = None,
                   table: str = REASONING_TABLE, workers: int = 1, limit: int | None = None,
                   cache: ResponseCache | None | bool = True, views: Callable | None = None,
                   progress: Callable[[int, int], None] | None = None) -> ReasonRun:
    """Reason every grasp of the dataset at ``path`` into table ``table`` (resumable by unit).

    ``limit``: stop after this many grasps (whole units). ``workers``: concurrent requests within a unit (for
    network backends). A rerun with different settings than the table was started with is refused."""
    options = options or ReasonOptions()
    store = DatasetStore.open(path)
    be = backend if isinstance(backend, ReasoningBackend) else make_backend(backend, model=model, api_base=api_base)
    if cache is True:
        cache = ResponseCache(cache_dir() / "reasoner" / "responses")
    elif cache is False:
        cache = None
    units = sorted(store.completed_units(GRASPS_TABLE))
    if not units:
        raise ReasonerError(f"{path}: the dataset has no grasps (table {GRASPS_TABLE!r} is empty)")
    settings = {"backend": be.name, "model": be.model, "options": options.model_dump()}
    run_path = store.table_dir(table) / RUN_FILE
    if run_path.is_file():
        have = json.loads(run_path.read_text())
        if have.get("settings") != settings:
            raise ReasonerError(f"{run_path}: table {table!r} was written with {have.get('settings')}, this run asks "
                                f"for {settings}; pass --table NAME for a new table")
        usage_total = have.get("usage", {})
    else:
        usage_total = {}
    if options.vision and be.cacheable and not be.vision:
        warnings.warn(f"model {be.model!r} of backend {be.name!r} takes no images: sending text only",
                      UserWarning, stacklevel=2)
    done = store.completed_units(table)
    store.set_plan(table, units)
    reasoner = Reasoner(be, options, cache, views)
    run = ReasonRun()
    t0 = time.perf_counter()
    hands: dict[str, Any] = {}
    assets: dict[tuple[str, float], Any] = {}
    from ..plugins import registry
    from ..sim.validate import dataset_object

    total = store.row_count(GRASPS_TABLE) if limit is None else limit
    for unit in units:
        if unit in done:
            run.units_skipped += 1
            continue
        if limit is not None and run.grasps >= limit:
            break
        g = store.read_unit(GRASPS_TABLE, unit).to_pandas()
        if g.empty:
            store.write_unit(table, unit, [], schema=reasoning_schema())
            continue
        rows: list[GraspReasoning] = []
        for (hand_name, obj), grp in g.groupby(["hand", "object"], sort=False):
            hand = hands.get(hand_name) or hands.setdefault(hand_name, registry().create("hands", hand_name))
            scale = float(grp["object_scale"].iloc[0]) if "object_scale" in grp else 1.0
            if (obj, scale) not in assets:
                a = dataset_object(store, obj)
                assets[(obj, scale)] = a.at_scale(scale)
            asset = assets[(obj, scale)]
            qs = np.stack([np.asarray(q, float) for q in grp["grasp_qpos"]])
            inputs = compute_inputs(hand, asset, qs, grasp_ids=list(grp["grasp_id"]))
            if hasattr(views, "register"):
                for gid, q in zip(grp["grasp_id"], qs):
                    views.register(gid, hand, asset, q)
            if workers > 1:
                with ThreadPoolExecutor(workers) as ex:
                    rows += list(ex.map(reasoner.reason, inputs))
            else:
                rows += [reasoner.reason(x) for x in inputs]
        store.write_unit(table, unit, [r.model_dump() for r in rows], schema=reasoning_schema())
        run.units_done += 1
        run.grasps += len(rows)
        run.failed += sum(r.error is not None for r in rows)
        if progress:
            progress(run.grasps, total)
    run.usage = reasoner.usage
    total_usage = Usage(**{k: usage_total.get(k, 0) for k in ("prompt_tokens", "completion_tokens", "cost_usd",
                                                              "requests", "cached")})
    total_usage.add(run.usage)
    store.record_usage(table, total_usage.to_json())
    _write_run(run_path, {"settings": settings, "usage": total_usage.to_json(),
                          "last_run": run.to_json() | {"finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}})
    run.elapsed_s = time.perf_counter() - t0
    return run
