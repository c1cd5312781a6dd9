"""Distribution metrics of a set of grasps: how its grasp types, poses, contacts and affordances spread.

Each takes a grasps table (pandas, ``GraspRecord`` columns) or plain arrays and knows nothing of datasets on disk
or simulators, so any stage that produces grasps (DataGen, the GraspNet sampler) measures them the same way. The
definitions are :mod:`.metrics`' (its module docstring); :func:`.metrics.dataset_metrics` assembles them.

* :func:`kl_from_uniform`, :func:`type_distribution` -- KL(type) over the hand's feasible types;
* :func:`qpos_features`, :func:`pose_std` -- the pose STDs;
* :func:`average_hausdorff`, :func:`ahd_matrix`, :func:`ahd_score` -- the AHD of contact semantic maps;
* :func:`affordance_kl` -- KL(affordance) per object;
* :func:`pca_diversity` -- the benchmark's PCA diversity.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np
import torch
from pydantic import BaseModel

from ..hands.rotation import quat_mean, quat_mul, quat_to_rotvec

__all__ = ["kl_from_uniform", "is_missing", "type_signature", "type_distribution", "state_qpos", "qpos_features",
           "PoseSTD", "pose_std", "average_hausdorff", "ahd_matrix", "ahd_score", "affordance_kl", "pca_diversity"]


# -- KL --------------------------------------------------------------------------------------------------------------
def kl_from_uniform(weights: Sequence[float] | np.ndarray) -> float:
    """KL(P || U_N) in nats of the distribution proportional to ``weights`` (N,) (counts or masses; zeros allowed,
    they contribute 0). Raises ValueError when every weight is zero."""
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.size == 0 or np.any(w < 0) or w.sum() <= 0:
        raise ValueError(f"weights must be non-negative with a positive sum, got {w.tolist()}")
    p = w / w.sum()
    nz = p > 0
    return float(np.sum(p[nz] * np.log(p[nz] * w.size)))


def is_missing(v: Any) -> bool:
    """None, NaN, pd.NA / NaT (a list or array is not missing)."""
    if v is None:
        return True
    import pandas as pd

    r = pd.isna(v)
    return bool(r) if np.ndim(r) == 0 else False


def type_signature(fingers: Sequence[str], palm: bool) -> frozenset[str]:
    """What a grasp (or a type) touches: its contact fingers, plus ``"palm"``."""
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
            k = None if is_missing(v) else index.get(int(v))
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
        g = type_signature([] if f is None or isinstance(f, float) else list(f),
                           False if is_missing(palm) else bool(palm))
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
def state_qpos(grasps_df, state: str) -> list[np.ndarray]:
    """Each row's ``<state>_qpos`` (pregrasp / grasp / squeeze) as a float array."""
    return [np.asarray(v, dtype=float).reshape(-1) for v in grasps_df[f"{state}_qpos"]]


def qpos_features(qpos: np.ndarray | torch.Tensor) -> torch.Tensor:
    """(N, 7 + n_dof) benchmark-layout states -> (N, 6 + n_dof) [wrist xyz, rotation vector, joints] (float64)."""
    x = torch.as_tensor(np.asarray(qpos, dtype=float), dtype=torch.float64)
    return torch.cat([x[:, :3], quat_to_rotvec(x[:, 3:7]), x[:, 7:]], dim=1)


# -- pose STD --------------------------------------------------------------------------------------------------------
class PoseSTD(BaseModel):
    translation_cm: float | None
    orientation_rad: float | None
    joint_rad: float | None
    n_objects: int


def pose_std(grasps_df, state: str = "grasp") -> PoseSTD:
    """Per-object sample STDs averaged over coordinates, then over objects with >= 2 grasps (see module doc)."""
    tr, rot, jt = [], [], []
    if len(grasps_df):
        qs = state_qpos(grasps_df, state)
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


# -- average Hausdorff distance --------------------------------------------------------------------------------------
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


# -- affordance KL ---------------------------------------------------------------------------------------------------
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


# -- PCA diversity ---------------------------------------------------------------------------------------------------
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
