"""Quality rules of the DataGen samplers: contact lines near the centre of mass, reachable contacts, one designated
region per hand link, the off-part contact energy and masked squeeze forces."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.datagen.configuration import f_config
from omnidex_core.datagen.contacts import _exposed, sample_primary_contacts
from omnidex_core.datagen.energies import off_part_contact, vote_margin
from omnidex_core.datagen.states import balanced_forces

from sampler_scenes import hand, obj


def _com_line_distance(asset, pts: np.ndarray) -> np.ndarray:
    u = pts[:, 1] - pts[:, 0]
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return np.linalg.norm(np.cross(np.asarray(asset.center_mass)[None] - pts[:, 0], u), axis=1)


def test_pinch_contact_lines_pass_near_the_centre_of_mass():
    # a two-finger pinch resists a push at the centre of mass only through torsional friction about its line
    leap, asset = hand("leap"), obj("screwdriver_001")
    cfg = f_config(9, leap, asset, np.random.default_rng(0), part="handle")
    # clear_keep=1, edge_clear_m=0: the centre-of-mass ranking alone (the clearance and edge preferences would
    # also move the pairs; this handle is fluted, so the edge preference keeps only the pairs farthest from its ribs)
    ranked = sample_primary_contacts(asset, cfg, 32, np.random.default_rng(1), clear_keep=1.0, edge_clear_m=0.0)
    plain = sample_primary_contacts(asset, cfg, 32, np.random.default_rng(1), com_aim=0.0, com_keep=1.0,
                                    clear_keep=1.0, edge_clear_m=0.0)
    d_ranked = _com_line_distance(asset, ranked.points.double().numpy())
    d_plain = _com_line_distance(asset, plain.points.double().numpy())
    assert np.median(d_ranked) < 0.5 * np.median(d_plain)
    assert float(ranked.dfc.max()) < 0.1  # still force-closure pairs


def test_pinches_on_a_mug_body_avoid_the_cavity():
    # the inner wall and bottom of a mug are no place for a fingertip; the wall below the rim is reachable
    leap, asset = hand("leap"), obj("mug_000")
    cfg = f_config(9, leap, asset, np.random.default_rng(0), part="body")
    pc = sample_primary_contacts(asset, cfg, 32, np.random.default_rng(2))
    pts, nrm = pc.points.double().numpy().reshape(-1, 3), pc.normals.double().numpy().reshape(-1, 3)
    assert _exposed(asset, pts, nrm, 0.025).all()
    off = sample_primary_contacts(asset, cfg, 32, np.random.default_rng(2), exposure_m=0.0)
    pts0, nrm0 = off.points.double().numpy().reshape(-1, 3), off.normals.double().numpy().reshape(-1, 3)
    assert not _exposed(asset, pts0, nrm0, 0.025).all()  # without the rule some contacts sit in the cavity


def test_off_part_contact_counts_only_other_parts_near_the_hand():
    leap = hand("leap")
    st = leap.forward(torch.zeros(1, 3), torch.eye(3)[None], leap.pose("open")[None], with_surface=True)
    tip = st.fingertips[:, 0]  # (1, 3) a point on the hand
    far = tip + torch.tensor([[0.0, 0.0, 0.5]])
    pts = torch.stack([tip, far], 1)  # (1, 2, 3)
    on_hand_other_part = off_part_contact(st, leap, pts, torch.tensor([[True, True]]), 0.004)
    on_hand_target_part = off_part_contact(st, leap, pts, torch.tensor([[False, True]]), 0.004)
    assert float(on_hand_other_part) > 0 and float(on_hand_target_part) == 0
    # the link the point sits on is a designated one: it is meant to touch, so the point no longer counts
    sd = leap.link_signed_distance(st, tip[:, None])[0, 0]
    touching = sd <= 0.004
    assert bool(touching.any())
    assert float(off_part_contact(st, leap, pts, torch.tensor([[True, True]]), 0.004, exclude_links=touching)) == 0
    others = torch.zeros_like(touching)
    others[int((~touching).nonzero()[0])] = True  # excluding an unrelated link changes nothing
    assert float(off_part_contact(st, leap, pts, torch.tensor([[True, True]]), 0.004, exclude_links=others)) == \
        pytest.approx(float(on_hand_other_part))


def test_masked_squeeze_forces_leave_far_contacts_out():
    pts = torch.tensor([[[0.0, 0.0, 0.02], [0.0, 0.0, -0.02], [0.03, 0.0, 0.0]]])
    nrm = torch.tensor([[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]])
    F = balanced_forces(pts, nrm, 8.0, mask=torch.tensor([[True, True, False]]))
    assert float(F[0, 2]) == 0.0
    assert abs(float(F[0, 0] - F[0, 1])) < 1e-4 and float(F[0, 0]) > 1.0  # the two opposing contacts balance


def test_vote_margin_is_zero_once_the_target_part_leads_and_pushes_only_the_free_links_off_other_parts():
    leap = hand("leap")
    pos = torch.zeros(1, 3, requires_grad=True)
    st = leap.forward(pos, torch.eye(3)[None], leap.pose("open")[None], with_surface=False)
    tips = st.fingertips.detach()[0]  # (F, 3): points on the hand, one per fingertip
    pts = tips[None]
    n = pts.shape[1]
    # every fingertip touches part 1 (an "other" part) and nothing touches the target part 0
    on_other = vote_margin(st, leap, pts, torch.ones(1, n, dtype=torch.long), part=0, n_parts=2, margin=2.0)
    assert float(on_other.detach()) == pytest.approx(n + 2.0, abs=0.6)
    on_target = vote_margin(st, leap, pts, torch.zeros(1, n, dtype=torch.long), part=0, n_parts=2, margin=2.0)
    assert float(on_target.detach()) == 0.0  # the target part leads by more than the margin: no gradient, no pull
    # the gradient moves the hand off the other part ...
    on_other.sum().backward()
    assert float(pos.grad.norm()) > 0
    # ... but not through the designated links (every link here): they stay where their targets put them
    pos2 = torch.zeros(1, 3, requires_grad=True)
    st2 = leap.forward(pos2, torch.eye(3)[None], leap.pose("open")[None], with_surface=False)
    held = vote_margin(st2, leap, pts, torch.ones(1, n, dtype=torch.long), part=0, n_parts=2, margin=2.0,
                       designated=torch.ones(len(leap.link_names), dtype=torch.bool))
    assert float(held.detach()) == pytest.approx(float(on_other.detach()))  # same value: the vote itself is unchanged
    held.sum().backward()
    assert pos2.grad is None or float(pos2.grad.norm()) == 0.0


def test_vote_may_push_a_designated_palm_off_other_parts_while_the_fingers_stay_held():
    from omnidex_core.datagen.energies import EnergyWeights, vote_held_links

    leap = hand("leap")
    palm = leap.meta.link_names.index(leap.meta.palm_link)
    designated = torch.zeros(len(leap.meta.link_names), dtype=torch.bool)
    designated[palm] = True
    designated[leap.meta.link_names.index("fingertip")] = True
    assert torch.equal(vote_held_links(leap, designated, EnergyWeights()), designated)
    free_palm = vote_held_links(leap, designated, EnergyWeights(vote_hold_palm=False))
    assert not free_palm[palm] and int(free_palm.sum()) == 1
    assert vote_held_links(leap, designated, EnergyWeights(vote_hold_designated=False)) is None

    def palm_grad(held):
        pos = torch.zeros(1, 3, requires_grad=True)
        st = leap.forward(pos, torch.eye(3)[None], leap.pose("open")[None], with_surface=False)
        on_palm = (st.contact_link == palm).nonzero()[0, 0]
        pts = st.contact_points[:, on_palm].detach()[:, None]  # one object sample of another part on the palm
        assert float(leap.signed_distance(st, pts).detach().abs().max()) < 0.002
        v = vote_margin(st, leap, pts, torch.ones(1, 1, dtype=torch.long), part=0, n_parts=2, margin=2.0,
                        designated=held)
        v.sum().backward()
        return 0.0 if pos.grad is None else float(pos.grad.norm())

    assert palm_grad(designated) == 0.0  # held: the palm stays where its target put it
    assert palm_grad(free_palm) > 1.0  # free: the vote moves the hand, palm first, off the other part
