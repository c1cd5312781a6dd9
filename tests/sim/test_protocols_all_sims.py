"""Both protocols on every simulator, physically: the same (simulator-independent) grasp states must give the same
verdicts in MuJoCo, PyBullet and SAPIEN, and the backends' primitives must describe the same world."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import trimesh

from omnidex_core.plugins import registry
from omnidex_core.sim import DIRECTIONS, FCProtocol, GraspStates, HandPose, Pose, SimScene, get_protocol

from sim_scenes import cylinder

SIMS = ["mujoco", "pybullet", "sapien"]


@pytest.fixture(params=SIMS)
def sim(request):
    pytest.importorskip(request.param)
    return request.param


def run(sim, hand, grasp, protocol, pieces=None):
    scene = SimScene(hand, "cylinder", pieces or [cylinder()], protocol.physics)
    with registry().create("sims", sim) as backend:
        backend.load(scene)
        return protocol.run(backend, scene, grasp)


def opened(hand, grasp: GraspStates) -> GraspStates:
    q = hand.pose("open").numpy()
    return GraspStates(*(HandPose(s.wrist_pos, s.wrist_quat, q) for s in (grasp.pregrasp, grasp.grasp, grasp.squeeze)))


# -- fc ------------------------------------------------------------------------------------------------------------
def test_fc_known_good_grasp_holds(sim, leap, power_grasp):
    res = run(sim, leap, power_grasp, get_protocol("fc"))
    assert res.success, res
    assert res.sim == sim and [d.direction for d in res.directions] == list(DIRECTIONS)
    assert all(d.translation_m < 0.05 and d.rotation_deg < 15 for d in res.directions)
    assert res.prefilter_passed and res.hand_bodies_in_contact >= 4


def test_fc_opened_hand_fails(sim, leap, power_grasp):
    res = run(sim, leap, opened(leap, power_grasp), get_protocol("fc"))
    assert not res.success
    last = res.directions[-1]
    assert not last.passed and (last.translation_m >= 0.05 or last.rotation_deg >= 15)


def test_fc_five_kilogram_object_fails(sim, leap, power_grasp):
    fc = get_protocol("fc")
    heavy = FCProtocol(physics_settings=fc.physics.model_copy(update={"object_mass": 5.0}))  # 50 N pushes
    res = run(sim, leap, power_grasp, heavy)
    assert not res.success and not res.directions[-1].passed


def test_fc_penetrating_pregrasp_is_rejected(sim, leap, power_grasp):
    pre = power_grasp.pregrasp
    sunk = dataclasses.replace(power_grasp, pregrasp=HandPose(pre.wrist_pos - [0, 0, 0.025], pre.wrist_quat,
                                                              pre.joints))
    res = run(sim, leap, sunk, get_protocol("fc"))
    assert not res.prefilter_passed and not res.success and res.directions == []
    # the palm is 2.2 cm into the cylinder after the 2.5 cm drop (the pregrasp was 5 mm backed off, 3 mm above)
    assert res.penetration_pregrasp.hand_object == pytest.approx(0.017, abs=0.0015)


# -- gravity6 ------------------------------------------------------------------------------------------------------
def test_gravity6_power_grasp_passes(sim, leap, power_grasp):
    res = run(sim, leap, power_grasp, get_protocol("gravity6"))
    assert res.success, res
    assert len(res.directions) == 6 and all(d.passed for d in res.directions)
    assert all(d.translation_m < 0.02 for d in res.directions)  # held, not merely still touching
    assert res.penetration_grasp.hand_object < 0.001


def test_gravity6_opened_hand_fails(sim, leap, power_grasp):
    res = run(sim, leap, opened(leap, power_grasp), get_protocol("gravity6"))
    assert not res.success
    # Where gravity pulls the object out of the open hand it falls away freely for 1.7 s; where it presses the
    # object into the palm, the object still touches the hand (DexGraspNet's criterion counts that as a pass).
    fallen = [d for d in res.directions if not d.passed]
    assert len(fallen) >= 3 and all(d.translation_m > 1.0 for d in fallen)


# -- primitives describe the same world ----------------------------------------------------------------------------
def _torch_depth(hand, state: HandPose) -> float:
    """Independent reference: the deepest of 20k cylinder surface samples inside the hand (torch hand SDF)."""
    import torch

    from omnidex_core.datagen.states import quat_wxyz_to_rotmat

    pts = torch.as_tensor(trimesh.sample.sample_surface_even(cylinder(), 20000, seed=0)[0], dtype=hand.dtype)
    pos = torch.as_tensor(state.wrist_pos, dtype=hand.dtype)[None]
    R = quat_wxyz_to_rotmat(torch.as_tensor(state.wrist_quat, dtype=hand.dtype)[None])
    st = hand.forward(pos, R, torch.as_tensor(state.joints, dtype=hand.dtype)[None], with_surface=False)
    return float(torch.relu(-hand.signed_distance(st, pts[None])).max())


def test_penetration_and_contacts_agree_across_simulators(sim, leap, power_grasp):
    """Geometric queries on the same teleported states: depths within 0.3 mm of the torch reference."""
    scene = SimScene(leap, "cylinder", [cylinder()], get_protocol("fc").physics)
    g = power_grasp.grasp
    sunk = HandPose(g.wrist_pos - [0, 0, 0.008], g.wrist_quat, g.joints)  # palm 5 mm into the cylinder
    reference = _torch_depth(leap, sunk)
    assert reference > 0.003
    with registry().create("sims", sim) as backend:
        backend.load(scene)
        backend.reset(sunk)
        assert backend.penetration().hand_object == pytest.approx(reference, abs=0.0003)
        backend.reset(power_grasp.grasp)
        assert backend.penetration().hand_object < 0.0003
        near = [c for c in backend.contacts(0.002) if c.other == "object"]
        links = [c.hand_link for c in near]
        assert len(links) == len(set(links)), "contacts(margin) gives one entry per hand link"
        assert {"fingertip", "fingertip_2", "fingertip_3"} <= set(links) and any(n.startswith("thumb") for n in links)
        # each entry is the link's nearest point: none of the link's geometry is closer than the reported distance
        far = {c.hand_link: c.distance for c in backend.contacts(0.02) if c.other == "object"}
        assert all(far[c.hand_link] == pytest.approx(c.distance, abs=1e-6) for c in near)
        backend.reset(HandPose(power_grasp.grasp.wrist_pos + [0, 0, 0.3], [1, 0, 0, 0], leap.pose("open").numpy()))
        assert backend.penetration().hand_object == 0.0 and backend.contacts(0.002) == []


def test_object_frame_mass_and_gravity(sim, leap):
    """An off-centre object: reset places its mesh frame, a force accelerates it by F/m, gravity moves only it."""
    mesh = trimesh.creation.box([0.04, 0.06, 0.08])
    mesh.apply_translation([0.03, -0.01, 0.02])  # centre of mass away from the mesh frame
    physics = get_protocol("fc").physics.model_copy(update={"object_mass": 0.2})
    scene = SimScene(leap, "box", [mesh], physics)
    pose = Pose(np.array([0.1, -0.2, 0.3]), np.array([np.cos(0.4), 0.0, np.sin(0.4), 0.0]))
    far = HandPose([1.0, 1.0, 1.0], [1, 0, 0, 0], leap.pose("open").numpy())
    with registry().create("sims", sim) as backend:
        backend.load(scene)
        backend.reset(far, pose)
        got = backend.object_pose()
        assert np.allclose(got.pos, pose.pos, atol=1e-5) and abs(abs(np.dot(got.quat, pose.quat)) - 1) < 1e-6
        backend.set_object_force(np.array([0.0, 0.4, 0.0]))  # 2 m/s^2 at 0.2 kg
        backend.step(50)  # 0.2 s -> 4 cm
        assert backend.object_pose().pos[1] - pose.pos[1] == pytest.approx(0.04, rel=0.03)
        backend.reset(far, pose)
        backend.set_gravity(np.array([0.0, 0.0, -9.81]))
        backend.step(50)
        assert backend.object_pose().pos[2] - pose.pos[2] == pytest.approx(-0.5 * 9.81 * 0.2 ** 2, rel=0.03)
        assert backend.joint_positions() == pytest.approx(leap.pose("open").numpy(), abs=1e-3)  # hand unmoved


# -- rotated wrists (regression: SAPIEN's twist/swing wrist drive was unstable far from the identity) ------------------
def _rotated(grasp: GraspStates, quat_wxyz) -> tuple[GraspStates, trimesh.Trimesh]:
    """The power grasp with hand and cylinder rotated together about the object origin: the same grasp, physically."""
    from scipy.spatial.transform import Rotation

    w, x, y, z = quat_wxyz
    rot = Rotation.from_quat([x, y, z, w])

    def turn(s: HandPose) -> HandPose:
        xyzw = (rot * Rotation.from_quat(np.roll(s.wrist_quat, -1))).as_quat()
        return HandPose(rot.apply(s.wrist_pos), np.roll(xyzw, 1), s.joints)

    mesh = cylinder()
    T = np.eye(4)
    T[:3, :3] = rot.as_matrix()
    mesh.apply_transform(T)
    return GraspStates(turn(grasp.pregrasp), turn(grasp.grasp), turn(grasp.squeeze)), mesh


ROTATIONS = {
    "palm_up": (0.0, 1.0, 0.0, 0.0),  # 180 deg about x (the twist/swing decomposition's singular case)
    "dataset_wrist": (0.44345646, -0.57055234, -0.35928526, 0.59053408),  # 127 deg, a DataGen grasp's wrist
}


@pytest.mark.parametrize("rotation", list(ROTATIONS))
def test_fc_rotated_power_grasp_holds(sim, leap, power_grasp, rotation):
    """A grasp that holds must hold whatever the wrist orientation: before the SLERP wrist drive, SAPIEN's hand spun
    away from any wrist target far from the identity and threw the object (0/176 DataGen grasps held)."""
    grasp, mesh = _rotated(power_grasp, ROTATIONS[rotation])
    res = run(sim, leap, grasp, get_protocol("fc"), pieces=[mesh])
    assert res.success, res
    assert all(d.translation_m < 0.02 and d.rotation_deg < 10 for d in res.directions)
