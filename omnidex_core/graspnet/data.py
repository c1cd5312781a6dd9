"""GraspNet training data: validated DataGen grasps + the Reasoner's descriptions + partial point clouds.

    omnidex graspnet data DATASET... --out DIR [--test-objects a,b] [--clouds 16] [--points 1024]

``DIR`` holds three files, each written atomically (a crash leaves the previous version or nothing):

``grasps.parquet``  one row per validated grasp (``success`` in the dataset's ``validation.<sim>.fc`` table) that
                    the Reasoner described: its three states' qpos, its ``split``, its ``instructions`` (the
                    descriptions kept for training) and ``heldout_instructions`` (kept out of training: the split
                    by instruction), and the semantic labels an instruction asks for (``feix_id``, ``feix_name``,
                    ``coarse``, ``contact_fingers``, ``part``, ``affordance``, ``palm_contact``, ``n_fingers``:
                    the Reasoner's where it gave them, else the realised ones the dataset stores).
``clouds.parquet``  per object ``clouds`` partial point clouds (``objects.pointcloud.partial_point_cloud``: one
                    random camera each, depth noise ``noise_std``), object frame, ``n_points`` x 3 float32.
``meta.json``       hand, source datasets, parameters, row counts per split.

Splits: ``test`` = the grasps on ``test_objects`` (held-out object instances); of the rest, a seeded
``val_fraction`` of the grasps is ``val`` and the others ``train``. Per grasp the last ``heldout_instructions``
descriptions are held out (the split by instruction).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import DatasetError, GraspNetError
from ..fileio import atomic_target, atomic_write_text

if TYPE_CHECKING:
    from ..dataset import DatasetStore

__all__ = ["DataParams", "GraspNetData", "build_data", "load_data", "data_meta", "check_sources", "SPLITS"]

SPLITS = ("train", "val", "test")
GRASPS_FILE, CLOUDS_FILE, META_FILE = "grasps.parquet", "clouds.parquet", "meta.json"
FORMAT = "omnidex-graspnet-data"


@dataclass(frozen=True)
class DataParams:
    test_objects: tuple[str, ...] = ()
    val_fraction: float = 0.1
    clouds: int = 16
    n_points: int = 1024
    noise_std: float = 0.002
    heldout_instructions: int = 1
    sim: str | None = None
    seed: int = 0


def _grasps_schema() -> pa.Schema:
    f64, s, ls = pa.float64(), pa.string(), pa.list_(pa.string())
    return pa.schema([
        ("grasp_id", s), ("dataset", s), ("hand", s), ("object", s), ("object_category", s), ("split", s),
        ("pregrasp_qpos", pa.list_(f64)), ("grasp_qpos", pa.list_(f64)), ("squeeze_qpos", pa.list_(f64)),
        ("instructions", ls), ("heldout_instructions", ls),
        ("feix_id", pa.int64()), ("feix_name", s), ("coarse", s), ("contact_fingers", ls), ("part", s),
        ("affordance", s), ("palm_contact", pa.bool_()), ("n_fingers", pa.int64()),
    ])


def _validation_table(store, sim: str | None) -> str:
    tables = [t for t in store.tables() if t.startswith("validation.") and t.endswith(".fc")]
    if sim is not None:
        want = f"validation.{sim}.fc"
        if want not in tables:
            raise GraspNetError(f"{store.root}: no table {want} (validated tables: {', '.join(tables) or 'none'})")
        return want
    if not tables:
        raise GraspNetError(f"{store.root}: no validation table (validation.<sim>.fc); run omnidex validate first")
    return "validation.mujoco.fc" if "validation.mujoco.fc" in tables else tables[0]


def _listish(v: Any) -> list:
    if v is None:
        return []
    if isinstance(v, float) and np.isnan(v):
        return []
    return [x for x in list(v)]


def _text(v: Any) -> str:
    if v is None or (isinstance(v, float) and np.isnan(v)):
        return ""
    return str(v)


def _open_sources(datasets: Sequence[str | os.PathLike[str]], sim: str | None) -> list[tuple[DatasetStore, str]]:
    """Each dataset opened once, with its fc validation table: ``(store, table)``; every one must open and have a
    ``reasoning`` table and an fc validation table."""
    from ..dataset import DatasetStore
    from ..reasoner import REASONING_TABLE

    if not datasets:
        raise GraspNetError("give at least one dataset directory")
    out = []
    for path in datasets:
        try:
            store = DatasetStore.open(path)
        except DatasetError as exc:
            raise GraspNetError(str(exc)) from None
        if REASONING_TABLE not in store.tables():
            raise GraspNetError(f"{path}: no {REASONING_TABLE!r} table; run omnidex reason run {path} first")
        out.append((store, _validation_table(store, sim)))
    return out


def check_sources(datasets: Sequence[str | os.PathLike[str]], sim: str | None = None
                  ) -> list[tuple[DatasetStore, str]]:
    """Every dataset opens and has a ``reasoning`` table and an fc validation table (checked before any work).
    Returns the opened stores with their fc table, for :func:`build_data`'s ``sources``."""
    return _open_sources(datasets, sim)


def described_grasps(store: DatasetStore, vt: str) -> tuple[list[dict[str, Any]], str]:
    """The validated (fc table ``vt``), described grasps of one opened dataset as row dicts (without split /
    clouds) and its hand."""
    from ..reasoner import REASONING_TABLE

    path = store.root
    g = store.read("grasps").to_pandas()
    v = store.read(vt, columns=["grasp_id", "success"]).to_pandas()
    r = store.read(REASONING_TABLE).to_pandas()
    for col in ("grasp_id", "descriptions"):
        if col not in r.columns:
            raise GraspNetError(f"{path}: table {REASONING_TABLE!r} has no column {col!r}")
    ok = set(v.loc[v["success"].fillna(False).astype(bool), "grasp_id"])
    reason = {row["grasp_id"]: row for row in r.to_dict("records")}
    hands = set(g["hand"]) if len(g) else set()
    if len(hands) > 1:
        raise GraspNetError(f"{path}: grasps of several hands ({', '.join(sorted(hands))})")
    rows = []
    for row in g.to_dict("records"):
        gid = row["grasp_id"]
        if gid not in ok or gid not in reason:
            continue
        rs = reason[gid]
        if _text(rs.get("error")):
            continue
        desc = [d.strip() for d in _listish(rs.get("descriptions")) if isinstance(d, str) and d.strip()]
        if not desc:
            continue
        fingers = [str(f) for f in _listish(rs.get("contact_fingers"))] or [str(f) for f in
                                                                             _listish(row.get("contact_fingers"))]
        feix = rs.get("feix_id")
        feix = int(feix) if feix is not None and not (isinstance(feix, float) and np.isnan(feix)) else \
            (int(row["feix_id"]) if row.get("feix_id") is not None else -1)
        part = _text(rs.get("part")) or _text(row.get("affordance_vote"))
        palm = rs.get("palm_contact")
        palm = bool(row.get("palm_contact")) if palm is None or (isinstance(palm, float) and np.isnan(palm)) \
            else bool(palm)
        rows.append({
            "grasp_id": gid, "dataset": str(Path(path).resolve()), "hand": row["hand"], "object": row["object"],
            "object_category": _text(row.get("object_category")),
            "pregrasp_qpos": [float(x) for x in row["pregrasp_qpos"]],
            "grasp_qpos": [float(x) for x in row["grasp_qpos"]],
            "squeeze_qpos": [float(x) for x in row["squeeze_qpos"]],
            "descriptions": desc, "feix_id": feix,
            "feix_name": _text(rs.get("feix_name")) or _text(row.get("feix_name")),
            "coarse": _text(rs.get("coarse")) or _text(row.get("coarse")),
            "contact_fingers": fingers, "part": part,
            "affordance": _text(rs.get("affordance")) or _text(row.get("intended_affordance")),
            "palm_contact": palm, "n_fingers": len(fingers),
        })
    return rows, (hands.pop() if hands else "")


def build_data(datasets: Sequence[str | os.PathLike[str]], out: str | os.PathLike[str], params: DataParams,
               progress: Callable[[int, int], None] | None = None,
               sources: list[tuple[DatasetStore, str]] | None = None) -> dict[str, Any]:
    """Build ``out`` from ``datasets`` (see the module docstring); returns the meta.json content. ``sources``:
    the datasets as :func:`check_sources` opened them (opened here when not given)."""
    from ..objects.pointcloud import partial_point_cloud
    from ..sim.validate import dataset_object

    sources = _open_sources(datasets, params.sim) if sources is None else sources
    if not 0 <= params.val_fraction < 1:
        raise GraspNetError(f"--val-fraction must be in [0, 1), got {params.val_fraction}")
    if params.clouds < 1 or params.n_points < 1:
        raise GraspNetError("--clouds and --points must be >= 1")
    rows: list[dict[str, Any]] = []
    hand = ""
    for store, vt in sources:
        path = store.root
        try:
            got, h = described_grasps(store, vt)
        except DatasetError as exc:
            raise GraspNetError(str(exc)) from None
        if h and hand and h != hand:
            raise GraspNetError(f"{path}: grasps of hand {h!r}, the other datasets' are of {hand!r}")
        hand = hand or h
        rows += got
    if not rows:
        raise GraspNetError(f"{', '.join(map(str, datasets))}: no validated grasp with a description")
    objects = sorted({r["object"] for r in rows})
    unknown = sorted(set(params.test_objects) - set(objects))
    if unknown:
        raise GraspNetError(f"--test-objects: {', '.join(unknown)} not in the datasets (objects: "
                            f"{', '.join(objects)})")
    rng = np.random.default_rng(params.seed)
    test = set(params.test_objects)
    for r in rows:
        desc = r.pop("descriptions")
        k = min(params.heldout_instructions, len(desc) - 1) if len(desc) > 1 else 0
        r["instructions"], r["heldout_instructions"] = desc[:len(desc) - k] if k else desc, desc[len(desc) - k:]
        r["split"] = "test" if r["object"] in test else ("val" if rng.random() < params.val_fraction else "train")
    # clouds: each object from the first dataset with grasps on it (the copy beside the grasps)
    stores = {str(store.root.resolve()): store for store, _ in sources}
    src = {}
    for r in rows:
        src.setdefault(r["object"], stores[r["dataset"]])
    clouds = {"object": [], "cloud": [], "points": []}
    total = len(objects) * params.clouds
    done = 0
    for oi, obj in enumerate(objects):
        asset = dataset_object(src[obj], obj)
        for c in range(params.clouds):
            pc = partial_point_cloud(asset, n_points=params.n_points, n_views=1, seed=params.seed * 100003 +
                                     oi * 1009 + c, noise_std=params.noise_std)
            clouds["object"].append(obj)
            clouds["cloud"].append(c)
            clouds["points"].append(pc.points.astype(np.float32).ravel().tolist())
            done += 1
            if progress:
                progress(done, total)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    counts = {s: sum(r["split"] == s for r in rows) for s in SPLITS}
    meta = {"format": FORMAT, "version": 1, "hand": hand, "datasets": [str(Path(p).resolve()) for p in datasets],
            "objects": {s: sorted({r["object"] for r in rows if r["split"] == s}) for s in SPLITS},
            "rows": counts, "params": {**params.__dict__, "test_objects": list(params.test_objects)}}
    with atomic_target(out / GRASPS_FILE) as tmp:
        pq.write_table(pa.Table.from_pylist(rows, schema=_grasps_schema()), tmp)
    with atomic_target(out / CLOUDS_FILE) as tmp:
        pq.write_table(pa.table({"object": clouds["object"], "cloud": pa.array(clouds["cloud"], pa.int64()),
                                 "points": pa.array(clouds["points"], pa.list_(pa.float32()))}), tmp)
    atomic_write_text(out / META_FILE, json.dumps(meta, indent=2))
    return meta


@dataclass
class GraspNetData:
    """A loaded data directory: grasp rows (pandas) and each object's clouds (C, N, 3) float32."""

    root: Path
    meta: dict[str, Any]
    grasps: Any  # pandas.DataFrame
    clouds: dict[str, np.ndarray]

    @property
    def hand(self) -> str:
        return self.meta["hand"]

    def split(self, name: str):
        return self.grasps[self.grasps["split"] == name].reset_index(drop=True)

    def fingerprint(self) -> str:
        import hashlib

        h = hashlib.sha256()
        for f in (GRASPS_FILE, CLOUDS_FILE):
            h.update((self.root / f).read_bytes())
        return h.hexdigest()[:16]


def data_meta(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The meta.json of a data directory; ``GraspNetError`` when it is not one."""
    root = Path(path)
    meta_path = root / META_FILE
    if not meta_path.is_file():
        raise GraspNetError(f"{root} is not a GraspNet data directory (no {META_FILE}); make one with "
                            "omnidex graspnet data DATASET... --out DIR")
    try:
        meta = json.loads(meta_path.read_text())
    except json.JSONDecodeError as exc:
        raise GraspNetError(f"{meta_path}: not valid JSON: {exc}") from None
    if meta.get("format") != FORMAT:
        raise GraspNetError(f"{meta_path}: format {meta.get('format')!r} is not {FORMAT!r}")
    return meta


def load_data(path: str | os.PathLike[str]) -> GraspNetData:
    root = Path(path)
    meta = data_meta(root)
    grasps = pq.read_table(root / GRASPS_FILE).to_pandas()
    ct = pq.read_table(root / CLOUDS_FILE).to_pandas()
    clouds: dict[str, list] = {}
    for obj, pts in zip(ct["object"], ct["points"]):
        clouds.setdefault(obj, []).append(np.asarray(pts, np.float32).reshape(-1, 3))
    return GraspNetData(root, meta, grasps, {k: np.stack(v) for k, v in clouds.items()})
