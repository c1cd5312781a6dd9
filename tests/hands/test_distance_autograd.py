"""Under autograd HandModel.signed_distance differentiates only each point's nearest shape: the same values and
gradients as the minimum over every shape, for boxes, spheres, cylinders and convex meshes, whole hand or a subset
of its links."""

from __future__ import annotations

import textwrap

import numpy as np
import torch
import trimesh
import yaml

from omnidex_core.hands import load_hand

URDF = textwrap.dedent("""\
    <?xml version="1.0"?>
    <robot name="shapes">
      <link name="base">
        <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
        <collision><geometry><box size="0.04 0.04 0.01"/></geometry></collision>
        <collision><origin xyz="0 0.03 0" rpy="0.3 0 0.2"/><geometry><mesh filename="hull.obj"/></geometry></collision>
      </link>
      <link name="f1">
        <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
        <collision><origin xyz="0 0 0.02" rpy="0 0.2 0"/><geometry><cylinder radius="0.006" length="0.04"/></geometry></collision>
        <collision><origin xyz="0 0 0.045"/><geometry><sphere radius="0.007"/></geometry></collision>
      </link>
      <link name="f2">
        <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
        <collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.012 0.04"/></geometry></collision>
      </link>
      <joint name="j1" type="revolute">
        <origin xyz="0.015 0 0.005"/><parent link="base"/><child link="f1"/><axis xyz="0 1 0"/>
        <limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>
      </joint>
      <joint name="j2" type="revolute">
        <origin xyz="-0.015 0 0.005"/><parent link="base"/><child link="f2"/><axis xyz="0 1 0"/>
        <limit lower="-1.5" upper="0.5" effort="1" velocity="1"/>
      </joint>
    </robot>
    """)

ANNOTATION = {
    "name": "shapes", "urdf": "shapes.urdf", "base_link": "base", "actuated_joints": ["j1", "j2"],
    "fingers": {"a": {"links": ["f1"], "tip_point": [0, 0, 0.05]}, "b": {"links": ["f2"], "tip_point": [0, 0, 0.04]}},
    "palm": {"link": "base", "center": [0, 0, 0.005], "normal": [0, 0, 1], "approach": [1, 0, 0]},
    "contact_regions": [{"link": "f2", "kind": "pad", "patch": {"center": [-0.005, 0, 0.02], "normal": [-1, 0, 0],
                                                                 "u": [0, 0, 1], "half_extents": [0.01, 0.003]}}],
    "poses": {"open": {}, "pad_pregrasp": {"j1": 0.3}, "side_pregrasp": [0.1, -0.1], "power_pregrasp": {}},
}


def _hand(tmp_path):
    trimesh.creation.icosahedron().apply_scale(0.012).export(tmp_path / "hull.obj")
    (tmp_path / "shapes.urdf").write_text(URDF)
    (tmp_path / "shapes.yaml").write_text(yaml.safe_dump(ANNOTATION))
    return load_hand(tmp_path / "shapes.yaml", dtype=torch.float64)


def _dense(hand, st, pts, links=None):
    """The minimum over every shape (of ``links``) with autograd through all of them."""
    per_link = hand.link_signed_distance(st, pts)
    if links is not None:
        keep = torch.tensor([n in links for n in hand.meta.link_names])
        per_link = per_link.masked_fill(~keep, float("inf"))
    return per_link.amin(-1)


def test_nearest_shape_gradient_matches_the_dense_minimum(tmp_path):
    hand = _hand(tmp_path)
    assert len(hand._t_hull_link) == 1 and set(hand._t_prim_kind.tolist()) == {0, 1, 2}
    rng = np.random.default_rng(0)
    B, N = 3, 400
    q0 = torch.tensor(rng.uniform(-0.4, 0.4, (B, 2)))
    p0 = torch.tensor(rng.uniform(-0.05, 0.06, (B, N, 3)))
    pos0 = torch.tensor(rng.uniform(-0.005, 0.005, (B, 3)))
    for links in (None, ("base", "f2"), ("f1",)):
        grads = []
        for fn in (lambda st, p: hand.signed_distance(st, p, links=links), lambda st, p: _dense(hand, st, p, links)):
            q, p, pos = q0.clone().requires_grad_(True), p0.clone().requires_grad_(True), pos0.clone().requires_grad_(True)
            st = hand.forward(pos, torch.eye(3, dtype=torch.float64).expand(B, 3, 3), q)
            d = fn(st, p)
            (d * torch.linspace(0.5, 1.5, N, dtype=torch.float64)).sum().backward()
            grads.append((d.detach(), p.grad, q.grad, pos.grad))
        with torch.no_grad():
            ref = hand.signed_distance(hand.forward(pos0, torch.eye(3, dtype=torch.float64).expand(B, 3, 3), q0), p0,
                                       links=links)
        (d_sparse, *g_sparse), (d_dense, *g_dense) = grads
        torch.testing.assert_close(d_sparse, ref, atol=1e-12, rtol=0)
        torch.testing.assert_close(d_sparse, d_dense, atol=1e-12, rtol=0)
        assert (d_sparse < 0).any() and (d_sparse > 0).any()
        for a, b in zip(g_sparse, g_dense):
            torch.testing.assert_close(a, b, atol=1e-9, rtol=1e-9)
