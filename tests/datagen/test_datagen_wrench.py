"""Equilibrium contact forces in friction cones (wrench.py), the optimiser's wrench term, the surface margin and
the exact object-into-hand ranking: known answers on small cases."""

from __future__ import annotations

import math

import pytest
import torch

from optim_scenes import palm_at

from omnidex_core.datagen.energies import (disturbance_resistance, object_sdf, penetration_hand_into_object,
                                           penetration_object_into_hand, wrench_balance)
from omnidex_core.datagen.optimize import nearest_object_points, object_geometry
from omnidex_core.datagen.wrench import DISTURBANCES, cone_balanced_forces, disturbance_forces, project_cone


def _ring(tilt_deg: float, n: int = 3, r: float = 0.02):
    """n contacts on a circle whose outward normals tilt ``tilt_deg`` downwards (a cone-shaped surface)."""
    t = math.radians(tilt_deg)
    p = [[r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), 0.0] for k in range(n)]
    nrm = [[math.cos(t) * x / r, math.cos(t) * y / r, -math.sin(t)] for x, y, _ in p]
    return torch.tensor([p]), torch.tensor([nrm])


def test_antipodal_pair_balances_and_one_sided_contacts_do_not():
    p = torch.tensor([[[0.03, 0.0, 0.0], [-0.03, 0.0, 0.0]]])
    n = torch.tensor([[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]])
    f, res = cone_balanced_forces(p, n)
    assert res.item() < 1e-8
    assert torch.allclose(f.sum(1), torch.zeros(1, 3), atol=1e-6)
    one_side = torch.tensor([[[0.03, 0.0, 0.0], [0.03, 0.02, 0.0], [0.03, -0.02, 0.0]]])
    assert cone_balanced_forces(one_side, torch.tensor([[[1.0, 0.0, 0.0]] * 3]))[1].item() > 0.9


@pytest.mark.parametrize("tilt, balanced", [(0, True), (20, True), (35, False), (60, False)])
def test_friction_balances_a_tripod_on_a_cone_only_inside_the_cone(tilt, balanced):
    p, n = _ring(tilt)  # friction 0.5: cone half-angle 26.6 deg
    f, res = cone_balanced_forces(p, n, mu=0.5)
    assert (res.item() < 1e-6) == balanced
    a = (f * -n).sum(-1)
    tangential = (f + a[..., None] * n).norm(dim=-1)
    assert (a >= 1 - 1e-5).all() and (tangential <= 0.5 * a + 1e-5).all()  # every contact presses, in its cone


def test_cone_projection_keeps_forces_inside_and_leaves_inside_forces_alone():
    axis = torch.tensor([[0.0, 0.0, 1.0]])
    inside = torch.tensor([[0.1, 0.0, 2.0]])
    assert torch.allclose(project_cone(inside, axis, 0.5, 1.0), inside)
    out = project_cone(torch.tensor([[3.0, 0.0, 1.0]]), axis, 0.5, 1.0)
    assert out[0, 2] >= 1 - 1e-6 and out[0, 0] <= 0.5 * out[0, 2] + 1e-6


def test_wrench_term_gradient_turns_contacts_towards_equilibrium(box):
    geom = object_geometry(box, 0)
    # two contacts on adjacent faces of the box: their normals cannot balance
    pts = torch.tensor([[[0.0, 0.0, box.bounds[1][2]], [box.bounds[1][0], 0.0, 0.0]]], requires_grad=True)
    _, n = object_sdf(geom.sdf, pts, normals_differentiable=True)
    before = wrench_balance(pts, n)
    assert before.item() > 0.1
    before.sum().backward()
    assert pts.grad is not None and torch.isfinite(pts.grad).all() and pts.grad.abs().sum() > 0
    with torch.no_grad():  # a 1 mm step down the gradient lowers the residual
        moved = pts - 0.001 * pts.grad / pts.grad.norm()
        assert wrench_balance(moved, object_sdf(geom.sdf, moved)[1]).item() < before.item()


def test_pinch_through_the_centre_of_mass_resists_every_push_and_one_beside_it_does_not():
    p = torch.tensor([[[0.03, 0.0, 0.0], [-0.03, 0.0, 0.0]]], dtype=torch.float64)
    n = torch.tensor([[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]], dtype=torch.float64)
    f, res = disturbance_forces(p, n, torch.zeros(3, dtype=torch.float64))
    assert res.shape == (1, len(DISTURBANCES)) and res.max().item() < 1e-8
    a = (f * -n[:, None]).sum(-1)  # the forces stay inside the friction cones
    assert (a >= -1e-9).all() and ((f + a[..., None] * n[:, None]).norm(dim=-1) <= 0.5 * a + 1e-9).all()
    # centre of mass 4 cm off the pinch axis: a push along z turns the object about the axis (no torsion here)
    _, res = disturbance_forces(p, n, torch.tensor([0.0, 0.04, 0.0], dtype=torch.float64))
    assert res[0, :4].max().item() < 1e-8 and res[0, 4:].min().item() > 0.5
    # one contact pushes but cannot pull
    _, res = disturbance_forces(p[:, :1], n[:, :1], torch.zeros(3, dtype=torch.float64))
    assert res[0, 0].item() < 1e-8 and res[0, 1].item() > 0.99


def test_resistance_term_gradient_moves_a_pinch_towards_the_centre_of_mass():
    pts = torch.tensor([[[0.03, 0.02, 0.0], [-0.03, 0.02, 0.0]]], dtype=torch.float64, requires_grad=True)
    n = torch.tensor([[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]], dtype=torch.float64)
    com = torch.zeros(3, dtype=torch.float64)
    before = disturbance_resistance(pts, n, com)
    before.sum().backward()
    assert pts.grad[0, :, 1].min().item() > 0  # descending moves both contacts towards y = 0
    with torch.no_grad():
        assert disturbance_resistance(pts - 0.005 * pts.grad / pts.grad.norm(), n, com).item() < before.item()


def test_margin_counts_contacts_closer_than_it_as_penetration(leap, box):
    geom = object_geometry(box, 2048)
    st = palm_at(leap, [0.0, 0.0, float(box.bounds[1][2]) + 0.0008])  # palm 0.8 mm above the top
    assert penetration_hand_into_object(st, geom.sdf, reduce="max").item() == 0.0
    assert penetration_hand_into_object(st, geom.sdf, reduce="max", margin=0.001).item() > 0.0
    assert penetration_object_into_hand(st, leap, geom.points, reduce="max", margin=0.002).item() > 0.0


def test_nearest_object_points_are_the_exact_nearest(leap, box):
    geom = object_geometry(box, 4096)
    q = leap.pose("open")[None]
    palm = leap.palm_frame(leap.forward(None, None, q))[0]
    pos = -palm + torch.tensor([[0.0, 0.0, float(box.bounds[1][2]) - 0.002]])  # palm 2 mm into the top
    near = nearest_object_points(leap, geom.points, pos, torch.eye(3)[None], q, 16, chunk=1000)
    st = leap.forward(pos, torch.eye(3)[None], q, with_surface=False)
    d_all = leap.signed_distance(st, geom.points[None])[0]
    d_near = leap.signed_distance(st, near)[0]
    assert torch.allclose(d_near.sort().values, d_all.sort().values[:16], atol=1e-7)
    assert d_near.min().item() < -0.001  # the penetrating samples are found
