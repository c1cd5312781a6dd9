"""Validate a dataset's grasps in one or more simulators, in parallel, resumably; compare the simulators.

Work unit = one unit of the ``grasps`` table x one simulator x one protocol; its results are written as the same
unit of table ``validation.<sim>.<protocol>``, so a re-run skips what is done and a crash loses only the units in
flight. Workers are processes (spawned, one torch thread each); each builds its hand and object scenes once.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyarrow as pa

from ..dataset.records import GRASPS_TABLE, GraspRecord, validation_table
from ..dataset.store import DatasetStore
from ..errors import DatasetError
from ..executors import run_tasks
from .backend import SimScene
from .protocols import PROTOCOLS, get_protocol
from .types import direction_key

__all__ = ["ValidationJob", "SceneCache", "validate_unit", "validate_records", "validate_dataset",
           "validation_summary", "validation_schema", "cohen_kappa", "dataset_object"]


@dataclass(frozen=True)
class ValidationJob:
    dataset: str
    unit: str
    sim: str
    protocol: str


def validation_schema(protocol: str) -> pa.Schema:
    f64, b, s = pa.float64(), pa.bool_(), pa.string()
    fields = [("grasp_id", s), ("protocol", s), ("sim", s), ("success", b), ("prefilter_passed", b),
              ("pen_pregrasp_hand_object_m", f64), ("pen_pregrasp_hand_hand_m", f64),
              ("pen_grasp_hand_object_m", f64), ("pen_grasp_hand_hand_m", f64),
              ("hand_bodies_in_contact", pa.int64()), ("note", s)]
    for name in PROTOCOLS[protocol].direction_names:
        k = direction_key(name)
        fields += [(f"{k}_passed", b), (f"{k}_translation_m", f64), (f"{k}_rotation_deg", f64)]
    return pa.schema(fields)


def dataset_object(store: DatasetStore, name: str):
    """An object of the dataset: its stored copy beside the grasps, else the registered object sources."""
    from ..objects.source import find_object
    from ..objects.store import load_object

    folder = store.objects_dir / name
    if folder.is_dir():
        return load_object(folder)
    return find_object(name)


def validate_unit(job: ValidationJob) -> list[dict[str, Any]]:
    """Run one work unit; returns the result rows (in the unit's grasp order)."""
    store = DatasetStore.open(job.dataset)
    records = [GraspRecord.from_row(r) for r in store.read_unit(GRASPS_TABLE, job.unit).to_pylist()]
    return validate_records(records, job.sim, job.protocol, lambda name: dataset_object(store, name))


class SceneCache:
    """One loaded simulator backend per (hand, object, scale) of the grasp records it is asked for.

        scenes = SceneCache("mujoco", protocol.physics, lambda name: dataset_object(store, name))
        backend, scene = scenes.get(record)
        ...
        scenes.close()
    """

    def __init__(self, sim: str, physics: Any, load_object: Callable[[str], Any]):
        self.sim, self.physics, self.load_object = sim, physics, load_object
        self._scenes: dict[tuple[str, str, float], tuple[Any, SimScene]] = {}

    def get(self, rec: GraspRecord) -> tuple[Any, SimScene]:
        from ..plugins import registry

        key = (rec.hand, rec.object, rec.object_scale)
        if key not in self._scenes:
            # object_scale and asset.scale are both sizes relative to the source's geometry, and the loaded
            # vertices are at asset.scale already: only the ratio is applied (ObjectAsset.at_scale)
            asset = self.load_object(rec.object).at_scale(rec.object_scale)
            scene = SimScene(registry().shared("hands", rec.hand), rec.object, asset.convex_pieces(), self.physics)
            backend = registry().create("sims", self.sim)
            backend.load(scene)
            self._scenes[key] = (backend, scene)
        return self._scenes[key]

    def close(self) -> None:
        for backend, _ in self._scenes.values():
            backend.close()
        self._scenes.clear()


def validate_records(records: Sequence[GraspRecord], sim: str, protocol_name: str,
                     load_object: Callable[[str], Any]) -> list[dict[str, Any]]:
    """Validate grasp records in simulator ``sim`` under a protocol; one scene per (hand, object, scale)."""
    protocol = get_protocol(protocol_name)
    rows: list[dict[str, Any]] = []
    scenes = SceneCache(sim, protocol.physics, load_object)
    try:
        for rec in records:
            backend, scene = scenes.get(rec)
            result = protocol.run(backend, scene, rec.states())
            rows.append({"grasp_id": rec.grasp_id, **result.to_row(list(protocol.direction_names))})
    finally:
        scenes.close()
    return rows


@dataclass
class ValidationRun:
    validated_units: int = 0
    validated_grasps: int = 0
    skipped_units: int = 0
    elapsed_s: float = 0.0


def validate_dataset(path: str | os.PathLike[str], sims: Sequence[str], protocols: Sequence[str] = ("fc",),
                     workers: int = 1, progress: Callable[[int, int], None] | None = None) -> ValidationRun:
    """Validate every grasp not yet validated for each (sim, protocol); ``progress(done, total)`` in grasps."""
    from ..plugins import registry

    store = DatasetStore.open(path)
    for p in protocols:
        get_protocol(p)  # unknown names fail before any work
    for s in sims:
        entry = registry().get("sims", s)
        if not entry.available:
            raise DatasetError(f"simulator {s!r} is unavailable: {entry.reason}")
    units = sorted(store.completed_units(GRASPS_TABLE))
    if not units:
        raise DatasetError(f"{path}: no grasps to validate (table {GRASPS_TABLE!r} is empty)")
    counts = {u: store.read_unit(GRASPS_TABLE, u, columns=["grasp_id"]).num_rows for u in units}
    jobs: list[ValidationJob] = []
    run = ValidationRun()
    for sim in sims:
        for proto in protocols:
            table = validation_table(sim, proto)
            store.set_plan(table, units)
            done = store.completed_units(table)
            for u in units:
                if u in done:
                    run.skipped_units += 1
                else:
                    jobs.append(ValidationJob(str(store.root), u, sim, proto))
    total = sum(counts[j.unit] for j in jobs)
    finished = 0
    t0 = time.perf_counter()

    def _write(job: ValidationJob, rows: list[dict[str, Any]]) -> None:
        nonlocal finished
        store.write_unit(validation_table(job.sim, job.protocol), job.unit, rows,
                         schema=validation_schema(job.protocol))
        finished += len(rows)
        run.validated_units += 1
        run.validated_grasps += len(rows)
        if progress:
            progress(finished, total)

    if progress:
        progress(0, total)
    for i, rows in run_tasks([(validate_unit, (job,)) for job in jobs], "local", workers):
        _write(jobs[i], rows)
    run.elapsed_s = time.perf_counter() - t0
    return run


def cohen_kappa(a: np.ndarray, b: np.ndarray) -> float:
    """Cohen's kappa of two boolean verdict vectors (1.0 when they agree and neither varies)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    po = float(np.mean(a == b))
    pa_, pb = float(a.mean()), float(b.mean())
    pe = pa_ * pb + (1 - pa_) * (1 - pb)
    if pe >= 1.0:
        return 1.0 if po == 1.0 else 0.0
    return (po - pe) / (1 - pe)


def validation_summary(path: str | os.PathLike[str], sims: Iterable[str] | None = None,
                       protocols: Iterable[str] | None = None, max_examples: int = 5) -> dict[str, Any]:
    """Success rate per simulator and pairwise agreement (percent, Cohen's kappa, example disagreements)."""
    store = DatasetStore.open(path)
    found: dict[str, dict[str, dict[str, bool]]] = {}
    for table in store.tables():
        parts = table.split(".")
        if len(parts) != 3 or parts[0] != "validation":
            continue
        _, sim, proto = parts
        if (sims is not None and sim not in sims) or (protocols is not None and proto not in protocols):
            continue
        t = store.read(table, columns=["grasp_id", "success"]).to_pydict()
        found.setdefault(proto, {})[sim] = dict(zip(t["grasp_id"], t["success"]))
    out: dict[str, Any] = {}
    for proto, by_sim in sorted(found.items()):
        sims_out = {s: {"validated": len(v), "success": int(sum(v.values())),
                        "rate": (sum(v.values()) / len(v)) if v else None} for s, v in sorted(by_sim.items())}
        pairs = []
        names = sorted(by_sim)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                common = sorted(set(by_sim[a]) & set(by_sim[b]))
                va = np.array([by_sim[a][g] for g in common], bool)
                vb = np.array([by_sim[b][g] for g in common], bool)
                differ = [g for g, x, y in zip(common, va, vb) if x != y]
                pairs.append({"a": a, "b": b, "n": len(common),
                              "agreement": float(np.mean(va == vb)) if common else None,
                              "kappa": cohen_kappa(va, vb) if common else None,
                              "disagreements": differ[:max_examples], "n_disagreements": len(differ),
                              "only_a_holds": int((va & ~vb).sum()), "only_b_holds": int((vb & ~va).sum())})
        out[proto] = {"sims": sims_out, "agreement": pairs}
    return out
