"""Tax-DFCSampler (the paper's Algorithm 1, lines 9-20): initial hand poses from primary contacts, batched in torch.

For each candidate (``batch * oversample`` per round, ``rolls`` wrist rolls each):

1. pick a primary contact pair (p1, p2) from the AC-Sampler, RandomSwap it (the AC pairs are drawn symmetrically,
   so a swap only decides which side VF1 takes; ``swap=False`` turns it off);
2. force direction v = (p2 - p1)/|p2 - p1|, grasp centre c = (p1 + p2)/2 + N(0, noise^2 I) projected across v
   (noise along v would eat one side's clearance);
3. canonical finger joints: the type's pregrasp pose, opened towards ``open`` or closed a little beyond it (a grid
   of blends; closing only while the primary regions still face each other) to the tightest opening whose two
   primary regions span |p2 - p1| + 2 * clearance; ``blends`` openings from there to fully open are tried (palm
   types: from the pregrasp itself), the least open collision-free one wins;
4. wrist rotation from the hand's canonical-pose FK: the opposition axis (pad/side: VF1 primary region -> VF2
   primary region, so the thumb faces the index for pad and lies beside it for side, as the pregrasp pose puts
   it; palm: the palm normal) is turned onto v, then rolled about v by a random angle (``rolls`` stratified
   angles are tried, a random one with fewer than tau colliding links is kept: rolls that put the palm or
   fingers through the object are rejected);
5. translation: pad/side -> the primary regions' midpoint at c (each region ``clearance`` + slack outside its
   contact); palm -> the palm region at ``clearance`` outside p1's side;
6. idle (non-active) fingers: each moved a random fraction of the way from the pregrasp pose to ``open`` (+ small
   noise), clamped into the limits; active fingers get ``joint_noise``;
7. the skeleton-object collision count: hand links with a surface sample inside the object SDF (deeper than
   ``collision_margin``); candidates with count < tau are kept (Alg. 1 line 17); with ``spread`` > 1 rounds go
   on until spread x batch pass, and a farthest-point subset of batch of them (wrist rotation and position) is
   kept instead of the first batch;
8. targets: every designated contact region's centre is projected along +-v (the direction that runs into its
   pad) onto the object by ray casting (SDF projection for misses/inside points), snapped to the target part when
   it lands elsewhere; the two primary regions take the primary contacts themselves.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import torch

from ..hands.rotation import axis_angle_to_matrix, rotation_between
from .configuration import DataGenError, joint_fingers
from .settings import InitialSamplerConfig
from .types import GraspConfiguration, InitialPoses, PrimaryContacts

if TYPE_CHECKING:  # pragma: no cover
    from ..hands.model import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["InitialSamplerConfig", "sample_initial_poses", "farthest_points", "SPREAD_SCALE", "joint_fingers",
           "active_joint_mask", "collision_count", "NoInitialPosesError", "sample_starts", "project_onto_surface",
           "snap_to_part", "region_centres"]


class NoInitialPosesError(DataGenError):
    """No candidate passed the collision threshold within the allowed rounds."""


SPREAD_SCALE = 0.1  # m of wrist translation that weigh as much as a unit of rotation-matrix distance in `spread`


def farthest_points(x: torch.Tensor, k: int, start: int) -> torch.Tensor:
    """Indices (min(k, N),) of a farthest-point subset of the rows of x (N, D) (Euclidean), from row ``start``."""
    n = x.shape[0]
    k = min(k, n)
    idx = torch.empty(k, dtype=torch.long)
    idx[0] = start
    d = (x - x[start]).square().sum(-1)
    for i in range(1, k):
        idx[i] = int(torch.argmax(d))
        d = torch.minimum(d, (x - x[idx[i]]).square().sum(-1))
    return idx


# -- hand helpers ---------------------------------------------------------------------------------------------
def active_joint_mask(hand: "HandModel", fingers: tuple[str, ...]) -> torch.Tensor:
    """(n_dof,) bool: joints of the given fingers."""
    jf = joint_fingers(hand)
    return torch.tensor([f in fingers for f in jf], dtype=torch.bool, device=hand.device)


def _finger_index(hand: "HandModel") -> torch.Tensor:
    jf = joint_fingers(hand)
    return torch.tensor([hand.meta.fingers.index(f) if f is not None else -1 for f in jf], device=hand.device)


def _surface_subset(hand: "HandModel", n: int) -> torch.Tensor:
    P = hand._n_surface  # noqa: SLF001 - the count of hand surface samples
    step = max(1, math.ceil(P / n))
    return torch.arange(0, P, step, device=hand.device)


def _inside(sdf, points: torch.Tensor, margin: float) -> torch.Tensor:
    """(...,) bool: points deeper than ``margin`` inside the object. Only points inside the SDF grid's box can be
    inside the object; those are interpolated (distance only), the rest are skipped."""
    flat = points.reshape(-1, 3).to(sdf.values.device, torch.float32)
    g = (flat - sdf.origin) / sdf.voxel
    upper = torch.tensor(sdf.values.shape, dtype=torch.float32, device=flat.device) - 1
    inbox = ((g >= 0) & (g <= upper - 1e-4)).all(-1)
    out = torch.zeros(flat.shape[0], dtype=torch.bool, device=flat.device)
    idx = inbox.nonzero()[:, 0]
    if len(idx):
        gi = g[idx]
        i0 = gi.floor().long()
        f = gi - i0
        nx, ny, nz = sdf.values.shape
        v = sdf.values.reshape(-1)
        base = (i0[:, 0] * ny + i0[:, 1]) * nz + i0[:, 2]
        d = torch.zeros(len(idx), dtype=torch.float32, device=flat.device)
        for dx in (0, 1):
            wx = f[:, 0] if dx else 1 - f[:, 0]
            for dy in (0, 1):
                wy = f[:, 1] if dy else 1 - f[:, 1]
                for dz in (0, 1):
                    wz = f[:, 2] if dz else 1 - f[:, 2]
                    d += wx * wy * wz * v[base + (dx * ny + dy) * nz + dz]
        out[idx] = d < -margin
    return out.reshape(points.shape[:-1]).to(points.device)


def collision_count(hand: "HandModel", sdf, points_world: torch.Tensor, point_link: torch.Tensor,
                    margin: float = 0.002) -> torch.Tensor:
    """Number of hand links with a surface sample inside the object deeper than ``margin`` (the skeleton-object
    collision count of Alg. 1). points_world (..., P, 3) object frame, point_link (P,) link index -> (...,) long."""
    inside = _inside(sdf, points_world, margin).to(points_world.dtype)
    onehot = torch.nn.functional.one_hot(point_link, len(hand.meta.link_names)).to(points_world.dtype)
    return ((inside @ onehot) > 0).sum(-1)


class _Plan:
    """Everything about (hand, config) that does not depend on the sample."""

    def __init__(self, hand: "HandModel", config: GraspConfiguration, steps: int, close: float):
        self.hand = hand
        dev, dt = hand.device, hand.dtype
        names = hand.meta.pose_names
        self.q0 = hand.pose(config.pregrasp_pose if config.pregrasp_pose in names else names[0])
        self.q_open = hand.pose("open") if "open" in names else hand.clamp(torch.zeros_like(self.q0)[None])[0]
        if config.extra.get("open_q") is not None:  # e.g. Adduction Grip: the two fingers spread apart
            self.q_open = torch.as_tensor(config.extra["open_q"], dtype=dt, device=dev)
        self.active = active_joint_mask(hand, config.active_fingers)
        self.finger_of_joint = _finger_index(hand)
        n_close = int(round(steps * close)) if close > 0 else 0
        lam = torch.cat([torch.linspace(-close, 0, n_close + 1, dtype=dt, device=dev)[:-1],
                         torch.linspace(0, 1, steps, dtype=dt, device=dev)])
        self.lam = lam
        self.zero_index = n_close
        qg = self.q0 + lam[:, None] * (self.q_open - self.q0) * self.active.to(dt)
        self.q_grid = hand.clamp(qg)
        with torch.no_grad():
            st = hand.forward(None, None, self.q_grid, with_surface=False)
        regs = hand.meta.regions
        i1, i2 = config.primary_regions
        c1 = st.contact_points[:, regs[i1].start:regs[i1].stop].mean(1)
        c2 = st.contact_points[:, regs[i2].start:regs[i2].stop].mean(1)
        self.palm = config.opposition == "palm"
        if self.palm:
            a = torch.as_tensor(hand.annotation.palm.normal, dtype=dt, device=dev)
            self.axis = torch.nn.functional.normalize(a, dim=0).expand(len(lam), 3).clone()
            self.aperture = ((c2 - c1) * self.axis).sum(-1)
            self.anchor = c1
            self.valid = lam >= 0
        else:
            self.axis = torch.nn.functional.normalize(c2 - c1, dim=-1)
            self.aperture = (c2 - c1).norm(dim=-1)
            self.anchor = 0.5 * (c1 + c2)
            # closing beyond the pregrasp only while the two primary regions still face each other
            n1 = torch.nn.functional.normalize(st.contact_normals[:, regs[i1].start:regs[i1].stop].mean(1), dim=-1)
            n2 = torch.nn.functional.normalize(st.contact_normals[:, regs[i2].start:regs[i2].stop].mean(1), dim=-1)
            facing = ((n1 * self.axis).sum(-1) > 0.5) & ((n2 * self.axis).sum(-1) < -0.5)
            self.valid = (lam >= 0) | facing


def project_onto_surface(asset: "ObjectAsset", sdf, origins: np.ndarray, dirs: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Project points onto the object surface along dirs (first hit), else by the SDF. Returns points, outward
    normals, face-part labels (-1 for SDF projections)."""
    n = len(origins)
    pts, nrm, lab = np.zeros((n, 3)), np.zeros((n, 3)), np.full(n, -1, dtype=np.int64)
    q = torch.as_tensor(origins, dtype=torch.float32)
    d0 = sdf.distance(q, exact_outside=True).numpy()
    outside = d0 > 0
    hit = np.zeros(n, bool)
    if outside.any():
        idx = np.nonzero(outside)[0]
        locs, ray, tri = asset.mesh.ray.intersects_location(origins[idx], dirs[idx], multiple_hits=False)
        if len(ray):
            k = idx[ray]
            pts[k], nrm[k], lab[k] = locs, np.asarray(asset.mesh.face_normals)[tri], asset.face_labels[tri]
            hit[k] = True
    miss = np.nonzero(~hit)[0]
    if len(miss):
        p = torch.as_tensor(origins[miss], dtype=torch.float32)
        for _ in range(4):
            r = sdf(p, exact_outside=True)
            p = p - r.distance[:, None] * torch.nn.functional.normalize(r.gradient, dim=-1)
        g = torch.nn.functional.normalize(sdf(p, exact_outside=True).gradient, dim=-1)
        pts[miss], nrm[miss] = p.numpy(), g.numpy()
    return pts, nrm, lab


@torch.no_grad()
def region_centres(hand: "HandModel", wrist_pos: torch.Tensor, wrist_rot: torch.Tensor, q: torch.Tensor,
                   regions: tuple[int, ...]) -> tuple[torch.Tensor, torch.Tensor]:
    """Each contact region's centre (B, K, 3) and mean outward normal (unit, (B, K, 3)) at a pose: where the
    targets of the designated regions are projected from."""
    st = hand.forward(wrist_pos, wrist_rot, q, with_surface=False)
    regs = hand.meta.regions
    cen = torch.stack([st.contact_points[:, regs[i].start:regs[i].stop].mean(1) for i in regions], 1)
    nor = torch.nn.functional.normalize(
        torch.stack([st.contact_normals[:, regs[i].start:regs[i].stop].mean(1) for i in regions], 1), dim=-1)
    return cen, nor


def snap_to_part(asset: "ObjectAsset", part: str, points: np.ndarray, normals: np.ndarray, labels: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Targets (N, 3) with outward normals whose projection landed off ``part`` (``labels``: the part hit, -1 for
    an SDF projection; :func:`project_onto_surface`) moved to the part's nearest surface sample (copies)."""
    off = labels != asset.part_index(part)
    points, normals = points.copy(), normals.copy()
    if off.any():
        from scipy.spatial import cKDTree

        cloud = asset.sample_surface(2048, seed=7, part=part)
        _, nn = cKDTree(cloud.points).query(points[off])
        points[off], normals[off] = cloud.points[nn], cloud.normals[nn]
    return points, normals


def sample_initial_poses(hand: "HandModel", asset: "ObjectAsset", config: GraspConfiguration,
                         contacts: PrimaryContacts, rng: np.random.Generator, *, batch: int = 64,
                         noise: float = 0.004, collision_threshold: int = 1, **options) -> InitialPoses:
    """B (<= ``batch``) initial poses whose skeleton-object collision count is below ``collision_threshold``.

    ``options``: the other fields of :class:`InitialSamplerConfig` (oversample, rolls, blends, max_rounds, clearance,
    collision_margin, collision_points, joint_noise, idle_open, blend_steps, close, swap, snap_to_part, fill,
    spread).
    Returns fewer than ``batch`` poses when too few pass within ``max_rounds`` (``fill=True`` tops up with the
    least-colliding rejected ones); raises :class:`NoInitialPosesError` when none pass and ``fill`` is off.
    ``stats``: candidates, passed (those below tau, before ``spread`` chooses), kept, acceptance (kept poses /
    candidates tried, after the best of ``rolls``),
    roll_acceptance (per (candidate, roll)), rounds, mean_blend."""
    cfg = InitialSamplerConfig(batch=batch, noise=noise, collision_threshold=collision_threshold, **options)
    dev, dt = hand.device, hand.dtype
    plan = _Plan(hand, config, cfg.blend_steps, cfg.close)
    gen = torch.Generator().manual_seed(int(rng.integers(2 ** 62)))
    rand = lambda *s: torch.rand(*s, generator=gen, dtype=dt).to(dev)  # noqa: E731
    randn = lambda *s: torch.randn(*s, generator=gen, dtype=dt).to(dev)  # noqa: E731
    sdf = asset.sdf(device=dev)
    sub = _surface_subset(hand, cfg.collision_points)
    P_all, N_all = contacts.points.to(dev, dt), contacts.normals.to(dev, dt)
    n_pairs = P_all.shape[0]
    tau, K = cfg.collision_threshold, cfg.rolls

    kept: list[dict[str, torch.Tensor]] = []
    rejected: list[dict[str, torch.Tensor]] = []
    n_kept, rounds, tried, roll_ok, roll_tot, n_passed_total = 0, 0, 0, 0, 0, 0
    want = int(math.ceil(cfg.batch * cfg.spread))  # passing candidates to choose the batch from
    while n_kept < want and rounds < cfg.max_rounds:
        rounds += 1
        M = max(int(math.ceil(want * cfg.oversample)), cfg.min_candidates)
        tried += M
        j = torch.as_tensor(rng.integers(n_pairs, size=M), device=dev)
        p, nr = P_all[j].clone(), N_all[j].clone()
        if cfg.swap:
            sw = rand(M) < 0.5
            p[sw], nr[sw] = p[sw].flip(1), nr[sw].flip(1)
        delta = p[:, 1] - p[:, 0]
        s = delta.norm(dim=-1).clamp_min(1e-6)
        v = delta / s[:, None]
        eps = cfg.noise * randn(M, 3)
        c = 0.5 * (p[:, 0] + p[:, 1]) + eps - (eps * v).sum(-1, keepdim=True) * v  # noise across v keeps clearance
        # finger blends: from the tightest grid step whose aperture spans the contacts with clearance, to open
        need = s + 2 * cfg.clearance
        ap = torch.where(plan.valid, plan.aperture, torch.full_like(plan.aperture, -float("inf")))  # never fits
        fits = ap[None, :] >= need[:, None]
        last = len(plan.lam) - 1
        cost = torch.where(fits, ap[None, :].expand_as(fits), torch.full_like(fits, float("inf"), dtype=dt))
        k0 = torch.where(fits.any(1), cost.argmin(1), torch.full_like(s, last, dtype=torch.long))
        if plan.palm:  # a wrap: the fingers close around the object, so try from the pregrasp itself
            k0 = torch.full_like(k0, plan.zero_index)
        J = cfg.blends
        frac = torch.linspace(0, 1, J, dtype=dt, device=dev) if J > 1 else torch.zeros(1, dtype=dt, device=dev)
        kj = torch.round(k0[:, None] + (last - k0[:, None]).to(dt) * frac[None]).long()  # (M, J)
        # idle fingers towards open, per finger; active joints jittered
        act = plan.active
        u = cfg.idle_open[0] + (cfg.idle_open[1] - cfg.idle_open[0]) * rand(M, len(hand.meta.fingers))
        u_j = u[:, plan.finger_of_joint.clamp_min(0)]
        q_idle = plan.q0 + u_j * (plan.q_open - plan.q0) + 0.5 * cfg.joint_noise * randn(M, hand.n_dof)
        q = torch.where(act, plan.q_grid[kj] + cfg.joint_noise * randn(M, 1, hand.n_dof), q_idle[:, None])
        q = hand.clamp(q.reshape(M * J, -1)).reshape(M, J, -1)
        # rotation: axis -> v, then K stratified rolls about v
        R0 = rotation_between(plan.axis[kj], v[:, None].expand(M, J, 3))  # (M, J, 3, 3)
        theta = (rand(M, 1) + torch.arange(K, dtype=dt, device=dev)[None]) * (2 * math.pi / K)  # (M, K)
        Rr = axis_angle_to_matrix(v[:, None].expand(M, K, 3), theta)  # (M, K, 3, 3)
        R = Rr[:, None] @ R0[:, :, None]  # (M, J, K, 3, 3)
        anchor_w = c if not plan.palm else c - v * (0.5 * s + cfg.clearance)[:, None]
        t = anchor_w[:, None, None] - (R @ plan.anchor[kj][:, :, None, :, None])[..., 0]  # (M, J, K, 3)
        with torch.no_grad():
            st = hand.forward(None, None, q.reshape(M * J, -1), with_surface=True)
            X = st.surface_points[:, sub].reshape(M, J, -1, 3)  # base frame
            Xw = torch.einsum("mjkab,mjpb->mjkpa", R, X) + t[:, :, :, None]
            cnt = collision_count(hand, sdf, Xw, st.surface_link[sub], cfg.collision_margin)  # (M, J, K)
        good = cnt < tau
        roll_ok += int(good.sum())
        roll_tot += M * J * K
        # a passing (blend, roll), the least-open blend first, a random roll among equals; else the least colliding
        score = ((~good).to(dt) * 1000 + cnt.to(dt) * 10 + torch.arange(J, dtype=dt, device=dev)[None, :, None]
                 + 0.9 * rand(M, J, K))
        flat = score.reshape(M, J * K).argmin(1)
        jj, kk = flat // K, flat % K
        ar = torch.arange(M, device=dev)
        qs, Rs, ts = q[ar, jj], R[ar, jj, kk], t[ar, jj, kk]
        with torch.no_grad():  # exact count on every surface sample of the chosen pose
            full = hand.forward(ts, Rs, qs, with_surface=True)
            cnt_full = collision_count(hand, sdf, full.surface_points, full.surface_link, cfg.collision_margin)
        cand = {"wrist_pos": ts, "wrist_rot": Rs, "q": qs, "center": c, "force_dir": v,
                "points": p, "normals": nr, "count": cnt_full, "blend": plan.lam[kj[ar, jj]]}
        passed = cnt_full < tau
        n_passed_total += int(passed.sum())
        take = {key: val[passed] for key, val in cand.items()}
        kept.append(take)
        n_kept += int(passed.sum())
        if rounds >= 2 and n_passed_total == 0 and not cfg.fill:
            break  # nothing passed twice over: this (type, part) does not fit, give up early
        if cfg.fill:
            rejected.append({key: val[~passed] for key, val in cand.items()})

    pool = {key: torch.cat([d[key] for d in kept]) for key in kept[0]}
    n_pool = pool["q"].shape[0]
    if cfg.spread > 1 and n_pool > cfg.batch:  # the most spread wrist poses among those that passed
        feat = torch.cat([pool["wrist_rot"].reshape(n_pool, 9), pool["wrist_pos"] / SPREAD_SCALE], 1)
        pick = farthest_points(feat.cpu(), cfg.batch, int(rng.integers(n_pool))).to(dev)
        sel = {key: val[pick] for key, val in pool.items()}
    else:
        sel = {key: val[:cfg.batch] for key, val in pool.items()}
    n_pass = sel["q"].shape[0]
    if n_pass < cfg.batch and cfg.fill and rejected:
        rej = {key: torch.cat([d[key] for d in rejected]) for key in rejected[0]}
        order = torch.argsort(rej["count"].to(dt) + 1e-3 * rand(rej["count"].shape[0]))[:cfg.batch - n_pass]
        sel = {key: torch.cat([sel[key], rej[key][order]]) for key in sel}
    B = sel["q"].shape[0]
    if B == 0:
        raise NoInitialPosesError(
            f"no initial pose of grasp type {config.feix_id} {config.feix_name!r} on {asset.name!r} part "
            f"{config.part!r} had fewer than tau={tau} colliding links in {tried} candidates x {K} rolls; "
            f"raise collision_threshold or pass fill=True")

    # targets: one per designated region (primary regions = the primary contacts themselves)
    regions = tuple(config.contact_regions)
    cen, nor = region_centres(hand, sel["wrist_pos"], sel["wrist_rot"], sel["q"], regions)
    v = sel["force_dir"]
    sign = torch.sign((nor * v[:, None]).sum(-1, keepdim=True))  # outward pad normal faces the object
    sign = torch.where(sign == 0, torch.ones_like(sign), sign)
    dirs = sign * v[:, None]
    Kr = len(regions)
    o = cen.reshape(-1, 3).double().cpu().numpy()
    dd = dirs.reshape(-1, 3).double().cpu().numpy()
    tp, tn, lab = project_onto_surface(asset, sdf.to("cpu") if dev.type != "cpu" else sdf, o, dd)
    if cfg.snap_to_part:
        tp, tn = snap_to_part(asset, config.part, tp, tn, lab)
    tp_t = torch.as_tensor(tp, dtype=dt, device=dev).reshape(B, Kr, 3)
    tn_t = torch.as_tensor(tn, dtype=dt, device=dev).reshape(B, Kr, 3)
    for slot, ri in enumerate(config.primary_regions):
        kpos = regions.index(ri)
        tp_t[:, kpos], tn_t[:, kpos] = sel["points"][:, slot], sel["normals"][:, slot]

    stats = {"candidates": float(tried), "passed": float(n_passed_total), "kept": float(n_pass),
             "returned": float(B),
             "acceptance": n_passed_total / max(tried, 1), "roll_acceptance": roll_ok / max(roll_tot, 1),
             "rounds": float(rounds), "mean_blend": float(sel["blend"].mean()),
             "targets_snapped": float((lab != asset.part_index(config.part)).mean()) if cfg.snap_to_part else 0.0,
             "targets_ray_hit": float((lab >= 0).mean())}
    return InitialPoses(
        wrist_pos=sel["wrist_pos"].contiguous(), wrist_rot=sel["wrist_rot"].contiguous(), q=sel["q"].contiguous(),
        center=sel["center"], force_dir=v, target_points=tp_t, target_normals=tn_t, target_regions=regions,
        active_joints=plan.active.clone(), collisions=sel["count"].long(), config=config, stats=stats,
        target_labels=torch.as_tensor(lab, device=dev).reshape(B, Kr))


def sample_starts(hand: "HandModel", asset: "ObjectAsset", grasp_type, n: int, rng: np.random.Generator, *,
                  part: str | None = None, prefer: str | None = None, contacts: dict | None = None,
                  initial: dict | None = None) -> tuple[GraspConfiguration, PrimaryContacts, InitialPoses]:
    """f_config -> AC-Sampler -> Tax-DFCSampler for one work unit, with a part fallback.

    When the drawn part yields no admissible contact pair or no collision-free initial pose (e.g. a palm wrap on
    a kettle's lid, which sits on the body), the other feasible parts are tried in a random order (deterministic
    given ``rng``); an explicit ``part`` is never replaced; a ``prefer``-red part (the job's plan) is tried first
    instead of a drawn one, with the same fallback. ``contacts`` / ``initial``: keyword arguments of
    :func:`~omnidex_core.datagen.contacts.sample_primary_contacts` / :func:`sample_initial_poses`. Raises the
    last ``DataGenError`` when every feasible part fails (``NoSuitablePartError`` when none is feasible)."""
    from .configuration import f_config, feasible_parts
    from .contacts import NoContactsError, sample_primary_contacts

    contacts, initial = dict(contacts or {}), dict(initial or {})
    initial.setdefault("batch", n)
    cfg = f_config(grasp_type, hand, asset, rng, part=part or prefer)
    order = [cfg.part]
    if part is None:
        rest = [p for p in feasible_parts(grasp_type, asset, hand) if p != cfg.part]
        order += [rest[i] for i in rng.permutation(len(rest))]
    errors = []
    for i, p in enumerate(order):
        c = cfg if i == 0 else f_config(grasp_type, hand, asset, rng, part=p)
        try:
            pc = sample_primary_contacts(asset, c, n, rng, **contacts)
            init = sample_initial_poses(hand, asset, c, pc, rng, **initial)
        except (NoContactsError, NoInitialPosesError) as e:
            errors.append(e)
            continue
        if i:
            init.stats["part_fallbacks"] = float(i)
        return c, pc, init
    if len(errors) == 1:
        raise errors[0]
    raise NoInitialPosesError(f"every feasible part of {asset.name!r} failed for grasp type {cfg.feix_id} "
                              f"{cfg.feix_name!r}: " + "; ".join(str(e) for e in errors))
