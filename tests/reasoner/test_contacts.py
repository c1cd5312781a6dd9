"""C's contacts: each link's distance to the object's collision surface, and the rules the labeller shares."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from omnidex_core.datagen.semantics import state_from_qpos
from omnidex_core.objects.source import find_object
from omnidex_core.plugins import registry
from omnidex_core.reasoner.bench import load_bench
from omnidex_core.reasoner.contacts import link_distances, touched_part, touching
from omnidex_core.reasoner.inputs import CONTACT_DELTA, compute_inputs


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in load_bench()}


def _qpos(hand, row):
    return torch.tensor([row["realised_qpos"]], dtype=hand.dtype)


def test_link_distances_match_the_collision_surface_densely_sampled(rows):
    """Against 120k samples of the union of the convex pieces: within 0.3 mm for every link outside it and
    nearer than 10 mm (the SDF grid and the link samples' spacing are the only approximations)."""
    hand = registry().create("hands", "leap")
    row = rows["leap/hammer_000|t17|b000/0"]
    asset = find_object(row["object"])
    st = state_from_qpos(hand, _qpos(hand, row), with_surface=False)
    dist, point = link_distances(hand, asset, st)
    pts, _ = trimesh.sample.sample_surface(asset.collision_mesh(), 120_000, seed=0)
    ref = hand.link_signed_distance(st, torch.as_tensor(pts, dtype=hand.dtype)[None]).min(1).values[0].numpy()
    near = (ref > 0) & (ref < 0.01)
    assert near.sum() >= 3
    assert np.abs(dist[0, near] - ref[near]).max() < 3e-4
    assert np.isfinite(point[0, near]).all() and np.isinf(dist[0, ref > 0.03]).all()  # far links: not measured


def test_c_counts_a_link_on_a_piece_that_bridges_a_cavity(rows):
    """A DLR-HIT II fingertip resting on the bowl's convex piece across its hollow: the mesh (the contact map's
    samples) is 3 mm away, the surface the simulator collides with is touched; the labeller saw the contact."""
    hand = registry().create("hands", "dlr_hit2")
    row = rows["dlr_hit2/bowl_000|t14|b000/0"]
    x = compute_inputs(hand, find_object(row["object"]), _qpos(hand, row))[0]
    link = "Right_Index_Phadist"
    assert link in row["contact_links"]
    assert link in x.contact.links and "index" in x.contact.fingers and link not in x.contact.link_points
    assert x.contact.link_distance_mm[link] < CONTACT_DELTA * 1000
    assert set(x.contact.fingers) == set(row["contact_fingers"])


def test_touched_part_counts_links_then_takes_the_deepest_contact():
    assert touched_part({}, {}) == ""
    assert touched_part({"a": "lid", "b": "body", "c": "body"}, {"a": -0.002, "b": 0.001, "c": 0.001}) == "body"
    # a tie in links: the part pressed hardest, whatever its name
    assert touched_part({"a": "lid", "b": "body"}, {"a": -0.001, "b": 0.0005}) == "lid"
    assert touched_part({"a": "lid", "b": "body"}, {"a": 0.001, "b": -0.0005}) == "body"
    assert touched_part({"a": "lid", "b": "body"}, {}) == "body"  # no depths: by name


def test_touching_reads_digits_phalanges_and_palm_from_links():
    hand = registry().create("hands", "dlr_hit2")
    fingers, roles, palm = touching(hand, ["Right_Index_Phadist", "Right_Thumb_Phaprox", "Right_Index_Phaprox",
                                           hand.meta.palm_link])
    assert fingers == ["thumb", "index"] and palm
    assert roles == {"index": ["distal", "proximal"], "thumb": ["proximal"]}
