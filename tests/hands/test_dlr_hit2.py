"""DLR/HIT Hand II: the authored URDF against the reference kinematics, and the 1:1 distal coupling everywhere.

The reference is ``reference/hands/dlr_hit_ii_kinematics.json`` (HIT parameter sheet / hithand URDF). Its
``*_in_base_at_q0`` tables are copied below as facts; the FK here is an independent product-of-exponentials over
those tables (joint axes and points at q = 0), not the URDF's chain of origins.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import torch

from omnidex_core.plugins import discover

FINGERS = ("thumb", "index", "middle", "ring", "little")

# Reference tables (metres): joint origins of J0..J3 and the fingertip at q = 0 in base_link_hithand, the J0
# (abduction) axis and the shared J1..J3 (flexion) axis at q = 0.
REF = {
    "thumb": dict(origins=[[0.062176, 0.044373, 0.078735], [0.062176, 0.044373, 0.078735],
                           [0.085774, 0.054667, 0.127337], [0.0965, 0.059347, 0.149429]],
                  abd=[-0.699871, -0.549587, 0.456217], flex=[0.57105, -0.814198, -0.104808],
                  tip=[0.107226, 0.064026, 0.171521]),
    "index": dict(origins=[[-0.00253, 0.0368, 0.107784], [-0.00253, 0.0368, 0.107784],
                           [-0.00253, 0.0368, 0.162784], [-0.00253, 0.0368, 0.187784]],
                  abd=[0.996195, -0.087156, 0.0], flex=[0.087152, 0.996195, 0.0],
                  tip=[-0.00253, 0.0368, 0.212784]),
    "middle": dict(origins=[[-0.0037, 0.01, 0.117784], [-0.0037, 0.01, 0.117784],
                            [-0.0037, 0.01, 0.172784], [-0.0037, 0.01, 0.197784]],
                   abd=[1.0, 0.0, 0.0], flex=[-3e-06, 1.0, 0.0],
                   tip=[-0.0037, 0.01, 0.222784]),
    "ring": dict(origins=[[0.0, -0.0168, 0.112584], [0.0, -0.0168, 0.112584],
                          [0.0, -0.0168, 0.167584], [0.0, -0.0168, 0.192584]],
                 abd=[0.996195, 0.087156, 0.0], flex=[-0.08716, 0.996194, 0.0],
                 tip=[0.0, -0.0168, 0.217584]),
    "little": dict(origins=[[0.000972, -0.043396, 0.093584], [0.000972, -0.043396, 0.093584],
                            [0.000972, -0.043396, 0.148584], [0.000972, -0.043396, 0.173584]],
                   abd=[0.984808, 0.173648, 0.0], flex=[-0.173652, 0.984807, 0.0],
                   tip=[0.000972, -0.043396, 0.198584]),
}
# Reference limits (rad): J0 +-15 deg, J1 [0, 85 deg], J2 = J3 [0, 65 deg] (URDF lower limit 0, sheet 5 deg).
REF_LIMITS = {0: (-0.261799, 0.261799), 1: (0.0, 1.48353), 2: (0.0, 1.13446)}

# Test joint vectors, per finger (J0, J1, J2); J3 = J2.
Q_A = [(0.2, 0.3, 0.5), (-0.1, 0.7, 0.2), (0.05, 1.2, 0.9), (0.15, 0.4, 1.1), (-0.25, 0.9, 0.6)]
Q_B = [(-0.26, 1.48, 1.13), (0.26, 0.05, 1.0), (-0.2, 0.5, 0.01), (0.0, 1.4, 0.3), (0.1, 0.2, 0.8)]


# -- independent reference FK: product of exponentials over the q = 0 tables -----------------------------------
def _screw(axis, point, angle) -> np.ndarray:
    """4x4 rigid motion: rotation by ``angle`` about the line through ``point`` along ``axis``."""
    w = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(point) - R @ np.asarray(point)
    return T


def reference_fk(finger: str, j0: float, j1: float, j2: float) -> dict[str, np.ndarray]:
    """Positions (base frame) of the J1, J2, J3 origins and the fingertip, with J3 = J2 (the coupling)."""
    r = REF[finger]
    q = (j0, j1, j2, j2)
    axes = [r["abd"], r["flex"], r["flex"], r["flex"]]
    T = np.eye(4)
    out = {}
    for k in range(4):
        if k:
            out[f"J{k}"] = (T @ np.r_[r["origins"][k], 1.0])[:3]
        T = T @ _screw(axes[k], r["origins"][k], q[k])
    out["tip"] = (T @ np.r_[r["tip"], 1.0])[:3]
    return out


def _q15(per_finger) -> torch.Tensor:
    return torch.tensor([v for f in per_finger for v in f], dtype=torch.float64)[None]


# -- fixtures -----------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def entry():
    reg = discover()
    assert reg.has("hands", "dlr_hit2"), reg.failures
    return reg.get("hands", "dlr_hit2")


@pytest.fixture(scope="module")
def hand(entry):
    return entry.create(dtype=torch.float64)


@pytest.fixture(scope="module")
def assets(hand, tmp_path_factory):
    return hand.assets(cache_dir=tmp_path_factory.mktemp("dlr_assets"))


# -- the model against the reference --------------------------------------------------------------------------------
def test_registered_through_the_builtin_entry_point(entry):
    assert entry.distribution == "omnidex"
    assert entry.plugin == "dlr_hit2"


def test_joint_structure_and_limits(hand):
    assert hand.n_dof == 15 and hand.n_joints == 20
    assert hand.fingers == FINGERS
    names = [f"Right_{f.capitalize()}_{i}" for f in FINGERS for i in range(3)]
    assert list(hand.joint_names) == names
    lo, hi = hand.lower.numpy(), hand.upper.numpy()
    for k, name in enumerate(names):
        ref_lo, ref_hi = REF_LIMITS[int(name[-1])]
        assert lo[k] == pytest.approx(ref_lo, abs=1e-6) and hi[k] == pytest.approx(ref_hi, abs=1e-6), name


def test_reference_tables_agree_with_themselves():
    """The copied tables are consistent: phalanx lengths 55/25/25 mm (the DH lengths) for every finger."""
    for f in FINGERS:
        o = np.array(REF[f]["origins"] + [REF[f]["tip"]])
        np.testing.assert_allclose(np.linalg.norm(np.diff(o, axis=0), axis=1), [0, 0.055, 0.025, 0.025], atol=2e-6)


@pytest.mark.parametrize("qname,per_finger", [("zero", [(0.0, 0.0, 0.0)] * 5), ("A", Q_A), ("B", Q_B)])
def test_fingertips_and_joint_origins_match_reference(hand, qname, per_finger):
    q = _q15(per_finger)
    tips = hand.fingertips_base(q)[0].numpy()
    T = hand.link_transforms_base(q)[0].numpy()
    li = {n: i for i, n in enumerate(hand.link_names)}
    worst = 0.0
    for k, f in enumerate(FINGERS):
        ref = reference_fk(f, *per_finger[k])
        worst = max(worst, float(np.linalg.norm(tips[k] - ref["tip"])))
        C = f.capitalize()
        for j, link in ((1, "Phaprox"), (2, "Phamed"), (3, "Phadist")):
            got = T[li[f"Right_{C}_{link}"], :3, 3]
            worst = max(worst, float(np.linalg.norm(got - ref[f"J{j}"])))
    assert worst < 0.5e-3, f"max error vs reference {worst * 1e3:.4f} mm at q={qname}"


def test_fingertip_frames_sit_on_the_reference_tip(hand):
    q = _q15(Q_A)
    T = hand.link_transforms_base(q)[0]
    li = {n: i for i, n in enumerate(hand.link_names)}
    tips = hand.fingertips_base(q)[0]
    for k, f in enumerate(FINGERS):
        torch.testing.assert_close(T[li[f"Right_{f.capitalize()}_Fingertip"], :3, 3], tips[k], atol=1e-9, rtol=0)


# -- coupling: torch --------------------------------------------------------------------------------------------------
def test_coupling_matrix_maps_15_to_20(hand):
    A = hand.coupling_matrix.numpy()
    b = hand.coupling_offset.numpy()
    assert A.shape == (20, 15) and np.all(b == 0)
    full = list(hand.meta.full_joint_names)
    dof = list(hand.joint_names)
    for jn in full:
        row = np.zeros(15)
        driver = jn[:-1] + "2" if jn.endswith("_3") else jn
        row[dof.index(driver)] = 1.0
        np.testing.assert_array_equal(A[full.index(jn)], row, err_msg=jn)
    q = hand.random_q(8, torch.Generator().manual_seed(0))
    qf = hand.expand(q)
    for f in FINGERS:
        C = f.capitalize()
        torch.testing.assert_close(qf[:, full.index(f"Right_{C}_3")], q[:, dof.index(f"Right_{C}_2")])


def test_middle_joint_drives_the_distal_joint_in_torch_fk(hand):
    """Moving only J2 moves the fingertip as if J3 moved with it (the reference with J3 = J2), and the
    gradient of the tip w.r.t. J2 carries both joints' contributions."""
    dof = list(hand.joint_names)
    q = torch.zeros(1, 15, dtype=torch.float64)
    q[0, dof.index("Right_Index_2")] = 0.7
    q.requires_grad_(True)
    tip = hand.fingertips_base(q)[0, 1]
    np.testing.assert_allclose(tip.detach().numpy(), reference_fk("index", 0, 0, 0.7)["tip"], atol=1e-6)
    (g,) = torch.autograd.grad(tip.sum(), q)
    eps = 1e-6
    fd = (reference_fk("index", 0, 0, 0.7 + eps)["tip"] - reference_fk("index", 0, 0, 0.7 - eps)["tip"]).sum() / (2 * eps)
    assert g[0, dof.index("Right_Index_2")].item() == pytest.approx(fd, rel=1e-5)


# -- coupling: generated simulator assets ---------------------------------------------------------------------------
def test_generated_urdfs_carry_the_mimic_tags(assets):
    for path in {assets.urdf, assets.collision_urdf}:
        root = ET.parse(path).getroot()
        mimic = {j.get("name"): j.find("mimic") for j in root.iter("joint")}
        for f in FINGERS:
            C = f.capitalize()
            m = mimic[f"Right_{C}_3"]
            assert m is not None, f"{path}: Right_{C}_3 lost its <mimic>"
            assert m.get("joint") == f"Right_{C}_2" and float(m.get("multiplier", 1)) == 1.0
            assert float(m.get("offset", 0)) == 0.0
            assert mimic[f"Right_{C}_2"] is None


def test_mjcf_distal_joint_follows_middle_joint(hand, assets):
    """In MuJoCo only J0..J2 have actuators; driving each J2 to a target moves J3 with it, 1:1."""
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_path(str(assets.mjcf))
    data = mujoco.MjData(model)
    assert model.nu == 15
    act_joints = [model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu)]
    assert act_joints == list(hand.joint_names)
    model.opt.gravity[:] = 0
    targets = {f: 0.3 + 0.15 * k for k, f in enumerate(FINGERS)}
    for k, f in enumerate(FINGERS):
        data.ctrl[act_joints.index(f"Right_{f.capitalize()}_2")] = targets[f]
        data.ctrl[act_joints.index(f"Right_{f.capitalize()}_1")] = 0.2
    for _ in range(int(1.5 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    for f in FINGERS:
        C = f.capitalize()
        q2 = data.qpos[model.joint(f"Right_{C}_2").qposadr[0]]
        q3 = data.qpos[model.joint(f"Right_{C}_3").qposadr[0]]
        assert q2 == pytest.approx(targets[f], abs=0.02), f
        assert q3 == pytest.approx(q2, abs=2e-3), f


def test_canonical_poses_free_of_self_contact_and_match_torch(hand, assets):
    """The four canonical poses (MJCF keyframes) have no hand-hand contact, and MuJoCo puts the fingertip
    sites where the torch model puts the fingertips."""
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_path(str(assets.mjcf))
    data = mujoco.MjData(model)
    for name in ("open", "pad_pregrasp", "side_pregrasp", "power_pregrasp"):
        mujoco.mj_resetDataKeyframe(model, data, model.key(name).id)
        mujoco.mj_forward(model, data)
        pairs = [(model.body(model.geom_bodyid[c.geom1]).name, model.body(model.geom_bodyid[c.geom2]).name)
                 for c in data.contact[:data.ncon]]
        assert not pairs, f"{name}: self-contact {pairs}"
        tips = hand.fingertips_base(hand.pose(name)[None])[0].numpy()
        sites = np.array([data.site_xpos[model.site(s).id] for s in assets.tip_sites])
        np.testing.assert_allclose(sites, tips, atol=1e-6, err_msg=name)


def test_pd_actuators_close_from_open_to_each_pose(assets):
    """Under gravity, the annotation's PD gains (within the URDF effort limits) bring the hand from open to every
    canonical pose: within 0.03 rad after 1 s, at rest, with no self-contact on the way."""
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_path(str(assets.mjcf))
    data = mujoco.MjData(model)
    for k in range(model.nkey):
        mujoco.mj_resetDataKeyframe(model, data, model.key("open").id)
        data.ctrl[:] = model.key_ctrl[k]
        touched = 0
        for _ in range(int(1.0 / model.opt.timestep)):
            mujoco.mj_step(model, data)
            touched = max(touched, data.ncon)
        name = model.key(k).name
        assert np.abs(data.qpos - model.key_qpos[k]).max() < 0.03, name
        assert np.abs(data.qvel).max() < 1e-2, name
        assert touched == 0, f"{name}: self-contact while closing"
