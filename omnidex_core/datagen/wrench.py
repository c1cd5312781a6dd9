"""Contact forces inside friction cones that hold an object in equilibrium (batched, torch).

    f, residual = cone_balanced_forces(points, normals, mu=0.5)     # f (B, K, 3) on the object, residual (B,)

Given K contacts at ``points`` with OUTWARD object normals, find forces ``f_k`` (applied by the hand on the
object) with

    minimise  |sum_k f_k|^2 + |sum_k (p_k - o) x f_k / L|^2      (net force and torque, torque per length L)
    s.t.      a_k = f_k . (-n_k) >= 1,   |f_k - a_k (-n_k)| <= mu a_k   (every contact presses, inside its cone)

a convex problem solved by accelerated projected gradient descent (a fixed number of iterations, batched). The
residual is the optimal objective divided by ``(sum_k a_k)^2``: 0 when the contacts can squeeze the object without
pushing it anywhere, ~1 when every contact pushes the same way. Unlike the frictionless ``||G c||^2`` (``dfc.py``)
it lets tangential friction balance contacts whose normals do not oppose exactly (a tripod on a cone, a wrap
with the palm), and it is scale free in the number of contacts.

The squeeze state (``states.py``) presses with these forces, so the PD targets push the object into equilibrium;
the optimiser's ``wrench`` term is the residual at the optimal forces (envelope theorem: forces held fixed, the
gradient moves the contact points).
"""

from __future__ import annotations

import torch
from torch import Tensor

__all__ = ["cone_balanced_forces", "wrench_residual", "project_cone"]


def project_cone(f: Tensor, axis: Tensor, mu: float, a_min: float) -> Tensor:
    """Project forces (..., 3) onto {a = f . axis >= a_min, |f - a axis| <= mu a} (axis: unit (..., 3)).

    Exact Euclidean projection onto the cone first, then the normal component raised to ``a_min`` with the
    tangential part clipped to the cone there (the set is convex; the composition is a close, cheap surrogate)."""
    a = (f * axis).sum(-1, keepdim=True)
    t = f - a * axis
    tn = t.norm(dim=-1, keepdim=True).clamp_min(1e-12)
    inside = tn <= mu * a
    # onto the cone's surface: a' = (a + mu |t|) / (1 + mu^2)
    a_s = ((a + mu * tn) / (1 + mu * mu)).clamp_min(0.0)
    a_new = torch.where(inside, a, a_s)
    t_new = torch.where(inside, t, t / tn * (mu * a_s))
    a_final = a_new.clamp_min(a_min)
    tn_new = t_new.norm(dim=-1, keepdim=True)
    t_final = torch.where(tn_new > mu * a_final, t_new / tn_new.clamp_min(1e-12) * (mu * a_final), t_new)
    return a_final * axis + t_final


def wrench_residual(points: Tensor, forces: Tensor, center: Tensor | None = None, length: float = 0.05) -> Tensor:
    """Net wrench (..., 6) of forces (..., K, 3) at points (..., K, 3): sum f, sum (p - o) x f / length."""
    o = points.mean(-2, keepdim=True) if center is None else center.unsqueeze(-2)
    rel = (points - o) / length
    return torch.cat([forces.sum(-2), torch.linalg.cross(rel, forces, dim=-1).sum(-2)], -1)


@torch.no_grad()
def cone_balanced_forces(points: Tensor, normals: Tensor, mu: float = 0.5, iters: int = 100,
                         length: float = 0.05, mask: Tensor | None = None, init: Tensor | None = None
                         ) -> tuple[Tensor, Tensor]:
    """Equilibrium contact forces (B, K, 3) (normal components >= 1, inside cones of friction ``mu``) and the
    relative residual (B,) (see module doc). ``normals``: outward object normals (B, K, 3); ``mask`` (B, K) bool:
    contacts that take part (the others get zero force); ``init`` (B, K, 3): a warm start (e.g. the previous
    optimiser step's forces, then a few iterations suffice)."""
    B, K, _ = points.shape
    axis = -torch.nn.functional.normalize(normals, dim=-1)
    m = torch.ones(B, K, 1, dtype=points.dtype, device=points.device) if mask is None \
        else mask.to(points.dtype)[..., None]
    o = (points * m).sum(1, keepdim=True) / m.sum(1, keepdim=True).clamp_min(1)
    rel = (points - o) / length * m
    lip = (m.sum(1)[:, 0] * (1 + rel.square().sum(-1).amax(-1))).clamp_min(1.0)  # bound of ||W^T W||
    step = (1.0 / lip)[:, None, None]
    f = (axis if init is None else project_cone(init, axis, mu, 1.0)) * m
    y, f_prev = f, f
    for it in range(iters):
        F = (y * m).sum(1, keepdim=True)
        T = torch.linalg.cross(rel, y, dim=-1).sum(1, keepdim=True)
        grad = (F + torch.linalg.cross(T.expand_as(rel), rel, dim=-1)) * m
        f_new = project_cone(y - step * grad, axis, mu, 1.0) * m
        y = f_new + (it / (it + 3)) * (f_new - f_prev)
        f_prev = f_new
    f = f_prev
    w = wrench_residual(points * m + o * (1 - m), f, o[:, 0], length)
    a_sum = (f * axis).sum(-1).sum(-1).clamp_min(1e-9)
    return f, w.square().sum(-1) / a_sum.square()
