"""Realised grasp semantics: the paper's contact semantic map and what each grasp actually touches.

    M_c(p_i) = (l_j, f_k)   if d(p_i, L_jk) < delta

for object surface samples p_i and hand links L_jk (link j of finger k), d = the signed distance of the point to
the link's collision geometry (boxes / spheres / cylinders exact, meshes by their convex hulls). A point is
labelled with its closest link within delta; points farther from every link are unlabelled (-1).
The map is of the object's mesh whatever geometry the asset's SDF is of (``ObjectAsset.with_sdf_geometry``, a
job's ``object_sdf``), so datasets generated either way are labelled, and measured, alike.

    cmap = contact_map(hand, asset, batch)                      # ContactMap: per-point link / finger labels
    sem = realised_semantics(hand, asset, batch)                # RealisedSemantics per grasp
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable

import numpy as np
import torch

from ..hands.rotation import quat_wxyz_to_rotmat
from .energies import penetration_hand_into_object
from .settings import DEFAULT_DELTA, SEMANTIC_POINTS
from .types import GraspBatch, RealisedSemantics

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel, HandState
    from ..objects.asset import ObjectAsset

__all__ = ["DEFAULT_DELTA", "ContactMap", "contact_map", "realised_semantics", "part_counts", "affordance_votes",
           "state_from_qpos", "intent_realised"]


@dataclass
class ContactMap:
    """Per object point the hand link and finger in contact (the contact semantic map M_c) for B grasps."""

    points: torch.Tensor  # (N, 3) object surface samples (object frame)
    part: torch.Tensor  # (N,) long: part index (asset.part_names) of each point
    link: torch.Tensor  # (B, N) long: index into hand.link_names of the closest link within delta, -1 = none
    finger: torch.Tensor  # (B, N) long: index into hand.fingers, -1 = palm / no finger / not in contact
    distance: torch.Tensor  # (B, N) signed distance to the closest link (m, negative inside the hand)

    @property
    def in_contact(self) -> torch.Tensor:
        """(B, N) bool."""
        return self.link >= 0


def state_from_qpos(hand: "HandModel", qpos: torch.Tensor, with_surface: bool = True) -> "HandState":
    """Hand state of benchmark qpos (B, 7 + n_dof) (wrist xyz, quaternion wxyz, joints)."""
    qpos = qpos.to(hand.device, hand.dtype)
    return hand.forward(qpos[:, :3], quat_wxyz_to_rotmat(qpos[:, 3:7]), qpos[:, 7:], with_surface=with_surface)


def _finger_of_link(hand: "HandModel") -> torch.Tensor:
    table = torch.full((len(hand.link_names),), -1, dtype=torch.long)
    for fi, f in enumerate(hand.fingers):
        for ln in hand.meta.finger_links[f]:
            table[hand.link_names.index(ln)] = fi
    return table.to(hand.device)


@torch.no_grad()
def contact_map(hand: "HandModel", asset: "ObjectAsset", batch: GraspBatch | torch.Tensor,
                delta: float = DEFAULT_DELTA, n_points: int = SEMANTIC_POINTS, seed: int = 0) -> ContactMap:
    """Contact semantic map of the grasp states (``batch.grasp``, or a qpos tensor (B, 7 + n_dof)) on
    ``n_points`` object surface samples (deterministic for a given seed)."""
    qpos = batch.grasp if isinstance(batch, GraspBatch) else batch
    s = asset.sample_surface(n_points, seed=seed)
    pts = torch.as_tensor(s.points, dtype=hand.dtype, device=hand.device)
    st = state_from_qpos(hand, qpos, with_surface=False)
    B = qpos.shape[0]
    d = hand.link_signed_distance(st, pts[None].expand(B, -1, -1))
    dmin, link = d.min(-1)
    link = torch.where(dmin < delta, link, torch.full_like(link, -1))
    finger = torch.where(link >= 0, _finger_of_link(hand)[link.clamp_min(0)], torch.full_like(link, -1))
    return ContactMap(pts, torch.as_tensor(s.labels, dtype=torch.long, device=hand.device), link, finger, dmin)


def part_counts(cm: ContactMap, n_parts: int) -> torch.Tensor:
    """(B, n_parts) long: the in-contact object samples of each grasp on each part."""
    B = cm.link.shape[0]
    idx = torch.where(cm.in_contact, cm.part[None].expand(B, -1), torch.full_like(cm.link, n_parts))
    counts = torch.zeros(B, n_parts + 1, dtype=torch.long, device=cm.link.device)
    counts.scatter_add_(1, idx, torch.ones_like(idx))
    return counts[:, :n_parts]


def affordance_votes(counts, part_names) -> list[str]:
    """The affordance vote a* of each grasp from its per-part contact counts (B, P): the part with the most
    in-contact samples, "" when none (ties: the first part)."""
    counts = np.asarray(counts)
    return [part_names[int(c.argmax())] if c.sum() > 0 else "" for c in counts]


@torch.no_grad()
def realised_semantics(hand: "HandModel", asset: "ObjectAsset", batch: GraspBatch | torch.Tensor,
                       delta: float = DEFAULT_DELTA, n_points: int = SEMANTIC_POINTS, seed: int = 0
                       ) -> RealisedSemantics:
    """What each grasp state touches: links and fingers in contact, palm contact, in-contact points per part,
    affordance vote (part with the most in-contact points, "" when none) and the deepest interpenetration
    (max of object samples inside the hand and hand surface samples inside the object, m)."""
    cm = contact_map(hand, asset, batch, delta, n_points, seed)
    qpos = batch.grasp if isinstance(batch, GraspBatch) else batch
    B, L = cm.link.shape[0], len(hand.link_names)
    onehot = torch.zeros(B, L + 1, dtype=torch.long, device=cm.link.device)
    onehot.scatter_add_(1, cm.link + 1, torch.ones_like(cm.link))
    link_hit = (onehot[:, 1:] > 0).cpu().numpy()
    P = len(asset.parts)
    counts = part_counts(cm, P).cpu().numpy()
    finger_of = _finger_of_link(hand).cpu().numpy()
    palm = hand.meta.palm_link
    names = asset.part_names
    links, fingers, palms, parts, votes = [], [], [], [], []
    for b in range(B):
        hit = np.nonzero(link_hit[b])[0]
        links.append([hand.link_names[i] for i in hit])
        fs = {int(finger_of[i]) for i in hit if finger_of[i] >= 0}
        fingers.append([f for fi, f in enumerate(hand.fingers) if fi in fs])
        palms.append(palm in links[-1])
        parts.append({names[p]: int(counts[b, p]) for p in range(P) if counts[b, p] > 0})
    votes = affordance_votes(counts, names)
    st = state_from_qpos(hand, qpos, with_surface=True)
    pen_hand = penetration_hand_into_object(st, asset.sdf(device=hand.device, geometry="mesh"), reduce="max")
    pen_obj = torch.relu(-cm.distance).amax(-1)
    return RealisedSemantics(links, fingers, palms, parts, votes, torch.maximum(pen_hand, pen_obj))


def intent_realised(sem: RealisedSemantics, i: int, fingers: Iterable[str], part: str | None
                    ) -> tuple[bool, bool]:
    """Whether grasp ``i`` realises the intended fingers (all of them in contact; others may touch too) and the
    intended part (the affordance vote): the dataset's ``fingers_match`` / ``affordance_match`` flags."""
    return set(fingers) <= set(sem.contact_fingers[i]), sem.affordance_vote[i] == part
