"""Realised semantics: a hand whose thumb and index pads touch a box reports exactly those fingers and links and
the touched part; a far hand touches nothing; the contact map labels points with (link, finger)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from optim_scenes import pinch_init, region_id

from omnidex_core.datagen.semantics import contact_map, realised_semantics
from omnidex_core.datagen.states import to_qpos
from omnidex_core.datagen.types import GraspBatch
from omnidex_core.objects.asset import ObjectAsset, PartInfo


SLACK = 0.004


def _pad_gap(leap):
    st = leap.forward(None, None, leap.pose("pad_pregrasp")[None])
    c = [st.contact_points[0, r.start:r.stop].mean(0) for r in
         (leap.meta.regions[region_id(leap, "thumb.thumb_fingertip.pad")],
          leap.meta.regions[region_id(leap, "index.fingertip.pad")])]
    return float((c[0] - c[1]).norm())


@pytest.fixture(scope="module")
def pinched(leap):
    """A slab exactly as wide as the gap between the thumb and index pads of pad_pregrasp, between them: the
    +-x faces ("sides") are touched, the rest ("core") is not."""
    mesh = trimesh.creation.box(extents=(_pad_gap(leap) - SLACK, 0.03, 0.03))
    labels = (np.abs(np.asarray(mesh.face_normals)[:, 0]) < 0.5).astype(np.int64)
    asset = ObjectAsset(name="slab", category="box", vertices=mesh.vertices, faces=mesh.faces, face_labels=labels,
                        parts=(PartInfo(name="sides"), PartInfo(name="core")), mass=0.1)
    init = pinch_init(leap, asset, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2)
    far = init.wrist_pos.clone()
    far[1] += torch.tensor([0.0, 0.0, 0.3])
    qpos = to_qpos(far, init.wrist_rot, init.q)
    return asset, GraspBatch(qpos, qpos, qpos)


def test_thumb_and_index_touching_a_box_are_reported_exactly(leap, pinched):
    asset, batch = pinched
    sem = realised_semantics(leap, asset, batch)
    assert sem.contact_fingers[0] == ["index", "thumb"]
    assert sorted(sem.contact_links[0]) == ["fingertip", "thumb_fingertip"]
    assert sem.palm_contact[0] is False
    counts = sem.part_counts[0]  # points near the face edges of the thin slab count as "core" too
    assert counts["sides"] > 10 and counts["sides"] > 2 * counts.get("core", 0)
    assert sem.affordance_vote[0] == "sides"
    assert 0 <= sem.max_penetration[0].item() < 5e-3  # the pads' link boxes dip in near their edges


def test_far_hand_touches_nothing(leap, pinched):
    asset, batch = pinched
    sem = realised_semantics(leap, asset, batch)
    assert sem.contact_fingers[1] == [] and sem.contact_links[1] == [] and sem.affordance_vote[1] == ""
    assert sem.part_counts[1] == {} and sem.max_penetration[1].item() == 0.0


def test_contact_map_labels_points_with_link_and_finger(leap, pinched):
    asset, batch = pinched
    cm = contact_map(leap, asset, batch, n_points=1024)
    assert cm.link.shape == (2, 1024) and cm.points.shape == (1024, 3)
    near = cm.in_contact[0]
    thumb = leap.fingers.index("thumb")
    on_thumb_side = cm.points[:, 0] < 0  # the thumb touches the -x face (pinch axis -x)
    assert (cm.finger[0][near & on_thumb_side] == thumb).all()
    assert (cm.finger[0][near & ~on_thumb_side] == leap.fingers.index("index")).all()
    assert not cm.in_contact[1].any()
