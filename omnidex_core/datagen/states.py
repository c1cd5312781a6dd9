"""Derive the three hand states a validator needs (pregrasp, grasp, squeeze) from optimised grasps.

* grasp: the optimised pose.
* squeeze (``squeeze_mode="cone"``, default): joint targets ``q + J^T f / kp`` with the contacts' equilibrium forces
  inside friction cones (``wrench.cone_balanced_forces``, tangential parts included), mean normal force
  ``squeeze_force``: PD control presses the object into balance.
* ``squeeze_mode="force"``: joint targets that make the PD controller press every designated
  contact into the object with a force along the inward object normal: ``f_k = -F_k n_k``, magnitudes F_k around
  ``squeeze_force`` re-balanced so that the net force and torque of the contact forces vanish (regularised least
  squares, F_k >= 0.3 F), joint torques ``tau = sum_k J_k^T f_k`` (contact Jacobian from torch autograd), and
  ``q_squeeze = q + tau / kp`` with the hand's PD stiffness: the fingers stop on the surface and press with f.
  ``squeeze_mode="depth"``: the contacts pushed ``squeeze_depth`` into the object along the normal by one
  damped-least-squares step, ``dq = J^T (J J^T + lambda I)^-1 dx`` (unbalanced forces can push light objects away).
* pregrasp: the contacts moved ``pregrasp_open`` out of the object along the normal by the same DLS step (fingers
  opened) and the wrist backed off along the palm normal by ``backoff``; where that still touches the object (hand
  samples inside the object, or object samples inside the hand's collision geometry: ``energies.hand_object_depth``)
  or makes fingers collide, the search opens the active fingers further towards the hand's "open" pose (1/4, 1/2,
  all the way) and backs off in steps of ``backoff`` up to ``max_backoff``, keeping the first clear candidate.

qpos layout (the benchmark's): wrist xyz, wrist quaternion wxyz, joints in ``hand.joint_names`` order.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from ..hands.rotation import quat_wxyz_to_rotmat, rotmat_to_quat_wxyz
from .energies import hand_object_depth, nearest_by_spheres, object_sdf, region_contacts, region_point_index
from .settings import StatesConfig
from .types import GraspBatch, OptimResult
from .wrench import cone_balanced_forces

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel, HandState
    from ..objects.asset import ObjectAsset

__all__ = ["StatesConfig", "derive_states", "rotmat_to_quat_wxyz", "quat_wxyz_to_rotmat", "to_qpos",
           "contact_step", "contact_jacobian", "balanced_forces", "force_squeeze", "cone_squeeze", "press_targets"]


def to_qpos(wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor) -> torch.Tensor:
    """(B, 3), (B, 3, 3), (B, n_dof) -> (B, 7 + n_dof) benchmark qpos."""
    return torch.cat([wrist_pos, rotmat_to_quat_wxyz(wrist_rot), q], -1)


def contact_jacobian(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                     contact_index: torch.Tensor, active: torch.Tensor) -> torch.Tensor:
    """d contact_points[contact_index] / d q[active]: (B, 3K, A) (torch autograd, vectorised over the batch)."""
    B, K = contact_index.shape
    act = active.nonzero()[:, 0]
    gidx = contact_index[..., None].expand(B, K, 3)

    def points(qa: torch.Tensor) -> torch.Tensor:
        qq = q.detach().clone()
        qq[:, act] = qa
        st = hand.forward(wrist_pos, wrist_rot, qq, with_surface=False)
        return st.contact_points.gather(1, gidx).sum(0)  # (K, 3): samples are independent

    with torch.enable_grad():
        J = torch.autograd.functional.jacobian(points, q[:, act].detach(), vectorize=True)  # (K, 3, B, A)
    return J.permute(2, 0, 1, 3).reshape(B, 3 * K, len(act))


def contact_step(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                 contact_index: torch.Tensor, dx: torch.Tensor, active: torch.Tensor, damping: float = 1e-4
                 ) -> torch.Tensor:
    """One damped-least-squares step of the active joints moving contact points ``contact_index`` (B, K) of
    ``HandState.contact_points`` by ``dx`` (B, K, 3); returns the new joints (B, n_dof), clamped to the limits."""
    B, K = contact_index.shape
    act = active.nonzero()[:, 0]
    if len(act) == 0 or K == 0:
        return q.clone()
    J = contact_jacobian(hand, wrist_pos, wrist_rot, q, contact_index, active)
    JJt = J @ J.transpose(1, 2) + damping * torch.eye(3 * K, dtype=q.dtype, device=q.device)
    dqa = (J.transpose(1, 2) @ torch.linalg.solve(JJt, dx.reshape(B, 3 * K, 1)))[..., 0]
    out = q.detach().clone()
    out[:, act] = out[:, act] + dqa
    return hand.clamp(out)


def balanced_forces(points: torch.Tensor, normals: torch.Tensor, mean_force: float, reg: float = 0.1,
                    length: float = 0.05, mask: torch.Tensor | None = None) -> torch.Tensor:
    """Contact force magnitudes (B, K) around ``mean_force`` whose inward forces ``-F_k n_k`` best cancel in net
    force and torque (torque about the contacts' mean, divided by ``length``): F = F0 (1 + d) with
    d = argmin |W (1 + d)|^2 + reg |d|^2, clamped to [0.3, 3] F0. ``mask`` (B, K) bool: only those contacts
    press (the others get 0 and stay out of the balance)."""
    B, K, _ = points.shape
    if mask is not None:
        m = mask.to(points.dtype)[..., None]
        return balanced_forces(points, normals * m, mean_force, reg, length) * mask.to(points.dtype)
    rel = (points - points.mean(1, keepdim=True)) / length
    W = torch.cat([normals, torch.linalg.cross(rel, normals, dim=-1)], -1).transpose(1, 2)  # (B, 6, K)
    M = W.transpose(1, 2) @ W
    ones = torch.ones(B, K, 1, dtype=points.dtype, device=points.device)
    d = -torch.linalg.solve(M + reg * torch.eye(K, dtype=points.dtype, device=points.device), M @ ones)[..., 0]
    return mean_force * (1 + d).clamp(0.3, 3.0)


def force_squeeze(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                  contact_index: torch.Tensor, points: torch.Tensor, normals: torch.Tensor, active: torch.Tensor,
                  mean_force: float, mask: torch.Tensor | None = None) -> torch.Tensor:
    """Joint targets (B, n_dof) under which PD control presses the contacts with balanced inward forces
    (``mask`` (B, K): the contacts that press, see :func:`balanced_forces`)."""
    F = balanced_forces(points, normals, mean_force, mask=mask)
    return press_targets(hand, wrist_pos, wrist_rot, q, contact_index, -(F[..., None] * normals), active)


def press_targets(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                  contact_index: torch.Tensor, forces: torch.Tensor, active: torch.Tensor) -> torch.Tensor:
    """Joint targets ``q + J^T f / kp`` (B, n_dof), clamped to the limits: with the fingers stopped by the object,
    PD control then applies ``forces`` (B, K, 3, on the object) at the contacts ``contact_index`` (B, K)."""
    act = active.nonzero()[:, 0]
    if len(act) == 0 or contact_index.shape[1] == 0:
        return q.clone()
    J = contact_jacobian(hand, wrist_pos, wrist_rot, q, contact_index, active)  # (B, 3K, A)
    tau = (J.transpose(1, 2) @ forces.reshape(forces.shape[0], -1, 1))[..., 0]  # (B, A)
    kp = torch.tensor([hand.annotation.gains_for(hand.joint_names[j]).kp for j in act.tolist()],
                      dtype=q.dtype, device=q.device)
    out = q.detach().clone()
    out[:, act] = out[:, act] + tau / kp
    return hand.clamp(out)


def cone_squeeze(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                 contact_index: torch.Tensor, points: torch.Tensor, normals: torch.Tensor, active: torch.Tensor,
                 mean_force: float, mu: float, mask: torch.Tensor | None = None) -> torch.Tensor:
    """Joint targets (B, n_dof) under which PD control presses the contacts with equilibrium forces inside their
    friction cones (:func:`omnidex_core.datagen.wrench.cone_balanced_forces`), scaled so the mean normal force is
    ``mean_force``: ``q_squeeze = q + J^T f / kp``."""
    if contact_index.shape[1] == 0:
        return q.clone()
    f, _ = cone_balanced_forces(points, normals, mu, mask=mask)
    a = (f * -normals).sum(-1)  # normal components
    n_on = (a > 0).sum(-1).clamp_min(1)
    f = f * (mean_force * n_on / a.sum(-1).clamp_min(1e-9))[:, None, None]
    return press_targets(hand, wrist_pos, wrist_rot, q, contact_index, f, active)


@torch.no_grad()
def derive_states(hand: "HandModel", asset: "ObjectAsset", res: OptimResult, cfg: StatesConfig | None = None
                  ) -> GraspBatch:
    """Pregrasp, grasp and squeeze qpos (B, 7 + n_dof) for optimised grasps (``res.init`` must be set: its
    target regions / points pick the contacts and its ``active_joints`` the joints that move)."""
    init = res.init
    if init is None:
        raise ValueError("derive_states needs OptimResult.init (the InitialPoses the grasps were optimised from)")
    cfg = (cfg or StatesConfig()).for_opposition(str(init.config.opposition))
    sdf = asset.sdf(resolution=cfg.sdf_resolution, device=hand.device)
    pos, R, q = res.wrist_pos, res.wrist_rot, res.q
    active = init.active_joints.to(hand.device).bool()
    st = hand.forward(pos, R, q, with_surface=True)
    if len(init.target_regions):
        c = region_contacts(st, region_point_index(hand, init.target_regions), init.target_points)
        d_obj, n_obj = object_sdf(sdf, c.points)  # outward object normals at the contacts
        near = None if cfg.touch_distance is None else d_obj.abs() <= cfg.touch_distance
        if cfg.squeeze_mode == "cone":
            q_sq = cone_squeeze(hand, pos, R, q, c.index, c.points, n_obj, active, cfg.squeeze_force,
                                cfg.squeeze_mu, near)
        elif cfg.squeeze_mode == "force":
            q_sq = force_squeeze(hand, pos, R, q, c.index, c.points, n_obj, active, cfg.squeeze_force, near)
        else:
            q_sq = contact_step(hand, pos, R, q, c.index, -cfg.squeeze_depth * n_obj, active, cfg.damping)
        q_pre = contact_step(hand, pos, R, q, c.index, cfg.pregrasp_open * n_obj, active, cfg.damping)
    else:
        q_sq, q_pre = q.clone(), q.clone()

    # Pregrasp search: the smallest change (opening blended towards the open pose, then wrist back-off; last the
    # grasp's own joints, backed off) whose hand is clear of the object (no deeper than the grasp, at most 0.1 mm,
    # either way round) and self-penetrates no deeper than the grasp (the simulator's pre-filter rejects a
    # pregrasp whose fingers opened into each other). Only the grasps still searching are evaluated.
    obj_pts = None
    if cfg.object_points:  # per grasp, the samples near its hand (the search moves it a few centimetres)
        obj_pts = torch.as_tensor(asset.sample_surface(cfg.object_points, seed=0).points, dtype=q.dtype,
                                  device=q.device)
        obj_pts = obj_pts[nearest_by_spheres(st, obj_pts[None].expand(q.shape[0], -1, -1), cfg.object_points_local)]

    def depth_of(state: "HandState", rows: torch.Tensor | None = None) -> torch.Tensor:
        local = None if obj_pts is None else obj_pts if rows is None else obj_pts[rows]
        return hand_object_depth(state, hand, sdf, local, cfg.object_points_k)

    def depth(p: torch.Tensor, rot: torch.Tensor, qq: torch.Tensor, rows: torch.Tensor | None = None) -> torch.Tensor:
        return depth_of(hand.forward(p, rot, qq, with_surface=True), rows)

    def self_depth_of(state: "HandState") -> torch.Tensor:  # independent of the wrist
        if cfg.self_points_k:
            return hand.surface_self_penetration(state, cfg.self_points_k, reduce="max")
        return hand.self_penetration(state)

    spen_grasp = self_depth_of(st)
    pen_grasp = depth_of(st)
    limit = torch.minimum(pen_grasp, torch.full_like(pen_grasp, 1e-4))
    q_open = hand.pose("open") if "open" in hand.meta.pose_names else q_pre[0]
    q_open = torch.where(active, q_open, q[0])  # only active joints open
    normal = hand.palm_frame(st)[1]  # palm normal (towards the grasped object)
    B = q.shape[0]
    best_pos, best_q = pos - cfg.backoff * normal, q_pre.clone()
    best_cost = torch.full((B,), float("inf"), dtype=q.dtype, device=q.device)
    backs = [cfg.backoff * k for k in range(1, int(cfg.max_backoff / cfg.backoff) + 1)] if cfg.backoff > 0 else [0.0]
    found = torch.zeros(B, dtype=torch.bool, device=q.device)
    tol = cfg.self_tolerance if cfg.self_points_k else 1e-4
    for blend in (*cfg.open_blends, *((None,) if cfg.keep_joints_fallback else ())):  # None: the grasp's joints
        if blend is None:
            cand_q_all, spen_excess_all = q, torch.zeros_like(spen_grasp)
        else:
            cand_q_all = torch.where(active, hand.clamp(q_pre + blend * (q_open - q_pre)), q)
            cand_st = hand.forward(pos, R, cand_q_all, with_surface=bool(cfg.self_points_k))  # spheres need none
            spen_excess_all = torch.relu(self_depth_of(cand_st) - spen_grasp - tol)
        for back in backs:
            i = (~found).nonzero()[:, 0]
            p_i, R_i, q_i, c_q = pos[i], R[i], q[i], cand_q_all[i]
            cand_pos = p_i - back * normal[i]
            ok = spen_excess_all[i] <= 0
            # cost, for grasps where nothing is clear: the candidate's deepest penetration (pregrasp and path,
            # either way round), the least is kept
            cost = torch.maximum(depth(cand_pos, R_i, c_q, i), spen_excess_all[i])
            ok &= cost <= limit[i]
            # the validator moves linearly from pregrasp to grasp: the path must not sweep through the object.
            # Measured only where the candidate may still be taken (clear so far, or cheaper than the best)
            path_limit = torch.clamp(pen_grasp[i], min=1e-4) + cfg.path_tolerance
            for t in sorted(cfg.path_checks, reverse=True):
                j = (ok | (cost < best_cost[i])).nonzero()[:, 0]
                if not len(j):
                    break
                d = depth(cand_pos[j] + t * (p_i[j] - cand_pos[j]), R_i[j], c_q[j] + t * (q_i[j] - c_q[j]), i[j])
                cost[j] = torch.maximum(cost[j], d)
                ok[j] &= d <= path_limit[j]
            take = ok | (cost < best_cost[i])
            best_cost[i] = torch.where(take, cost, best_cost[i])
            best_pos[i[take]], best_q[i[take]] = cand_pos[take], c_q[take]
            found[i[ok]] = True
            if found.all():
                break
        if found.all():
            break
    q_pre, pre_pos = best_q, best_pos
    return GraspBatch(to_qpos(pre_pos, R, q_pre), to_qpos(pos, R, q), to_qpos(pos, R, q_sq))
