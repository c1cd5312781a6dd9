"""Energy terms of the DataGen optimiser: penetration signs, joint-limit hinge, alignment at its target, finite
values and gradients (also for the DexGraspNet baseline energy)."""

from __future__ import annotations

import pytest
import torch

from optim_scenes import palm_at, pinch_init

from omnidex_core.datagen.energies import (EnergyWeights, contact_alignment, dexgraspnet_energy, joint_limits,
                                           palm_touch, penetration_hand_into_object, penetration_object_into_hand,
                                           region_point_index, self_penetration, weighted_sum)
from omnidex_core.datagen.optimize import grasp_energies, object_geometry


@pytest.fixture(scope="module")
def geom(box):
    return object_geometry(box, 256)


def test_hand_inside_object_penetrates_and_far_hand_does_not(leap, geom):
    inside, far = palm_at(leap, [0.0, 0.0, 0.0]), palm_at(leap, [0.0, 0.0, 0.5])
    assert penetration_hand_into_object(inside, geom.sdf, reduce="max").item() > 0.005
    assert penetration_hand_into_object(inside, geom.sdf, k=64).item() > 0.01
    assert penetration_object_into_hand(inside, leap, geom.points).item() > 0.01
    assert penetration_object_into_hand(inside, leap, geom.points, k=32).item() > 0.01
    assert penetration_hand_into_object(far, geom.sdf).item() == 0.0
    assert penetration_object_into_hand(far, leap, geom.points, k=32).item() == 0.0


def test_topk_penetration_matches_the_full_sum_when_few_points_penetrate(leap, geom):
    st = palm_at(leap, [0.0, 0.0, 0.028])  # palm just dipping into the box top
    full = penetration_hand_into_object(st, geom.sdf)
    assert full.item() > 0
    assert torch.allclose(penetration_hand_into_object(st, geom.sdf, k=256), full)


def test_joint_limit_hinge(leap):
    mid = (leap.lower + leap.upper)[None] / 2
    assert joint_limits(mid, leap).item() == 0.0
    q = mid.clone()
    q[0, 0] = leap.upper[0] + 0.1
    q[0, 1] = leap.lower[1] - 0.2
    assert joint_limits(q, leap).item() == pytest.approx(0.3, abs=1e-5)
    assert self_penetration(leap.forward(None, None, leap.pose("open")[None]), leap).item() == 0.0


def test_alignment_is_zero_at_the_target_and_grows_away(leap, geom):
    st = leap.forward(None, None, leap.pose("pad_pregrasp")[None])
    r = leap.meta.regions[0]
    ridx = region_point_index(leap, [0])
    target = st.contact_points[:, r.start + 2][:, None]  # (1, 1, 3)
    al = contact_alignment(st, ridx, target, geom.sdf)
    assert al.align.item() < 1e-4 and al.contacts.index.item() == r.start + 2
    far = contact_alignment(st, ridx, target + torch.tensor([0.0, 0.0, 0.05]), geom.sdf)
    assert far.align.item() > 0.03


def test_energies_and_gradients_are_finite(leap, box, geom):
    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=4, noise=0.01)
    pos = init.wrist_pos.clone().requires_grad_(True)
    q = init.q.clone().requires_grad_(True)
    weights = EnergyWeights(resist=10.0, off_part=100.0, vote=1.0)  # every term on, the optional ones included
    terms = grasp_energies(leap, geom, pos, init.wrist_rot, q, init, weights, pen_k=128, pen_obj_k=32)
    assert set(terms) == {"align", "touch", "normal", "dfc", "wrench", "resist", "off_part", "vote", "pen",
                          "pen_obj", "spen", "joints"}
    assert set(grasp_energies(leap, geom, pos, init.wrist_rot, q, init, EnergyWeights())) == \
        set(terms) - {"resist", "off_part"}  # off by default (the vote term is on)
    total = weighted_sum(terms, weights)
    assert total.shape == (4,) and torch.isfinite(total).all()
    total.sum().backward()
    assert torch.isfinite(pos.grad).all() and torch.isfinite(q.grad).all() and pos.grad.abs().sum() > 0

    q2 = init.q.clone().requires_grad_(True)
    st = leap.forward(init.wrist_pos, init.wrist_rot, q2)
    idx = torch.randint(0, st.contact_points.shape[1], (4, 4), generator=torch.Generator().manual_seed(0))
    e, parts = dexgraspnet_energy(st, leap, idx, geom.sdf, geom.points)
    assert set(parts) == {"fc", "dis", "pen", "spen", "joints"}
    assert e.shape == (4,) and torch.isfinite(e).all()
    e.sum().backward()
    assert torch.isfinite(q2.grad).all()


def test_zero_weight_switches_a_term_off(leap, box, geom):
    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2)
    w = EnergyWeights(pen_obj=0.0, dfc=0.0)
    terms = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    assert "pen_obj" not in terms and "dfc" not in terms and "pen" in terms


def test_link_subset_distance_is_that_of_the_links_alone(leap, geom):
    st = palm_at(leap, [0.0, 0.0, 0.04])
    pts = geom.points[None]
    per_link = leap.link_signed_distance(st, pts)
    palm = leap.meta.link_names.index(leap.meta.palm_link)
    assert torch.allclose(leap.signed_distance(st, pts, links=[leap.meta.palm_link]), per_link[..., palm])
    assert torch.allclose(leap.signed_distance(st, pts, links=leap.meta.link_names), leap.signed_distance(st, pts))


def test_palm_touch_measures_the_gap_between_palm_link_and_object(leap, geom):
    pts = geom.points[None]
    far = palm_at(leap, [0.0, 0.0, 0.5])
    gap = leap.signed_distance(far, pts, links=[leap.meta.palm_link]).amin().item()
    assert gap > 0.3
    assert palm_touch(far, leap, pts, margin=0.001).item() == pytest.approx(gap - 0.001)
    assert palm_touch(palm_at(leap, [0.0, 0.0, 0.0]), leap, pts).item() == 0.0  # palm inside the box
    # its gradient moves the palm towards the object
    q = leap.pose("open")[None]
    centre = leap.palm_frame(leap.forward(None, None, q))[0]
    pos = (-centre + torch.tensor([[0.0, 0.0, 0.1]])).requires_grad_(True)
    e = palm_touch(leap.forward(pos, None, q), leap, pts)
    e.sum().backward()
    with torch.no_grad():
        closer = palm_touch(leap.forward(pos - 0.01 * pos.grad / pos.grad.norm(), None, q), leap, pts)
    assert closer.item() < e.item() - 0.005


def test_palm_term_applies_to_palm_types_only(leap, box, geom):
    import dataclasses

    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2)
    w = EnergyWeights(palm=100.0)
    assert "palm" not in grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    init.config = dataclasses.replace(init.config, palm_contact=True)
    terms = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    assert terms["palm"].shape == (2,) and (terms["palm"] >= 0).all()
    assert "palm" not in grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, EnergyWeights(palm=0))
