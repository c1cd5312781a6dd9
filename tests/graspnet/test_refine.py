"""Refinement of sampled grasps by DataGen's optimiser and state derivation (graspnet.refine)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.graspnet.pose import DecodedGrasps
from omnidex_core.graspnet.refine import instructed_part, instructed_type, optimise_from


def _asset(name: str):
    from omnidex_core.plugins import registry

    return registry().create("objects", "builtin").load(name)


@pytest.mark.parametrize("text,feix", [
    ("Four fingers and the palm grip the body; this power Large Diameter grasp is made for holding it.", 1),
    ("Grasp the cup at the rim (Small Diameter, a power grasp) for pouring from it.", 2),
    ("pinch the mug's handle with thumb and index finger in a Tip Pinch", 24),
    ("Three fingers wrap the handle of the screwdriver, a power Fixed Hook grasp", 15),
])
def test_instructed_type_names_the_feix_type(text, feix):
    assert instructed_type(text).id == feix


def test_a_digit_is_not_a_type_and_no_name_is_none():
    # "Ring" is a Feix type (31) and a finger: "ring finger" names the finger
    assert instructed_type("hold it with the ring finger and thumb") is None
    assert instructed_type("pick the mug up") is None
    assert instructed_type("a Ring grasp on the bottle neck").id == 31


def test_instructed_part_names_a_part_of_the_object():
    mug = _asset("mug_000")
    assert "handle" in mug.part_names
    assert instructed_part("pinch the mug's handle with thumb and index", mug) == "handle"
    assert instructed_part("hold it", mug) is None


@pytest.fixture(scope="module")
def penetrating_samples():
    """DataGen's own initial poses for a Large Diameter grasp on a cup's body, pushed 15 mm towards the object's
    axis: samples that sit deep inside the object, as a network's often do."""
    from omnidex_core.datagen.initial import sample_starts
    from omnidex_core.hands.rotation import rotmat_to_quat_wxyz
    from omnidex_core.plugins import registry

    torch.set_num_threads(1)
    hand = registry().create("hands", "leap")
    asset = _asset("cup_000")
    _, _, init = sample_starts(hand, asset, 1, 4, np.random.default_rng(0), part="body")
    pos = init.wrist_pos.clone()
    lo, hi = asset.bounds
    axis = torch.as_tensor((np.asarray(lo) + np.asarray(hi)) / 2, dtype=pos.dtype)
    inward = axis - pos
    inward[:, 2] = 0
    pos = pos + 0.015 * torch.nn.functional.normalize(inward, dim=-1)
    q = torch.cat([pos, rotmat_to_quat_wxyz(init.wrist_rot), init.q], 1).double()
    return hand, asset, DecodedGrasps(q.clone(), q.clone(), q.clone())


def test_refinement_turns_penetrating_samples_into_grasps_that_hold(penetrating_samples):
    from omnidex_core.datagen.semantics import realised_semantics
    from omnidex_core.graspnet.infer import validate

    hand, asset, raw = penetrating_samples
    before = realised_semantics(hand, asset, raw.grasp.to(hand.dtype))
    assert float(before.max_penetration.min()) > 0.005  # every sample is inside the cup
    raw_ok = [v["success"] for v in validate("leap", asset, raw)]
    assert not any(raw_ok)

    out = optimise_from(hand, asset, raw, grasp_type="large diameter", part="body", steps=300)
    after = realised_semantics(hand, asset, out.grasp.to(hand.dtype))
    assert float(after.max_penetration.max()) < 0.003
    assert all(p == "body" for p in after.affordance_vote)
    # DataGen's states: a pregrasp clear of the cup, a squeeze that presses beyond the grasp
    pre = realised_semantics(hand, asset, out.pregrasp.to(hand.dtype))
    assert float(pre.max_penetration.max()) < 0.001
    assert float((out.squeeze[:, 7:] - out.grasp[:, 7:]).abs().amax()) > 1e-3
    held = [v["success"] for v in validate("leap", asset, out)]
    assert sum(held) >= 2, held


def test_without_an_instructed_type_each_sample_keeps_its_own(penetrating_samples):
    hand, asset, raw = penetrating_samples
    out = optimise_from(hand, asset, raw, steps=5)  # types and parts from the samples themselves
    assert out.grasp.shape == raw.grasp.shape and torch.isfinite(out.grasp).all()
    same = optimise_from(hand, asset, raw, steps=0)
    assert torch.equal(same.grasp, raw.grasp)


def test_a_type_the_hand_cannot_do_leaves_the_samples_unchanged(penetrating_samples):
    hand, asset, raw = penetrating_samples
    out = optimise_from(hand, asset, raw, grasp_type="prismatic 4 finger", part="body", steps=5)  # 4 fingers + thumb
    assert torch.equal(out.grasp, raw.grasp)


def test_an_instructed_part_is_taken_outside_the_samplers_size_window():
    from omnidex_core.datagen.configuration import NoSuitablePartError, f_config
    from omnidex_core.plugins import registry

    hand = registry().create("hands", "leap")
    mug = _asset("mug_001")
    with pytest.raises(NoSuitablePartError):  # DataGen would not plan a Power Sphere on this mug's body
        f_config(11, hand, mug, np.random.default_rng(0), part="body")
    cfg = f_config(11, hand, mug, np.random.default_rng(0), part="body", require_fit=False)
    assert (cfg.feix_id, cfg.part) == (11, "body")


def test_batched_classifier_gives_each_states_label(penetrating_samples):
    from omnidex_core.reasoner import classify_state, classify_states

    hand, asset, raw = penetrating_samples
    rows = raw.grasp.tolist()
    one = [classify_state(hand, asset, q) for q in rows]
    assert [(x.coarse, x.feix_id) for x in classify_states(hand, asset, rows, chunk=3)] == \
        [(x.coarse, x.feix_id) for x in one]
