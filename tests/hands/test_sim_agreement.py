"""Torch FK, MuJoCo (generated MJCF), PyBullet (URDF) and SAPIEN (collision-only URDF) agree on every
registered hand: same joint vector -> same fingertip positions and link frames (within 1 mm)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.plugins import registry

HANDS = registry().names("hands")
CONFIGS = ["zero", "random1", "random2"]
TOL = 1e-3  # metres
_hands: dict = {}


def _hand(name):
    entry = registry().get("hands", name)
    if not entry.available:
        pytest.skip(entry.reason)
    if name not in _hands:
        _hands[name] = registry().create("hands", name)
    return _hands[name]


def _q(hand, config):
    if config == "zero":
        return hand.clamp(torch.zeros(1, hand.n_dof))  # zero clamped into the limits
    return hand.random_q(1, torch.Generator().manual_seed(int(config[-1])))


def _torch_frames(hand, q):
    st = hand.forward(None, None, q, with_surface=False)
    links = {n: st.link_transforms[0, i].double().numpy() for i, n in enumerate(hand.link_names)}
    return st.fingertips[0].double().numpy(), links


def _tips_from_links(assets, link_T):
    return np.array([link_T[ln][:3, :3] @ np.array(p) + link_T[ln][:3, 3]
                     for ln, p in zip(assets.tip_links, assets.tip_points)])


def _compare(hand, q, tips, links, what):
    want_tips, want_links = _torch_frames(hand, q)
    err = np.abs(tips - want_tips).max()
    assert err < TOL, f"{what}: fingertips differ by {err * 1000:.3f} mm"
    common = [n for n in want_links if n in links]
    assert len(common) >= len(hand.link_names) - 1, f"{what}: links missing: {set(want_links) - set(links)}"
    for n in common:
        e = np.abs(links[n][:3, 3] - want_links[n][:3, 3]).max()
        assert e < TOL, f"{what}: link {n} origin differs by {e * 1000:.3f} mm"
        r = np.abs(links[n][:3, :3] - want_links[n][:3, :3]).max()
        assert r < 1e-3, f"{what}: link {n} orientation differs by {r}"


def _full(hand, q):
    return dict(zip(hand.meta.full_joint_names, hand.expand(q)[0].tolist()))


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("name", HANDS)
def test_mujoco_agrees(name, config):
    mujoco = pytest.importorskip("mujoco")
    hand = _hand(name)
    q = _q(hand, config)
    a = hand.assets()
    m = mujoco.MjModel.from_xml_path(str(a.mjcf))
    d = mujoco.MjData(m)
    for jn, v in _full(hand, q).items():
        d.qpos[m.joint(jn).qposadr[0]] = v
    mujoco.mj_kinematics(m, d)
    sites = np.array([d.site(s).xpos for s in a.tip_sites])
    links = {}
    for b in range(1, m.nbody):
        T = np.eye(4)
        T[:3, :3] = d.xmat[b].reshape(3, 3)
        T[:3, 3] = d.xpos[b]
        links[m.body(b).name] = T
    _compare(hand, q, sites, links, "mujoco")
    assert np.abs(_tips_from_links(a, links) - sites).max() < 1e-9


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("name", HANDS)
def test_pybullet_agrees(name, config):
    p = pytest.importorskip("pybullet")
    hand = _hand(name)
    q = _q(hand, config)
    a = hand.assets()
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(a.urdf), useFixedBase=True, physicsClientId=cid)
        full = _full(hand, q)
        idx = {}
        for i in range(p.getNumJoints(body, physicsClientId=cid)):
            info = p.getJointInfo(body, i, physicsClientId=cid)
            idx[info[12].decode()] = i
            if info[1].decode() in full:
                p.resetJointState(body, i, full[info[1].decode()], physicsClientId=cid)
        links = {a.base_link: np.eye(4)}
        for ln, i in idx.items():
            ls = p.getLinkState(body, i, computeForwardKinematics=True, physicsClientId=cid)
            T = np.eye(4)
            T[:3, :3] = np.array(p.getMatrixFromQuaternion(ls[5])).reshape(3, 3)
            T[:3, 3] = ls[4]
            links[ln] = T
    finally:
        p.disconnect(cid)
    _compare(hand, q, _tips_from_links(a, links), links, "pybullet")


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("name", HANDS)
def test_sapien_agrees(name, config):
    sapien = pytest.importorskip("sapien")
    hand = _hand(name)
    q = _q(hand, config)
    a = hand.assets()
    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    loader = scene.create_urdf_loader()
    loader.fix_root_link = True
    robot = loader.load(str(a.collision_urdf))
    full = _full(hand, q)
    robot.set_qpos(np.array([full[j.name] for j in robot.get_active_joints()]))
    links = {ln.name: ln.entity_pose.to_transformation_matrix() for ln in robot.get_links()}
    _compare(hand, q, _tips_from_links(a, links), links, "sapien")


@pytest.mark.parametrize("name", HANDS)
def test_mujoco_enforces_couplings_while_moving(name):
    mujoco = pytest.importorskip("mujoco")
    hand = _hand(name)
    if not hand.meta.couplings:
        pytest.skip("no coupled joints")
    m = mujoco.MjModel.from_xml_path(str(hand.assets().mjcf))
    d = mujoco.MjData(m)
    target = hand.random_q(1, torch.Generator().manual_seed(3))[0].tolist()
    d.ctrl[:] = target
    for _ in range(500):
        mujoco.mj_step(m, d)
    for jn, (drv, mult, off) in hand.meta.couplings.items():
        qj, qd = d.qpos[m.joint(jn).qposadr[0]], d.qpos[m.joint(drv).qposadr[0]]
        assert abs(qj - (mult * qd + off)) < 0.02, f"{jn} = {qj:.4f}, {drv} = {qd:.4f}"


@pytest.mark.parametrize("name", HANDS)
def test_mujoco_actuators_reach_canonical_poses_without_self_contact(name):
    """Physical check of the generated MJCF: position actuators (annotation gains, URDF effort limits) hold
    every canonical pose against gravity, and the hand does not touch itself there."""
    mujoco = pytest.importorskip("mujoco")
    hand = _hand(name)
    m = mujoco.MjModel.from_xml_path(str(hand.assets().mjcf))
    for pose in hand.meta.pose_names:
        d = mujoco.MjData(m)
        target = hand.pose(pose).tolist()
        d.ctrl[:] = target
        for _ in range(int(1.5 / m.opt.timestep)):
            mujoco.mj_step(m, d)
        reached = [d.qpos[m.joint(j).qposadr[0]] for j in hand.joint_names]
        err = np.abs(np.array(reached) - np.array(target))
        assert err.max() < 0.05, f"{pose}: {hand.joint_names[int(err.argmax())]} off by {err.max():.3f} rad"
        assert d.ncon == 0, f"{pose}: {d.ncon} self-contacts"
