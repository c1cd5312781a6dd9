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

:func:`disturbance_forces` solves the same kind of problem for the fc test's six 1 N pushes at the centre of mass
(forces in the cones, normal part in [0, a_max], cancelling each push); its residual is the ``resist`` energy term.

The squeeze state (``states.py``) presses with these forces, so the PD targets push the object into equilibrium;
the optimiser's ``wrench`` term is the residual at the optimal forces (envelope theorem: forces held fixed, the
gradient moves the contact points).
"""

from __future__ import annotations

import torch
from torch import Tensor

__all__ = ["cone_balanced_forces", "wrench_residual", "project_cone", "disturbance_forces", "push_residual",
           "DISTURBANCES"]

#: The six unit disturbance forces of the fc protocol (+x, -x, +y, -y, +z, -z), applied at the centre of mass.
DISTURBANCES = ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0),
                (0.0, 0.0, -1.0))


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
    cap = mu * a_final
    t_final = torch.where(tn_new > cap, t_new / tn_new.clamp_min(1e-12) * cap, t_new)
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

    def masked(x: Tensor) -> Tensor:  # without a mask every factor is 1 (x * 1 == x exactly): skip the kernel
        return x if mask is None else x * m

    f = masked(axis if init is None else project_cone(init, axis, mu, 1.0))
    y, f_prev = f, f
    for it in range(iters):
        F = masked(y).sum(1, keepdim=True)
        T = torch.linalg.cross(rel, y, dim=-1).sum(1, keepdim=True)
        grad = masked(F + torch.linalg.cross(T.expand_as(rel), rel, dim=-1))
        f_new = masked(project_cone(y - step * grad, axis, mu, 1.0))
        y = f_new + (it / (it + 3)) * (f_new - f_prev)
        f_prev = f_new
    f = f_prev
    w = wrench_residual(points * m + o * (1 - m), f, o[:, 0], length)
    a_sum = (f * axis).sum(-1).sum(-1).clamp_min(1e-9)
    return f, w.square().sum(-1) / a_sum.square()


def _project_bounded(f: Tensor, axis: Tensor, mu: float, a_max: float) -> Tensor:
    f = project_cone(f, axis, mu, 0.0)
    a = (f * axis).sum(-1, keepdim=True)
    return torch.where(a > a_max, f * (a_max / a.clamp_min(1e-12)), f)


@torch.no_grad()
def disturbance_forces(points: Tensor, normals: Tensor, com: Tensor, mu: float = 0.5, force: float = 1.0,
                       a_max: float = 16.0, iters: int = 200, length: float = 0.05, init: Tensor | None = None
                       ) -> tuple[Tensor, Tensor]:
    """Contact forces that resist each of the protocol's six disturbances, and how well they can.

    For every direction u of :data:`DISTURBANCES`, forces ``f_k`` inside the friction cones (normal part in
    ``[0, a_max]`` N) that cancel ``force * u`` applied at ``com`` (object frame):

        minimise  |sum_k f_k + F u|^2 + |sum_k (p_k - o) x f_k / L + (com - o) x F u / L|^2

    points (B, K, 3), OUTWARD normals (B, K, 3), com (3,) or (B, 3). Returns the forces (B, 6, K, 3) and the
    residual per direction (B, 6) divided by ``force^2`` (0: the contacts can hold that push; 1: as if they were
    not there). A two-finger pinch whose axis misses the centre of mass cannot cancel the torque about its axis;
    a balanced wrap resists every direction. ``init`` warm-starts from earlier forces."""
    B, K, _ = points.shape
    D = len(DISTURBANCES)
    dirs = torch.tensor(DISTURBANCES, dtype=points.dtype, device=points.device)
    axis = -torch.nn.functional.normalize(normals, dim=-1)[:, None].expand(B, D, K, 3)
    o = points.mean(1)
    com = com.to(points)
    com = com.expand(B, 3) if com.dim() == 1 else com
    rel = ((points - o[:, None]) / length)[:, None].expand(B, D, K, 3)
    F = force * dirs[None].expand(B, D, 3)
    T = torch.linalg.cross(((com - o) / length)[:, None].expand(B, D, 3), F, dim=-1)
    lip = (K * (1 + rel.square().sum(-1).amax(-1)))[..., None, None].clamp_min(1.0)
    f = torch.zeros_like(axis) if init is None else _project_bounded(init, axis, mu, a_max)
    y, f_prev = f, f
    for it in range(iters):
        Fn = y.sum(2) + F
        Tn = torch.linalg.cross(rel, y, dim=-1).sum(2) + T
        grad = Fn[:, :, None] + torch.linalg.cross(Tn[:, :, None].expand_as(rel), rel, dim=-1)
        f_new = _project_bounded(y - grad / lip, axis, mu, a_max)
        y = f_new + (it / (it + 3)) * (f_new - f_prev)
        f_prev = f_new
    return f_prev, push_residual(points, f_prev, com, force, length)


def push_residual(points: Tensor, forces: Tensor, com: Tensor, force: float = 1.0, length: float = 0.05) -> Tensor:
    """What the contact forces (B, 6, K, 3) at points (B, K, 3) leave uncancelled of each of the six pushes of
    ``force`` N at ``com`` ((3,) or (B, 3)): |net force|^2 + |net torque / L|^2 per direction (B, 6), / force^2
    (torques about the contacts' mean, as in :func:`disturbance_forces`)."""
    dirs = force * torch.tensor(DISTURBANCES, dtype=points.dtype, device=points.device)
    o = points.mean(1, keepdim=True)
    com = com.to(points)
    com = com.expand(points.shape[0], 3) if com.dim() == 1 else com
    rel = ((points - o) / length)[:, None].expand_as(forces)
    push_torque = torch.linalg.cross(((com - o[:, 0]) / length)[:, None].expand(-1, len(DISTURBANCES), 3),
                                     dirs[None].expand(points.shape[0], -1, -1), dim=-1)
    Fn = forces.sum(2) + dirs[None]
    Tn = torch.linalg.cross(rel, forces, dim=-1).sum(2) + push_torque
    return (Fn.square().sum(-1) + Tn.square().sum(-1)) / (force * force)
