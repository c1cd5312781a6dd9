"""Fixtures of the reasoner tests: a few grasps of the packaged labelled set, and a small dataset made of them."""

from __future__ import annotations

import pytest

from omnidex_core.dataset import DatasetStore, GraspRecord, grasp_schema
from omnidex_core.reasoner.bench import load_bench


@pytest.fixture(scope="session")
def bench_rows():
    """Twelve labelled LEAP grasps on two objects plus six DLR-HIT II ones (realised states, labels)."""
    rows = load_bench()
    leap = [r for r in rows if r["hand"] == "leap" and r["object"] in ("mug_000", "hammer_000")][:12]
    dlr = [r for r in rows if r["hand"] == "dlr_hit2" and r["object"] == "screwdriver_000"][:6]
    return leap + dlr


def write_dataset(root, rows, per_unit: int = 3, intended=None) -> DatasetStore:
    """A dataset in the store's schema whose grasps are the labelled rows' realised states, ``per_unit`` per
    unit; ``intended(row)`` may override the plan's columns."""
    store = DatasetStore.create(root, seed=0, params={"test": True})
    by_unit: dict[str, list] = {}
    for i, r in enumerate(rows):
        q = [float(v) for v in r["realised_qpos"]]
        unit = f"{r['hand']}|{r['object']}|{i // per_unit:03d}"
        rec = dict(grasp_id=f"{unit}/{i % per_unit}", unit=unit, hand=r["hand"], object=r["object"],
                   object_category=r["object"].rsplit("_", 1)[0], pregrasp_qpos=q, grasp_qpos=q, squeeze_qpos=q,
                   feix_id=r.get("intended_feix_id"), coarse=r.get("intended_coarse") or "",
                   intended_part=r.get("intended_part") or "")
        if intended is not None:
            rec.update(intended(r))
        by_unit.setdefault(unit, []).append(GraspRecord(**rec).to_row())
    for unit, recs in by_unit.items():
        store.write_unit("grasps", unit, recs, schema=grasp_schema())
    return store


@pytest.fixture
def small_dataset(tmp_path, bench_rows):
    write_dataset(tmp_path / "ds", bench_rows[:9])
    return tmp_path / "ds"
