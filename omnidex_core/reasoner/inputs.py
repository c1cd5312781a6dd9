"""The reasoner's inputs H (hand), O (object) and C (contact), computed once per grasp in core.

C reuses DataGen's contact semantic map (:func:`omnidex_core.datagen.semantics.contact_map`) and affordance vote
(:func:`~omnidex_core.datagen.semantics.affordance_votes`): one implementation of the paper's M_c and a*. Which
links touch is each link's distance to the object's collision surface (:mod:`.contacts`), what the simulator
measures, not whether one of the map's samples fell within delta (on a large or concave object the samples are
too sparse, and the mesh lies inside the surface the simulator collides with); each touching link's contact
point gives its part and its kind of hand surface, as a simulator's contact point does for the labeller.
V (views) is in :mod:`.views`. Every model here is what a backend is shown (the agents' prompts carry them as
JSON); nothing DataGen intended (the plan's columns) is ever part of them.

    inputs = compute_inputs(hand, asset, qpos)        # qpos (B, 7 + n_dof), object frame -> list[GraspInputs]
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from ..datagen.semantics import affordance_votes, contact_map, part_counts
from ..sim.protocols import FCProtocol
from .affordance import part_affordance
from .contacts import REACH_M, contact_kinds, link_distances, touching
from .handfeatures import apertures, finger_flexion, hand_geometry, thumb_opposition

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset

#: delta of the reasoner's contacts and contact map: the fc protocol's contact margin, so C counts as touching what
#: the simulator counts (DataGen's own map uses 3 mm).
CONTACT_DELTA = FCProtocol.model_fields["contact_margin_m"].default
CONTACT_POINTS = 8192

__all__ = ["CONTACT_DELTA", "CONTACT_POINTS", "HandInfo", "PartInfo", "ObjectInfo", "ContactInfo", "GraspInputs", "compute_inputs", "object_info"]


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid")


class HandInfo(_M):
    """H: the hand, its joint configuration and what it implies."""

    name: str
    fingers: list[str]
    links: dict[str, list[str]] = Field(description="finger -> its links, palm side first")
    palm_link: str
    joints: dict[str, float] = Field(description="joint name -> position (rad)")
    flexion: dict[str, float] = Field(description="finger -> flexion 0 (straight) .. 1 (fully curled)")
    thumb_opposition: float = Field(description="thumb tip in front of the palm, in hand lengths")
    thumb_abducted: bool = Field(description="thumb_opposition above the hand's pad/side midpoint")
    aperture_mm: float = Field(description="widest thumb-fingertip distance now")
    max_aperture_mm: float = Field(description="widest thumb-fingertip distance the hand can open to")


class PartInfo(_M):
    name: str
    affordance: str
    size_mm: list[float] = Field(description="oriented-box extents of the part, smallest first")


class ObjectInfo(_M):
    """O: the object, its size and its affordance-labelled parts."""

    name: str
    category: str
    size_mm: list[float] = Field(description="oriented-box extents, smallest first")
    parts: list[PartInfo]


class ContactInfo(_M):
    """C: the contact semantic map summarised, and the affordance vote a*."""

    link_points: dict[str, int] = Field(description="hand link -> object surface samples within delta of it (the "
                                        "contact semantic map M_c)")
    link_distance_mm: dict[str, float] = Field(default_factory=dict, description="hand link -> its distance to the "
                                               "object's collision surface (negative: pressed in), nearest first, "
                                               "links within 10 mm")
    fingers: list[str] = Field(description="fingers with a link in contact")
    links: list[str] = Field(description="hand links in contact: within delta of the object's collision surface")
    palm_contact: bool
    roles: dict[str, list[str]] = Field(description="finger -> phalanges touching (proximal / middle / distal)")
    regions: dict[str, list[str]] = Field(description="finger -> surface kinds touching (pad / tip / side)")
    part_points: dict[str, int] = Field(description="object part -> in-contact samples")
    link_parts: dict[str, str] = Field(default_factory=dict, description="hand link in contact -> the object "
                                       "part at its contact point")
    vote_part: str = Field(description="a*: the part with the most in-contact samples ('' = none)")
    vote_affordance: str
    delta_mm: float


class GraspInputs(_M):
    grasp_id: str = ""
    hand: HandInfo
    object: ObjectInfo
    contact: ContactInfo


def _extents_mm(mesh) -> list[float]:
    try:
        ext = mesh.bounding_box_oriented.extents
    except Exception:  # degenerate part
        ext = mesh.extents
    return [round(float(v) * 1000, 1) for v in sorted(ext)]


_OBJECTS: dict[str, ObjectInfo] = {}


def object_info(asset: "ObjectAsset") -> ObjectInfo:
    """O of an asset (cached by its content hash)."""
    key = asset.content_hash
    if key in _OBJECTS:
        return _OBJECTS[key]
    parts = [PartInfo(name=p, affordance=part_affordance(asset, p), size_mm=_extents_mm(asset.part_mesh(p)))
             for p in asset.part_names]
    info = ObjectInfo(name=asset.name, category=getattr(asset, "category", "") or "", size_mm=_extents_mm(asset.mesh),
                      parts=parts)
    _OBJECTS[key] = info
    return info


@torch.no_grad()
def compute_inputs(hand: "HandModel", asset: "ObjectAsset", qpos, grasp_ids: list[str] | None = None,
                   delta: float = CONTACT_DELTA, n_points: int = CONTACT_POINTS) -> list[GraspInputs]:
    """H, O, C of B grasp states ``qpos`` (B, 7 + n_dof): wrist xyz and quaternion wxyz in the object frame, then
    the joints in ``hand.joint_names`` order."""
    qpos = torch.as_tensor(np.asarray(qpos, dtype=float), dtype=hand.dtype)
    if qpos.ndim != 2 or qpos.shape[1] != 7 + hand.n_dof:
        raise ValueError(f"qpos must be (B, {7 + hand.n_dof}) for hand {hand.meta.name!r}, got {tuple(qpos.shape)}")
    B = qpos.shape[0]
    cm = contact_map(hand, asset, qpos, delta=delta, n_points=n_points)
    counts = part_counts(cm, len(asset.parts)).cpu().numpy()
    votes = affordance_votes(counts, asset.part_names)
    from scipy.spatial import cKDTree

    from ..datagen.semantics import state_from_qpos

    st = state_from_qpos(hand, qpos, with_surface=False)
    dist, near = link_distances(hand, asset, st)
    tree, sample_part = cKDTree(cm.points.cpu().numpy()), cm.part.cpu().numpy()
    g = hand_geometry(hand)
    O = object_info(asset)
    out = []
    joints = qpos[:, 7:].numpy()
    opps, aps = thumb_opposition(hand, joints), apertures(hand, joints)
    link_np = cm.link.cpu().numpy()
    for b in range(B):
        q = qpos[b, 7:].numpy()
        lk = link_np[b]
        ids, n = np.unique(lk[lk >= 0], return_counts=True)
        link_points = {hand.link_names[i]: int(c) for i, c in zip(ids, n)}
        touch = np.nonzero(dist[b] < delta)[0]
        links = [hand.link_names[i] for i in touch]
        fingers, roles, palm = touching(hand, links)
        # each touching link's contact point (its point nearest the object): the part of the object sample
        # nearest it, the kind of hand surface there
        link_parts = {hand.link_names[i]: asset.part_names[int(sample_part[tree.query(near[b, i])[1]])]
                      for i in touch}
        kinds = contact_kinds(hand, st, b, [(hand.link_names[i], near[b, i]) for i in touch])
        near_mm = {hand.link_names[i]: round(float(dist[b, i]) * 1000, 1) for i in np.argsort(dist[b], kind="stable")
                   if dist[b, i] < REACH_M}
        opp = float(opps[b])
        H = HandInfo(name=hand.meta.name, fingers=list(hand.fingers),
                     links={f: list(v) for f, v in hand.meta.finger_links.items()}, palm_link=hand.meta.palm_link,
                     joints={j: round(float(v), 4) for j, v in zip(hand.joint_names, q)},
                     flexion={f: round(v, 3) for f, v in finger_flexion(hand, q).items()},
                     thumb_opposition=round(opp, 3), thumb_abducted=bool(opp > g.thumb_threshold),
                     aperture_mm=round(float(aps[b]) * 1000, 1), max_aperture_mm=round(g.max_aperture * 1000, 1))
        parts = {asset.part_names[p]: int(counts[b, p]) for p in range(len(asset.parts)) if counts[b, p] > 0}
        C = ContactInfo(link_points=link_points, link_distance_mm=near_mm, fingers=fingers, links=links,
                        palm_contact=palm, roles=roles, regions={f: sorted(v) for f, v in kinds.items()},
                        part_points=parts, link_parts=link_parts, vote_part=votes[b],
                        vote_affordance=part_affordance(asset, votes[b]) if votes[b] else "None",
                        delta_mm=delta * 1000)
        out.append(GraspInputs(grasp_id=(grasp_ids[b] if grasp_ids else str(b)), hand=H, object=O, contact=C))
    return out
