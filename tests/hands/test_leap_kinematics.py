"""LEAP kinematics against the public LEAP Hand v1 URDF facts, by an independent numpy FK of the joint table."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from omnidex_core.plugins import registry

REF = json.loads((Path(__file__).parent / "data" / "leap_reference.json").read_text())
# MuJoCo Menagerie leap_hand/right_hand.xml actuator order.
MENAGERIE_ORDER = ["if_mcp", "if_rot", "if_pip", "if_dip", "mf_mcp", "mf_rot", "mf_pip", "mf_dip",
                   "rf_mcp", "rf_rot", "rf_pip", "rf_dip", "th_cmc", "th_axl", "th_mcp", "th_ipl"]
FINGERS = {"index": "fingertip", "middle": "fingertip_2", "ring": "fingertip_3", "thumb": "thumb_fingertip"}


def _rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _axis_angle(axis, a):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def reference_tips(q_by_menagerie_name: dict[str, float]) -> dict[str, np.ndarray]:
    """Fingertip points in palm_lower from the reference joint table (URDF conventions)."""
    by_child = {j["child"]: j for j in REF["joints"]}

    def T(link):
        if link == REF["base_link"]:
            return np.eye(4)
        j = by_child[link]
        M = np.eye(4)
        M[:3, :3] = _rpy(*j["origin_rpy"]) @ _axis_angle(j["axis"], q_by_menagerie_name[j["menagerie_mjcf_name"]])
        M[:3, 3] = j["origin_xyz"]
        return T(j["parent"]) @ M

    out = {}
    for finger, tip_link in FINGERS.items():
        off = REF["fingers"][finger]["tip_offset_in_tip_link"]
        out[finger] = (T(tip_link) @ np.array([*off, 1.0]))[:3]
    return out


@pytest.fixture(scope="module")
def leap():
    return registry().create("hands", "leap")


def test_joint_names_and_actuator_order_are_menageries(leap):
    assert list(leap.joint_names) == MENAGERIE_ORDER
    assert list(leap.fingers) == ["index", "middle", "ring", "thumb"]
    assert leap.meta.base_link == "palm_lower"


def test_tips_at_zero_match_the_reference_table(leap):
    tips = leap.fingertips_base(torch.zeros(1, 16))[0].double().numpy()
    for i, finger in enumerate(leap.fingers):
        ref = np.array(REF["fingers"][finger]["tip_in_base_at_q0"])
        assert np.abs(tips[i] - ref).max() < 5e-4, finger


@pytest.mark.parametrize("seed", [1, 2])
def test_tips_match_independent_fk(leap, seed):
    gen = torch.Generator().manual_seed(seed)
    q = leap.random_q(1, gen).double()
    tips = leap.fingertips_base(q.float())[0].double().numpy()
    ref = reference_tips(dict(zip(leap.joint_names, q[0].tolist())))
    for i, finger in enumerate(leap.fingers):
        err = np.abs(tips[i] - ref[finger]).max()
        assert err < 5e-4, f"{finger}: {err * 1000:.3f} mm"
    # The configurations really move the tips away from q = 0 (the check is not trivially at rest).
    rest = leap.fingertips_base(torch.zeros(1, 16))[0].numpy()
    assert np.linalg.norm(tips - rest, axis=1).min() > 0.005


def test_limits_are_urdf_except_thumb_intersection(leap):
    """Chosen source: the LEAP URDF; where Menagerie differs (th_axl, th_mcp) the intersection (README.md)."""
    lo, hi = leap.lower.tolist(), leap.upper.tolist()
    ref = {j["menagerie_mjcf_name"]: j for j in REF["joints"]}
    for k, name in enumerate(leap.joint_names):
        j = ref[name]
        want = (max(j["limit"]["lower"], j["menagerie_range"][0]), min(j["limit"]["upper"], j["menagerie_range"][1]))
        assert lo[k] == pytest.approx(want[0], abs=1e-6) and hi[k] == pytest.approx(want[1], abs=1e-6), name
        if name not in ("th_axl", "th_mcp"):
            assert want == (j["limit"]["lower"], j["limit"]["upper"])
    assert (lo[13], hi[13]) == pytest.approx((-0.349, 2.094))
    assert (lo[14], hi[14]) == pytest.approx((-0.47, 1.9))


def test_tip_geometry_reaches_like_the_real_tip(leap):
    """The authored distal collision reaches the real tip's extent (y = -0.050 / -0.062 in the tip link)."""
    from omnidex_core.hands.geometry import signed_distance_np

    urdf = leap.description.urdf
    finger = urdf.links["fingertip"].collisions
    thumb = urdf.links["thumb_fingertip"].collisions
    assert signed_distance_np(finger, np.array([[-0.0005, -0.0499, 0.0145]]))[0] < 0
    assert signed_distance_np(finger, np.array([[-0.0005, -0.0505, 0.0145]]))[0] > 0
    assert signed_distance_np(thumb, np.array([[-0.0005, -0.0619, -0.015]]))[0] < 0
    assert signed_distance_np(thumb, np.array([[-0.0005, -0.0625, -0.015]]))[0] > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_link_frames_match_the_menagerie_model(leap, seed):
    """Grasps exchanged with Menagerie-based tools: same joint vector (by name) -> same link frames and
    fingertips in MuJoCo Menagerie's own leap_hand/right_hand.xml (from the optional envpool-assets-mujoco-large)."""
    pytest.importorskip("envpool_assets_mujoco_large")
    mujoco = pytest.importorskip("mujoco")
    from omnidex_plugins.hands.leap.hifi import BODY_TO_LINK, menagerie_leap_dir

    m = mujoco.MjModel.from_xml_path(str(menagerie_leap_dir() / "right_hand.xml"))
    d = mujoco.MjData(m)
    q = torch.zeros(1, 16) if seed == 0 else leap.random_q(1, torch.Generator().manual_seed(seed))
    for name, v in zip(leap.joint_names, q[0].tolist()):
        d.qpos[m.joint(name).qposadr[0]] = v
    mujoco.mj_kinematics(m, d)
    palm = m.body("palm").id
    Rp, tp = d.xmat[palm].reshape(3, 3), d.xpos[palm]
    T = leap.link_transforms_base(q)[0].double().numpy()
    for body, link in BODY_TO_LINK.items():
        b = m.body(body).id
        R, t = Rp.T @ d.xmat[b].reshape(3, 3), Rp.T @ (d.xpos[b] - tp)
        Tl = T[leap.link_names.index(link)]
        assert np.abs(t - Tl[:3, 3]).max() < 2e-4, f"{body}/{link}"
        assert np.abs(R - Tl[:3, :3]).max() < 1e-3, f"{body}/{link}"
    tips = leap.fingertips_base(q)[0].double().numpy()
    for i, finger in enumerate(leap.fingers):
        body = {"index": "if_ds", "middle": "mf_ds", "ring": "rf_ds", "thumb": "th_ds"}[finger]
        b = m.body(body).id
        p = Rp.T @ (d.xmat[b].reshape(3, 3) @ np.array(leap.annotation.fingers[finger].tip_point) + d.xpos[b] - tp)
        assert np.abs(p - tips[i]).max() < 5e-4, finger


def test_actuator_order_matches_the_menagerie_model(leap):
    pytest.importorskip("envpool_assets_mujoco_large")
    mujoco = pytest.importorskip("mujoco")
    from omnidex_plugins.hands.leap.hifi import menagerie_leap_dir

    m = mujoco.MjModel.from_xml_path(str(menagerie_leap_dir() / "right_hand.xml"))
    assert [m.joint(m.actuator_trnid[i, 0]).name for i in range(m.nu)] == list(leap.joint_names)
    ours = leap.assets()
    mine = mujoco.MjModel.from_xml_path(str(ours.mjcf))
    assert [mine.actuator(i).name for i in range(mine.nu)] == [m.actuator(i).name for i in range(m.nu)]
