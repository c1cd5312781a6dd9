"""Energy terms of the DataGen optimiser: penetration signs, joint-limit hinge, alignment at its target, finite
values and gradients (also for the DexGraspNet baseline energy)."""

from __future__ import annotations

import pytest
import torch

from optim_scenes import palm_at, pinch_init

from omnidex_core.datagen.energies import (EnergyWeights, contact_alignment, dexgraspnet_energy,
                                           finger_candidates, finger_gaps, finger_touch, joint_limits, palm_touch,
                                           penetration_hand_into_object, penetration_object_into_hand,
                                           region_point_index, self_penetration, weighted_sum)
from omnidex_core.datagen.optimize import grasp_energies, object_geometry, touch_candidates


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
    assert set(terms) == {"align", "touch", "normal", "dfc", "wrench", "resist", "off_part", "vote", "edge",
                          "pen", "pen_obj", "spen", "joints"}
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


def test_finger_touch_is_the_gap_of_each_designated_finger(leap, geom):
    pts = geom.points[None]
    far = palm_at(leap, [0.0, 0.0, 0.3])
    gaps = {f: leap.signed_distance(far, pts, links=leap.meta.finger_links[f]).amin().item()
            for f in ("index", "thumb")}
    assert min(gaps.values()) > 0.15
    for f, gap in gaps.items():  # the nearest candidates by the spheres hold the exact nearest sample here
        assert finger_touch(far, leap, pts, [f], margin=0.001).item() == pytest.approx(gap - 0.001, abs=1e-6)
    assert finger_touch(far, leap, pts, ["index", "thumb"]).item() == pytest.approx(sum(gaps.values()), abs=1e-6)
    # a finger that touches anywhere (a sample on its tip) contributes nothing; the others still do
    tip = far.fingertips[:, list(leap.meta.fingers).index("index")][:, None]
    touching = torch.cat([pts, tip], 1)
    assert finger_touch(far, leap, touching, ["index"], margin=0.001).item() == 0.0
    thumb = leap.signed_distance(far, touching, links=leap.meta.finger_links["thumb"]).amin().item()
    assert finger_touch(far, leap, touching, ["index", "thumb"]).item() == pytest.approx(thumb, abs=1e-6)
    # with every finger marked as touching the term is 0 without measuring
    idx = finger_candidates(far, leap, pts, ["index", "thumb"])
    assert finger_gaps(far, leap, pts, ["index", "thumb"], idx)[0].tolist() == pytest.approx([gaps["index"],
                                                                                                gaps["thumb"]])
    assert finger_touch(far, leap, pts, ["index", "thumb"], index=idx,
                        active=torch.zeros(1, 2, dtype=torch.bool)).item() == 0.0


def test_finger_touch_gradient_moves_the_finger_towards_the_object(leap, geom):
    pts = geom.points[None]
    q = leap.pose("pad_pregrasp")[None].clone().requires_grad_(True)
    pos = torch.tensor([[0.0, 0.0, 0.15]])
    e = finger_touch(leap.forward(pos, None, q), leap, pts, ["thumb"])
    e.sum().backward()
    assert q.grad.abs().sum() > 0
    thumb = [i for i, n in enumerate(leap.meta.joint_names) if n.startswith("th_")]
    assert q.grad[0, [i for i in range(leap.n_dof) if i not in thumb]].abs().max() == 0  # only the thumb's joints
    with torch.no_grad():
        closer = finger_touch(leap.forward(pos, None, q - 0.05 * q.grad / q.grad.norm()), leap, pts, ["thumb"])
    assert closer.item() < e.item()


def test_finger_term_uses_the_configuration_fingers_and_its_candidates(leap, box, geom):
    import dataclasses

    init = pinch_init(leap, box, [0, 0, 0], [-1, 0, 0], [0, 0, -1], batch=2, noise=0.01)
    w = EnergyWeights(finger=1000.0, spen_surface=300.0)
    pinch = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    assert "finger" not in pinch and pinch["spen_surface"].shape == (2,)  # a pad type: no finger term by default
    assert "finger" in grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init,
                                      EnergyWeights(finger=1000.0, finger_all_types=True))
    init.config = dataclasses.replace(init.config, palm_contact=True)  # a palm type
    terms = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    assert terms["finger"].shape == (2,) and (terms["finger"] >= 0).all()
    assert terms["spen_surface"].shape == (2,) and (terms["spen_surface"] >= 0).all()
    cand = touch_candidates(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w)
    assert cand["finger"].shape[:2] == (2, len(init.config.active_fingers)) and cand["spen_surface"].shape[0] == 2
    again = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, w, candidates=cand)
    assert torch.allclose(again["finger"], terms["finger"]) and torch.allclose(again["spen_surface"],
                                                                               terms["spen_surface"])
    off = grasp_energies(leap, geom, init.wrist_pos, init.wrist_rot, init.q, init, EnergyWeights())
    assert "finger" not in off and "spen_surface" not in off  # both off by default

def _mujoco_self_depth(hand, q) -> float:
    """Deepest hand-hand contact of the hand's MJCF at joints q (1, n_dof), in MuJoCo."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(hand.assets().mjcf))
    d = mujoco.MjData(m)
    for n, v in zip(hand.meta.full_joint_names, hand.expand(q)[0].tolist()):
        d.qpos[m.jnt_qposadr[m.joint(n).id]] = v
    mujoco.mj_forward(m, d)
    return max([-c.dist for c in d.contact[:d.ncon]] + [0.0])


def test_surface_self_penetration_agrees_with_mujoco_where_the_spheres_do_not(leap):
    names = list(leap.meta.joint_names)
    # index and middle abducted apart by 0.2 rad: no contact, though their covering spheres overlap
    apart = leap.pose("open")[None].clone()
    apart[0, names.index("if_rot")], apart[0, names.index("mf_rot")] = -0.2, 0.2
    # curled fingers whose box corners overlap (MuJoCo: 4.4 mm) while no two covering spheres do
    corners = torch.tensor([[0.012, 0.399, 0.652, 0.003, 0.733, 0.261, 0.907, 0.925, 0.273, -0.225, 1.129, 0.426,
                             0.0, 0.0, 0.0, 0.0]])
    for q, collides in ((apart, False), (corners, True)):
        st = leap.forward(None, None, q, with_surface=True)
        assert (_mujoco_self_depth(leap, q) > 0.002) == collides
        assert (leap.surface_self_penetration(st).item() > 0) == collides
        # the deepest sample: a lower bound of MuJoCo's deepest contact (the samples lie ~4 mm apart)
        deepest, sim = leap.surface_self_penetration(st, reduce="max").item(), _mujoco_self_depth(leap, q)
        assert 0.5 * sim <= deepest <= sim + 1e-4
    assert leap.self_penetration(leap.forward(None, None, apart)).item() > 0.004  # what the spheres report
    assert leap.self_penetration(leap.forward(None, None, corners)).item() == 0.0
    # its gradient separates the links
    q = corners.clone().requires_grad_(True)
    e = leap.surface_self_penetration(leap.forward(None, None, q, with_surface=True))
    e.sum().backward()
    with torch.no_grad():
        after = leap.surface_self_penetration(leap.forward(None, None, q - 0.02 * q.grad / q.grad.norm(),
                                                           with_surface=True))
    assert after.item() < e.item()


def test_optimiser_settings_take_the_hand_annotation_weights_under_the_job_ones(leap, dlr):
    from types import SimpleNamespace

    from omnidex_core.datagen.configuration import DataGenError
    from omnidex_core.datagen.hand_settings import optim_config

    assert optim_config({}, leap).weights.finger == 0.0  # LEAP's annotation leaves the finger term off
    assert optim_config({}, leap).weights.normal == 5.0 > EnergyWeights().normal  # and raises the normal term
    assert optim_config({}, leap).for_opposition("pad").weights.normal == 30.0  # the more for pad grasps
    job = optim_config({"weights": {"normal": 1.0}}, leap)  # which a job overrides, for every opposition
    assert job.weights.normal == job.for_opposition("pad").weights.normal == 1.0
    assert optim_config({}, dlr).weights.finger == 1000.0  # DLR-HIT II's sets the finger term
    assert optim_config({}, dlr).weights.normal == 5.0  # and the normal term as LEAP's
    assert optim_config({}, dlr).for_opposition("pad").weights.normal == 30.0
    job = optim_config({"weights": {"finger": 5.0, "vote": 0.0}, "steps": 50}, dlr)
    assert (job.weights.finger, job.weights.vote, job.steps) == (5.0, 0.0, 50)
    assert optim_config({"weights": EnergyWeights(vote=0.5)}, dlr).weights.finger == 1000.0
    bad = SimpleNamespace(name="odd", annotation=SimpleNamespace(datagen=SimpleNamespace(weights={"fingers": 1.0},
                                                                                        weights_by_opposition={})))
    with pytest.raises(DataGenError, match="'odd'.*datagen.weights.*fingers"):
        optim_config({}, bad)
    bad.annotation.datagen.weights = {"finger": -1.0}
    with pytest.raises(DataGenError, match="'odd'.*datagen.weights.*finger.*greater than or equal to 0"):
        optim_config({}, bad)
    bad.annotation.datagen.weights = {}
    bad.annotation.datagen.weights_by_opposition = {"side": {"normal": -2.0}}
    with pytest.raises(DataGenError, match="'odd'.*datagen.weights_by_opposition.side.*normal"):
        optim_config({}, bad)


def test_per_opposition_weights_go_hand_global_then_hand_opposition_then_job():
    from types import SimpleNamespace

    from omnidex_core.datagen.hand_settings import optim_config
    from omnidex_core.hands.annotation import DataGenHints

    hints = DataGenHints(weights={"normal": 5.0, "touch": 2.0},
                         weights_by_opposition={"pad": {"normal": 20.0, "dfc": 3.0}})
    hand = SimpleNamespace(name="h", annotation=SimpleNamespace(datagen=hints))
    at = lambda cfg, opp, name: getattr(cfg.for_opposition(opp).weights, name)  # noqa: E731
    cfg = optim_config({}, hand)
    assert (at(cfg, "pad", "normal"), at(cfg, "palm", "normal"), at(cfg, "side", "normal")) == (20.0, 5.0, 5.0)
    assert at(cfg, "pad", "touch") == 2.0 and at(cfg, "pad", "dfc") == 3.0
    # a weight the job names replaces the hand's everywhere; the hand's other per-opposition weights stay
    job = optim_config({"weights": {"normal": 1.0}}, hand)
    assert (at(job, "pad", "normal"), at(job, "palm", "normal"), at(job, "pad", "dfc")) == (1.0, 1.0, 3.0)
    # and the job's own per-opposition weights come last
    job = optim_config({"weights": {"normal": 1.0}, "weights_by_opposition": {"side": {"normal": 7.0}}}, hand)
    assert (at(job, "pad", "normal"), at(job, "side", "normal"), at(job, "palm", "normal")) == (1.0, 7.0, 1.0)


def test_squeeze_settings_go_hand_then_job_and_bad_hand_ones_name_the_hand():
    from types import SimpleNamespace

    from omnidex_core.datagen.configuration import DataGenError
    from omnidex_core.datagen.hand_settings import states_config
    from omnidex_core.hands.annotation import DataGenHints

    def hand(**states):
        return SimpleNamespace(name="h", annotation=SimpleNamespace(datagen=DataGenHints(states=states)))

    force = lambda cfg, opp: cfg.for_opposition(opp).squeeze_force  # noqa: E731
    assert force(states_config({}, hand()), "pad") == 8.0  # the default
    h = hand(squeeze_force_by_opposition={"pad": 4.0}, backoff=0.01)
    cfg = states_config({}, h)
    assert (force(cfg, "pad"), force(cfg, "palm"), cfg.backoff) == (4.0, 8.0, 0.01)
    # the job's per-opposition entries merge with the hand's; a squeeze force the job sets replaces the hand's
    cfg = states_config({"squeeze_force_by_opposition": {"palm": 6.0}}, h)
    assert (force(cfg, "pad"), force(cfg, "palm"), force(cfg, "side")) == (4.0, 6.0, 8.0)
    cfg = states_config({"squeeze_force": 5.0}, h)
    assert (force(cfg, "pad"), force(cfg, "palm")) == (5.0, 5.0)
    with pytest.raises(DataGenError, match="hand 'h'.*datagen.states.*squeeze_forse"):
        states_config({}, hand(squeeze_forse=1.0))


def _rod_in_palm(hand, depth: float):
    """The open hand at the origin and a 2 mm x 2 mm x 2 cm rod lying ``depth`` metres under its palm's surface,
    along the palm (an ObjectAsset, its mesh)."""
    import numpy as np
    import trimesh

    from omnidex_core.objects.asset import ObjectAsset, PartInfo

    q = hand.pose("open")[None]
    st = hand.forward(None, None, q, with_surface=True)
    center, normal, approach = (v[0] for v in hand.palm_frame(st))
    t = torch.linspace(-0.03, 0.03, 601)
    d = hand.signed_distance(st, (center + t[:, None] * normal)[None])[0]
    t_surface = float(t[((t > 0) & (d > 0)).nonzero()[0, 0]])  # where the palm's surface is, along its normal
    axis = torch.linalg.cross(normal, approach)
    T = np.eye(4)
    T[:3, :3] = torch.stack([axis, approach, normal], 1).double().numpy()  # thin along the normal
    T[:3, 3] = (center + (t_surface - depth) * normal).double().numpy()
    rod = trimesh.creation.box(extents=(0.02, 0.002, 0.002), transform=T)
    asset = ObjectAsset(name="rod", category="rod", vertices=rod.vertices, faces=rod.faces,
                        face_labels=np.zeros(len(rod.faces), dtype=np.int64),
                        parts=(PartInfo(name="body", affordance="WrapGrasp"),), mass=0.1, source="test")
    return q, st, asset, rod


def _mujoco_hand_object_depth(hand, rod, qpos) -> float:
    import numpy as np

    from omnidex_core.plugins import registry
    from omnidex_core.sim import FCProtocol, SimScene
    from omnidex_core.sim.types import HandPose

    backend = registry().create("sims", "mujoco")
    backend.load(SimScene(hand, "rod", [rod], FCProtocol().physics))
    backend.reset(HandPose.from_qpos(np.asarray(qpos, float)))
    return backend.penetration().hand_object


def test_hand_object_depth_catches_a_thin_part_inside_a_link_as_mujoco_does(leap):
    """A 2 mm rod lying 1-3 mm under the palm's surface: no hand sample is inside it, so the hand-into-object
    depth is 0, but its samples are inside the palm; the two-way depth reports what MuJoCo's contact reports."""
    from omnidex_core.datagen.energies import hand_object_depth

    q, st, asset, rod = _rod_in_palm(leap, 0.002)
    pts = torch.as_tensor(asset.sample_surface(2048, seed=0).points, dtype=torch.float32)
    sdf = asset.sdf()
    assert penetration_hand_into_object(st, sdf, reduce="max").item() == 0.0
    depth = hand_object_depth(st, leap, sdf, pts).item()
    assert depth > 0.0025
    qpos = torch.cat([torch.zeros(3), torch.tensor([1.0, 0, 0, 0]), q[0]])
    assert abs(_mujoco_hand_object_depth(leap, rod, qpos) - depth) < 0.0005


def _optimised_at(hand, q, active: bool):
    """An OptimResult of one grasp at joints q (1, n_dof), wrist at the origin, with no designated regions (the
    pregrasp search alone decides its pregrasp); ``active``: every joint may open, else none."""
    from omnidex_core.datagen.types import GraspConfiguration, InitialPoses, OptimResult

    z = torch.zeros(1, 0, 3)
    cfg = GraspConfiguration(feix_id=0, feix_name="test", coarse="power", opposition="palm", active_fingers=(),
                             contact_links={}, contact_regions=(), primary_regions=(0, 0), pregrasp_pose="open",
                             part="body", affordance="WrapGrasp")
    init = InitialPoses(wrist_pos=torch.zeros(1, 3), wrist_rot=torch.eye(3)[None], q=q, center=torch.zeros(1, 3),
                        force_dir=torch.tensor([[1.0, 0, 0]]), target_points=z, target_normals=z, target_regions=(),
                        active_joints=torch.full((hand.n_dof,), active, dtype=torch.bool),
                        collisions=torch.zeros(1, dtype=torch.long), config=cfg)
    return OptimResult(torch.zeros(1, 3), torch.eye(3)[None], q, {}, init)


def test_the_pregrasp_backs_off_until_a_thin_part_inside_the_palm_is_clear(leap):
    """A grasp with a rod 8 mm deep in the palm: one 5 mm back-off leaves it inside (no hand sample touches it), so
    the pregrasp search must measure the object's samples too; MuJoCo confirms where the pregrasp ends up."""
    from omnidex_core.datagen.states import StatesConfig, derive_states

    q, _, asset, rod = _rod_in_palm(leap, 0.008)
    res = _optimised_at(leap, q, active=False)
    assert _mujoco_hand_object_depth(leap, rod, derive_states(leap, asset, res).grasp[0]) > 0.007
    old = derive_states(leap, asset, res, StatesConfig(object_points=0)).pregrasp[0]
    assert _mujoco_hand_object_depth(leap, rod, old) > 0.002  # the hand's samples alone: still inside
    assert _mujoco_hand_object_depth(leap, rod, derive_states(leap, asset, res).pregrasp[0]) < 1e-4


def test_the_pregrasp_does_not_open_fingers_into_each_other(leap, monkeypatch):
    """Opening towards a pose whose side-by-side finger links overlap at their box corners (MuJoCo: 4.4 mm; their
    covering spheres do not overlap): the search measures the hand's self-penetration exactly and, with no opening
    clear, keeps the grasp's joints and backs the wrist off, which the simulator's pre-filter sees clear."""
    from omnidex_core.datagen.states import StatesConfig, derive_states

    corners = torch.tensor([0.012, 0.399, 0.652, 0.003, 0.733, 0.261, 0.907, 0.925, 0.273, -0.225, 1.129, 0.426,
                            0.0, 0.0, 0.0, 0.0])
    q, _, asset, _ = _rod_in_palm(leap, -0.05)  # the object 5 cm off the palm: clear whatever the fingers do
    poses = leap.pose
    monkeypatch.setattr(leap, "pose", lambda name: corners.clone() if name == "open" else poses(name))
    res = _optimised_at(leap, q, active=True)
    assert _mujoco_self_depth(leap, q) == 0.0
    spheres = derive_states(leap, asset, res, StatesConfig(open_blends=(1.0,), self_points_k=0)).pregrasp
    assert torch.allclose(spheres[0, 7:], corners) and _mujoco_self_depth(leap, spheres[:, 7:]) > 0.004
    exact = derive_states(leap, asset, res, StatesConfig(open_blends=(1.0,))).pregrasp
    assert torch.allclose(exact[0, 7:], q[0]) and _mujoco_self_depth(leap, exact[:, 7:]) == 0.0
    assert exact[0, :3].norm().item() > 0.004  # the wrist backed off


def test_the_edge_term_moves_touching_links_off_sharp_edges(leap, box):
    """A pinch aimed 4 mm from the box's edge: with the edge term every designated link that touches the box does
    so at least (about) its radius from the box's creases; without it some touch nearer."""
    from omnidex_core.datagen.energies import designated_links, edge_candidates
    from omnidex_core.datagen.optimize import OptimConfig, optimise

    init = pinch_init(leap, box, [0, 0.021, 0.0], [-1, 0, 0], [0, 0, -1], batch=6, noise=0.004, seed=1)
    geom = object_geometry(box)
    assert len(geom.creases) > 0
    links = designated_links(leap, init.target_regions)

    def crease_distance(weight):
        res = optimise(leap, box, init, OptimConfig(steps=150, weights=EnergyWeights(edge=weight)), geom)
        st = leap.forward(res.wrist_pos, res.wrist_rot, res.q, with_surface=True)
        c = edge_candidates(st, geom.sdf, links, geom.creases)
        p = st.surface_points.gather(1, c["edge"][..., None].expand(-1, -1, 3))  # each link's touching point
        d = torch.cdist(p, geom.creases[None].expand(len(p), -1, -1)).amin(-1)
        return d[c["edge_gap"] < 0.002]

    assert crease_distance(0.0).min() < 0.003
    assert crease_distance(1000.0).min() > 0.0035
