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

Centre of mass: a pinch resists a disturbance at the centre of mass only with torsional friction about its
contact line, so a ``com_aim`` fraction of the rays is aimed from p1 through ``asset.center_mass`` (when that
is within ``com_cone_deg`` of the inward normal; never with ``cone_deg=0``, straight rays), and the valid pairs are ranked by the distance of the centre
of mass from their contact line relative to the part size: the ``n`` are drawn among the best ``com_keep``
fraction of the valid pairs (at least ``n``), so pairs through the centre of mass win where the part allows.
Clearance from the other parts: where the target part borders others (a handle on a body, a trigger under a
barrel), a hand holding contacts near the border also touches the neighbour, whose samples then outvote the part
in the realised affordance. With ``clear_keep`` < 1 only that fraction of the valid pairs whose contacts lie
farthest from any other part (the smaller of the two contacts' distances to the nearest of 4096 surface samples
of the other parts) go on to the centre-of-mass ranking (at least ``n``; objects of one part: no effect). The
default keeps half for pad and side opposition and every pair for palm opposition (``clear_keep_palm``): a wrap
moved away from the body loses more stability than it gains in affordance (docs/experiments.md).
Exposure: a pair is dropped when either contact lies deeper than ``exposure_m`` inside the object's convex hull
along every free direction near its normal (the inner wall or bottom of a mug, the body behind a handle: no room
for a finger; see :func:`_exposed`), unless no pair is left.
Edges: for pad and side opposition, pairs with a contact within ``edge_clear_m`` of a sharp convex edge
(``ObjectAsset.crease_points``: a box's edges, a rim's corners, where the contact normal is undefined) are
dropped while at least ``n`` others are valid (else the ``n`` farthest from the edges are kept).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import torch

from .configuration import DataGenError
from .dfc import dfc_energy
from .settings import ContactSamplerConfig
from .types import GraspConfiguration, PrimaryContacts

if TYPE_CHECKING:  # pragma: no cover
    from ..objects.asset import ObjectAsset

__all__ = ["ContactSamplerConfig", "sample_primary_contacts", "NoContactsError", "part_clearance",
           "crease_clearance"]


class NoContactsError(DataGenError):
    """No pair of opposing contacts with an admissible separation exists on the target part."""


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


def _exposed(asset: "ObjectAsset", points: np.ndarray, normals: np.ndarray, depth: float) -> np.ndarray:
    """(P,) bool: a finger can reach the point from outside the object's convex hull within ``depth`` metres along
    the normal or a direction 60 deg off it (6 azimuths) without passing through the object (rejects the inner
    wall and bottom of a mug, the body behind a handle; the inner wall just below a rim stays reachable)."""
    P = len(points)
    helper = np.where(np.abs(normals[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    u = np.cross(normals, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    w = np.cross(normals, u)
    phi = np.arange(6) * (np.pi / 3)
    tilt = np.cos(np.pi / 3) * normals[:, None] + np.sin(np.pi / 3) * (
        np.cos(phi)[None, :, None] * u[:, None] + np.sin(phi)[None, :, None] * w[:, None])
    dirs = np.concatenate([normals[:, None], tilt], 1).reshape(-1, 3)  # (P * 7, 3)
    orig = np.repeat(points, 7, axis=0) + 1e-4 * dirs
    t_obj = np.full(len(dirs), np.inf)
    loc, ray, _ = asset.mesh.ray.intersects_location(orig, dirs, multiple_hits=False)
    if len(ray):
        t_obj[ray] = np.linalg.norm(loc - orig[ray], axis=1)
    t_hull = np.zeros(len(dirs))
    hull = asset.mesh.convex_hull
    loc, ray, _ = hull.ray.intersects_location(orig, dirs, multiple_hits=False)
    if len(ray):
        t_hull[ray] = np.linalg.norm(loc - orig[ray], axis=1)
    reach = np.where(t_obj > t_hull, t_hull, np.inf).reshape(P, 7).min(1)
    return reach <= depth


_TREES: dict = {}


def _distance_to(key: tuple, targets: Callable[[], np.ndarray], points: np.ndarray) -> np.ndarray:
    """(P,) distance from each point to the nearest of the point set ``targets()`` (inf when it is empty); the
    set's KD-tree is built once per ``key``."""
    from scipy.spatial import cKDTree

    if key not in _TREES:
        t = targets()
        if len(_TREES) > 64:
            _TREES.clear()
        _TREES[key] = cKDTree(t) if len(t) else None
    tree = _TREES[key]
    if tree is None:
        return np.full(len(points), np.inf)
    return tree.query(np.asarray(points, float))[0]


def part_clearance(asset: "ObjectAsset", part: str, points: np.ndarray, n_samples: int = 4096) -> np.ndarray:
    """(P,) metres from each point (object frame) to the nearest of ``n_samples`` seeded surface samples of the
    object's parts other than ``part`` (inf when it has no other part). The tree is cached per geometry."""

    def other() -> np.ndarray:
        s = asset.sample_surface(n_samples, seed=0)
        return s.points[s.labels != asset.part_index(part)]

    return _distance_to(("parts", asset.mesh_hash, tuple(asset.part_names), part, n_samples), other, points)


def crease_clearance(asset: "ObjectAsset", points: np.ndarray) -> np.ndarray:
    """(P,) metres from each point (object frame) to the nearest of the object's crease points (inf when it has
    none). The tree is cached per geometry."""
    return _distance_to(("creases", asset.mesh_hash), asset.crease_points, points)


def _round(asset: "ObjectAsset", part: str, m: int, lo: float, hi: float, cone: float,
           rng: np.random.Generator, com: np.ndarray | None = None, com_aim: float = 0.0,
           com_cone: float = 0.0, exposure: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """One round: candidate pairs (C, 2, 3) points and normals."""
    s = asset.sample_surface(m, seed=int(rng.integers(2 ** 31)), part=part)
    d = _tilted(-s.normals, cone, rng)
    if com is not None and com_aim > 0 and cone > 0:  # aim a share of the rays through the centre of mass
        to = com[None] - s.points
        to /= np.linalg.norm(to, axis=1, keepdims=True) + 1e-12
        aim = (rng.random(m) < com_aim) & ((to * -s.normals).sum(1) >= np.cos(com_cone))
        d[aim] = _tilted(to[aim], np.deg2rad(2.0), rng)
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
    if exposure > 0 and len(pts):  # both contacts must be reachable from outside (not deep in a cavity)
        ok = _exposed(asset, pts.reshape(-1, 3), nrm.reshape(-1, 3), exposure).reshape(-1, 2).all(1)
        if ok.any():
            pts, nrm = pts[ok], nrm[ok]
    return pts, nrm


def sample_primary_contacts(asset: "ObjectAsset", config: GraspConfiguration, n: int, rng: np.random.Generator, *,
                            oversample: int = 8, dfc_threshold: float = 0.1, max_rounds: int = 4,
                            cone_deg: float = 15.0, com_aim: float = 0.5, com_cone_deg: float = 35.0,
                            com_keep: float = 0.25, min_rays: int = 256, exposure_m: float = 0.025,
                            clear_keep: float = 0.5, clear_keep_palm: float = 1.0, edge_clear_m: float = 0.004,
                            separation: tuple[float, float] | None = None,
                            dtype: torch.dtype = torch.float32, device: str | torch.device = "cpu"
                            ) -> PrimaryContacts:
    """``n`` primary contact pairs on ``config.part`` (object frame): points/normals (n, 2, 3), dfc (n,).

    ``separation`` (metres) overrides ``config.extra["separation_m"]``. Raises :class:`NoContactsError` when no
    admissible pair exists. ``stats``: candidates, valid, rounds, acceptance (valid / candidates)."""
    ContactSamplerConfig(oversample=oversample, dfc_threshold=dfc_threshold, max_rounds=max_rounds,
                         cone_deg=cone_deg, com_aim=com_aim, com_cone_deg=com_cone_deg, com_keep=com_keep,
                         min_rays=min_rays, exposure_m=exposure_m, clear_keep=clear_keep,
                         clear_keep_palm=clear_keep_palm, edge_clear_m=edge_clear_m)
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    lo, hi = separation or config.extra.get("separation_m", (1e-3, 0.2))
    part = config.part
    cone = np.deg2rad(cone_deg)
    com = np.asarray(asset.center_mass, float)
    pts_l, nrm_l, dfc_l = [], [], []
    n_valid, rounds, seeds = 0, 0, 0
    while rounds < max_rounds and n_valid < n:
        rounds += 1
        m = max(n * oversample, min_rays)
        seeds += m
        p, nr = _round(asset, part, m, lo, hi, cone, rng, com, com_aim, np.deg2rad(com_cone_deg), exposure_m)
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
    # distance of the centre of mass from each contact line, relative to the part size
    u = P[:, 1] - P[:, 0]
    u /= np.linalg.norm(u, axis=1, keepdims=True) + 1e-12
    d_com = np.linalg.norm(np.cross(com[None] - P[:, 0], u), axis=1)
    pv = np.asarray(asset.mesh.vertices)[np.asarray(asset.mesh.faces)[asset.part_face_mask(part)].ravel()]
    size = float(np.linalg.norm(np.ptp(pv, axis=0))) or 1.0
    com_score = d_com / size
    n_valid = len(valid)  # for the stats: before the clearance preference
    edge = None
    if edge_clear_m > 0 and len(valid) > n and config.opposition != "palm":
        edge = crease_clearance(asset, P.reshape(-1, 3)).reshape(-1, 2).min(1)
        smooth = valid[edge[valid] >= edge_clear_m]
        valid = smooth if len(smooth) >= n else np.sort(valid[np.argsort(-edge[valid], kind="stable")[:n]])
    clearance = None
    if config.opposition == "palm":
        clear_keep = clear_keep_palm
    if clear_keep < 1 and len(valid) > n and len(asset.part_names) > 1:
        clearance = part_clearance(asset, part, P.reshape(-1, 3)).reshape(-1, 2).min(1)
        n_clear = max(n, int(np.ceil(clear_keep * len(valid))))
        valid = np.sort(valid[np.argsort(-clearance[valid], kind="stable")[:n_clear]])
    if len(valid) >= n:
        n_keep = min(len(valid), max(n, int(np.ceil(com_keep * len(valid)))))
        best = valid[np.argsort(com_score[valid], kind="stable")[:n_keep]]
        idx = rng.choice(best, size=n, replace=False)
    else:
        rest = np.setdiff1d(np.arange(len(E)), valid)
        rest = rest[np.argsort(E[rest] / dfc_threshold + com_score[rest])]
        idx = np.concatenate([valid, rest])[:n]
        if len(idx) < n:  # fewer candidates than asked: repeat them
            idx = idx[rng.integers(len(idx), size=n)]
    out = PrimaryContacts(points=torch.as_tensor(P[idx], dtype=dtype, device=device),
                          normals=torch.as_tensor(N[idx], dtype=dtype, device=device),
                          dfc=torch.as_tensor(E[idx], dtype=dtype, device=device), part=part)
    out.stats = {"candidates": float(len(E)), "valid": float(n_valid), "rounds": float(rounds),
                 "seeds": float(seeds), "acceptance": float(n_valid / max(len(E), 1)),
                 "com_line_mm": float(1000 * d_com[idx].mean())}
    if edge is not None:
        out.stats["edge_clearance_mm"] = float(1000 * np.minimum(edge[idx], 1.0).mean())
    if clearance is not None:
        out.stats["clearance_mm"] = float(1000 * clearance[idx].mean())
    return out
