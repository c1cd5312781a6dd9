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
  builds the maps from a grasps table: the object's 2048 seeded surface samples within ``semantics.DEFAULT_DELTA``
  (3 mm) of a hand link at the grasp state (``semantics.contact_map``).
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
from typing import Any, Literal, get_args

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from ..hands.rotation import quat_mean, quat_mul, quat_to_rotvec
from .settings import MetricsConfig

__all__ = ["MetricsConfig", "DatasetMetrics", "dataset_metrics", "format_table", "kl_from_uniform",
           "type_distribution", "pose_std", "PoseSTD", "average_hausdorff", "ahd_matrix", "ahd_score",
           "affordance_kl", "pca_diversity", "qpos_features", "quat_to_rotvec", "quat_mean", "METRIC_COLUMNS",
           "DATASET_COLUMNS",
           "contact_maps_from_grasps", "GroupMetrics", "breakdown", "format_breakdown", "BREAKDOWNS",
           "DatasetTables", "load_dataset_tables"]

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


# -- KL ----------------------------------------------------------------------------------------------------------
def kl_from_uniform(weights: Sequence[float] | np.ndarray) -> float:
    """KL(P || U_N) in nats of the distribution proportional to ``weights`` (N,) (counts or masses; zeros allowed,
    they contribute 0). Raises ValueError when every weight is zero."""
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.size == 0 or np.any(w < 0) or w.sum() <= 0:
        raise ValueError(f"weights must be non-negative with a positive sum, got {w.tolist()}")
    p = w / w.sum()
    nz = p > 0
    return float(np.sum(p[nz] * np.log(p[nz] * w.size)))


def _missing(v: Any) -> bool:
    """None, NaN, pd.NA / NaT (a list or array is not missing)."""
    if v is None:
        return True
    import pandas as pd

    r = pd.isna(v)
    return bool(r) if np.ndim(r) == 0 else False


def _signature(fingers: Sequence[str], palm: bool) -> frozenset[str]:
    return frozenset([*fingers, *(["palm"] if palm else [])])


def type_distribution(grasps_df, type_ids: Sequence[int], source: Literal["intended", "realised"],
                      type_signatures: Mapping[int, frozenset[str]] | None = None) -> tuple[np.ndarray, int]:
    """Mass per type (aligned with ``type_ids``) and the number of grasps left unassigned.

    ``source="realised"`` needs ``type_signatures`` (type id -> set of touching fingers, plus "palm")."""
    ids = [int(t) for t in type_ids]
    index = {t: k for k, t in enumerate(ids)}
    mass = np.zeros(len(ids))
    unassigned = 0
    if source == "intended":
        col = grasps_df["feix_id"] if "feix_id" in grasps_df else [None] * len(grasps_df)
        for v in col:
            k = None if _missing(v) else index.get(int(v))
            if k is None:
                unassigned += 1
            else:
                mass[k] += 1.0
        return mass, unassigned
    if type_signatures is None:
        raise ValueError("type_distribution(source='realised') needs type_signatures")
    sigs = [type_signatures[t] for t in ids]
    fingers = grasps_df["contact_fingers"] if "contact_fingers" in grasps_df else [[]] * len(grasps_df)
    palms = grasps_df["palm_contact"] if "palm_contact" in grasps_df else [False] * len(grasps_df)
    cache: dict[frozenset[str], np.ndarray] = {}
    for f, palm in zip(fingers, palms):
        g = _signature([] if f is None or isinstance(f, float) else list(f), False if _missing(palm) else bool(palm))
        if not g:
            unassigned += 1
            continue
        if g not in cache:
            jac = np.array([len(g & s) / len(g | s) if (g | s) else 0.0 for s in sigs])
            best = np.isclose(jac, jac.max()) & (jac > 0)
            cache[g] = best / best.sum() if best.any() else best.astype(float)
        share = cache[g]
        if share.sum() == 0:
            unassigned += 1
        else:
            mass += share
    return mass, unassigned


# -- pose features ---------------------------------------------------------------------------------------------------
def _qpos(grasps_df, state: str) -> list[np.ndarray]:
    return [np.asarray(v, dtype=float).reshape(-1) for v in grasps_df[f"{state}_qpos"]]


def qpos_features(qpos: np.ndarray | torch.Tensor) -> torch.Tensor:
    """(N, 7 + n_dof) benchmark-layout states -> (N, 6 + n_dof) [wrist xyz, rotation vector, joints] (float64)."""
    x = torch.as_tensor(np.asarray(qpos, dtype=float), dtype=torch.float64)
    return torch.cat([x[:, :3], quat_to_rotvec(x[:, 3:7]), x[:, 7:]], dim=1)


# -- pose STD ----------------------------------------------------------------------------------------------------
class PoseSTD(BaseModel):
    translation_cm: float | None
    orientation_rad: float | None
    joint_rad: float | None
    n_objects: int


def pose_std(grasps_df, state: str = "grasp") -> PoseSTD:
    """Per-object sample STDs averaged over coordinates, then over objects with >= 2 grasps (see module doc)."""
    tr, rot, jt = [], [], []
    if len(grasps_df):
        qs = _qpos(grasps_df, state)
        objs = np.asarray(grasps_df["object"])
        for obj in dict.fromkeys(objs.tolist()):
            sel = [q for q, o in zip(qs, objs) if o == obj]
            if len(sel) < 2:
                continue
            x = torch.as_tensor(np.stack(sel), dtype=torch.float64)
            quat = torch.nn.functional.normalize(x[:, 3:7], dim=-1)
            mean = quat_mean(quat)
            conj = mean * torch.tensor([1.0, -1.0, -1.0, -1.0], dtype=torch.float64)
            rel = quat_to_rotvec(quat_mul(conj.expand_as(quat), quat))
            tr.append(float(x[:, :3].std(dim=0, unbiased=True).mean()) * 100.0)
            rot.append(float(rel.std(dim=0, unbiased=True).mean()))
            if x.shape[1] > 7:
                jt.append(float(x[:, 7:].std(dim=0, unbiased=True).mean()))
    mean = (lambda v: float(np.mean(v)) if v else None)
    return PoseSTD(translation_cm=mean(tr), orientation_rad=mean(rot), joint_rad=mean(jt), n_objects=len(tr))


# -- average Hausdorff distance ----------------------------------------------------------------------------------
_EXACT = "donot_use_mm_for_euclid_dist"  # exact differences: identical sets give exactly 0

def average_hausdorff(a: torch.Tensor | np.ndarray, b: torch.Tensor | np.ndarray) -> float:
    """The paper's AHD of two non-empty point sets (M, 3), (K, 3): sum of the two directed mean NN distances."""
    a = torch.as_tensor(np.asarray(a, dtype=float), dtype=torch.float64).reshape(-1, 3)
    b = torch.as_tensor(np.asarray(b, dtype=float), dtype=torch.float64).reshape(-1, 3)
    if len(a) == 0 or len(b) == 0:
        raise ValueError("average_hausdorff needs two non-empty point sets")
    d = torch.cdist(a, b, compute_mode=_EXACT)
    return float(d.min(dim=1).values.mean() + d.min(dim=0).values.mean())


def ahd_matrix(sets: Sequence[torch.Tensor | np.ndarray], *, block_elems: int = 1 << 24) -> torch.Tensor:
    """Pairwise AHD (N, N) of N non-empty point sets (M_i, 3), vectorised: the sets are padded to max M, and the
    directed mean NN distance D[i, j] = mean_{x in C_i} min_{y in C_j} |x - y| is computed for blocks of i at
    once (at most ``block_elems`` distances in memory); AHD = D + D^T."""
    pts = [torch.as_tensor(np.asarray(s, dtype=float), dtype=torch.float64).reshape(-1, 3) for s in sets]
    if any(len(p) == 0 for p in pts):
        raise ValueError("ahd_matrix needs non-empty point sets")
    n = len(pts)
    m = max(len(p) for p in pts)
    P = torch.zeros(n, m, 3, dtype=torch.float64)
    mask = torch.zeros(n, m, dtype=torch.bool)
    for i, p in enumerate(pts):
        P[i, : len(p)] = p
        mask[i, : len(p)] = True
    flat = P.reshape(-1, 3)
    ymask = mask.reshape(1, 1, n, m)
    counts = mask.sum(1).to(torch.float64)  # (n,)
    D = torch.empty(n, n, dtype=torch.float64)
    step = max(1, block_elems // max(1, m * n * m))
    for i0 in range(0, n, step):
        i1 = min(n, i0 + step)
        d = torch.cdist(P[i0:i1].reshape(-1, 3), flat, compute_mode=_EXACT).reshape(i1 - i0, m, n, m)
        d = d.masked_fill(~ymask, float("inf")).min(dim=3).values  # (b, m, n): NN distance of x to set j
        d = d.masked_fill(~mask[i0:i1, :, None], 0.0).sum(dim=1)  # (b, n)
        D[i0:i1] = d / counts[i0:i1, None]
    return D + D.T


def ahd_score(sets: Sequence[torch.Tensor | np.ndarray]) -> tuple[float, int]:
    """Mean AHD over the unique pairs i < j of the given non-empty sets, and the number of pairs."""
    n = len(sets)
    if n < 2:
        raise ValueError("ahd_score needs at least two point sets")
    A = ahd_matrix(sets)
    iu = torch.triu_indices(n, n, offset=1)
    return float(A[iu[0], iu[1]].mean()), int(iu.shape[1])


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


# -- affordance KL -----------------------------------------------------------------------------------------------
def affordance_kl(grasps_df, target_parts: Mapping[str, Sequence[str]] | None = None,
                  column: str = "affordance_vote") -> tuple[float | None, int]:
    """Mean over objects of KL(votes || uniform over candidate parts) and the number of unassigned grasps.
    ``column="intended_part"``: the same for the planned parts (the plan's own KL, which realisation adds to)."""
    if not len(grasps_df) or column not in grasps_df:
        return None, len(grasps_df)
    objs = np.asarray(grasps_df["object"]).tolist()
    votes = [v if isinstance(v, str) else "" for v in grasps_df[column]]
    intended = ([v if isinstance(v, str) else "" for v in grasps_df["intended_part"]]
                if "intended_part" in grasps_df else [""] * len(votes))
    kls, unassigned = [], 0
    for obj in dict.fromkeys(objs):
        rows = [k for k, o in enumerate(objs) if o == obj]
        if target_parts is not None and obj in target_parts:
            parts = list(dict.fromkeys(target_parts[obj]))
        else:
            parts = list(dict.fromkeys(p for k in rows for p in (intended[k], votes[k]) if p))
        index = {p: i for i, p in enumerate(parts)}
        counts = np.zeros(len(parts))
        for k in rows:
            i = index.get(votes[k])
            if i is None:
                unassigned += 1
            else:
                counts[i] += 1
        if counts.sum() > 0:
            kls.append(kl_from_uniform(counts))
    return (float(np.mean(kls)) if kls else None), unassigned


# -- PCA diversity -----------------------------------------------------------------------------------------------
def pca_diversity(features: torch.Tensor | np.ndarray, k: int = 5) -> list[float]:
    """Cumulative explained-variance ratio of the top 1..k principal components of (N, D) rows (centred, not
    scaled). Fewer than k components available -> the list is padded with 1.0."""
    x = torch.as_tensor(np.asarray(features, dtype=float), dtype=torch.float64)
    if x.dim() != 2 or x.shape[0] < 2:
        return []
    x = x - x.mean(0, keepdim=True)
    s = torch.linalg.svdvals(x) ** 2
    total = float(s.sum())
    if total <= 0:
        return []
    cum = (torch.cumsum(s, 0) / total).clamp(max=1.0).tolist()
    return [float(cum[i]) if i < len(cum) else 1.0 for i in range(k)]


# -- the table ---------------------------------------------------------------------------------------------------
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
        by_id = {ft.type.id: _signature(ft.mapping.contact_fingers, ft.type.palm_contact) for ft in fts}
    else:
        by_id = {}
    sigs = {}
    for t in ids:
        if t in by_id:
            sigs[t] = by_id[t]
        else:
            gt = get_grasp_type(t)
            sigs[t] = _signature(gt.contact_digits, gt.palm_contact)
    return ids, sigs


def _rate(values) -> float | None:
    vals = [bool(v) for v in values if not _missing(v)]
    return float(np.mean(vals)) if vals else None


def contact_maps_from_grasps(hand: Any, assets: Mapping[str, Any], grasps_df, *, delta: float | None = None,
                             n_points: int = 2048, seed: int = 0, chunk: int = 64) -> dict[str, np.ndarray]:
    """grasp_id -> (M, 3) object points in contact (the contact semantic map's labelled points) at each grasp's
    ``grasp_qpos``, from ``semantics.contact_map`` on ``n_points`` surface samples per object (the same samples
    for every grasp of an object, so identical contact regions give an AHD of exactly 0). ``assets``: object name
    -> ObjectAsset."""
    from .semantics import DEFAULT_DELTA, contact_map

    delta = DEFAULT_DELTA if delta is None else delta
    out: dict[str, np.ndarray] = {}
    objs = grasps_df["object"].tolist()
    gids = grasps_df["grasp_id"].tolist()
    qpos = _qpos(grasps_df, "grasp")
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
    out["pca_cumulative"] = pca_diversity(qpos_features(np.stack(_qpos(df, cfg.state))), cfg.pca_components)
    return out


def _quality(df, validation_df) -> dict[str, Any]:
    """Success, penetration and match rates over every grasp of the table."""
    out: dict[str, Any] = {}
    if "max_penetration_m" in df:
        pen = df["max_penetration_m"].dropna().to_numpy(dtype=float)
        if pen.size:
            out.update(mean_penetration_mm=float(pen.mean() * 1e3), max_penetration_mm=float(pen.max() * 1e3))

    success = None
    if validation_df is not None and len(validation_df):
        val = validation_df.drop_duplicates("grasp_id", keep="last").set_index("grasp_id")
        in_val = df["grasp_id"].isin(val.index)
        success = df["grasp_id"].map(val["success"]).where(in_val)
        ok = success.dropna().astype(bool)
        out.update(n_validated=int(ok.size), success_rate=float(ok.mean()) if ok.size else None)
        for col, name in (("pen_grasp_hand_object_m", "penetration"), ("pen_grasp_hand_hand_m", "self_penetration")):
            sp = df["grasp_id"].map(val[col]).dropna().to_numpy(dtype=float) if col in val else np.zeros(0)
            if sp.size:
                out.update({f"sim_mean_{name}_mm": float(sp.mean() * 1e3), f"sim_max_{name}_mm": float(sp.max() * 1e3)})

    for col, key in (("fingers_match", "fingers_match_rate"), ("affordance_match", "affordance_match_rate")):
        if col in df:
            out[key] = _rate(df[col].tolist())
            if success is not None:
                kept = (success == True).to_numpy()  # noqa: E712 (NaN-safe elementwise test)
                out[f"{key}_kept"] = _rate(df.loc[kept, col].tolist())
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
        out.update(_quality(full, validation_df))
    return DatasetMetrics(**out)


# -- formatting --------------------------------------------------------------------------------------------------
#: (header, field, arrow, format) of the ablation table: the paper's dataset-table columns, then ours.
METRIC_COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    ("KL type", "kl_type", "↓", "{:.3f}"),
    ("STD trans (cm)", "std_translation_cm", "↑", "{:.3f}"),
    ("STD rot (rad)", "std_orientation_rad", "↑", "{:.3f}"),
    ("STD joint (rad)", "std_joint_rad", "↑", "{:.3f}"),
    ("AHD (cm)", "ahd_cm", "↓", "{:.3f}"),
    ("KL aff", "kl_affordance", "↓", "{:.3f}"),
    ("PCA1/3/5", "pca_cumulative", "↓", ""),
    ("success", "success_rate", "↑", "{:.1%}"),
    ("pen mean/max (mm)", "mean_penetration_mm", "↓", ""),
    ("fingers ok", "fingers_match_rate", "↑", "{:.1%}"),
    ("aff ok", "affordance_match_rate", "↑", "{:.1%}"),
    ("n", "n_grasps", "", "{}"),
)


def _cell(m: DatasetMetrics, field: str, fmt: str) -> str:
    if field == "pca_cumulative":
        v = m.pca_cumulative
        return "/".join(f"{v[i]:.2f}" for i in (0, 2, 4) if i < len(v)) or "-"
    if field == "mean_penetration_mm":
        if m.mean_penetration_mm is None:
            return "-"
        return f"{m.mean_penetration_mm:.2f}/{m.max_penetration_mm:.2f}"
    v = getattr(m, field)
    return "-" if v is None else fmt.format(v)


#: One dataset's table (``omnidex metrics``): the ablation's columns and the plan's own KL(affordance), which a
#: method without a plan (the baseline) does not have.
_AFTER_KL_AFF = [f for _, f, _, _ in METRIC_COLUMNS].index("kl_affordance") + 1
DATASET_COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    METRIC_COLUMNS[:_AFTER_KL_AFF] + (("KL aff planned", "kl_affordance_planned", "↓", "{:.3f}"),)
    + METRIC_COLUMNS[_AFTER_KL_AFF:])


def format_table(rows: Mapping[str, DatasetMetrics], title: str = "Dataset metrics",
                 columns: Sequence[tuple[str, str, str, str]] = METRIC_COLUMNS):
    """A rich Table with one column per method (label -> metrics) and one row per ``columns`` entry (the
    ablation's ``METRIC_COLUMNS`` by default; transposed, so four methods fit a terminal)."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("metric")
    for label in rows:
        table.add_column(label, justify="right")
    for header, f, arrow, fmt in columns:
        table.add_row(f"{header} {arrow}".rstrip(), *(_cell(m, f, fmt) for m in rows.values()))
    return table


def markdown_table(rows: Mapping[str, DatasetMetrics]) -> str:
    """The same table as Markdown, one row per method (for the README)."""
    head = "| method | " + " | ".join(f"{h} {a}".rstrip() for h, _, a, _ in METRIC_COLUMNS) + " |"
    sep = "|---" * (len(METRIC_COLUMNS) + 1) + "|"
    body = ["| " + label + " | " + " | ".join(_cell(m, f, fmt) for _, f, _, fmt in METRIC_COLUMNS) + " |"
            for label, m in rows.items()]
    return "\n".join([head, sep, *body])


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


# -- breakdown ---------------------------------------------------------------------------------------------------
BreakdownBy = Literal["type", "opposition", "object", "part"]
BREAKDOWNS: tuple[str, ...] = get_args(BreakdownBy)


class GroupMetrics(BaseModel):
    """Success, penetration and match rates of one group of grasps (``omnidex metrics DIR --by ...``); the fields
    are :class:`DatasetMetrics`' of the same names, over the group's grasps."""

    model_config = ConfigDict(extra="forbid")

    group: str
    n_grasps: int
    n_validated: int = 0
    success_rate: float | None = None
    mean_penetration_mm: float | None = None
    fingers_match_rate: float | None = None
    affordance_match_rate: float | None = None
    fingers_match_rate_kept: float | None = None
    affordance_match_rate_kept: float | None = None


def _group_keys(df, by: str):
    """One key per row: ``"09 Palmar Pinch"`` (type), ``"mug_000/handle"`` (part), else the column's value."""
    def text(col: str):
        if col not in df:
            return df["grasp_id"].map(lambda _: "-")
        return df[col].map(lambda v: "-" if _missing(v) or v == "" else str(v))

    if by == "type":
        ids = df["feix_id"].map(lambda v: "--" if _missing(v) else f"{int(v):02d}")
        names = df["feix_name"].map(lambda v: "" if _missing(v) else str(v)) if "feix_name" in df else ""
        return (ids + " " + names).str.rstrip()
    if by == "part":
        return text("object") + "/" + text("intended_part")
    return text(by)


def breakdown(grasps_df, validation_df=None, by: BreakdownBy = "type") -> list[GroupMetrics]:
    """:func:`dataset_metrics`' success, penetration and match rates per group of grasps: per grasp type
    (``"type"``: Feix id and name), opposition (pad / side / palm), object, or intended part of each object
    (``"part"``: ``object/part``); groups in key order. Where the success target is missed, this says which types
    or objects miss it."""
    if by not in BREAKDOWNS:
        raise ValueError(f"breakdown by {by!r}: expected one of {', '.join(BREAKDOWNS)}")
    df = grasps_df.reset_index(drop=True)
    val = None if validation_df is None else validation_df.drop_duplicates("grasp_id", keep="last")
    out = []
    for key, sub in df.groupby(_group_keys(df, by), sort=True):
        rows = sub.reset_index(drop=True)
        q = _quality(rows, None if val is None else val[val["grasp_id"].isin(rows["grasp_id"])])
        out.append(GroupMetrics(group=str(key), n_grasps=len(rows),
                                **{k: q[k] for k in GroupMetrics.model_fields if k in q}))
    return out


def format_breakdown(groups: Sequence[GroupMetrics], by: str, title: str = ""):
    """A rich Table with one row per group: grasps, success, realised fingers / affordance match (all grasps, and
    the kept ones), mean penetration (mm)."""
    from rich import box
    from rich.table import Table

    pct = lambda v: "-" if v is None else f"{v * 100:.1f}"  # noqa: E731
    table = Table(title=title or f"By {by} (rates in %)", box=box.SIMPLE_HEAD)
    table.add_column(by, no_wrap=True)
    for name in ("n", "success", "fingers", "aff", "kept\nfingers", "kept\naff", "pen\nmm"):
        table.add_column(name, justify="right", no_wrap=True)
    for g in groups:
        table.add_row(g.group, str(g.n_grasps), pct(g.success_rate), pct(g.fingers_match_rate),
                      pct(g.affordance_match_rate), pct(g.fingers_match_rate_kept), pct(g.affordance_match_rate_kept),
                      "-" if g.mean_penetration_mm is None else f"{g.mean_penetration_mm:.2f}")
    return table
