"""What a grasp touches, read one way for the labeller and the inputs: which finger a link belongs to, the digits,
phalanges and palm a set of touching links makes, the kind of hand surface (pad / tip / side) at each contact
point, and each hand link's distance to the object's collision surface.

The labeller reads the simulator's contact list (one nearest point per link within the contact margin); the
inputs' C measures the same quantity from the hand model: the distance of each link's collision geometry to the
object's *collision* surface (:meth:`ObjectAsset.collision_mesh`, the union of the convex pieces every simulator
collides with), which on hollow or concave objects lies outside the mesh where a piece bridges a cavity (a bowl's
rim, a mug's handle, a pan's lip). The object's surface samples of the contact map lie on the mesh, and 8192 of
them are 3-4 mm apart on a kettle or a pan, so a link within the margin can have no sample within it: the map
alone misses contacts the simulator reports. The distance is measured at the link's own surface samples, spread
:data:`PROBE_SPACING` apart over its collision geometry (edges and corners too), against the object's collision
SDF; its arg-min is the link's contact point, as the simulator's nearest point is.

    dist, point = link_distances(hand, asset, state)     # (B, L) m, (B, L, 3) object frame
    fingers, roles, palm = touching(hand, links)
    part = touched_part(link_parts, depth)               # the part the grasp touches (labeller and classifier)
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

from .handfeatures import link_role

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["PROBE_SPACING", "REACH_M", "finger_of_link", "touching", "touched_part", "contact_kinds", "contact_probe",
           "link_distances"]

#: Spacing of the surface samples a link's distance is measured at (m): under the 2 mm contact margin, so that
#: where a link face lies within the margin of the object some sample does too (a curved link on a flat face
#: is then off by (spacing / 2)^2 / (2 r), 0.06 mm for the 8 mm fingertip sphere of DLR-HIT II).
PROBE_SPACING = 0.0015
#: links are measured when their bounding sphere comes this near the object (m); C lists links within it
REACH_M = 0.01
#: the samples are grouped in cubes of this size (link frame) for culling: a chunk is measured only when its
#: bounding sphere comes within REACH_M of the object
CHUNK_M = 0.008
CHUNK_POINTS = 32  # at most this many samples per chunk (a fuller cube is split)

_FINGER_OF: "weakref.WeakKeyDictionary[HandModel, dict[str, str]]" = weakref.WeakKeyDictionary()
_PROBES: "weakref.WeakKeyDictionary[HandModel, _Probe]" = weakref.WeakKeyDictionary()


def finger_of_link(hand: "HandModel") -> dict[str, str]:
    """link -> the finger it belongs to (the palm and other links: absent)."""
    if hand not in _FINGER_OF:
        _FINGER_OF[hand] = {ln: f for f, lns in hand.meta.finger_links.items() for ln in lns}
    return _FINGER_OF[hand]


def touching(hand: "HandModel", links: list[str]) -> tuple[list[str], dict[str, list[str]], bool]:
    """The fingers (in the hand's order), each finger's touching phalanges (KB roles: proximal / middle /
    distal, in the order of ``links``) and whether the palm touches, from the touching links."""
    finger_of = finger_of_link(hand)
    roles: dict[str, list[str]] = {}
    for ln in links:
        f = finger_of.get(ln)
        if f is not None:
            r = link_role(hand, ln)
            roles.setdefault(f, [])
            if r not in roles[f]:
                roles[f].append(r)
    return [f for f in hand.fingers if f in roles], roles, hand.meta.palm_link in links


def touched_part(link_parts: dict[str, str], depth: dict[str, float]) -> str:
    """The part a grasp touches: the part most touching links touch (each link's contact point's part); ties go
    to the part of the deepest contact (the smallest distance in ``depth``: the part pressed hardest), then to
    the part's name. ``""`` when no link touches."""
    if not link_parts:
        return ""
    per: dict[str, int] = {}
    for part in link_parts.values():
        per[part] = per.get(part, 0) + 1
    top = max(per.values())
    deepest = {part: min(depth.get(ln, math.inf) for ln, p in link_parts.items() if p == part) for part in per}
    return min((part for part, n in per.items() if n == top), key=lambda part: (deepest[part], part))


def contact_kinds(hand: "HandModel", state, b: int, contacts: list[tuple[str, np.ndarray]]) -> dict[str, set[str]]:
    """finger -> the kinds (pad / tip / side) of the hand's annotated regions nearest each contact point
    ``(link, point)`` on its link, for grasp ``b`` of a hand state (same frame as the points)."""
    rlink = state.contact_link.cpu().numpy()
    rid = state.contact_region.cpu().numpy()
    cp = state.contact_points[b].cpu().numpy()
    out: dict[str, set[str]] = {}
    for link, p in contacts:
        cand = np.nonzero(rlink == hand.link_names.index(link))[0]
        if not len(cand):
            continue
        r = hand.meta.regions[rid[cand[np.argmin(((cp[cand] - np.asarray(p)) ** 2).sum(1))]]]
        if r.finger is not None:
            out.setdefault(r.finger, set()).add(r.kind)
    return out


@dataclass(frozen=True)
class _Probe:
    """A hand's dense link surface samples in chunks (link frames), each chunk's link and bounding sphere."""

    link: torch.Tensor  # (C,) long: the link of each chunk
    points: torch.Tensor  # (C, P, 3) link frame; a chunk smaller than P repeats its first point
    centre: torch.Tensor  # (C, 3) link frame
    radius: torch.Tensor  # (C,)


def contact_probe(hand: "HandModel") -> _Probe:
    """Samples :data:`PROBE_SPACING` apart over each link's collision geometry (by area, plus its edges and
    corners; deterministic), grouped in cubes of :data:`CHUNK_M` with the sphere around each. Made once per hand."""
    if hand not in _PROBES:
        from ..hands.geometry import edge_samples, geom_trimesh, sample_surface

        urdf = hand.description.urdf
        chunks: list[tuple[int, np.ndarray]] = []
        for li, ln in enumerate(hand.link_names):
            geoms = urdf.links[ln].collisions
            if not geoms:
                continue
            n = max(16, math.ceil(sum(geom_trimesh(g).area for g in geoms) / PROBE_SPACING ** 2))
            p = np.concatenate([sample_surface(geoms, n, seed=li)[0], edge_samples(geoms, PROBE_SPACING)[0]])
            cell = np.floor(p / CHUNK_M).astype(np.int64)
            _, inv = np.unique(cell, axis=0, return_inverse=True)
            for cc in range(inv.max() + 1):
                q = p[inv.reshape(-1) == cc]
                chunks += [(li, q[i:i + CHUNK_POINTS]) for i in range(0, len(q), CHUNK_POINTS)]
        size = max(len(c) for _, c in chunks)
        pts = np.stack([np.concatenate([c, np.repeat(c[:1], size - len(c), 0)]) for _, c in chunks])
        centre = (pts.min(1) + pts.max(1)) / 2
        radius = np.linalg.norm(pts - centre[:, None], axis=-1).max(1)
        as_t = lambda a: torch.as_tensor(a, dtype=hand.dtype, device=hand.device)  # noqa: E731
        _PROBES[hand] = _Probe(torch.as_tensor([li for li, _ in chunks], device=hand.device), as_t(pts),
                               as_t(centre), as_t(radius))
    return _PROBES[hand]


@torch.no_grad()
def link_distances(hand: "HandModel", asset: "ObjectAsset", state) -> tuple[np.ndarray, np.ndarray]:
    """(B, L) distance (m, negative: pressed in) of each hand link to the object's collision surface and (B, L, 3)
    the link's point nearest it, for a hand state in the object frame. Only the chunks of samples whose bounding
    sphere reaches within :data:`REACH_M` of the surface are measured (the SDF is 1-Lipschitz: the others are
    farther); links with none, or without collision geometry, read inf / nan."""
    probe = contact_probe(hand)
    sdf = asset.sdf(geometry="collision")
    T = state.link_transforms[:, probe.link]  # (B, C, 4, 4)
    R, t = T[..., :3, :3], T[..., :3, 3]
    centres = (R @ probe.centre[None, :, :, None])[..., 0] + t  # (B, C, 3)
    reach = sdf.distance(centres, exact_outside=False) - probe.radius[None] - sdf.voxel  # lower bounds
    b, c = torch.nonzero(reach < REACH_M, as_tuple=True)
    B, L = T.shape[0], len(hand.link_names)
    dist = np.full((B, L), np.inf)
    point = np.full((B, L, 3), np.nan)
    if not len(b):
        return dist, point
    pts = probe.points[c] @ R[b, c].transpose(1, 2) + t[b, c][:, None]  # (S, P, 3)
    m, a = sdf.distance(pts, exact_outside=False).min(1)
    key = b * L + probe.link[c]  # (grasp, link) of each measured chunk
    best = torch.full((B * L,), float("inf"), dtype=m.dtype, device=m.device).scatter_reduce(0, key, m, "amin")
    win = torch.nonzero(m == best[key])[:, 0]  # the nearest chunk of each (grasp, link)
    dist.reshape(-1)[key[win].cpu().numpy()] = m[win].cpu().numpy()
    point.reshape(-1, 3)[key[win].cpu().numpy()] = pts[win, a[win]].cpu().numpy()
    return dist, point
