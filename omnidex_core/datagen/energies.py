"""Grasp energy terms of the DataGen optimiser (and of the DexGraspNet-style baseline), each a plain function.

Every term maps a batch of hand states to one value per sample, ``(B,)``; the optimiser adds them with the
weights of an :class:`EnergyWeights` (a weight of 0 switches a term off, which is how ablations are run):

    terms = {"align": contact_alignment(st, reg, tp, sdf).align, "pen": penetration_hand_into_object(st, sdf), ...}
    total = weighted_sum(terms, weights)

Units: metres (distances, depths), radians (joint violations); the normal term is unitless in [0, 1] per region.
All object quantities are in the object frame, like the hand states the optimiser builds.

Semantic contact alignment (the paper's term), per designated contact region k with region points P_k (from
``hand.meta.regions[k].start:stop``) and object target point t_k:

* ``c_k = argmin_{p in P_k} |p - t_k|``: the region point closest to its target (selection re-done every step,
  so a region may roll over the target rather than being glued to one sampled point);
* ``align = sum_k |c_k - t_k|``  pulls the region onto its target;
* ``touch = sum_k |sdf(c_k) - margin|``   makes that point lie on the surface, ``margin`` outside it (lets it slide
  to a reachable spot near the target when the exact target cannot be reached without penetrating);
* ``normal = sum_k (1 + n_hand(c_k) . n_obj(c_k)) / 2``  the region's outward normal opposes the object's outward
  normal at the contact (0 when facing, 1 when pointing away), so the region touches with its pad, not its back.

``dfc`` is the DFC energy ``||G c||^2`` of the contact points ``c_k`` with the object's outward normals there
(``omnidex_core.datagen.dfc.dfc_energy``); ``wrench`` the relative net wrench of their best equilibrium forces
inside friction cones (``wrench.py``); ``resist`` how much of the fc protocol's six 1 N pushes at the object's
centre of mass the contacts cannot cancel inside their cones (a two-finger pinch whose axis misses the centre of
mass turns under a push across it). Penetration terms count depths beyond ``-margin`` (hand samples within
``margin`` of the object, object samples within ``margin`` of the hand), so a grasp settles touching-not-overlapping.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Mapping, NamedTuple, Sequence

import torch
from pydantic import BaseModel
from torch import Tensor

from .dfc import dfc_energy
from .settings import DexGraspNetWeights, EnergyWeights
from .wrench import DISTURBANCES, cone_balanced_forces, disturbance_forces, push_residual, wrench_residual

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel, HandState
    from ..objects.sdf import SDFGrid

__all__ = ["EnergyWeights", "DexGraspNetWeights", "RegionContacts", "AlignmentTerms", "region_point_index",
           "region_contacts", "contact_alignment", "edge_contact", "edge_candidates", "dfc",
           "penetration_hand_into_object", "penetration_object_into_hand", "hand_object_depth", "off_part_contact",
           "self_penetration", "joint_limits", "hand_keypoints",
           "keypoint_self_penetration", "dexgraspnet_energy", "weighted_sum", "object_sdf", "wrench_balance",
           "disturbance_resistance", "designated_links", "vote_margin", "vote_held_links", "palm_touch",
           "finger_touch", "finger_candidates", "finger_gaps",
           "nearest_by_spheres"]


def weighted_sum(terms: Mapping[str, Tensor], weights: BaseModel | Mapping[str, float]) -> Tensor:
    """sum_name weight[name] * terms[name] over the terms that have a non-zero weight -> (B,)."""
    w = weights.model_dump() if isinstance(weights, BaseModel) else dict(weights)
    total = None
    for name, value in terms.items():
        k = float(w.get(name, 0.0))
        if k == 0.0:
            continue
        total = k * value if total is None else total + k * value
    if total is None:
        first = next(iter(terms.values()))
        return torch.zeros_like(first)
    return total


def object_sdf(sdf: "SDFGrid", points: Tensor, normals_differentiable: bool = False) -> tuple[Tensor, Tensor]:
    """Signed distance (...,) (differentiable) and outward unit normal (..., 3) (detached unless
    ``normals_differentiable``) at ``points`` (..., 3).

    Outside the grid the distance is the grid's cheap bound (distance to the grid box + the value there), which is
    what an optimiser needs (a gradient towards the object) without an exact mesh query per step."""
    q = sdf(points, exact_outside=False, grad_differentiable=normals_differentiable)
    return q.distance, torch.nn.functional.normalize(q.gradient, dim=-1, eps=1e-9)


# -- designated contact regions --------------------------------------------------------------------------------
def region_point_index(hand: "HandModel", regions: Sequence[int]) -> tuple[Tensor, Tensor]:
    """Point indices of the given regions into ``HandState.contact_points``, padded: (K, M) long and (K, M) bool
    mask (True = a real point). M is the largest region's size."""
    spans = [(hand.meta.regions[r].start, hand.meta.regions[r].stop) for r in regions]
    m = max((b - a for a, b in spans), default=1)
    idx = torch.zeros(len(spans), m, dtype=torch.long, device=hand.device)
    mask = torch.zeros(len(spans), m, dtype=torch.bool, device=hand.device)
    for k, (a, b) in enumerate(spans):
        idx[k, :b - a] = torch.arange(a, b, device=hand.device)
        idx[k, b - a:] = a
        mask[k, :b - a] = True
    return idx, mask


class RegionContacts(NamedTuple):
    """The contact point of each designated region: its point closest to the region's target."""

    points: Tensor  # (B, K, 3)
    normals: Tensor  # (B, K, 3) hand outward normals
    index: Tensor  # (B, K) long: index into HandState.contact_points


def region_contacts(state: "HandState", region_index: tuple[Tensor, Tensor], targets: Tensor) -> RegionContacts:
    """For each region k (``region_point_index``) the point closest to ``targets`` (B, K, 3)."""
    idx, mask = region_index
    B = state.contact_points.shape[0]
    K, M = idx.shape
    pts = state.contact_points[:, idx.reshape(-1)].view(B, K, M, 3)
    d2 = (pts.detach() - targets.detach()[:, :, None]).square().sum(-1)
    d2 = d2.masked_fill(~mask[None], float("inf"))
    j = d2.argmin(-1)  # (B, K)
    sel = idx[None].expand(B, K, M).gather(2, j[..., None])[..., 0]  # (B, K)
    flat = sel.reshape(B, K)
    gidx = flat[..., None].expand(B, K, 3)
    return RegionContacts(state.contact_points.gather(1, gidx), state.contact_normals.gather(1, gidx), flat)


class AlignmentTerms(NamedTuple):
    """The parts of the semantic contact alignment (each (B,)) and the contacts they were computed at."""

    align: Tensor
    touch: Tensor
    normal: Tensor
    contacts: RegionContacts
    object_normals: Tensor  # (B, K, 3) outward object normals at the contacts (detached)
    sdf: Tensor  # (B, K) signed distance of the contacts


def contact_alignment(state: "HandState", region_index: tuple[Tensor, Tensor], targets: Tensor,
                      sdf: "SDFGrid", normals_differentiable: bool = False, margin: float = 0.0
                      ) -> AlignmentTerms:
    """Semantic contact alignment of the designated regions to their target object points (see module doc).

    region_index: from ``region_point_index(hand, init.target_regions)``; targets: (B, K, 3) object points."""
    c = region_contacts(state, region_index, targets)
    d, n_obj = object_sdf(sdf, c.points, normals_differentiable)
    align = (c.points - targets).square().sum(-1).add(1e-10).sqrt().sum(-1)
    touch = (d - margin).abs().sum(-1)
    normal = ((1.0 + (c.normals * n_obj.detach()).sum(-1)) * 0.5).sum(-1)
    return AlignmentTerms(align, touch, normal, c, n_obj, d)


@torch.no_grad()
def edge_candidates(state: "HandState", sdf: "SDFGrid", links: Tensor, creases: Tensor, k: int = 16
                    ) -> dict[str, Tensor]:
    """What the edge term measures at this pose: per link in ``links`` (L,) bool its surface sample nearest the
    object ({"edge": (B, L') indices into the hand's surface samples, "edge_gap": (B, L') their signed distances})
    and the ``k`` crease points nearest each ({"edge_creases": (B, L', k) indices into ``creases``}), L' =
    links.sum(). Needs ``with_surface=True``; chosen by the optimiser every few steps (the hand moves well under a
    millimetre per step)."""
    ids = links.nonzero()[:, 0]
    sel = links[state.surface_link].nonzero()[:, 0]  # (P',) samples on those links
    d = sdf.distance(state.surface_points[:, sel], exact_outside=False)  # (B, P')
    member = state.surface_link[sel][None] == ids[:, None]  # (L', P')
    j = torch.where(member[None], d[:, None], torch.full_like(d[:, None], float("inf"))).argmin(-1)  # (B, L')
    idx = sel[j]
    out = {"edge": idx, "edge_gap": d.gather(1, j)}
    if creases.shape[-2]:
        p = state.surface_points.gather(1, idx[..., None].expand(-1, -1, 3))
        cr = creases if creases.dim() == 3 else creases[None].expand(len(p), -1, -1)
        out["edge_creases"] = torch.cdist(p, cr).topk(min(k, creases.shape[-2]), dim=-1, largest=False).indices
    return out


def edge_contact(state: "HandState", creases: Tensor, radius: float, candidates: dict[str, Tensor],
                 reach: float = 0.002) -> Tensor:
    """Designated links touching the object near sharp convex edges: sum over the links of relu(radius - distance
    from the link's point nearest the object to the nearest crease point) -> (B,) metres, counting the links
    within ``reach`` of the surface; ``candidates``: :func:`edge_candidates`, ``creases`` (E, 3)
    (``ObjectAsset.crease_points``). On an edge the contact normal is not defined: the optimiser's SDF normal there
    is rounded (the direction to the edge) while a simulator's contact takes a face's normal, so contacts that
    balance in the model push the object away."""
    idx = candidates["edge"]
    if not creases.shape[-2] or not idx.shape[1]:
        return state.q.new_zeros(state.q.shape[0])
    p = state.surface_points.gather(1, idx[..., None].expand(-1, -1, 3))  # (B, L', 3)
    ec = candidates["edge_creases"]  # (B, L', k) indices into each row's creases: shared (E, 3) or (B, E, 3)
    cr = creases if creases.dim() == 3 else creases[None].expand(len(ec), -1, -1)
    e = cr[torch.arange(len(ec), device=ec.device)[:, None, None], ec]  # (B, L', k, 3)
    d = (p[:, :, None] - e).norm(dim=-1).amin(-1)
    return (torch.relu(radius - d) * (candidates["edge_gap"] < reach).to(d.dtype)).sum(-1)


def dfc(points: Tensor, object_normals: Tensor, center: Tensor | None = None) -> Tensor:
    """DFC energy (B,) of contact points (B, K, 3) with the object's outward normals there (B, K, 3)."""
    return dfc_energy(points, object_normals, center)


def _held_in_contact_frame(f: Tensor, object_normals: Tensor) -> Tensor:
    """Forces ``f`` (..., K, 3) solved without gradient, re-expressed through (possibly differentiable) outward
    ``object_normals`` (broadcastable) with their normal and tangential components held fixed: the gradient of
    a residual of them moves the contacts and turns their normals, not the forces."""
    n0 = -object_normals.detach()
    a = (f * n0).sum(-1, keepdim=True)
    t = f - a * n0
    axis = -object_normals
    return a * axis + (t - (t * axis).sum(-1, keepdim=True) * axis)


def wrench_balance(points: Tensor, object_normals: Tensor, mu: float = 0.5, warm: dict | None = None,
                   warm_iters: int = 5) -> Tensor:
    """Relative net wrench (B,) in [0, 1] of the contacts' best equilibrium forces inside friction cones
    (``wrench.cone_balanced_forces``; 0 = the contacts can squeeze the object without pushing it anywhere).

    The forces are solved without gradient and kept fixed in each contact's own frame (normal and tangential
    components); the gradient moves the contact points and, through ``object_normals`` when they are
    differentiable, turns the contacts' normals towards equilibrium. ``warm``: a dict kept across optimiser steps;
    the previous step's forces warm-start the solve (``warm_iters`` iterations instead of 100)."""
    prev = warm.get("f") if warm is not None else None
    if prev is not None and prev.shape != points.shape:
        prev = None
    f, _ = cone_balanced_forces(points.detach(), object_normals.detach(), mu,
                                iters=100 if prev is None else warm_iters, init=prev)
    if warm is not None:
        warm["f"] = f
    force = _held_in_contact_frame(f, object_normals)
    w = wrench_residual(points, force)
    # total normal force: per-contact dot products, then their sum (this summation order is the one the README's
    # figures were produced with; the optimiser's trajectory follows it to the last bit)
    normal = (f * -object_normals.detach()).sum(-1, keepdim=True)
    return w.square().sum(-1) / normal.sum((-1, -2)).square().clamp_min(1e-9)


def disturbance_resistance(points: Tensor, object_normals: Tensor, com: Tensor, mu: float = 0.5,
                           warm: dict | None = None, warm_iters: int = 5, length: float = 0.05) -> Tensor:
    """Mean (B,) over the six fc disturbances of the residual of :func:`wrench.disturbance_forces`: 0 when the
    contacts can cancel a 1 N push at the centre of mass in every direction. As in :func:`wrench_balance`, the
    forces are solved without gradient and held in each contact's frame; the gradient moves the contacts."""
    prev = warm.get("fd") if warm is not None else None
    if prev is not None and prev.shape != (points.shape[0], len(DISTURBANCES), *points.shape[1:]):
        prev = None
    f, _ = disturbance_forces(points.detach(), object_normals.detach(), com, mu,
                              iters=200 if prev is None else warm_iters, length=length, init=prev)
    if warm is not None:
        warm["fd"] = f
    return push_residual(points, _held_in_contact_frame(f, object_normals[:, None]), com, length=length).mean(-1)


# -- penetration, limits ---------------------------------------------------------------------------------------
def penetration_hand_into_object(state: "HandState", sdf: "SDFGrid", *, reduce: str = "sum",
                                 k: int | None = None, margin: float = 0.0) -> Tensor:
    """Hand surface points inside the object: sum (or max, ``reduce="max"``) of relu(-sdf) over the hand's
    surface samples -> (B,) metres. Needs a state with ``with_surface=True``.

    ``k``: only the k samples deepest in (or closest to) the object per grasp carry the gradient (a no-grad pass
    ranks them first); exact whenever at most k samples penetrate, and much cheaper for large batches."""
    if state.surface_points is None:
        raise ValueError("penetration_hand_into_object needs hand.forward(..., with_surface=True)")
    pts = state.surface_points
    if k is not None and k < pts.shape[1]:
        with torch.no_grad():  # rank: outside the grid box the box distance is a lower bound, skip the lookup
            box = sdf.box_distance(pts.detach())  # (B, P)
            inside = box == 0
            d_all = box + 1.0
            if inside.any():
                d_all[inside] = sdf.distance_where(pts.detach(), inside, exact_outside=False)
        idx = d_all.topk(k, dim=-1, largest=False).indices
        pts = pts.gather(1, idx[..., None].expand(-1, -1, 3))
    depth = torch.relu(margin - sdf.distance(pts, exact_outside=False))
    return depth.amax(-1) if reduce == "max" else depth.sum(-1)


@torch.no_grad()
def nearest_by_spheres(state: "HandState", points: Tensor, k: int, spheres: Tensor | None = None,
                       candidates: Tensor | None = None) -> Tensor:
    """(B, k) indices of the object samples ``points`` (B, N, 3) nearest the hand's self-collision spheres (their
    distance to a sphere's surface: a cheap proxy of the distance to the hand); ``spheres`` (S,) bool: only
    those spheres; ``candidates`` (B, N) bool: only those samples (the others rank last)."""
    centers, radii = state.sphere_centers.detach(), state.sphere_radii
    if spheres is not None:
        centers, radii = centers[:, spheres], radii[spheres]
    proxy = (torch.cdist(points, centers) - radii).amin(-1)
    if candidates is not None:
        proxy = torch.where(candidates, proxy, torch.full_like(proxy, float("inf")))
    return proxy.topk(min(k, points.shape[1]), dim=-1, largest=False).indices


def penetration_object_into_hand(state: "HandState", hand: "HandModel", object_points: Tensor, *,
                                 reduce: str = "sum", k: int | None = None, margin: float = 0.0) -> Tensor:
    """Object surface points (N, 3) or (B, N, 3) inside the hand's collision geometry: sum (or max) of
    relu(-hand.signed_distance) -> (B,) metres.

    ``k``: only the k object points closest to the hand per grasp are measured exactly, ranked by the distance to
    the hand's self-collision spheres (cheap); exact whenever the k nearest by that proxy include every point
    inside the hand."""
    B = state.q.shape[0]
    pts = object_points if object_points.dim() == 3 else object_points[None].expand(B, -1, -1)
    if k is not None and k < pts.shape[1]:
        idx = nearest_by_spheres(state, pts, k)
        pts = pts.gather(1, idx[..., None].expand(-1, -1, 3))
    depth = torch.relu(margin - hand.signed_distance(state, pts))
    return depth.amax(-1) if reduce == "max" else depth.sum(-1)


def hand_object_depth(state: "HandState", hand: "HandModel", sdf: "SDFGrid", object_points: Tensor | None = None,
                      k: int | None = 512) -> Tensor:
    """Deepest interpenetration of hand and object either way round -> (B,) metres: the hand's surface samples
    inside the object (SDF) and, with ``object_points`` (N, 3) or (B, N, 3), the object samples inside the hand's
    collision geometry (the k nearest its self-collision spheres measured exactly). The second catches a thin part
    (a rim, a handle) entering a link between the hand's samples, as a simulator sees it. Needs
    ``with_surface=True``."""
    d = penetration_hand_into_object(state, sdf, reduce="max")
    if object_points is not None and len(object_points):
        d = torch.maximum(d, penetration_object_into_hand(state, hand, object_points, reduce="max", k=k))
    return d


def _link_names(hand: "HandModel", mask: Tensor) -> tuple[str, ...]:
    """The names of the links with ``mask`` (L,) bool set."""
    return tuple(n for n, m in zip(hand.meta.link_names, mask.tolist()) if m)


def designated_links(hand: "HandModel", regions: Sequence[int]) -> Tensor:
    """(L,) bool: the hand links that carry one of the designated contact ``regions``."""
    names = hand.meta.link_names
    out = torch.zeros(len(names), dtype=torch.bool, device=hand.device)
    for r in regions:
        out[names.index(hand.meta.regions[r].link)] = True
    return out


def off_part_contact(state: "HandState", hand: "HandModel", object_points: Tensor, off_mask: Tensor,
                     delta: float, k: int | None = None, exclude_links: Tensor | None = None) -> Tensor:
    """Object samples of other parts near or inside the hand: sum of relu(delta - hand.signed_distance) over the
    points with ``off_mask`` -> (B,) metres. object_points (B, N, 3), off_mask (B, N) bool; ``k``: only the k
    off-part points closest to the hand's self-collision spheres are measured; ``exclude_links`` (L,) bool: links
    whose distance does not count (the designated ones, which go where their targets are)."""
    pts, msk = object_points, off_mask
    if k is not None and k < pts.shape[1]:
        idx = nearest_by_spheres(state, pts, k, candidates=msk)
        pts, msk = pts.gather(1, idx[..., None].expand(-1, -1, 3)), msk.gather(1, idx)
    if exclude_links is None or not bool(exclude_links.any()):
        dist = hand.signed_distance(state, pts)
    else:
        dist = hand.signed_distance(state, pts, links=_link_names(hand, ~exclude_links))
    return (torch.relu(delta - dist) * msk.to(pts.dtype)).sum(-1)


def vote_margin(state: "HandState", hand: "HandModel", points: Tensor, labels: Tensor, part: "int | Tensor",
                n_parts: int,
                delta: float = 0.003, tau: float = 0.001, margin: float = 4.0,
                designated: Tensor | None = None) -> Tensor:
    """Hinge on the realised affordance vote (``semantics.realised_semantics``: the part with the most object
    samples within ``delta`` of the hand) -> (B,) in samples.

    points (B, N, 3) object samples near the hand, labels (B, N) their part index (of ``n_parts``), ``part`` the
    target part's index (or (B,) per row, -1 = no vote on that row). Each sample counts sigmoid((delta - d) /
    tau) for its signed distance d to the hand (soft version of the vote's indicator); the term is relu(max count
    over the other parts - count on the target part + margin): 0 once the target part leads by ``margin``
    samples, and while it does not, its gradient moves the hand off the other parts and onto the target part.
    ``designated`` (L,) bool: links that the term does not push off the other parts (their distance to those
    samples is held fixed, so the designated fingers stay where their targets put them and the rest of the hand
    moves); they are still pulled onto the target part."""
    if not isinstance(part, Tensor):
        part = torch.full((points.shape[0],), part, dtype=torch.long, device=points.device)
    if designated is None or not bool(designated.any()):
        d = hand.signed_distance(state, points)
    else:
        d_des = hand.signed_distance(state, points, links=_link_names(hand, designated))
        d_und = hand.signed_distance(state, points, links=_link_names(hand, ~designated))
        d = torch.minimum(d_und, torch.where(labels == part[:, None], d_des, d_des.detach()))
    w = torch.sigmoid((delta - d) / tau)
    counts = w.new_zeros(w.shape[0], n_parts).scatter_add(1, labels, w)
    p = part.clamp_min(0)  # -1: no vote on that row (the term is 0 there)
    on = counts.gather(1, p[:, None])[:, 0]
    off = counts.masked_fill(torch.arange(n_parts, device=w.device) == p[:, None], float("-inf")).amax(-1)
    return torch.relu(off - on + margin) * (part >= 0).to(w.dtype)


def vote_held_links(hand: "HandModel", designated: Tensor | None, weights: EnergyWeights) -> Tensor | None:
    """The links the vote term holds (``vote_margin``'s ``designated``): the designated links with
    ``vote_hold_designated``, less the palm link unless ``vote_hold_palm``; None = none held."""
    if designated is None or not weights.vote_hold_designated:
        return None
    if weights.vote_hold_palm:
        return designated
    held = designated.clone()
    held[hand.meta.link_names.index(hand.meta.palm_link)] = False
    return held


def palm_touch(state: "HandState", hand: "HandModel", points: Tensor, margin: float = 0.0, k: int | None = 64
               ) -> Tensor:
    """How far the palm is from touching: relu(min over ``points`` (B, N, 3) of the signed distance to the palm
    link's collision geometry - ``margin``) -> (B,) metres. The realised semantics count palm contact when any
    object sample lies within delta of the palm link, wherever on the link; the designated palm region is one
    face of it, which a protruding thumb base can hold off a large object (DLR-HIT II). ``k``: only the k points
    nearest the palm link's self-collision spheres are measured exactly (None = all)."""
    spheres = state.sphere_link == hand.meta.link_names.index(hand.meta.palm_link)
    if k is not None and k < points.shape[1] and bool(spheres.any()):
        idx = nearest_by_spheres(state, points, k, spheres=spheres)
        points = points.gather(1, idx[..., None].expand(-1, -1, 3))
    d = hand.signed_distance(state, points, links=(hand.meta.palm_link,)).amin(-1)
    # a palm link without collision geometry is infinitely far: no term (not an infinite loss)
    return torch.where(torch.isfinite(d), torch.relu(d - margin), torch.zeros_like(d))


def _finger_groups(hand: "HandModel", fingers: Sequence[str]) -> list[tuple[int, ...]]:
    names = hand.meta.link_names
    groups = [tuple(sorted(names.index(n) for n in hand.meta.finger_links.get(f, ()))) for f in fingers]
    return [g for g in groups if g]


@torch.no_grad()
def finger_candidates(state: "HandState", hand: "HandModel", points: Tensor, fingers: Sequence[str],
                      k: int = 8) -> Tensor:
    """(B, F', k) indices of the samples ``points`` (B, N, 3) nearest each designated finger's self-collision
    spheres (F' = the fingers with links), the candidates :func:`finger_touch` measures exactly."""
    B, N = points.shape[:2]
    groups = _finger_groups(hand, fingers)
    k = min(k, N)
    if not groups or not N:
        return torch.zeros(B, 0, k, dtype=torch.long, device=points.device)
    centers, radii = state.sphere_centers.detach(), state.sphere_radii
    picks = []
    for g in groups:
        cols = torch.isin(state.sphere_link, torch.tensor(g, device=points.device)).nonzero()[:, 0]
        if not len(cols):
            cols = torch.arange(len(radii), device=points.device)
        proxy = (torch.cdist(points, centers[:, cols]) - radii[cols]).amin(-1)
        picks.append(proxy.topk(k, dim=-1, largest=False).indices)
    return torch.stack(picks, 1)


def _finger_distances(state: "HandState", hand: "HandModel", points: Tensor, fingers: Sequence[str],
                      index: Tensor) -> Tensor:
    """(B, F) exact distance from each finger's links to the nearest of its candidate samples ``index`` (B, F, k)
    of ``points`` (B, N, 3); one distance evaluation for all fingers."""
    B = points.shape[0]
    F, k = index.shape[1:]
    near = points.gather(1, index.reshape(B, -1)[..., None].expand(-1, -1, 3))
    groups = [hand.meta.finger_links[f] for f in fingers if hand.meta.finger_links.get(f)]
    d = hand.group_signed_distance(state, near, groups).view(B, F, k, F)
    return d.diagonal(dim1=1, dim2=3).amin(1)  # each finger's samples against its own links


@torch.no_grad()
def finger_gaps(state: "HandState", hand: "HandModel", points: Tensor, fingers: Sequence[str],
                index: Tensor) -> Tensor:
    """(B, F') exact distance from each designated finger's links (collision geometry) to the nearest of its
    candidate samples ``index`` (B, F', k) of :func:`finger_candidates` among ``points`` (B, N, 3)."""
    return _finger_distances(state, hand, points, fingers, index)


def finger_touch(state: "HandState", hand: "HandModel", points: Tensor, fingers: Sequence[str],
                 margin: float = 0.0, k: int = 8, index: Tensor | None = None, active: Tensor | None = None
                 ) -> Tensor:
    """Sum over the designated ``fingers`` of how far each is from touching anywhere: relu(min over ``points``
    (B, N, 3) of the signed distance to any of the finger's links - ``margin``) -> (B,) metres. The realised
    fingers (the ``fingers_match`` flag) count a finger in contact when any of its links lies within delta of
    the object, so a finger whose regions cannot reach their targets (a thumb blocked by curled fingers) is still
    pulled onto the object somewhere; 0 for every finger that touches. Only the candidates ``index`` (B, F', k) of
    :func:`finger_candidates` (computed here if None) are measured exactly, all fingers in one distance
    evaluation. ``active`` (B, F'): the fingers found not touching when the candidates were chosen; when none is,
    the term is 0 without evaluating distances (the optimiser re-checks every few steps)."""
    groups = _finger_groups(hand, fingers)
    B, N = points.shape[:2]
    if not groups or not N or (active is not None and not bool(active.any())):
        return points.new_zeros(B)
    if index is None:
        index = finger_candidates(state, hand, points, fingers, k)
    best = _finger_distances(state, hand, points, fingers, index)
    return torch.where(torch.isfinite(best), torch.relu(best - margin), torch.zeros_like(best)).sum(-1)


def self_penetration(state: "HandState", hand: "HandModel") -> Tensor:
    """Hand self-penetration (B,): sum of the overlaps of the hand's self-collision spheres (metres)."""
    return hand.self_penetration(state)


def joint_limits(q: Tensor, hand: "HandModel") -> Tensor:
    """Hinge on joint-limit violation: sum_j relu(q_j - upper_j) + relu(lower_j - q_j) -> (B,) radians."""
    return (torch.relu(q - hand.upper) + torch.relu(hand.lower - q)).sum(-1)


# -- DexGraspNet's energy (baseline) ---------------------------------------------------------------------------
def hand_keypoints(state: "HandState") -> tuple[Tensor, Tensor]:
    """One keypoint per hand link that has self-collision spheres (the mean of its sphere centres): (B, L', 3)
    and the (L',) link index of each keypoint."""
    links = torch.unique(state.sphere_link)
    onehot = (state.sphere_link[None] == links[:, None]).to(state.sphere_centers.dtype)  # (L', S)
    onehot = onehot / onehot.sum(-1, keepdim=True)
    return torch.einsum("ls,bsi->bli", onehot, state.sphere_centers), links


def keypoint_self_penetration(state: "HandState", hand: "HandModel", threshold: float = 0.02) -> Tensor:
    """DexGraspNet's E_spen: sum over keypoint pairs of relu(threshold - |k_i - k_j|) (B,), over pairs of links
    on different fingers (or a finger and the palm), which do not touch in any normal pose."""
    kp, links = hand_keypoints(state)
    pairs = _keypoint_pairs(hand, links)
    if pairs.shape[1] == 0:
        return kp.new_zeros(kp.shape[0])
    d = (kp[:, pairs[0]] - kp[:, pairs[1]]).square().sum(-1).add(1e-12).sqrt()
    return torch.relu(threshold - d).sum(-1)


_PAIR_CACHE: dict[tuple[int, tuple[int, ...]], Tensor] = {}


def _keypoint_pairs(hand: "HandModel", links: Tensor) -> Tensor:
    key = (id(hand), tuple(links.tolist()))
    if key not in _PAIR_CACHE:
        finger_of = {}
        for f, lks in hand.meta.finger_links.items():
            for ln in lks:
                finger_of[hand.meta.link_names.index(ln)] = f
        li = links.tolist()
        pairs = [(a, b) for a in range(len(li)) for b in range(a + 1, len(li))
                 if finger_of.get(li[a]) != finger_of.get(li[b]) and finger_of.get(li[a]) is not None
                 and finger_of.get(li[b]) is not None]
        _PAIR_CACHE[key] = torch.tensor(pairs, dtype=torch.long, device=links.device).reshape(-1, 2).T
    return _PAIR_CACHE[key]


def dexgraspnet_energy(state: "HandState", hand: "HandModel", contact_index: Tensor, sdf: "SDFGrid",
                       object_points: Tensor, weights: DexGraspNetWeights | None = None
                       ) -> tuple[Tensor, dict[str, Tensor]]:
    """DexGraspNet's energy E = E_fc + 100 E_dis + 100 E_pen + 10 E_spen + E_joints on the same primitives.

    contact_index: (B, 4) long indices into ``state.contact_points`` (the hand's contact candidates), resampled by
    the baseline's annealing optimiser; object_points (N, 3) object surface samples for E_pen.
    Returns (total (B,), terms {"fc", "dis", "pen", "spen", "joints"} each (B,)).
    """
    w = weights or DexGraspNetWeights()
    gidx = contact_index[..., None].expand(*contact_index.shape, 3)
    cp = state.contact_points.gather(1, gidx)
    d, n_obj = object_sdf(sdf, cp)
    terms = {
        "fc": dfc_energy(cp, n_obj),
        "dis": d.abs().sum(-1),
        "pen": penetration_object_into_hand(state, hand, object_points),
        "spen": keypoint_self_penetration(state, hand),
        "joints": joint_limits(state.q, hand),
    }
    return weighted_sum(terms, w), terms
