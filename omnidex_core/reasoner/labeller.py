"""The labeller of the benchmark set: a grasp as it is after the fc protocol's squeeze in MuJoCo, labelled by the
knowledge base's written definitions (:mod:`.definitions`).

For each grasp: reset at the pregrasp, close pregrasp -> grasp -> squeeze (:meth:`FCProtocol.close`), then read
the simulator's contacts with the object (links within the protocol's 2 mm contact margin), where the fingers
stopped and where the object went. The realised state (wrist and joints in the frame of the moved object) is what
the benchmark's classifier is given; the labels come from the simulator's contact list, not from the contact map
the classifier reads: palm contact, digits and phalanges touching, the part touched (:func:`.contacts.touched_part`:
the part nearest most links' contact points; ties: the deepest contact's), thumb abduction and flexion from the realised joints, aperture against the part's size.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from ..sim import GraspStates
from ..sim.protocols import FCProtocol
from .affordance import part_affordance
from .definitions import DefinitionLabel, GraspState, apply_definitions, type_definitions
from .contacts import contact_kinds, touched_part, touching
from .handfeatures import apertures, finger_flexion, hand_geometry, thumb_opposition
from .inputs import GraspInputs, object_info

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["RealisedGrasp", "label_realised", "state_from_inputs"]


@dataclass
class RealisedGrasp:
    qpos: list[float]  # realised hand state in the object's frame (wrist xyz, quat wxyz, joints)
    contact_links: list[str]
    contact_fingers: list[str]
    palm_contact: bool
    part: str
    affordance: str
    label: DefinitionLabel
    state: GraspState

    def to_json(self) -> dict[str, Any]:
        return {"realised_qpos": [round(float(v), 6) for v in self.qpos], "contact_links": self.contact_links,
                "contact_fingers": self.contact_fingers, "palm_contact": self.palm_contact, "part": self.part,
                "affordance": self.affordance, "coarse": self.label.coarse, "feix_id": self.label.feix_id,
                "feix_name": self.label.feix_name, "human_like": self.label.human_like,
                "violated": list(self.label.violated),
                "state": {"flexion": {k: round(v, 3) for k, v in self.state.flexion.items()},
                          "thumb_abducted": self.state.thumb_abducted, "aperture_mm": round(self.state.aperture_mm, 1),
                          "part_size_mm": self.state.part_size_mm,
                          "roles": {k: sorted(v) for k, v in self.state.roles.items()},
                          "regions": {k: sorted(v) for k, v in self.state.regions.items()}}}


def _grasp_state(hand: "HandModel", q: np.ndarray, links: list[str], part_size: list[float]) -> GraspState:
    g = hand_geometry(hand)
    _, roles, palm = touching(hand, links)
    return GraspState(palm=palm, digits=set(roles), roles={f: set(v) for f, v in roles.items()},
                      thumb_abducted=float(thumb_opposition(hand, q)[0]) > g.thumb_threshold,
                      flexion=finger_flexion(hand, q), part_size_mm=list(part_size),
                      aperture_mm=float(apertures(hand, q)[0]) * 1000)


def state_from_inputs(inputs: GraspInputs) -> GraspState:
    """A :class:`GraspState` from the reasoner's inputs (contact map instead of the simulator's contacts)."""
    c, h = inputs.contact, inputs.hand
    size = next((p.size_mm for p in inputs.object.parts if p.name == c.vote_part), inputs.object.size_mm)
    return GraspState(palm=c.palm_contact, digits=set(c.fingers), roles={f: set(v) for f, v in c.roles.items()},
                      thumb_abducted=h.thumb_abducted, flexion=dict(h.flexion), part_size_mm=list(size),
                      aperture_mm=h.aperture_mm, regions={f: set(v) for f, v in c.regions.items()})


def label_realised(hand: "HandModel", asset: "ObjectAsset", states: list[GraspStates], sim: str = "mujoco",
                   protocol: FCProtocol | None = None) -> list[RealisedGrasp]:
    """Close each grasp in the simulator and label what it realised (see the module doc)."""
    from ..datagen.semantics import state_from_qpos
    from ..datagen.settle import in_object_frame
    from ..datagen.states import quat_wxyz_to_rotmat
    from ..sim.validate import SceneCache
    from ..dataset.records import GraspRecord

    protocol = protocol or FCProtocol()
    scenes = SceneCache(sim, protocol.physics, lambda name: asset)
    defs = type_definitions(hand.meta.name, hand.fingers)
    O = object_info(asset)
    sizes = {p.name: p.size_mm for p in O.parts}
    surf = asset.sample_surface(4096, seed=1)
    pts, labels = np.asarray(surf.points), np.asarray(surf.labels)
    out = []
    try:
        for st in states:
            rec = GraspRecord(grasp_id="x", unit="x", hand=hand.meta.name, object=asset.name,
                              pregrasp_qpos=list(st.pregrasp.as_qpos()), grasp_qpos=list(st.grasp.as_qpos()),
                              squeeze_qpos=list(st.squeeze.as_qpos()))
            backend, scene = scenes.get(rec)
            start = protocol.close(backend, st)
            contacts = [c for c in backend.contacts(protocol.contact_margin_m) if c.other == "object"]
            now = backend.object_pose()
            q = np.asarray(backend.joint_positions(), dtype=float)
            if not (np.isfinite(now.pos).all() and np.isfinite(q).all()):
                now, q = start, st.grasp.joints
            R = quat_wxyz_to_rotmat(torch.tensor(np.asarray(now.quat, float)[None] / np.linalg.norm(now.quat)))
            world = torch.tensor(np.concatenate([st.grasp.as_qpos()[:7], q])[None])
            qpos = in_object_frame(world, torch.tensor(np.asarray(now.pos, float)[None]), R)[0].numpy()
            links = sorted({c.hand_link for c in contacts})
            Rn = R[0].numpy()
            on_obj, link_parts, depth = [], {}, {}
            for c in contacts:  # one per link: its point nearest the object
                p_obj = Rn.T @ (np.asarray(c.position, float) - np.asarray(now.pos, float))
                on_obj.append((c.hand_link, p_obj))
                link_parts[c.hand_link] = asset.part_names[int(labels[np.argmin(((pts - p_obj) ** 2).sum(1))])]
                depth[c.hand_link] = float(c.distance)
            part = touched_part(link_parts, depth)
            gs = _grasp_state(hand, q, links, sizes.get(part, O.size_mm))
            gs.regions = contact_kinds(hand, state_from_qpos(hand, torch.as_tensor(qpos[None]), with_surface=False),
                                       0, on_obj)
            lab = apply_definitions(gs, defs)
            fingers, _, palm = touching(hand, links)
            out.append(RealisedGrasp(list(qpos), links, fingers, palm, part,
                                     part_affordance(asset, part) if part else "None", lab, gs))
    finally:
        scenes.close()
    return out
