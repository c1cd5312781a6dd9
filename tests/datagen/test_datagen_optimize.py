"""The DataGen optimiser and the derived states: energy goes down, contacts touch without penetrating, only
active joints move, pregrasp is clear of the object, squeeze is closed further, and optimised grasps HOLD in
MuJoCo under the fc protocol (one scene on a test box, one on a built-in object)."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from optim_scenes import capped_box_asset, pinch_init

from omnidex_core.datagen.energies import (EnergyWeights, object_sdf, penetration_hand_into_object,
                                           penetration_object_into_hand, region_contacts, region_point_index)
from omnidex_core.datagen.optimize import (OptimConfig, can_batch, grasp_energies, object_geometry, optimise,
                                          optimise_many)
from omnidex_core.datagen.semantics import realised_semantics, state_from_qpos
from omnidex_core.datagen.states import StatesConfig, derive_states, quat_wxyz_to_rotmat, rotmat_to_quat_wxyz
from omnidex_core.hands.rotation import rot6d_to_matrix
from omnidex_core.plugins import registry


@pytest.fixture(scope="module")
def box_run(leap, box):
    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=6, noise=0.01, seed=1)
    geom = object_geometry(box)
    res = optimise(leap, box, init, OptimConfig(), geom)
    return init, geom, res, derive_states(leap, box, res)


def test_optimisation_lowers_energy_and_touches_without_penetrating(leap, box_run):
    init, geom, res, _ = box_run
    cfg = OptimConfig()
    before = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, cfg.weights)
    total0 = sum(cfg.weights.model_dump()[k] * v for k, v in before.items())
    e = res.energies
    assert (e["total"] < total0).all()
    assert e["pen_depth"].max().item() < 1e-3 and e["pen_obj_depth"].max().item() < 1e-3
    assert (e["touch"] / len(init.target_regions)).mean().item() < 2e-3  # contacts on the surface (mean < 2 mm)
    assert (e["align"] / len(init.target_regions)).mean().item() < 1e-2  # ... near their targets
    assert set(e) >= {"align", "touch", "normal", "dfc", "pen", "pen_obj", "spen", "joints", "total"}


def test_only_active_joints_move_and_limits_hold(leap, box_run):
    init, _, res, _ = box_run
    fixed = ~init.active_joints
    assert torch.equal(res.q[:, fixed], init.q[:, fixed])
    assert not torch.allclose(res.q[:, init.active_joints], init.q[:, init.active_joints])
    assert (res.q >= leap.lower - 1e-6).all() and (res.q <= leap.upper + 1e-6).all()
    assert torch.allclose(res.wrist_rot @ res.wrist_rot.transpose(1, 2), torch.eye(3).expand(6, 3, 3), atol=1e-5)


def test_quaternion_round_trip():
    R = rot6d_to_matrix(torch.randn(32, 6, generator=torch.Generator().manual_seed(0)))
    q = rotmat_to_quat_wxyz(R)
    assert (q[:, 0] >= 0).all() and torch.allclose(q.norm(dim=-1), torch.ones(32), atol=1e-6)
    assert torch.allclose(quat_wxyz_to_rotmat(q), R, atol=1e-5)


def test_pregrasp_is_clear_and_squeeze_is_closed_further(leap, box, box_run):
    init, geom, res, batch = box_run
    assert batch.grasp.shape == (6, 7 + leap.n_dof)
    assert torch.allclose(batch.grasp[:, :3], res.wrist_pos) and torch.allclose(batch.grasp[:, 7:], res.q)
    pen = {n: penetration_hand_into_object(state_from_qpos(leap, getattr(batch, n)), geom.sdf, reduce="max")
           for n in ("pregrasp", "grasp", "squeeze")}
    assert (pen["pregrasp"] <= pen["grasp"]).all() and pen["pregrasp"].max().item() < 1e-4
    # ... either way round: no object sample inside the hand's collision geometry at the pregrasp either
    dense = torch.as_tensor(box.sample_surface(20000, seed=3).points, dtype=torch.float32)
    assert penetration_object_into_hand(state_from_qpos(leap, batch.pregrasp), leap, dense, reduce="max",
                                        k=2048).max().item() < 1e-4
    ridx = region_point_index(leap, init.target_regions)

    def contact_sdf(qpos):
        c = region_contacts(state_from_qpos(leap, qpos), ridx, init.target_points)
        return object_sdf(geom.sdf, c.points)[0]

    # squeeze targets press the contacts into the object (PD targets beyond the surface), pregrasp opens them
    assert (contact_sdf(batch.squeeze).mean(-1) < contact_sdf(batch.grasp).mean(-1) - 0.003).all()
    fixed = ~init.active_joints
    assert torch.equal(batch.squeeze[:, 7:][:, fixed], batch.grasp[:, 7:][:, fixed])
    opened = contact_sdf(batch.pregrasp) - contact_sdf(batch.grasp)  # opened away from it
    assert (opened > 0.002).all() and (opened.mean(-1) > 0.005).all()


def test_squeeze_force_by_opposition_sets_the_squeeze_of_that_opposition_only(leap, box, box_run):
    init, _, res, batch = box_run
    assert init.config.opposition == "pad"
    soft = derive_states(leap, box, res, StatesConfig(squeeze_force=4.0))
    assert not torch.allclose(soft.squeeze, batch.squeeze)  # a softer squeeze closes less far
    assert torch.equal(soft.grasp, batch.grasp) and torch.equal(soft.pregrasp, batch.pregrasp)
    by_pad = derive_states(leap, box, res, StatesConfig(squeeze_force_by_opposition={"pad": 4.0}))
    assert torch.equal(by_pad.squeeze, soft.squeeze)
    by_palm = derive_states(leap, box, res, StatesConfig(squeeze_force_by_opposition={"palm": 4.0}))
    assert torch.equal(by_palm.squeeze, batch.squeeze)
    with pytest.raises(ValueError, match="squeeze_force_by_opposition.pad"):
        StatesConfig(squeeze_force_by_opposition={"pad": -1.0})
    with pytest.raises(ValueError):
        StatesConfig(squeeze_force_by_opposition={"tip": 4.0})


def _fc_successes(hand, asset, batch, pieces):
    from omnidex_core.sim import GraspStates, HandPose, SimScene, get_protocol

    proto = get_protocol("fc")
    scene = SimScene(hand, asset.name, pieces, proto.physics)
    ok = []
    with registry().create("sims", "mujoco") as backend:
        backend.load(scene)
        for i in range(batch.grasp.shape[0]):
            states = GraspStates(*(HandPose.from_qpos(x[i].numpy()) for x in
                                   (batch.pregrasp, batch.grasp, batch.squeeze)))
            ok.append(proto.run(backend, scene, states).success)
    return ok


def test_optimised_box_pinches_hold_under_fc(leap, box, box_run):
    pytest.importorskip("mujoco")
    ok = _fc_successes(leap, box, box_run[3], [box.mesh])
    assert sum(ok) >= 4, ok  # observed 5/6


def test_optimised_grasp_on_builtin_screwdriver_holds_under_fc(leap):
    pytest.importorskip("mujoco")
    asset = registry().create("objects", "builtin").load("screwdriver_001")
    init = pinch_init(leap, asset, list(asset.center_mass), [0, 1, 0], [0, 0, -1], batch=4, noise=0.005, seed=0)
    res = optimise(leap, asset, init, OptimConfig())
    assert res.energies["pen_depth"].max().item() < 1e-3
    ok = _fc_successes(leap, asset, derive_states(leap, asset, res), asset.convex_pieces())
    assert sum(ok) >= 3, ok  # observed 4/4


def test_vote_term_moves_a_pinch_across_a_part_boundary_onto_the_target_part(leap):
    # a pinch centred 6 mm below the cap's boundary with its targets 4 mm above it: the pads straddle both parts
    # and half the grasps vote "body"; the vote term moves them onto the cap and keeps both fingers in contact
    asset = capped_box_asset(split_z=0.01)
    init = pinch_init(leap, asset, [0, 0, 0.004], [-1, 0, 0], [0, 0, -1], batch=4, noise=0.003, seed=0)
    tp = init.target_points.clone()
    tp[..., 2] = 0.014
    init = dataclasses.replace(init, target_points=tp, config=dataclasses.replace(init.config, part="cap"))
    geom = object_geometry(asset)
    votes, fingers = {}, {}
    for w in (0.0, 1.0):
        res = optimise(leap, asset, init, OptimConfig(steps=150, weights=EnergyWeights(vote=w), vote_start=0.0), geom)
        sem = realised_semantics(leap, asset, derive_states(leap, asset, res))
        votes[w], fingers[w] = sem.affordance_vote, sem.contact_fingers
    assert "body" in votes[0.0]  # without the term the vote follows the pads' overlap
    assert votes[1.0] == ["cap"] * 4
    assert all({"thumb", "index"} <= set(f) for f in fingers[1.0])


def test_opposition_weights_apply_to_the_grasps_of_that_opposition_only(leap, box):
    from pydantic import ValidationError

    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2, noise=0.003, seed=0)
    geom = object_geometry(box)
    opp = init.config.opposition
    other = next(o for o in ("pad", "side", "palm") if o != opp)
    run = lambda **kw: optimise(leap, box, init, OptimConfig(steps=10, **kw), geom)  # noqa: E731
    base, elsewhere = run(), run(weights_by_opposition={other: {"normal": 50.0}})
    here, global_ = run(weights_by_opposition={opp: {"normal": 50.0}}), run(weights=EnergyWeights(normal=50.0))
    assert torch.equal(base.q, elsewhere.q) and torch.equal(base.wrist_pos, elsewhere.wrist_pos)
    assert not torch.equal(base.wrist_pos, here.wrist_pos)
    # for this grasp's opposition the entry is exactly the global weight
    assert torch.equal(here.wrist_pos, global_.wrist_pos) and torch.equal(here.q, global_.q)
    assert torch.equal(here.energies["total"], global_.energies["total"])
    with pytest.raises(ValidationError, match="nromal"):
        OptimConfig(weights_by_opposition={"pad": {"nromal": 1.0}})
    with pytest.raises(ValidationError, match="weights_by_opposition"):
        OptimConfig(weights_by_opposition={"tip": {"normal": 1.0}})


def test_vote_term_switches_on_at_vote_start(leap):
    asset = capped_box_asset(split_z=0.01)
    init = pinch_init(leap, asset, [0, 0, 0.004], [-1, 0, 0], [0, 0, -1], batch=2, noise=0.003, seed=0)
    init = dataclasses.replace(init, config=dataclasses.replace(init.config, part="cap"))
    geom = object_geometry(asset)
    run = lambda **kw: optimise(leap, asset, init, OptimConfig(steps=20, **kw), geom)  # noqa: E731
    off, never, late = run(weights=EnergyWeights(vote=0.0)), run(weights=EnergyWeights(vote=1.0), vote_start=1.0), \
        run(weights=EnergyWeights(vote=1.0), vote_start=0.5)
    assert torch.equal(off.q, never.q) and torch.equal(off.wrist_pos, never.wrist_pos)  # never switched on
    assert not torch.equal(off.wrist_pos, late.wrist_pos)  # on for the last 10 steps
    assert "vote" in never.energies  # the final energies still report the term


def test_units_optimised_in_one_batch_end_where_each_alone_does(leap, box):
    # pinches on a box targeting no part of it (no vote, no off-part term) next to pinches on a capped box
    # targeting its cap (both on): each row sees only its own object, so the batch ends in the grasps each unit
    # reaches alone, to the bit
    capped = capped_box_asset(split_z=0.01)
    a = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2, noise=0.01, seed=1)
    a = dataclasses.replace(a, config=dataclasses.replace(a.config, part="anywhere"))
    b = pinch_init(leap, capped, [0, 0, 0.004], [-1, 0, 0], [0, 0, -1], batch=3, noise=0.003, seed=0)
    b = dataclasses.replace(b, config=dataclasses.replace(b.config, part="cap"))
    assert can_batch([a, b])
    cfg = OptimConfig(steps=40, vote_start=0.0, weights=EnergyWeights(vote=1.0, off_part=100.0))
    alone = [optimise(leap, box, a, cfg), optimise(leap, capped, b, cfg)]
    together = optimise_many(leap, [(box, a), (capped, b)], cfg)
    assert "vote" in alone[1].energies and "vote" not in alone[0].energies
    assert torch.all(together[0].energies["vote"] == 0)  # the box's rows have no part to vote for
    assert torch.all(together[1].energies["vote"] == alone[1].energies["vote"])
    for x, y in zip(alone, together):
        assert x.q.shape == y.q.shape
        assert torch.equal(x.wrist_pos, y.wrist_pos) and torch.equal(x.q, y.q)
        assert torch.equal(x.wrist_rot, y.wrist_rot)
        for k in x.energies:
            assert torch.equal(x.energies[k], y.energies[k]), k
    other = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2, seed=2,
                       regions=("thumb.thumb_fingertip.pad", "middle.fingertip_2.pad"))
    assert not can_batch([a, other])
    with pytest.raises(ValueError, match="differ"):
        optimise_many(leap, [(box, a), (box, other)], cfg)
