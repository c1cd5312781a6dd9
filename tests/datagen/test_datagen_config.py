"""f_config and the DFC energy: known answers on LEAP / DLR-HIT II and simple geometry."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.datagen.configuration import (FIT_FACTOR, NoSuitablePartError, f_config, feasible_parts,
                                                 finger_row, part_compatibility, part_length)
from omnidex_core.datagen.dfc import dfc_energy
from omnidex_core.errors import OmniDexError
from omnidex_core.taxonomy import feasible_types

from sampler_scenes import box_asset, hand, obj


# -- DFC ------------------------------------------------------------------------------------------------------------
def _box_pair(face_a: int, face_b: int, u: float = 0.3, v: float = -0.2):
    """Points on two faces of the 6x4x3 cm box (face k: +-x, +-y, +-z) with their outward normals."""
    half = np.array([0.03, 0.02, 0.015])
    pts, nrm = [], []
    for f, (s, t) in ((face_a, (u, v)), (face_b, (u, v))):
        axis, sign = f // 2, (1 if f % 2 == 0 else -1)
        p = np.zeros(3)
        others = [i for i in range(3) if i != axis]
        p[axis] = sign * half[axis]
        p[others[0]], p[others[1]] = s * half[others[0]], t * half[others[1]]
        n = np.zeros(3)
        n[axis] = sign
        pts.append(p)
        nrm.append(n)
    return torch.tensor(np.array([pts])), torch.tensor(np.array([nrm]))


def test_dfc_antipodal_pair_on_box_is_zero_and_a_non_antipodal_one_is_not():
    p, n = _box_pair(0, 1)  # +x and -x faces, same (y, z): antipodal
    assert float(dfc_energy(p, n)) < 1e-12
    p2, n2 = _box_pair(0, 2)  # +x and +y faces: perpendicular normals
    assert float(dfc_energy(p2, n2)) > 1.0
    # opposite faces but offset: forces balance, torque does not
    p3, n3 = p.clone(), n.clone()
    p3[0, 1, 1] += 0.02
    assert 0 < float(dfc_energy(p3, n3)) < 1e-2


def test_dfc_is_translation_invariant_sign_invariant_and_differentiable():
    g = torch.Generator().manual_seed(0)
    p = torch.randn(5, 4, 3, generator=g, dtype=torch.float64) * 0.05
    n = torch.nn.functional.normalize(torch.randn(5, 4, 3, generator=g, dtype=torch.float64), dim=-1)
    e = dfc_energy(p, n)
    assert e.shape == (5,)
    assert torch.allclose(e, dfc_energy(p + torch.tensor([0.3, -1.0, 2.0], dtype=torch.float64), n))
    assert torch.allclose(e, dfc_energy(p, -n))
    # explicit centre = mean gives the same value; another centre changes only the torque part
    assert torch.allclose(e, dfc_energy(p, n, p.mean(1)))
    p.requires_grad_(True)
    dfc_energy(p, n).sum().backward()
    assert p.grad is not None and torch.isfinite(p.grad).all() and p.grad.abs().sum() > 0


def test_dfc_of_box_contacts_sampled_by_the_ac_sampler_is_small():
    from omnidex_core.datagen.contacts import sample_primary_contacts

    box = box_asset()
    cfg = f_config(9, hand("leap"), box, np.random.default_rng(0))
    pc = sample_primary_contacts(box, cfg, 32, np.random.default_rng(1), cone_deg=0.0)
    assert float(pc.dfc.max()) < 1e-6  # straight through a box: exactly antipodal


# -- f_config -------------------------------------------------------------------------------------------------------
def test_pad_type_on_leap_uses_thumb_and_index_distal_pads():
    h = hand("leap")
    cfg = f_config(9, h, obj("bottle_000"), np.random.default_rng(0))  # Palmar Pinch
    R = h.meta.regions
    assert cfg.feix_id == 9 and cfg.opposition == "pad" and cfg.pregrasp_pose == "pad_pregrasp"
    assert cfg.active_fingers == ("thumb", "index")
    assert cfg.contact_links == {"thumb": ("thumb_fingertip",), "index": ("fingertip",)}
    assert {R[i].kind for i in cfg.contact_regions} == {"pad"}
    assert {R[i].link for i in cfg.contact_regions} == {"thumb_fingertip", "fingertip"}
    a, b = cfg.primary_regions
    assert (R[a].finger, R[a].link, R[a].kind) == ("thumb", "thumb_fingertip", "pad")
    assert (R[b].finger, R[b].link, R[b].kind) == ("index", "fingertip", "pad")
    assert not cfg.palm_contact


@pytest.mark.parametrize("hand_name", ["leap", "dlr_hit2"])
def test_side_type_primary_regions_are_thumb_pad_vs_the_index_side_facing_it(hand_name):
    h = hand(hand_name)
    cfg = f_config(16, h, obj("marker_000"), np.random.default_rng(0))  # Lateral
    R = h.meta.regions
    a, b = cfg.primary_regions
    assert cfg.opposition == "side" and cfg.pregrasp_pose == "side_pregrasp"
    assert (R[a].finger, R[a].kind) == ("thumb", "pad")
    assert (R[b].finger, R[b].kind) == ("index", "side")
    # exactly one side region per index link, the one facing the thumb
    index_sides = [R[i] for i in cfg.contact_regions if R[i].finger == "index"]
    assert all(r.kind == "side" for r in index_sides)
    assert len({r.link for r in index_sides}) == len(index_sides)
    if hand_name == "leap":  # LEAP names its sides: the thumb is on the radial side
        assert all("radial" in r.name for r in index_sides)


@pytest.mark.parametrize("hand_name,fingers", [("leap", ("thumb", "index", "middle", "ring")),
                                               ("dlr_hit2", ("thumb", "index", "middle", "ring", "little"))])
def test_power_type_has_palm_contact_and_all_fingers(hand_name, fingers):
    h = hand(hand_name)
    cfg = f_config(1, h, obj("bottle_000"), np.random.default_rng(0))  # Large Diameter
    R = h.meta.regions
    assert cfg.opposition == "palm" and cfg.palm_contact and cfg.pregrasp_pose == "power_pregrasp"
    assert cfg.active_fingers == fingers
    assert "palm" in cfg.contact_links and cfg.contact_links["palm"] == (h.meta.palm_link,)
    assert R[cfg.primary_regions[0]].kind == "palm"
    assert R[cfg.primary_regions[1]].finger in fingers and R[cfg.primary_regions[1]].kind == "pad"
    assert any(R[i].kind == "palm" for i in cfg.contact_regions)
    assert {R[i].finger for i in cfg.contact_regions} - {None} == set(fingers)


def test_leap_never_gets_a_little_finger_and_every_feasible_type_configures():
    h = hand("leap")
    bottle = obj("bottle_000")
    for ft in feasible_types(h.meta.fingers, "leap"):
        if not feasible_parts(ft.type, bottle, h):
            continue
        cfg = f_config(ft.type, h, bottle, np.random.default_rng(ft.type.id))
        assert "little" not in cfg.active_fingers
        assert cfg.part in feasible_parts(ft.type, bottle, h)
        assert set(cfg.primary_regions) <= set(cfg.contact_regions)
        assert all(h.meta.regions[i].finger in cfg.active_fingers or h.meta.regions[i].kind == "palm"
                   for i in cfg.contact_regions)


def test_type_without_a_suitable_part_raises_a_clear_error():
    marker = obj("marker_000")  # ~2 cm thick everywhere: no large-diameter wrap
    assert feasible_parts(1, marker, hand("leap")) == []
    with pytest.raises(NoSuitablePartError) as ei:
        f_config(1, hand("leap"), marker, np.random.default_rng(0))
    msg = str(ei.value)
    assert "Large Diameter" in msg and "marker_000" in msg and isinstance(ei.value, OmniDexError)


def test_blades_are_never_targeted_and_an_explicit_unsuitable_part_is_refused():
    knife = obj("knife_000")
    for t in (9, 16, 2):
        assert "blade" not in feasible_parts(t, knife, hand("leap"))
    with pytest.raises(NoSuitablePartError, match="blade"):
        f_config(9, hand("leap"), knife, np.random.default_rng(0), part="blade")


def test_part_choice_is_uniform_over_affordances_and_deterministic():
    h = hand("leap")
    mug = obj("mug_000")
    parts = feasible_parts(9, mug, h)
    assert sorted(parts) == ["body", "handle"]
    rng = np.random.default_rng(3)
    draws = [f_config(9, h, mug, rng).part for _ in range(400)]
    share = draws.count("handle") / len(draws)
    assert 0.42 < share < 0.58
    a = [f_config(9, h, mug, np.random.default_rng(11)).part for _ in range(3)]
    b = [f_config(9, h, mug, np.random.default_rng(11)).part for _ in range(3)]
    assert a == b


def test_a_part_too_short_for_the_fingers_side_by_side_is_ruled_out_for_that_type_only():
    h = hand("leap")
    spray = obj("spray_bottle_000")
    nozzle = part_length(spray, "nozzle")
    assert 0.01 < nozzle < 0.02  # ~1.5 cm
    row, spread = finger_row(14, h)  # Tripod: index and middle side by side, opposite the thumb
    assert row == ("index", "middle") and 0.03 < spread < 0.06
    assert finger_row(9, h) == (("index",), 0.0)  # Palmar Pinch: one finger opposes the thumb
    assert nozzle < FIT_FACTOR * spread
    check = {c.part: c for c in part_compatibility(14, spray, h)}["nozzle"]
    assert not check.ok and check.reason.startswith("fit:") and "index, middle" in check.reason
    assert "nozzle" not in feasible_parts(14, spray, h)
    assert "nozzle" in feasible_parts(9, spray, h)  # a pinch fits on it
    assert "nozzle" in feasible_parts(14, spray)  # without a hand there is no finger row to check
    # a long part takes the whole row: three LEAP fingers side by side on a 20 cm pan handle
    assert "handle" in feasible_parts(7, obj("pan_000"), h)


def test_infeasible_type_on_a_hand_is_a_clear_error():
    with pytest.raises(OmniDexError, match="infeasible on hand 'leap'"):
        f_config(6, hand("leap"), obj("bottle_000"), np.random.default_rng(0))  # Prismatic 4 Finger


def test_adduction_grip_holds_between_index_and_middle_sides_and_spreads_them():
    h = hand("leap")
    cfg = f_config(23, h, obj("marker_000"), np.random.default_rng(0))
    R = h.meta.regions
    assert cfg.active_fingers == ("index", "middle") and cfg.opposition == "side"
    assert {R[i].kind for i in cfg.contact_regions} == {"side"}
    a, b = cfg.primary_regions
    assert (R[a].finger, R[b].finger) == ("index", "middle")
    assert "ulnar" in R[a].name and "radial" in R[b].name  # the sides that face each other
    q_open, q_spread = h.pose("open"), torch.tensor(cfg.extra["open_q"], dtype=h.dtype)
    moved = [h.joint_names[i] for i in torch.nonzero(q_spread != q_open)[:, 0].tolist()]
    assert moved and all(j.startswith(("if_", "mf_")) for j in moved)
    with torch.no_grad():
        st = h.forward(None, None, torch.stack([q_open, q_spread]), with_surface=False)
    gap = [(st.contact_points[k, R[a].start:R[a].stop].mean(0) - st.contact_points[k, R[b].start:R[b].stop].mean(0)
            ).norm() for k in (0, 1)]
    assert float(gap[1]) > float(gap[0]) + 0.01
