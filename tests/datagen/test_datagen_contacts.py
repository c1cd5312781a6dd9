"""AC-Sampler: primary contact pairs on the requested part, opposed, within the separation window."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from omnidex_core.datagen.configuration import f_config
from omnidex_core.datagen.contacts import NoContactsError, sample_primary_contacts

from sampler_scenes import hand, obj


def _face_labels_at(asset, points: np.ndarray) -> np.ndarray:
    _, _, tri = trimesh.proximity.closest_point(asset.mesh, points)
    return asset.face_labels[tri]


@pytest.mark.parametrize("object_name,type_id,part", [("mug_000", 9, "handle"), ("mug_000", 3, "handle"),
                                                      ("bottle_000", 9, "cap"), ("bottle_000", 1, "body")])
def test_contacts_lie_on_the_requested_part_opposed_and_within_the_window(object_name, type_id, part):
    asset = obj(object_name)
    cfg = f_config(type_id, hand("leap"), asset, np.random.default_rng(0), part=part)
    pc = sample_primary_contacts(asset, cfg, 48, np.random.default_rng(1), dfc_threshold=0.1)
    assert pc.points.shape == (48, 2, 3) and pc.normals.shape == (48, 2, 3) and pc.dfc.shape == (48,)
    assert pc.part == part
    labels = _face_labels_at(asset, pc.points.reshape(-1, 3).double().numpy())
    assert (labels == asset.part_index(part)).all()
    # on the surface
    d = trimesh.proximity.closest_point(asset.mesh, pc.points.reshape(-1, 3).double().numpy())[1]
    assert d.max() < 1e-5
    lo, hi = cfg.extra["separation_m"]
    sep = (pc.points[:, 1] - pc.points[:, 0]).norm(dim=-1)
    assert float(sep.min()) >= lo - 1e-6 and float(sep.max()) <= hi + 1e-6
    assert float(pc.dfc.max()) < 0.1  # every kept pair passed the DFC check
    assert float((pc.normals[:, 0] * pc.normals[:, 1]).sum(-1).max()) < -0.9  # roughly opposed normals
    assert pc.stats["acceptance"] > 0.2


def test_the_dfc_filter_prefers_antipodal_pairs():
    asset = obj("bottle_000")
    cfg = f_config(1, hand("leap"), asset, np.random.default_rng(0), part="body")
    loose = sample_primary_contacts(asset, cfg, 64, np.random.default_rng(2), dfc_threshold=10.0, cone_deg=40)
    tight = sample_primary_contacts(asset, cfg, 64, np.random.default_rng(2), dfc_threshold=0.02, cone_deg=40)
    assert float(tight.dfc.max()) < 0.02
    assert float(loose.dfc.mean()) > 3 * float(tight.dfc.mean())


def test_contacts_are_deterministic_given_the_seed():
    asset = obj("mug_000")
    cfg = f_config(9, hand("leap"), asset, np.random.default_rng(0), part="body")
    a = sample_primary_contacts(asset, cfg, 16, np.random.default_rng(5))
    b = sample_primary_contacts(asset, cfg, 16, np.random.default_rng(5))
    c = sample_primary_contacts(asset, cfg, 16, np.random.default_rng(6))
    assert torch.equal(a.points, b.points) and torch.equal(a.dfc, b.dfc)
    assert not torch.equal(a.points, c.points)


def test_no_admissible_separation_is_a_clear_error():
    asset = obj("bottle_000")
    cfg = f_config(9, hand("leap"), asset, np.random.default_rng(0), part="cap")
    with pytest.raises(NoContactsError, match="cap"):
        sample_primary_contacts(asset, cfg, 8, np.random.default_rng(0), separation=(0.5, 0.6), max_rounds=1)


def test_clear_keep_moves_contacts_away_from_the_other_parts():
    from omnidex_core.datagen.contacts import part_clearance

    asset = obj("drill_000")

    def clearance(type_id, **kw):
        cfg = f_config(type_id, hand("leap"), asset, np.random.default_rng(0), part="handle")
        pc = sample_primary_contacts(asset, cfg, 32, np.random.default_rng(1), **kw)
        assert (_face_labels_at(asset, pc.points.reshape(-1, 3).double().numpy()) == asset.part_index("handle")).all()
        return part_clearance(asset, "handle", pc.points.reshape(-1, 3).numpy()).reshape(-1, 2).min(1)

    # palm opposition (Medium Wrap): no preference by default, clear_keep_palm sets it
    wrap = clearance(3)
    assert np.array_equal(wrap, clearance(3, clear_keep=0.25))
    assert clearance(3, clear_keep_palm=0.25).mean() > wrap.mean() + 0.005
    # pad opposition (Palmar Pinch): half the valid pairs by default
    assert clearance(9).mean() > clearance(9, clear_keep=1.0).mean() + 0.002
    # points on another part lie within the sample spacing of its samples
    s = asset.sample_surface(64, seed=0)
    body = s.points[s.labels == asset.part_index("body")]
    assert part_clearance(asset, "handle", body).max() < 0.01


def test_edge_clearance_keeps_contacts_off_sharp_edges():
    from omnidex_core.datagen.contacts import crease_clearance

    asset = obj("box_000")  # a Precision Disk on its lid, a 2.5 cm band between two sharp edges
    cfg = f_config(12, hand("leap"), asset, np.random.default_rng(0), part="lid")

    def clearance(**kw):
        pc = sample_primary_contacts(asset, cfg, 16, np.random.default_rng(1), **kw)
        return crease_clearance(asset, pc.points.reshape(-1, 3).numpy())

    assert clearance(edge_clear_m=0.006).min() >= 0.006
    assert clearance(edge_clear_m=0.0).min() < 0.006  # without the preference some pairs lie nearer an edge
    # too few pairs that far from every edge: the farthest are kept instead of failing
    assert clearance(edge_clear_m=0.2).min() > clearance(edge_clear_m=0.0).min()
    # the crease points run along the sharp edges: a box's corners are on them
    box = obj("box_000")
    assert crease_clearance(box, np.asarray(box.mesh.vertices)).max() < 1e-6
