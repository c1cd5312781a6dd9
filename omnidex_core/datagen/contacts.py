"""AC-Sampler: functional affordance-aware primary contact sampling (the paper's SamplePrimaryContacts + f_DFC).

For a configuration G targeting part P, it oversamples pairs of contacts on P and keeps those that pass the DFC
check (two contacts: ``G c = 0`` iff they are antipodal):

1. ``n * oversample`` area-uniform seed points p1 on P (outward normals n1); for palm opposition p1 is where the
   palm goes, otherwise where the VF1 digit (thumb) goes;
2. a ray from p1 into the object along -n1, tilted by a random angle up to ``cone_deg``; every point where it
   LEAVES the object through P is an opposing contact candidate p2 (outward normal n2 ~ the ray direction), kept
   when |p2 - p1| lies in the configuration's separation window (the type's object size range, capped by the
   hand's reach; ``config.extra["separation_m"]``), one drawn at random per ray;
3. f_DFC = ||G c||^2 of the pair (centre = midpoint); pairs under ``dfc_threshold`` are valid. Rounds repeat
   until ``n`` are valid (or ``max_rounds``); ``n`` are drawn among the valid ones (diversity), topped up with
   the lowest-DFC remaining candidates if too few were valid.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from .configuration import DataGenError
from .dfc import dfc_energy
from .types import GraspConfiguration, PrimaryContacts

if TYPE_CHECKING:  # pragma: no cover
    from ..objects.asset import ObjectAsset

__all__ = ["ContactSamplerConfig", "sample_primary_contacts", "NoContactsError"]


class NoContactsError(DataGenError):
    """No pair of opposing contacts with an admissible separation exists on the target part."""


class ContactSamplerConfig(BaseModel):
    """Knobs of the AC-Sampler (all optional keyword arguments of :func:`sample_primary_contacts`)."""

    model_config = ConfigDict(extra="forbid")
    oversample: int = Field(8, ge=1)
    dfc_threshold: float = Field(0.1, gt=0)
    max_rounds: int = Field(4, ge=1)
    cone_deg: float = Field(15.0, ge=0, le=80)


def _tilted(d: np.ndarray, max_angle: float, rng: np.random.Generator) -> np.ndarray:
    """Unit vectors within ``max_angle`` (rad) of the unit rows of d (uniform angle, uniform azimuth)."""
    if max_angle <= 0:
        return d
    helper = np.where(np.abs(d[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    u = np.cross(d, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    w = np.cross(d, u)
    a = rng.uniform(0, max_angle, len(d))[:, None]
    phi = rng.uniform(0, 2 * np.pi, len(d))[:, None]
    out = np.cos(a) * d + np.sin(a) * (np.cos(phi) * u + np.sin(phi) * w)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def _round(asset: "ObjectAsset", part: str, m: int, lo: float, hi: float, cone: float,
           rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """One round: candidate pairs (C, 2, 3) points and normals."""
    s = asset.sample_surface(m, seed=int(rng.integers(2 ** 31)), part=part)
    d = _tilted(-s.normals, cone, rng)
    locs, ray, tri = asset.mesh.ray.intersects_location(s.points + 1e-5 * d, d, multiple_hits=True)
    if not len(ray):
        return np.zeros((0, 2, 3)), np.zeros((0, 2, 3))
    fn = np.asarray(asset.mesh.face_normals)[tri]
    span = np.linalg.norm(locs - s.points[ray], axis=1)
    ok = ((fn * d[ray]).sum(1) > 0) & (asset.face_labels[tri] == asset.part_index(part)) & (span >= lo) & (span <= hi)
    ray, locs, fn = ray[ok], locs[ok], fn[ok]
    if not len(ray):
        return np.zeros((0, 2, 3)), np.zeros((0, 2, 3))
    # one random admissible exit per ray
    key = rng.random(len(ray))
    order = np.lexsort((key, ray))
    first = np.ones(len(order), bool)
    first[1:] = ray[order][1:] != ray[order][:-1]
    pick = order[first]
    r = ray[pick]
    pts = np.stack([s.points[r], locs[pick]], 1)
    nrm = np.stack([s.normals[r], fn[pick]], 1)
    return pts, nrm


def sample_primary_contacts(asset: "ObjectAsset", config: GraspConfiguration, n: int, rng: np.random.Generator, *,
                            oversample: int = 8, dfc_threshold: float = 0.1, max_rounds: int = 4,
                            cone_deg: float = 15.0, separation: tuple[float, float] | None = None,
                            dtype: torch.dtype = torch.float32, device: str | torch.device = "cpu"
                            ) -> PrimaryContacts:
    """``n`` primary contact pairs on ``config.part`` (object frame): points/normals (n, 2, 3), dfc (n,).

    ``separation`` (metres) overrides ``config.extra["separation_m"]``. Raises :class:`NoContactsError` when no
    admissible pair exists. ``stats``: candidates, valid, rounds, acceptance (valid / candidates)."""
    ContactSamplerConfig(oversample=oversample, dfc_threshold=dfc_threshold, max_rounds=max_rounds,
                         cone_deg=cone_deg)
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    lo, hi = separation or config.extra.get("separation_m", (1e-3, 0.2))
    part = config.part
    cone = np.deg2rad(cone_deg)
    pts_l, nrm_l, dfc_l = [], [], []
    n_valid, rounds, seeds = 0, 0, 0
    while rounds < max_rounds and n_valid < n:
        rounds += 1
        m = n * oversample
        seeds += m
        p, nr = _round(asset, part, m, lo, hi, cone, rng)
        if not len(p):
            continue
        e = dfc_energy(torch.as_tensor(p), torch.as_tensor(nr)).numpy()
        pts_l.append(p)
        nrm_l.append(nr)
        dfc_l.append(e)
        n_valid += int((e < dfc_threshold).sum())
    if not pts_l:
        raise NoContactsError(
            f"object {asset.name!r} part {part!r}: no opposing contact pair {lo * 1000:.0f}-{hi * 1000:.0f} mm "
            f"apart in {seeds} rays (grasp type {config.feix_id} {config.feix_name!r})")
    P, N, E = np.concatenate(pts_l), np.concatenate(nrm_l), np.concatenate(dfc_l)
    valid = np.nonzero(E < dfc_threshold)[0]
    if len(valid) >= n:
        idx = rng.choice(valid, size=n, replace=False)
    else:
        rest = np.setdiff1d(np.arange(len(E)), valid)
        rest = rest[np.argsort(E[rest])]
        idx = np.concatenate([valid, rest])[:n]
        if len(idx) < n:  # fewer candidates than asked: repeat them
            idx = idx[rng.integers(len(idx), size=n)]
    out = PrimaryContacts(points=torch.as_tensor(P[idx], dtype=dtype, device=device),
                          normals=torch.as_tensor(N[idx], dtype=dtype, device=device),
                          dfc=torch.as_tensor(E[idx], dtype=dtype, device=device), part=part)
    out.stats = {"candidates": float(len(E)), "valid": float(len(valid)), "rounds": float(rounds),
                 "seeds": float(seeds), "acceptance": float(len(valid) / max(len(E), 1))}
    return out
