"""The contract every registered hand must meet (built-in, DLR-HIT II, third-party ones alike).

Parametrized at collection time over ``registry().names("hands")``; a hand whose optional dependencies are
missing is skipped with the registry's reason.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch

from omnidex_core.hands import HAND_REGION_KINDS, REQUIRED_POSES, HandModel, dump_annotation, parse_annotation
from omnidex_core.hands.geometry import signed_distance_np
from omnidex_core.hands.rotation import matrix_to_rot6d, rot6d_to_matrix
from omnidex_core.plugins import registry

HANDS = registry().names("hands")
_built: dict[str, HandModel] = {}


@pytest.fixture(params=HANDS, scope="module")
def hand(request) -> HandModel:
    name = request.param
    entry = registry().get("hands", name)
    if not entry.available:
        pytest.skip(entry.reason)
    if name not in _built:
        _built[name] = registry().create("hands", name)
    return _built[name]


def _random_pose(hand, B, seed):
    g = torch.Generator().manual_seed(seed)
    q = hand.random_q(B, g)
    pos = torch.randn(B, 3, generator=g) * 0.1
    r6 = torch.randn(B, 6, generator=g)
    return pos, r6, q


def test_registry_lists_built_in_hands():
    assert {"leap", "dlr_hit2"} <= set(HANDS)


def test_is_a_hand_model(hand):
    assert isinstance(hand, HandModel)
    assert hand.n_dof == len(hand.joint_names) and hand.n_joints >= hand.n_dof
    assert len(hand.fingers) >= 2
    assert all(len(hand.meta.finger_links[f]) >= 1 for f in hand.fingers)


def test_fk_shapes(hand):
    B = 3
    st = hand.forward(*_random_pose(hand, B, 0))
    L, F, R = len(hand.link_names), len(hand.fingers), st.contact_points.shape[1]
    assert st.link_transforms.shape == (B, L, 4, 4)
    assert st.fingertips.shape == (B, F, 3)
    assert st.contact_points.shape == st.contact_normals.shape == (B, R, 3) and R > 0
    for ids in (st.contact_region, st.contact_finger, st.contact_link, st.contact_kind):
        assert ids.shape == (R,) and ids.dtype == torch.long
    assert st.surface_points.shape[0] == B and st.surface_points.shape[1] == st.surface_link.shape[0] > 0
    assert st.sphere_centers.shape == (B, st.sphere_radii.shape[0], 3)
    assert st.q_full.shape == (B, hand.n_joints)
    assert set(st.contact_kind.tolist()) <= set(range(len(HAND_REGION_KINDS)))
    assert int(st.contact_finger.max()) < F
    # Rotation matrices and 6-D give the same result; 6-D round-trips.
    pos, r6, q = _random_pose(hand, B, 1)
    R_ = rot6d_to_matrix(r6)
    assert torch.allclose(rot6d_to_matrix(matrix_to_rot6d(R_)), R_, atol=1e-6)
    a = hand.forward(pos, r6, q, with_surface=False).fingertips
    b = hand.forward(pos, R_, q, with_surface=False).fingertips
    assert torch.allclose(a, b, atol=1e-6)


def test_world_pose_is_a_rigid_transform_of_the_base_frame(hand):
    pos, r6, q = _random_pose(hand, 2, 2)
    world = hand.forward(pos, r6, q)
    base = hand.forward(None, None, q)
    R = rot6d_to_matrix(r6)
    expect = torch.einsum("bij,bpj->bpi", R, base.surface_points) + pos[:, None]
    assert torch.allclose(world.surface_points, expect, atol=1e-5)
    expect_n = torch.einsum("bij,bpj->bpi", R, base.contact_normals)
    assert torch.allclose(world.contact_normals, expect_n, atol=1e-5)


def test_gradients_finite_within_limits(hand):
    pos, r6, q = _random_pose(hand, 16, 3)
    # Include the limits themselves.
    q = torch.cat([q, hand.lower[None], hand.upper[None]])
    pos, r6 = torch.cat([pos, torch.zeros(2, 3)]), torch.cat([r6, torch.tensor([[1.0, 0, 0, 0, 1, 0]] * 2)])
    for t in (pos, r6, q):
        t.requires_grad_(True)
    st = hand.forward(pos, r6, q)
    loss = (st.surface_points.square().sum() + st.fingertips.square().sum() + st.contact_points.sum()
            + st.contact_normals.sum() + st.sphere_centers.sum() + st.link_transforms.sum())
    loss.backward()
    for t in (pos, r6, q):
        assert t.grad is not None and torch.isfinite(t.grad).all()
    assert q.grad.abs().sum() > 0


def test_fingertip_gradient_matches_finite_differences(hand):
    h64 = copy.deepcopy(hand).to(dtype=torch.float64)
    g = torch.Generator().manual_seed(4)
    q = h64.lower + (0.1 + 0.8 * torch.rand(1, h64.n_dof, generator=g, dtype=torch.float64)) * (h64.upper - h64.lower)
    pos = torch.tensor([[0.01, -0.02, 0.03]], dtype=torch.float64, requires_grad=True)
    r6 = torch.tensor([[0.9, 0.1, 0.2, -0.1, 1.0, 0.3]], dtype=torch.float64, requires_grad=True)
    q.requires_grad_(True)
    w = torch.randn(len(h64.fingers), 3, generator=g, dtype=torch.float64)

    def f(pos, r6, q):
        return (h64.forward(pos, r6, q, with_surface=False).fingertips[0] * w).sum()

    f(pos, r6, q).backward()
    eps = 1e-6
    args = [pos.detach(), r6.detach(), q.detach()]
    for k, t in enumerate((pos, r6, q)):
        num = torch.zeros_like(t)
        for i in range(t.shape[1]):
            d = torch.zeros_like(t)
            d[0, i] = eps
            plus, minus = list(args), list(args)
            plus[k], minus[k] = args[k] + d, args[k] - d
            num[0, i] = (f(*plus) - f(*minus)) / (2 * eps)
        assert torch.allclose(t.grad, num, atol=1e-6, rtol=1e-5), (k, t.grad, num)


def test_couplings_respected(hand):
    q = hand.random_q(8, torch.Generator().manual_seed(5))
    full = hand.expand(q)
    names = list(hand.meta.full_joint_names)
    for jn in hand.joint_names:
        assert torch.allclose(full[:, names.index(jn)], q[:, list(hand.joint_names).index(jn)])
    for jn, (drv, mult, off) in hand.meta.couplings.items():
        assert torch.allclose(full[:, names.index(jn)], mult * full[:, names.index(drv)] + off, atol=1e-6)


def test_coupled_joints_stay_in_their_own_limits(hand):
    limits = hand.description.joint_limits()
    full = hand.expand(torch.stack([hand.lower, hand.upper]))
    for k, jn in enumerate(hand.meta.full_joint_names):
        lo, hi = limits[jn]
        assert (full[:, k] >= lo - 1e-5).all() and (full[:, k] <= hi + 1e-5).all(), jn


def _to_link(st, b, link, pts):
    T = st.link(link)[b].double().numpy()
    return (pts - T[:3, 3]) @ T[:3, :3]


def test_contact_regions_on_the_surface_with_outward_unit_normals(hand):
    st = hand.forward(*_random_pose(hand, 1, 6), with_surface=False)
    n = st.contact_normals[0].double()
    assert torch.allclose(n.norm(dim=-1), torch.ones(len(n), dtype=torch.float64), atol=1e-5)
    urdf = hand.description.urdf
    for reg in hand.meta.regions:
        geoms = urdf.links[reg.link].collisions
        if not geoms:
            pytest.fail(f"region {reg.name} is on link {reg.link} which has no collision geometry")
        p = st.contact_points[0, reg.start:reg.stop].double().numpy()
        nn = st.contact_normals[0, reg.start:reg.stop].double().numpy()
        p_l = _to_link(st, 0, reg.link, p)
        n_l = _to_link(st, 0, reg.link, p + nn) - p_l
        on = np.abs(signed_distance_np(geoms, p_l))
        assert on.max() < 1e-3, f"{reg.name}: {on.max() * 1000:.2f} mm off the collision surface"
        out = signed_distance_np(geoms, p_l + 2e-3 * n_l)
        assert (out > 1e-3).all(), f"{reg.name}: a normal does not point out of {reg.link}"


def test_surface_points_on_the_collision_surface(hand):
    st = hand.forward(*_random_pose(hand, 1, 7))
    urdf = hand.description.urdf
    names = hand.link_names
    for li in torch.unique(st.surface_link).tolist():
        m = (st.surface_link == li)
        geoms = urdf.links[names[li]].collisions
        if any(g.kind == "mesh" for g in geoms):
            continue  # faceted meshes: checked by the primitives of the built-in hands
        p_l = _to_link(st, 0, names[li], st.surface_points[0, m].double().numpy())
        assert np.abs(signed_distance_np(geoms, p_l)).max() < 1e-4, names[li]
    # Deterministic: a second model samples the same points.
    again = HandModel(hand.description).forward(None, None, st.q, with_surface=True)
    base = hand.forward(None, None, st.q)
    assert torch.equal(again.surface_points, base.surface_points)


def test_signed_distance_of_own_surface_is_not_outside(hand):
    st = hand.forward(*_random_pose(hand, 2, 8))
    d = hand.signed_distance(st, st.surface_points)
    assert torch.isfinite(d).all()
    assert d.max() < 1e-4
    far = st.T_world_base[:, None, :3, 3] + torch.tensor([5.0, 5.0, 5.0])
    assert (hand.signed_distance(st, far) > 1.0).all()


def test_canonical_poses_within_limits(hand):
    for name in REQUIRED_POSES:
        q = hand.pose(name)
        assert q.shape == (hand.n_dof,)
        assert (q >= hand.lower - 1e-6).all() and (q <= hand.upper + 1e-6).all(), name
    assert torch.equal(hand.clamp(hand.upper[None] + 1)[0], hand.upper)


def test_annotation_round_trip(hand):
    import yaml

    ann = hand.annotation
    assert parse_annotation(dump_annotation(ann)) == ann
    assert parse_annotation(yaml.safe_load(yaml.safe_dump(dump_annotation(ann)))) == ann


def test_assets_generate_and_load(hand, tmp_path):
    a = hand.assets(tmp_path)
    assert a.mjcf.is_file() and a.collision_urdf.is_file() and a.urdf.is_file()
    assert "<visual" not in a.collision_urdf.read_text()
    assert hand.assets(tmp_path) == a  # cached
    mujoco = pytest.importorskip("mujoco")
    m = mujoco.MjModel.from_xml_path(str(a.mjcf))
    assert m.nu == hand.n_dof
    assert [m.actuator(i).name for i in range(m.nu)] == list(a.actuator_names)
    assert [m.joint(m.actuator_trnid[i, 0]).name for i in range(m.nu)] == list(hand.joint_names)
    assert m.neq == len(hand.meta.couplings)
    assert m.nkey >= len(REQUIRED_POSES)
    for i in range(m.nu):
        jn = hand.joint_names[i]
        k = list(hand.joint_names).index(jn)
        assert m.actuator_ctrlrange[i].tolist() == pytest.approx([hand.lower[k].item(), hand.upper[k].item()],
                                                                 abs=1e-5)


def test_self_collision_spheres(hand):
    st = hand.forward(None, None, hand.pose("open")[None], with_surface=False)
    assert (st.sphere_radii > 0).all() and hand.sphere_pairs.shape[0] == 2 and hand.sphere_pairs.shape[1] > 0
    assert set(torch.unique(st.sphere_link).tolist()) >= {hand.link_names.index(f) for f in
                                                          (hand.meta.finger_links[x][-1] for x in hand.fingers)}
    assert hand.self_penetration(st).item() < 1e-3  # the open hand does not collide with itself
    st = hand.forward(None, None, hand.pose("open")[None], with_surface=True)
    assert hand.surface_self_penetration(st).item() == 0.0
    assert hand.link_pairs.shape == (len(hand.link_names),) * 2 and not hand.link_pairs.diagonal().any()
    q = hand.pose("open")[None].requires_grad_(True)
    pen = hand.self_penetration(hand.forward(None, None, q, with_surface=False))
    pen.sum().backward()
    assert torch.isfinite(q.grad).all()


def test_palm_frame_is_on_the_palm_and_points_out(hand):
    st = hand.forward(None, None, hand.pose("open")[None], with_surface=False)
    centre, normal, approach = hand.palm_frame(st)
    assert abs(float((normal * approach).sum())) < 0.2, "palm normal and approach axis should be ~perpendicular"
    geoms = hand.description.urdf.links[hand.meta.palm_link].collisions
    c = _to_link(st, 0, hand.meta.palm_link, centre.double().numpy())
    n = _to_link(st, 0, hand.meta.palm_link, (centre + normal).double().numpy()) - c
    assert abs(signed_distance_np(geoms, c)[0]) < 3e-3, "palm centre should lie on the palm surface"
    assert signed_distance_np(geoms, c + 5e-3 * n)[0] > 3e-3, "palm normal should point out of the palm"


def test_link_signed_distance_is_per_link_and_its_minimum_is_the_hand_distance(hand):
    import torch

    torch.manual_seed(0)
    q = hand.pose("power_pregrasp")[None]
    st = hand.forward(None, None, q, with_surface=True)
    jitter = 0.002 * torch.randn_like(st.surface_points[:, ::7])
    pts = st.surface_points[:, ::7] + jitter
    per_link = hand.link_signed_distance(st, pts)
    assert per_link.shape == (1, pts.shape[1], len(hand.link_names))
    assert torch.allclose(per_link.amin(-1), hand.signed_distance(st, pts), atol=1e-6)
    own = per_link[0, torch.arange(pts.shape[1]), st.surface_link[::7]]
    # A jittered surface sample is no farther from its own link's surface than the jitter moved it.
    assert (own.abs() <= jitter[0].norm(dim=-1) + 1e-5).all()
