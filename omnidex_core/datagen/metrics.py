"""Dataset metrics: the paper's dataset table (diversity, contact coverage, affordance diversity) plus the
MuJoCo grasp benchmark's (PCA diversity, success, penetration) and our semantic match rates.

Input is a dataset's ``grasps`` table as a pandas DataFrame (columns of ``GraspRecord``), optionally one
``validation.<sim>.<protocol>`` table (``grasp_id``, ``success``, ...) and per-grasp contact maps. Every
definition below is what :func:`dataset_metrics` computes; the README quotes them.

Definitions (natural logarithm throughout; poses from ``grasp_qpos``, the grasp state, in the object frame).
The diversity metrics (KLs, STDs, AHD, PCA) use every grasp of the table, or with ``MetricsConfig(subset="kept")``
only those whose validation succeeded; success, penetration and match rates always use every grasp.

* ``kl_type`` -- KL(P_gen || U) = sum_i p_i ln(p_i N) over the N feasible types of the hand (the paper's
  formula). U is uniform over the feasible types; a type with no grasp contributes 0 (0 ln 0 = 0), so no
  smoothing is needed (KL in this direction is always finite, at most ln N). ``type_source``:
  ``"intended"`` counts ``feix_id`` (one grasp = one count); ``"realised"`` classifies each grasp from what it
  touches: its signature is the set of fingers in contact plus ``palm`` if the palm touches, each feasible type's
  signature is its mapping's ``contact_fingers`` plus ``palm`` if the type has palm contact, and the grasp's unit
  mass is split equally among the types of highest Jaccard similarity (so a dataset that is uniform over types
  and realises every type's signature scores exactly 0). Grasps without contact, or whose intended type is not
  feasible, are left out (counted in ``n_type_unassigned``). ``"auto"`` = intended when every row has a
  ``feix_id``, else realised. The default is ``"realised"``: the pipeline writes the unit's type as ``feix_id`` even
  for the baseline rows, so intended types would rate every row as uniform by construction.
* ``std_translation_cm`` / ``std_orientation_rad`` / ``std_joint_rad`` -- per object, the sample standard
  deviation (ddof = 1) of each coordinate over its grasps, averaged over the coordinates (3 wrist xyz in cm;
  3 rotation-vector components; n_dof joints in rad), then averaged over objects with >= 2 grasps (each object
  weighs the same). Orientation is parameterised as the rotation vector (axis * angle, radians) of each grasp's
  wrist rotation *relative to the object's mean wrist rotation* (Markley quaternion mean), so the value measures
  angular spread and has no jump at angle pi.
* ``ahd_cm`` -- the paper's average Hausdorff distance between contact semantic maps, in cm. C_i = the object
  surface points in contact with grasp i (metres, object frame). For two maps
  AHD(C_i, C_j) = mean_{x in C_i} min_{y in C_j} |x - y| + mean_{y in C_j} min_{x in C_i} |y - x|
  (the sum of the two directed mean distances, exactly the paper's equation; two copies of a set shifted by t,
  with points farther apart than |t|, give 2|t|). Per object: mean of AHD over all unique pairs i < j of its grasps
  with non-empty maps; the score is the mean over objects with >= 2 such grasps. For speed at most
  ``ahd_max_grasps`` grasps per object and ``ahd_max_points`` points per map are drawn without replacement with a
  seeded generator (``seed``, object name). The paper's table marks it lower-is-better although its text reads
  higher as wider coverage; we report the number and keep the table's arrow. :func:`contact_maps_from_grasps`
  builds the maps from a grasps table: the object's ``settings.SEMANTIC_POINTS`` (2048) seeded surface samples
  within ``settings.DEFAULT_DELTA`` (3 mm) of a hand link at the grasp state (``semantics.contact_map``).
* ``kl_affordance`` -- per object, the distribution of ``affordance_vote`` (the part with most in-contact points)
  over the object's candidate parts, KL from uniform over those parts (same formula), averaged over objects with
  >= 1 voted grasp. Candidate parts: ``target_parts[object]`` when given (pass the same mapping for every row of an
  ablation, e.g. the parts the configuration sampler may target), else every non-empty ``intended_part`` or
  ``affordance_vote`` that occurs for that object in the table. Grasps with an empty vote (no contact) or a vote
  outside the candidates are left out (``n_affordance_unassigned``).
  ``kl_affordance_planned``: the same KL of the ``intended_part`` column over the same candidates, i.e. of the
  plan before any grasp is realised (a floor the plan sets: parts that few types fit get few grasps planned).
* ``pca_cumulative`` -- the benchmark's diversity: PCA of the pooled (all objects) feature rows
  [wrist xyz (m), wrist rotation vector (rad, of the quaternion itself, angle in [0, pi]), joints (rad)],
  centred, not scaled; the cumulative explained-variance ratio of the top 1..5 components (lower = more diverse).
* ``success_rate`` -- mean of ``success`` over grasps of the table that have a validation row.
* ``mean/max_penetration_mm`` -- of ``max_penetration_m`` (our SDF-based deepest hand-object penetration at the
  grasp state); ``sim_mean/max_penetration_mm`` from the validation table's ``pen_grasp_hand_object_m``;
  ``sim_mean/max_self_penetration_mm`` from its ``pen_grasp_hand_hand_m`` (the benchmark's self-penetration: the
  deepest contact between two hand links at the grasp state).
* ``fingers_match_rate`` / ``affordance_match_rate`` -- fraction of True among rows where the flag is set;
  the ``_kept`` variants restrict to grasps whose validation succeeded.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from .diversity import (affordance_kl, ahd_score, kl_from_uniform, pca_diversity, pose_std, qpos_features,
                        state_qpos, type_distribution, type_signature)
from .settings import SEMANTIC_POINTS, MetricsConfig
from .success import quality_rates

__all__ = ["DatasetMetrics", "dataset_metrics", "contact_maps_from_grasps", "DatasetTables", "load_dataset_tables",
           "metrics_for_dataset"]


class DatasetMetrics(BaseModel):
    """One row of the dataset table (JSON-able; ``None`` = not computable from the given tables)."""

    model_config = ConfigDict(extra="forbid")

    n_grasps: int  # grasps the diversity metrics were computed on
    n_objects: int
    subset: str = "all"
    # grasp diversity (paper)
    kl_type: float | None = None
    n_types: int = 0
    type_source: str = ""
    n_type_unassigned: int = 0
    std_translation_cm: float | None = None
    std_orientation_rad: float | None = None
    std_joint_rad: float | None = None
    # contact surface coverage / affordance diversity (paper)
    ahd_cm: float | None = None
    ahd_pairs: int = 0
    kl_affordance: float | None = None
    n_affordance_unassigned: int = 0
    kl_affordance_planned: float | None = None
    # benchmark
    pca_cumulative: list[float] = Field(default_factory=list)
    n_validated: int = 0
    success_rate: float | None = None
    mean_penetration_mm: float | None = None
    max_penetration_mm: float | None = None
    sim_mean_penetration_mm: float | None = None
    sim_max_penetration_mm: float | None = None
    sim_mean_self_penetration_mm: float | None = None
    sim_max_self_penetration_mm: float | None = None
    # semantics
    fingers_match_rate: float | None = None
    affordance_match_rate: float | None = None
    fingers_match_rate_kept: float | None = None
    affordance_match_rate_kept: float | None = None


# -- the table -------------------------------------------------------------------------------------------------------
def _feasible(hand_name: str | None, feasible_type_ids: Sequence[int] | None
              ) -> tuple[list[int], dict[int, frozenset[str]] | None]:
    from ..taxonomy import feasible_types, get_grasp_type, hand_finger_names

    from ..errors import OmniDexError

    fts = None
    if hand_name:
        try:
            fts = feasible_types(hand_finger_names(hand_name).fingers, hand_name)
        except OmniDexError:
            if feasible_type_ids is None:
                raise
    if feasible_type_ids is not None:
        ids = sorted({int(t) for t in feasible_type_ids})
    elif fts is not None:
        ids = [ft.type.id for ft in fts]
    else:
        return [], None
    if fts is not None:
        by_id = {ft.type.id: type_signature(ft.mapping.contact_fingers, ft.type.palm_contact) for ft in fts}
    else:
        by_id = {}
    sigs = {}
    for t in ids:
        if t in by_id:
            sigs[t] = by_id[t]
        else:
            gt = get_grasp_type(t)
            sigs[t] = type_signature(gt.contact_digits, gt.palm_contact)
    return ids, sigs


def contact_maps_from_grasps(hand: Any, assets: Mapping[str, Any], grasps_df, *, delta: float | None = None,
                             n_points: int = SEMANTIC_POINTS, seed: int = 0, chunk: int = 64) -> dict[str, np.ndarray]:
    """grasp_id -> (M, 3) object points in contact (the contact semantic map's labelled points) at each grasp's
    ``grasp_qpos``, from ``semantics.contact_map`` on ``n_points`` surface samples per object (the same samples
    for every grasp of an object, so identical contact regions give an AHD of exactly 0). ``assets``: object name
    -> ObjectAsset."""
    from .semantics import DEFAULT_DELTA, contact_map

    delta = DEFAULT_DELTA if delta is None else delta
    out: dict[str, np.ndarray] = {}
    objs = grasps_df["object"].tolist()
    gids = grasps_df["grasp_id"].tolist()
    qpos = state_qpos(grasps_df, "grasp")
    for obj in dict.fromkeys(objs):
        rows = [k for k, o in enumerate(objs) if o == obj]
        for c0 in range(0, len(rows), chunk):
            part = rows[c0:c0 + chunk]
            q = torch.as_tensor(np.stack([qpos[k] for k in part]), dtype=hand.dtype, device=hand.device)
            cm = contact_map(hand, assets[obj], q, delta, n_points, seed)
            pts = cm.points.cpu().numpy()
            mask = cm.in_contact.cpu().numpy()
            for j, k in enumerate(part):
                out[gids[k]] = pts[mask[j]]
    return out


def _subsample_maps(grasp_ids: Sequence[str], contact_maps: Mapping[str, Any], obj: str,
                    cfg: MetricsConfig) -> list[np.ndarray]:
    rng = np.random.default_rng([cfg.seed, zlib.crc32(obj.encode())])
    maps = []
    for gid in grasp_ids:
        pts = contact_maps.get(gid)
        if pts is None:
            continue
        pts = np.asarray(pts.detach().cpu() if isinstance(pts, torch.Tensor) else pts, dtype=float).reshape(-1, 3)
        if len(pts):
            maps.append(pts)
    if len(maps) > cfg.ahd_max_grasps:
        keep = np.sort(rng.choice(len(maps), cfg.ahd_max_grasps, replace=False))
        maps = [maps[k] for k in keep]
    return [p[np.sort(rng.choice(len(p), cfg.ahd_max_points, replace=False))] if len(p) > cfg.ahd_max_points
            else p for p in maps]


def _diversity(df, hand_name, feasible_type_ids, contact_maps, target_parts, cfg: MetricsConfig) -> dict[str, Any]:
    out: dict[str, Any] = {}
    ids, sigs = _feasible(hand_name, feasible_type_ids)
    if ids:
        source = cfg.type_source
        if source == "auto":
            has = "feix_id" in df and df["feix_id"].notna().all()
            source = "intended" if has else "realised"
        mass, unassigned = type_distribution(df, ids, source, sigs)
        out.update(n_types=len(ids), type_source=source, n_type_unassigned=unassigned,
                   kl_type=kl_from_uniform(mass) if mass.sum() > 0 else None)

    st = pose_std(df, cfg.state)
    out.update(std_translation_cm=st.translation_cm, std_orientation_rad=st.orientation_rad,
               std_joint_rad=st.joint_rad)

    if contact_maps is not None:
        scores, pairs = [], 0
        objs = df["object"].tolist()
        gids = df["grasp_id"].tolist()
        for obj in dict.fromkeys(objs):
            maps = _subsample_maps([g for g, o in zip(gids, objs) if o == obj], contact_maps, obj, cfg)
            if len(maps) >= 2:
                s, p = ahd_score(maps)
                scores.append(s * 100.0)
                pairs += p
        out.update(ahd_cm=float(np.mean(scores)) if scores else None, ahd_pairs=pairs)

    kl_a, un_a = affordance_kl(df, target_parts)
    out.update(kl_affordance=kl_a, n_affordance_unassigned=un_a,
               kl_affordance_planned=affordance_kl(df, target_parts, column="intended_part")[0])
    out["pca_cumulative"] = pca_diversity(qpos_features(np.stack(state_qpos(df, cfg.state))), cfg.pca_components)
    return out


def dataset_metrics(grasps_df, validation_df=None, *, hand_name: str | None = None,
                    feasible_type_ids: Sequence[int] | None = None,
                    contact_maps: Mapping[str, Any] | None = None,
                    target_parts: Mapping[str, Sequence[str]] | None = None,
                    config: MetricsConfig | None = None) -> DatasetMetrics:
    """All metrics of one dataset (or one ablation row); definitions in the module docstring.

    grasps_df: the ``grasps`` table (GraspRecord columns). validation_df: one validation table (``grasp_id``,
    ``success``, optional ``pen_grasp_hand_object_m``). hand_name: registry name, for the feasible types (default:
    the table's ``hand`` column when it has a single value). feasible_type_ids: overrides the hand's feasible set.
    contact_maps: grasp_id -> (M, 3) in-contact object points (metres, object frame) for the AHD.
    target_parts: object -> candidate parts for the affordance KL.
    """
    cfg = config or MetricsConfig()
    full = grasps_df.reset_index(drop=True)
    df = full
    if cfg.subset == "kept":
        if validation_df is None:
            raise ValueError("MetricsConfig(subset='kept') needs a validation table")
        ok = set(validation_df.loc[validation_df["success"].fillna(False).astype(bool), "grasp_id"])
        df = full[full["grasp_id"].isin(ok)].reset_index(drop=True)
    out: dict[str, Any] = {"n_grasps": len(df), "n_objects": int(df["object"].nunique()) if len(df) else 0,
                           "subset": cfg.subset}
    if hand_name is None and "hand" in full and full["hand"].nunique() == 1:
        hand_name = str(full["hand"].iloc[0])
    if len(df):
        out.update(_diversity(df, hand_name, feasible_type_ids, contact_maps, target_parts, cfg))
    if len(full):
        out.update(quality_rates(full, validation_df))
    return DatasetMetrics(**out)


# -- dataset directories ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DatasetTables:
    """What :func:`metrics_for_dataset` reads from dataset directories: the grasps, one validation table (or
    None), the stored objects, every object's targetable parts and the hand."""

    grasps: Any  # pandas DataFrame
    validation: Any  # pandas DataFrame | None
    assets: dict[str, Any]
    targets: dict[str, list[str]]
    hand: str

    def subset(self, objects: Sequence[str] | None = None, types: Sequence[int] | None = None,
               parts: Sequence[str] | None = None) -> "DatasetTables":
        """The tables of the grasps of ``objects``, grasp ``types`` (Feix ids) and / or intended ``parts`` only,
        measured as a dataset of their own (e.g. one object's KL(affordance), or the four-fingertip types' success
        on the objects' bodies). A part is ``"object/part"`` or a part name, which means that part of every object
        that has one. An object, type or part the dataset has no grasps of is an error naming the ones it has."""
        from ..errors import DatasetError

        g = self.grasps
        keep = np.ones(len(g), dtype=bool)
        planned = None
        if parts is not None:  # "object/part" keys; a bare part name stands for that part of every object
            planned = g["object"].astype(str) + "/" + g["intended_part"].astype(str)
            have = set(planned)
            parts = [k for w in parts
                     for k in ([w] if w in have else sorted(k for k in have if k.split("/", 1)[1] == w) or [w])]
        for what, wanted, have in (("object", objects, g["object"]), ("grasp type", types, g["feix_id"]),
                                   ("intended part", parts, planned)):
            if wanted is None:
                continue
            present = sorted(set(have.tolist()))
            missing = [w for w in wanted if w not in present]
            if missing:
                raise DatasetError(f"the dataset has no grasps of {what} {', '.join(map(str, missing))}; it has "
                                   f"{', '.join(map(str, present))}")
            keep &= have.isin(list(wanted)).to_numpy()
        g = g[keep].reset_index(drop=True)
        v = self.validation
        if v is not None:
            v = v[v["grasp_id"].isin(g["grasp_id"])].reset_index(drop=True)
        names = set(g["object"])
        return DatasetTables(g, v, {k: a for k, a in self.assets.items() if k in names},
                             {k: t for k, t in self.targets.items() if k in names}, self.hand)


def load_dataset_tables(path: Any, *, sim: str | None = None, protocol: str = "fc") -> DatasetTables:
    """The tables of a dataset directory (or of a list of them, pooled: see :func:`metrics_for_dataset`): its
    grasps, the validation table of ``sim`` for ``protocol`` (else the first one for ``protocol``; None if there is
    none), its stored objects and their targetable parts."""
    import pandas as pd

    from ..dataset.records import GRASPS_TABLE, validation_table
    from ..dataset.store import DatasetStore
    from ..errors import DatasetError
    from ..sim.validate import dataset_object
    from ..taxonomy import get_grasp_type
    from .configuration import feasible_parts

    paths = list(path) if isinstance(path, (list, tuple)) else [path]
    frames, validations, assets, targets = [], [], {}, {}
    for p in paths:
        store = DatasetStore.open(p)
        grasps = store.to_pandas(GRASPS_TABLE)
        if grasps.empty:
            raise DatasetError(f"{p}: the dataset has no grasps")
        tables = [t for t in store.tables() if t.startswith("validation.") and t.endswith(f".{protocol}")]
        if sim is not None:
            tables = [t for t in tables if t == validation_table(sim, protocol)]
        if tables:
            validations.append(store.to_pandas(tables[0]))
        types = [int(t) for t in store.manifest.params.get("types", sorted(grasps["feix_id"].dropna().unique()))]
        for name in grasps["object"].unique():
            assets[name] = dataset_object(store, name)
            targets[name] = sorted({q for t in types for q in feasible_parts(get_grasp_type(t), assets[name])})
        frames.append(grasps)
    grasps = pd.concat(frames, ignore_index=True)
    hands = sorted(set(grasps["hand"].astype(str)))
    if len(hands) != 1:
        raise DatasetError(f"{', '.join(map(str, paths))}: pooled datasets must be of one hand, found {hands}")
    if validations and len(validations) != len(paths):
        raise DatasetError(f"{', '.join(map(str, paths))}: only some of the pooled datasets have a {protocol} "
                           "validation table")
    validation = pd.concat(validations, ignore_index=True) if validations else None
    return DatasetTables(grasps, validation, assets, targets, hands[0])


def metrics_for_dataset(path: Any, *, sim: str | None = None, protocol: str = "fc",
                        config: MetricsConfig | None = None, tables: DatasetTables | None = None) -> DatasetMetrics:
    """:func:`dataset_metrics` of a dataset directory: its grasps, one validation table (``sim`` or the only one
    for ``protocol``), contact maps rebuilt from the stored objects, and every object's targetable parts
    (:func:`load_dataset_tables`; pass ``tables`` when they are already read).

    ``path`` may also be a list of dataset directories of one hand, measured pooled as one dataset (e.g. one job
    split over objects into several runs: unit seeds depend only on the job seed and the unit, and parts are
    planned per object, so the pooled runs hold the single job's grasps)."""
    from ..plugins import registry

    t = tables or load_dataset_tables(path, sim=sim, protocol=protocol)
    hand = registry().shared("hands", t.hand)
    maps = contact_maps_from_grasps(hand, t.assets, t.grasps)
    return dataset_metrics(t.grasps, t.validation, hand_name=hand.name, contact_maps=maps, target_parts=t.targets,
                           config=config)
