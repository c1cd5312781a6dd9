"""Tax-DFCSampler (Alg. 1): initial poses from primary contacts, checked geometrically."""

from __future__ import annotations

import functools

import numpy as np
import pytest
import torch

from omnidex_core.datagen.configuration import f_config
from omnidex_core.datagen.contacts import sample_primary_contacts
from omnidex_core.datagen.initial import SPREAD_SCALE, farthest_points, joint_fingers, sample_initial_poses

from sampler_scenes import hand, obj, region_centres

B = 24


@functools.lru_cache(maxsize=None)
def _run(hand_name: str, type_id: int, object_name: str, part: str | None = None, seed: int = 0, **kw):
    h, a = hand(hand_name), obj(object_name)
    rng = np.random.default_rng(seed)
    cfg = f_config(type_id, h, a, rng, part=part)
    pc = sample_primary_contacts(a, cfg, 32, rng)
    return cfg, pc, sample_initial_poses(h, a, cfg, pc, rng, batch=B, **kw)


def _state(hand_name, init, surface=False):
    return hand(hand_name).forward(init.wrist_pos, init.wrist_rot, init.q, with_surface=surface)


@pytest.mark.parametrize("hand_name", ["leap", "dlr_hit2"])
def test_pad_type_initial_poses_shapes_centre_and_thumb_opposite_index(hand_name):
    cfg, pc, init = _run(hand_name, 9, "bottle_000", "cap")
    h = hand(hand_name)
    assert init.q.shape == (B, h.n_dof) and init.wrist_rot.shape == (B, 3, 3) and init.wrist_pos.shape == (B, 3)
    assert torch.allclose(init.wrist_rot @ init.wrist_rot.transpose(1, 2), torch.eye(3).expand(B, 3, 3), atol=1e-5)
    assert torch.allclose(init.force_dir.norm(dim=-1), torch.ones(B), atol=1e-5)
    # centre = midpoint of the primary contacts (the targets of the primary regions) + small noise
    k = [init.target_regions.index(i) for i in cfg.primary_regions]
    mid = init.target_points[:, k].mean(1)
    assert float((init.center - mid).norm(dim=-1).max()) < 0.02
    v = init.target_points[:, k[1]] - init.target_points[:, k[0]]
    assert torch.allclose(torch.nn.functional.normalize(v, dim=-1), init.force_dir, atol=1e-4)
    # thumb pad faces the index pad across the object
    st = _state(hand_name, init)
    t_c, t_n = region_centres(st, h.meta.regions, cfg.primary_regions[0])
    i_c, i_n = region_centres(st, h.meta.regions, cfg.primary_regions[1])
    d = torch.nn.functional.normalize(t_c - i_c, dim=-1)
    assert float((d * i_n).sum(-1).median()) > 0.6
    assert float((t_n * init.force_dir).sum(-1).median()) > 0.6  # thumb pad looks along v, into the object
    # the primary regions straddle their contacts: outside, on the correct sides
    assert float(((t_c - init.center) * init.force_dir).sum(-1).max()) < 0
    assert float(((i_c - init.center) * init.force_dir).sum(-1).min()) > 0


@pytest.mark.parametrize("hand_name", ["leap", "dlr_hit2"])
def test_side_type_puts_the_thumb_beside_the_index_not_opposite_its_pad(hand_name):
    cfg, pc, init = _run(hand_name, 16, "marker_000")  # Lateral
    h = hand(hand_name)
    R = h.meta.regions
    side = R[cfg.primary_regions[1]]
    pad = next(r for r in R if r.finger == "index" and r.link == side.link and r.kind == "pad")
    st = _state(hand_name, init)
    thumb, _ = region_centres(st, R, cfg.primary_regions[0])
    s_c, s_n = region_centres(st, R, side.index)
    p_c, p_n = region_centres(st, R, pad.index)
    cos_side = (torch.nn.functional.normalize(thumb - s_c, dim=-1) * s_n).sum(-1)
    cos_pad = (torch.nn.functional.normalize(thumb - p_c, dim=-1) * p_n).sum(-1)
    assert float(cos_side.median()) > 0.45
    assert float(cos_side.median()) > float(cos_pad.median()) + 0.2
    assert float((cos_side > cos_pad).float().mean()) >= 0.8
    assert float((thumb - s_c).norm(dim=-1).median()) < 0.06  # close to the index's side, not across the hand


@pytest.mark.parametrize("hand_name", ["leap", "dlr_hit2"])
def test_power_type_puts_the_palm_against_the_object(hand_name):
    cfg, pc, init = _run(hand_name, 1, "bottle_000", "body")
    h = hand(hand_name)
    st = _state(hand_name, init)
    centre, normal, _ = h.palm_frame(st)
    assert float((normal * init.force_dir).sum(-1).min()) > 0.99  # palm normal along v, towards the object
    p1 = init.target_points[:, init.target_regions.index(cfg.primary_regions[0])]
    palm_c, _ = region_centres(st, h.meta.regions, cfg.primary_regions[0])
    gap = ((p1 - palm_c) * init.force_dir).sum(-1)
    assert float(gap.min()) > 0.0 and float(gap.max()) < 0.03  # palm just outside the first contact


@pytest.mark.parametrize("hand_name,type_id,object_name", [("leap", 9, "bottle_000"), ("leap", 1, "bottle_000"),
                                                           ("dlr_hit2", 16, "marker_000")])
def test_kept_candidates_are_below_the_collision_threshold_on_every_surface_sample(hand_name, type_id, object_name):
    cfg, pc, init = _run(hand_name, type_id, object_name)
    assert init.collisions.shape == (B,) and int(init.collisions.max()) < 1
    st = _state(hand_name, init, surface=True)
    d = obj(object_name).sdf().distance(st.surface_points, exact_outside=False)
    assert float(d.min()) > -0.0025  # no hand surface sample deeper than the 2 mm margin (+ interpolation)
    assert 0 < init.stats["acceptance"] <= 1 and init.stats["kept"] >= B


def test_targets_one_per_region_on_the_surface_and_primary_targets_are_the_contacts():
    cfg, pc, init = _run("leap", 1, "bottle_000", "body")
    K = len(cfg.contact_regions)
    assert init.target_regions == cfg.contact_regions
    assert init.target_points.shape == (B, K, 3) and init.target_normals.shape == (B, K, 3)
    a = obj("bottle_000")
    d = a.sdf().distance(init.target_points.reshape(-1, 3))
    assert float(d.abs().max()) < 0.003
    assert torch.allclose(init.target_normals.norm(dim=-1), torch.ones(B, K), atol=1e-3)
    # primary targets are exactly AC-Sampler pairs
    k = [init.target_regions.index(i) for i in cfg.primary_regions]
    pairs = init.target_points[:, k]  # (B, 2, 3)
    dist = (pairs[:, None] - pc.points[None]).norm(dim=-1).sum(-1)  # (B, N)
    swapped = (pairs[:, None] - pc.points.flip(1)[None]).norm(dim=-1).sum(-1)
    assert float(torch.minimum(dist, swapped).min(1).values.max()) < 1e-5


def test_active_joints_and_idle_fingers():
    cfg, pc, init = _run("leap", 9, "bottle_000", "cap")
    h = hand("leap")
    jf = joint_fingers(h)
    assert jf[h.joint_names.index("if_mcp")] == "index" and jf[h.joint_names.index("th_cmc")] == "thumb"
    expected = torch.tensor([f in ("thumb", "index") for f in jf])
    assert torch.equal(init.active_joints.cpu(), expected)
    assert bool(((init.q >= h.lower - 1e-6) & (init.q <= h.upper + 1e-6)).all())
    # idle fingers are perturbed between the pregrasp and open, so they vary across the batch
    idle = ~init.active_joints
    q0, qo = h.pose("pad_pregrasp"), h.pose("open")
    assert float(init.q[:, idle].std(0).max()) > 0.05
    lo, hi = torch.minimum(q0, qo)[idle], torch.maximum(q0, qo)[idle]
    assert bool(((init.q[:, idle] >= lo - 0.15) & (init.q[:, idle] <= hi + 0.15)).all())


def test_initial_poses_are_deterministic_given_the_seed():
    h, a = hand("leap"), obj("marker_000")
    outs = []
    for _ in range(2):
        rng = np.random.default_rng(42)
        cfg = f_config(29, h, a, rng)
        pc = sample_primary_contacts(a, cfg, 16, rng)
        outs.append(sample_initial_poses(h, a, cfg, pc, rng, batch=8))
    for name in ("wrist_pos", "wrist_rot", "q", "center", "target_points"):
        assert torch.equal(getattr(outs[0], name), getattr(outs[1], name)), name


def test_farthest_points_takes_the_far_end_then_what_lies_farthest_from_both():
    x = torch.tensor([[0.0], [1.0], [2.0], [10.0], [6.0]])
    assert farthest_points(x, 3, 0).tolist() == [0, 3, 4]
    assert farthest_points(x, 9, 1).tolist() == [1, 3, 4, 0, 2]  # never more than there are rows


def _closest_pair(init) -> float:
    f = torch.cat([init.wrist_rot.reshape(-1, 9), init.wrist_pos / SPREAD_SCALE], 1)
    d = torch.cdist(f, f) + 1e9 * torch.eye(f.shape[0])
    return float(d.min())


@pytest.mark.parametrize("type_id,part", [(9, "cap"), (1, "body")])
def test_spread_keeps_a_batch_of_wrist_poses_farther_apart_that_still_pass(type_id, part):
    for seed in range(3):
        *_, first = _run("leap", type_id, "bottle_000", part, seed)
        *_, spread = _run("leap", type_id, "bottle_000", part, seed, spread=4.0)
        assert spread.q.shape[0] == B and int(spread.collisions.max()) < 1  # as many, every one collision-free
        assert spread.stats["passed"] >= 4 * B  # chosen among four times as many that passed
        assert _closest_pair(spread) > 1.5 * _closest_pair(first)


def test_impossible_threshold_gives_fewer_or_a_clear_error():
    from omnidex_core.datagen.initial import NoInitialPosesError

    h, a = hand("leap"), obj("bottle_000")
    rng = np.random.default_rng(0)
    cfg = f_config(1, h, a, rng, part="body")
    pc = sample_primary_contacts(a, cfg, 16, rng)
    # a negative clearance drives the palm into the object: nothing passes tau = 1
    with pytest.raises(NoInitialPosesError, match="Large Diameter"):
        sample_initial_poses(h, a, cfg, pc, rng, batch=4, clearance=0.0, noise=0.0, max_rounds=1, rolls=1, blends=1,
                             collision_margin=0.0, oversample=1, idle_open=(0.0, 0.0), **{"close": 0.0})


def test_sample_starts_falls_back_to_another_part_when_the_drawn_one_cannot_be_grasped():
    from omnidex_core.datagen.initial import NoInitialPosesError, sample_starts

    h, kettle = hand("leap"), obj("kettle_000")  # a palm wrap on the lid always hits the kettle's body
    with pytest.raises(NoInitialPosesError, match="lid"):
        sample_starts(h, kettle, 3, 8, np.random.default_rng(0), part="lid")
    cfg, pc, init = sample_starts(h, kettle, 3, 8, np.random.default_rng(0))
    assert cfg.part == "handle" and init.stats.get("part_fallbacks") == 1.0
    assert init.q.shape[0] == 8 and pc.part == "handle"
