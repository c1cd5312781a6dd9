"""The DataGen grasp optimiser: batched Adam over wrist translation, 6-D wrist rotation and the ACTIVE joints.

    res = optimise(hand, asset, init, OptimConfig())      # OptimResult: final poses + every energy term (B,)

Energy (``energies.py``): semantic contact alignment of the designated regions (align + touch + normal), DFC of
their contacts, friction-cone wrench balance, hand-into-object and object-into-hand penetration, self-penetration
and the joint-limit hinge (optional: ``resist``, ``off_part`` and the hinge on the realised affordance ``vote``),
added with ``OptimConfig.weights``. Non-active joints stay at their initial values; active joints are clamped
into the limits after every step (the hinge keeps the gradient honest between). The learning rates follow a cosine
schedule from ``lr_*`` down to ``lr_* * lr_final``; the penetration weights ramp up from ``pen_ramp_start`` of
their value to the full value over the first ``pen_ramp`` fraction of the steps (contacts first, then clean up).

Speed (the hot path is penetration): hand-into-object uses only the ``pen_k`` hand samples deepest in the object
(ranked by a cheap no-grad pass that skips samples outside the SDF grid); object-into-hand uses the ``pen_obj_k``
object samples nearest the hand's collision geometry, ranked exactly every ``pen_obj_rank_every`` steps among a
per-grasp local subset (``pen_obj_local`` samples nearest the self-collision spheres, re-chosen every
``pen_obj_local_refresh`` steps). The spheres alone are no ranking: a large link (the palm box) is covered by large
spheres, and the points nearest their surfaces are not the ones inside the box. The vote term measures the
``vote_local`` vote samples nearest the spheres, re-chosen with that subset. Each step runs one forward pass of
the hand; the rankings use its detached copy, and the hand's signed distance under autograd differentiates only
each point's nearest shape (``HandModel.signed_distance``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import torch

from ..hands.rotation import matrix_to_rot6d, rot6d_to_matrix
from .energies import (EnergyWeights, contact_alignment, designated_links, dfc, disturbance_resistance,
                       edge_candidates, edge_contact, finger_candidates, finger_gaps, finger_touch, joint_limits,
                       nearest_by_spheres, off_part_contact, palm_touch, penetration_hand_into_object,
                       penetration_object_into_hand, region_point_index, self_penetration, vote_held_links,
                       vote_margin, wrench_balance)
from .settings import OptimConfig
from .types import InitialPoses, OptimResult

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel, HandState
    from ..objects.asset import ObjectAsset
    from ..objects.sdf import SDFGrid

__all__ = ["OptimConfig", "optimise", "optimise_many", "can_batch", "batch_key", "grasp_energies",
           "touch_candidates", "ObjectGeometry", "object_geometry", "nearest_object_points"]

_PEN_TERMS = ("pen", "pen_obj")


class ObjectGeometry:
    """What the energies need of an object: its SDF grid, surface samples and sharp convex edges (torch, object
    frame). A geometry made by :meth:`stack` holds several objects, one per batch row (points (B, N, 3), labels
    (B, N) indices into the concatenated ``part_names``, ``com`` (B, 3), ``creases`` (B, E, 3), a
    :class:`~omnidex_core.objects.sdf.StackedSDF`), so grasps on several objects optimise in one batch."""

    def __init__(self, sdf: "SDFGrid", points: torch.Tensor, normals: torch.Tensor,
                 labels: torch.Tensor | None = None, part_names: tuple[str, ...] = (),
                 com: torch.Tensor | None = None, creases: torch.Tensor | None = None,
                 target_part: torch.Tensor | None = None):
        self.sdf = sdf
        self.points = points  # (N, 3)
        self.normals = normals  # (N, 3)
        self.labels = labels  # (N,) long part index of each sample (asset.part_names order), None = unknown
        self.part_names = tuple(part_names)
        self.com = com if com is not None else torch.zeros(3, dtype=points.dtype, device=points.device)  # (3,)
        # (E, 3) points along the convex creases (ObjectAsset.crease_points), for the edge term
        self.creases = creases if creases is not None else points.new_zeros((0, 3))
        # stacked only: (B,) each row's target part (index into part_names; -1 = no part to vote for)
        self.target_part = target_part

    @property
    def stacked(self) -> bool:
        return self.points.dim() == 3

    @property
    def n_points(self) -> int:
        return self.points.shape[-2]

    def row_points(self, batch: int) -> torch.Tensor:
        """(B, N, 3) every row's samples."""
        return self.points if self.stacked else self.points[None].expand(batch, -1, -1)

    def row_labels(self, batch: int) -> torch.Tensor | None:
        """(B, N) every row's sample labels (None: unknown)."""
        if self.labels is None:
            return None
        return self.labels if self.stacked else self.labels[None].expand(batch, -1)

    @classmethod
    def stack(cls, geoms: Sequence["ObjectGeometry"], parts: Sequence[str], sizes: Sequence[int]
              ) -> "ObjectGeometry":
        """One geometry for a batch whose first ``sizes[0]`` rows grasp ``geoms[0]`` (targeting its part
        ``parts[0]``), the next ``sizes[1]`` ``geoms[1]``, and so on. Every object needs the same number of
        samples and part labels; creases are padded with points 1 km away (never within reach of a hand)."""
        from ..objects.sdf import StackedSDF

        if not geoms or len(geoms) != len(parts) or len(geoms) != len(sizes):
            raise ValueError("ObjectGeometry.stack: one part name and one row count per geometry")
        if len({g.n_points for g in geoms}) != 1 or any(g.stacked or g.labels is None for g in geoms):
            raise ValueError("ObjectGeometry.stack: single-object geometries with labels and equal sample counts")
        dev = geoms[0].points.device
        rows = torch.repeat_interleave(torch.arange(len(geoms), device=dev),
                                       torch.as_tensor(list(sizes), device=dev))
        names: list[str] = []
        offsets, targets = [], []
        for k, (g, part) in enumerate(zip(geoms, parts)):
            offsets.append(len(names))
            targets.append(offsets[-1] + g.part_names.index(part)
                           if len(g.part_names) >= 2 and part in g.part_names else -1)
            names.extend(f"{k}:{n}" for n in g.part_names)
        e_max = max(len(g.creases) for g in geoms)
        far = geoms[0].points.new_full((3,), 1000.0)
        creases = torch.stack([torch.cat([g.creases, far.expand(e_max - len(g.creases), 3)]) for g in geoms])
        off = torch.as_tensor(offsets, device=dev)
        return cls(StackedSDF([g.sdf for g in geoms], rows),
                   torch.stack([g.points for g in geoms])[rows], torch.stack([g.normals for g in geoms])[rows],
                   (torch.stack([g.labels for g in geoms]) + off[:, None])[rows], tuple(names),
                   torch.stack([g.com for g in geoms])[rows], creases[rows],
                   torch.as_tensor(targets, device=dev)[rows])


def object_geometry(asset: "ObjectAsset", n_points: int = 1024, seed: int = 0, resolution: int = 96,
                    dtype: torch.dtype = torch.float32, device: str | torch.device = "cpu") -> ObjectGeometry:
    """SDF grid (``asset.sdf``, cached), ``n_points`` surface samples and the crease points of an object."""
    s = asset.sample_surface(max(n_points, 1), seed=seed)
    pts = torch.as_tensor(s.points, dtype=dtype, device=device)[:n_points]
    nrm = torch.as_tensor(s.normals, dtype=dtype, device=device)[:n_points]
    lab = torch.as_tensor(s.labels, dtype=torch.long, device=device)[:n_points]
    com = torch.as_tensor(asset.center_mass, dtype=dtype, device=device)
    creases = torch.as_tensor(asset.crease_points(), dtype=dtype, device=device)
    return ObjectGeometry(asset.sdf(resolution=resolution, device=device), pts, nrm, lab, tuple(asset.part_names),
                          com, creases)


def grasp_energies(hand: "HandModel", geom: ObjectGeometry, wrist_pos: torch.Tensor, wrist_rot: torch.Tensor,
                   q: torch.Tensor, init: InitialPoses, weights: EnergyWeights,
                   region_index: tuple[torch.Tensor, torch.Tensor] | None = None, pen_k: int | None = None,
                   pen_obj_k: int | None = None, object_points: torch.Tensor | None = None,
                   local_points: torch.Tensor | None = None, local_off: torch.Tensor | None = None,
                   warm: dict | None = None, designated: torch.Tensor | None = None,
                   vote_points: tuple[torch.Tensor, torch.Tensor] | None = None,
                   candidates: dict[str, torch.Tensor] | None = None, state: "HandState | None" = None
                   ) -> dict[str, torch.Tensor]:
    """Every energy term (B,) of the OmniDex grasp energy at one pose (terms with weight 0 are skipped).

    wrist_pos (B, 3), wrist_rot (B, 6) or (B, 3, 3), q (B, n_dof). ``object_points`` (B, k, 3): the object samples
    to test against the hand (default: all of ``geom.points``, ranked by ``pen_obj_k``); ``local_points``
    (B, m, 3): per-grasp candidates ranked by ``pen_obj_k`` instead of all of ``geom.points``; ``local_off``
    (B, m) bool: which of them lie off the target part (the ``off_part`` term; default from ``geom.labels``);
    ``warm``: a dict the optimiser keeps across steps (warm start of the wrench terms' force solves; where the
    ``edge`` term's candidates are not given, the ones it chose at this pose are left in ``warm["edge_candidates"]``);
    ``designated``: :func:`energies.designated_links` of ``init.target_regions`` (computed here if None);
    ``vote_points``: (points (B, m, 3), part labels (B, m)) the vote term measures (default: the first
    ``OptimConfig.vote_points`` samples of ``geom``); ``candidates``: the samples the ``finger`` and ``spen_surface``
    terms measure exactly (:func:`touch_candidates`, re-chosen by the optimiser every few steps; computed here
    if None); ``state``: ``hand.forward`` at this pose, if the caller has it (with the surface samples where the
    ``pen`` term is on)."""
    w = weights
    ridx = region_index if region_index is not None else region_point_index(hand, init.target_regions)
    st = state if state is not None else hand.forward(wrist_pos, wrist_rot, q, with_surface=w.pen > 0)
    terms: dict[str, torch.Tensor] = {}
    if len(init.target_regions) and (w.align or w.touch or w.normal or w.dfc or w.wrench or w.resist):
        al = contact_alignment(st, ridx, init.target_points, geom.sdf, normals_differentiable=w.wrench > 0,
                               margin=w.margin)
        terms.update(align=al.align, touch=al.touch, normal=al.normal)
        if w.dfc:
            terms["dfc"] = dfc(al.contacts.points, al.object_normals.detach())
        if w.wrench:
            terms["wrench"] = wrench_balance(al.contacts.points, al.object_normals, w.wrench_mu, warm)
        if w.resist:
            terms["resist"] = disturbance_resistance(al.contacts.points, al.object_normals, geom.com, w.wrench_mu,
                                                     warm)
    if _edge_term_on(w, geom, init):
        if st.surface_points is None:
            st = hand.forward(wrist_pos, wrist_rot, q, with_surface=True)
        if candidates and "edge" in candidates:
            ec = candidates
        else:  # chosen at this pose (the optimiser keeps them for a few steps: warm["edge_candidates"])
            ec = edge_candidates(st, geom.sdf, designated if designated is not None
                                 else designated_links(hand, init.target_regions), geom.creases)
            if warm is not None:
                warm["edge_candidates"] = ec
        terms["edge"] = edge_contact(st, geom.creases, w.edge_radius, ec)
    if w.pen:
        terms["pen"] = penetration_hand_into_object(st, geom.sdf, k=pen_k, margin=w.margin)
    B = q.shape[0]
    if w.pen_obj and geom.n_points:
        terms["pen_obj"] = (penetration_object_into_hand(st, hand, object_points, margin=w.margin)
                            if object_points is not None
                            else penetration_object_into_hand(st, hand, local_points if local_points is not None
                                                              else geom.row_points(B), k=pen_obj_k, margin=w.margin))
    if w.off_part and geom.n_points:
        off = local_off
        pts = local_points
        if off is None:
            off = _off_mask(geom, init, B)  # None: no target part (or no part labels)
            pts = geom.row_points(B)
        if off is not None and bool(off.any()):
            if designated is None:
                designated = designated_links(hand, init.target_regions)
            terms["off_part"] = off_part_contact(st, hand, pts, off, w.off_part_delta, k=pen_obj_k,
                                                 exclude_links=designated)
    if w.vote and _vote_part(geom, init) is not None and geom.n_points:
        if vote_points is None:
            vote_points = _vote_samples(geom, OptimConfig.model_fields["vote_points"].default, q.shape[0])
        if w.vote_hold_designated and designated is None:
            designated = designated_links(hand, init.target_regions)
        terms["vote"] = vote_margin(st, hand, vote_points[0], vote_points[1], _vote_part(geom, init),
                                    len(geom.part_names), w.vote_delta, w.vote_tau, w.vote_margin,
                                    vote_held_links(hand, designated, w))
    if w.palm and init.config.palm_contact and geom.n_points:
        pts = local_points if local_points is not None else geom.row_points(B)
        terms["palm"] = palm_touch(st, hand, pts, w.margin)
    cand = candidates or {}
    if _finger_term_on(w, init) and geom.n_points:
        pts = local_points if local_points is not None else geom.row_points(B)
        terms["finger"] = finger_touch(st, hand, pts, init.config.active_fingers, w.margin,
                                       index=cand.get("finger"), active=cand.get("finger_active"))
    if w.spen:
        terms["spen"] = self_penetration(st, hand)
    if w.spen_surface:
        if st.surface_points is None:
            st = hand.forward(wrist_pos, wrist_rot, q, with_surface=True)
        terms["spen_surface"] = hand.surface_self_penetration(st, margin=w.margin, index=cand.get("spen_surface"))
    if w.joints:
        terms["joints"] = joint_limits(q, hand)
    return terms


@torch.no_grad()
def touch_candidates(hand: "HandModel", geom: ObjectGeometry, wrist_pos: torch.Tensor, wrist_rot: torch.Tensor,
                     q: torch.Tensor, init: InitialPoses, weights: EnergyWeights,
                     local_points: torch.Tensor | None = None, spen_k: int = 64, state: "HandState | None" = None
                     ) -> dict[str, torch.Tensor]:
    """The samples the ``finger`` and ``spen_surface`` terms of :func:`grasp_energies` measure exactly at this
    pose: {"finger": (B, F, k) indices into ``local_points`` (or ``geom.points``), "finger_active": (B, F) the
    designated fingers that do not touch yet, "spen_surface": (B, k) indices of the hand's surface samples}, for
    the terms that are on. (The ``edge`` term's candidates come from :func:`grasp_energies` itself.) ``state``:
    ``hand.forward`` at this pose (with the surface samples where ``spen_surface`` is on), if the caller has it."""
    out: dict[str, torch.Tensor] = {}
    if not (_finger_term_on(weights, init) or weights.spen_surface):
        return out
    st = state if state is not None else hand.forward(wrist_pos, wrist_rot, q,
                                                      with_surface=bool(weights.spen_surface))
    if _finger_term_on(weights, init) and geom.n_points:
        pts = local_points if local_points is not None else geom.row_points(q.shape[0])
        out["finger"] = finger_candidates(st, hand, pts, init.config.active_fingers)
        out["finger_active"] = finger_gaps(st, hand, pts, init.config.active_fingers, out["finger"]) > weights.margin
    if weights.spen_surface:
        out["spen_surface"] = hand.self_contact_candidates(st, spen_k)
    return out


def _edge_term_on(w: EnergyWeights, geom: ObjectGeometry, init: InitialPoses) -> bool:
    """Whether the ``edge`` term applies: pad and side types on an object with creases."""
    return bool(w.edge and geom.creases.shape[-2] and len(init.target_regions) and init.config.opposition != "palm")


def _finger_term_on(w: EnergyWeights, init: InitialPoses) -> bool:
    """Whether the ``finger`` term applies to this configuration (palm types, unless ``finger_all_types``)."""
    return bool(w.finger and init.config.active_fingers and (init.config.palm_contact or w.finger_all_types))


def _vote_samples(geom: ObjectGeometry, n: int, batch: int) -> tuple[torch.Tensor, torch.Tensor]:
    """The first ``n`` samples of ``geom`` and their part labels, for every grasp: (B, n, 3), (B, n)."""
    n = min(geom.n_points, n)
    return geom.row_points(batch)[:, :n], geom.row_labels(batch)[:, :n]


def _vote_part(geom: ObjectGeometry, init: InitialPoses) -> int | torch.Tensor | None:
    """Index of the configuration's target part among ``geom.part_names`` (None: no vote to keep); for a stacked
    geometry (B,) per row (-1: no vote on that row)."""
    if geom.stacked:
        tp = geom.target_part
        return tp if tp is not None and bool((tp >= 0).any()) else None
    if geom.labels is None or len(geom.part_names) < 2 or init.config.part not in geom.part_names:
        return None
    return geom.part_names.index(init.config.part)


def _off_mask(geom: ObjectGeometry, init: InitialPoses, batch: int) -> torch.Tensor | None:
    """(B, N) bool: each row's samples on parts other than its target part (None: not applicable; a stacked
    geometry's rows without a target part are all False)."""
    if geom.stacked:
        tp = geom.target_part
        if tp is None or geom.labels is None:
            return None
        return (geom.labels != tp[:, None]) & (tp[:, None] >= 0)
    if geom.labels is None or init.config.part not in geom.part_names:
        return None
    return (geom.labels != geom.part_names.index(init.config.part))[None].expand(batch, -1)


def _take(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """Per-row samples ``x`` (B, N) or (B, N, 3) at per-row indices ``idx`` (B, k)."""
    return x.gather(1, idx if x.dim() == 2 else idx[..., None].expand(-1, -1, x.shape[2]))


@torch.no_grad()
def nearest_object_points(hand: "HandModel", points: torch.Tensor, wrist_pos: torch.Tensor, wrist_rot: torch.Tensor,
                          q: torch.Tensor, k: int, chunk: int = 1024, state: "HandState | None" = None
                          ) -> torch.Tensor:
    """The k object samples with the smallest exact signed distance to each hand's collision geometry.

    points (N, 3) shared or (B, N, 3) per grasp -> (B, k, 3); ranked in chunks of ``chunk`` samples. ``state``:
    ``hand.forward`` at this pose, if the caller has it."""
    st = state if state is not None else hand.forward(wrist_pos, wrist_rot, q, with_surface=False)
    B = q.shape[0]
    pts = points if points.dim() == 3 else points[None].expand(B, -1, -1)
    k = min(k, pts.shape[1])
    d = torch.cat([hand.signed_distance(st, pts[:, i:i + chunk]) for i in range(0, pts.shape[1], chunk)], 1)
    idx = d.topk(k, dim=-1, largest=False).indices
    return pts.gather(1, idx[..., None].expand(-1, -1, 3))


def _geometry(hand: "HandModel", asset: "ObjectAsset", cfg: OptimConfig) -> ObjectGeometry:
    """The geometry the optimiser measures ``asset`` with, under ``cfg``, in the hand's dtype and device."""
    return object_geometry(asset, cfg.n_object_points, cfg.seed, cfg.sdf_resolution, hand.dtype, hand.device)


def _total(terms: dict[str, torch.Tensor], weights: EnergyWeights, pen_scale: float = 1.0) -> torch.Tensor:
    w = weights.model_dump()
    total = None
    for name, v in terms.items():
        k = w.get(name, 0.0) * (pen_scale if name in _PEN_TERMS else 1.0)
        if k:
            total = k * v if total is None else total + k * v
    return total if total is not None else next(iter(terms.values())) * 0


def optimise(hand: "HandModel", asset: "ObjectAsset", init: InitialPoses, cfg: OptimConfig | None = None,
             geom: ObjectGeometry | None = None) -> OptimResult:
    """Optimise B initial poses; returns the final poses and every energy term per sample.

    ``energies`` holds each weighted term's raw value (B,) (align, touch, normal, dfc, pen, pen_obj, spen,
    joints), ``total`` (B,) with the full weights, and two diagnostics in metres: ``pen_depth`` (deepest hand
    surface sample inside the object) and ``pen_obj_depth`` (deepest object sample inside the hand).
    ``geom`` (SDF + surface samples) may be passed in to share it across calls on the same object."""
    cfg = (cfg or OptimConfig()).for_opposition(str(init.config.opposition))
    dt, dev = hand.dtype, hand.device
    geom = geom or _geometry(hand, asset, cfg)
    B = init.q.shape[0]
    active = init.active_joints.to(dev).bool()
    q0 = init.q.to(dev, dt).detach()
    lo, hi = hand.lower[active], hand.upper[active]
    pos = init.wrist_pos.to(dev, dt).detach().clone().requires_grad_(True)
    rot = matrix_to_rot6d(init.wrist_rot.to(dev, dt)).detach().clone().requires_grad_(True)
    qa = q0[:, active].clamp(lo, hi).clone().requires_grad_(True)
    ridx = region_point_index(hand, init.target_regions)
    params = [{"params": [pos], "lr": cfg.lr_pos}, {"params": [rot], "lr": cfg.lr_rot}]
    if qa.shape[1]:
        params.append({"params": [qa], "lr": cfg.lr_joint})
    opt = torch.optim.Adam(params)
    base_lr = [g["lr"] for g in opt.param_groups]
    n_ramp = max(1, int(round(cfg.pen_ramp * cfg.steps)))

    def full_q(qa_: torch.Tensor) -> torch.Tensor:
        if not active.any():
            return q0
        q = q0.clone()
        q[:, active] = qa_
        return q

    use_pen_obj = bool(cfg.weights.pen_obj) and geom.n_points > 0
    use_local = use_pen_obj and cfg.pen_obj_local is not None and cfg.pen_obj_local < geom.n_points
    all_points = geom.row_points(B)  # (B, N, 3): every row's own object
    near = local = local_off = None
    warm: dict = {}
    off_all = _off_mask(geom, init, B)
    designated = designated_links(hand, init.target_regions)
    use_vote = bool(cfg.weights.vote) and _vote_part(geom, init) is not None and geom.n_points > 0
    vote_from = int(math.ceil(cfg.vote_start * cfg.steps))
    spen_from = int(math.ceil(cfg.spen_surface_start * cfg.steps))
    phases = {(v, sp): cfg.weights.model_copy(update={**({} if v else {"vote": 0.0}),
                                                     **({} if sp else {"spen_surface": 0.0})})
              for v in (False, True) for sp in (False, True)}
    vote_all = _vote_samples(geom, cfg.vote_points, B) if use_vote else None
    vote = None
    use_touch = _finger_term_on(cfg.weights, init) or bool(cfg.weights.spen_surface)  # candidates: every few steps
    cand: dict[str, torch.Tensor] | None = None
    edge_cand: dict[str, torch.Tensor] | None = None
    with_surface = bool(cfg.weights.pen or cfg.weights.spen_surface or _edge_term_on(cfg.weights, geom, init))

    for step in range(cfg.steps):
        frac = step / max(1, cfg.steps - 1)
        scale = cfg.lr_final + (1 - cfg.lr_final) * 0.5 * (1 + math.cos(math.pi * frac))
        for g, lr in zip(opt.param_groups, base_lr):
            g["lr"] = lr * scale
        pen_scale = min(1.0, cfg.pen_ramp_start + (1 - cfg.pen_ramp_start) * step / n_ramp)
        # one forward pass per step: the energy's, whose detached copy the no-grad rankings below use
        q_full = full_q(qa)
        st = hand.forward(pos, rot, q_full, with_surface=with_surface)
        sd = st.detached()
        if use_local and step % cfg.pen_obj_local_refresh == 0:
            idx = nearest_by_spheres(sd, all_points, cfg.pen_obj_local)
            local, local_off = _take(all_points, idx), (_take(off_all, idx) if off_all is not None else None)
        voting = use_vote and step >= vote_from
        if voting and (vote is None or step % cfg.pen_obj_local_refresh == 0):
            idx = nearest_by_spheres(sd, vote_all[0], cfg.vote_local)
            vote = (_take(vote_all[0], idx), _take(vote_all[1], idx))
        if use_pen_obj and step % cfg.pen_obj_rank_every == 0:
            near = nearest_object_points(hand, local if local is not None else all_points, pos.detach(),
                                         rot.detach(), sd.q, cfg.pen_obj_k or geom.n_points, state=sd)
        weights = phases[(voting or not use_vote, step >= spen_from)]
        # the exactly measured candidates are re-chosen every few steps (step 0 included) and when the set they
        # are drawn from changes
        refresh = (step % cfg.pen_obj_rank_every == 0 or step == spen_from
                   or (use_local and step % cfg.pen_obj_local_refresh == 0))
        if use_touch and refresh:
            cand = touch_candidates(hand, geom, pos.detach(), rot.detach(), sd.q, init, weights, local,
                                    cfg.spen_surface_k, state=sd)
        # the edge term's candidates: grasp_energies chooses them at this pose on a refresh (left in warm), the
        # steps between reuse them
        step_cand = {**(cand or {}), **(edge_cand or {})} if not refresh else cand
        terms = grasp_energies(hand, geom, pos, rot, q_full, init, weights, ridx, cfg.pen_k, cfg.pen_obj_k,
                               object_points=near, local_points=local, local_off=local_off, warm=warm,
                               designated=designated, vote_points=vote, candidates=step_cand, state=st)
        if refresh:
            edge_cand = warm.pop("edge_candidates", None)
        loss = _total(terms, cfg.weights, pen_scale).sum()
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        with torch.no_grad():
            qa.copy_(torch.maximum(torch.minimum(qa, hi), lo))

    with torch.no_grad():
        R = rot6d_to_matrix(rot)
        q = full_q(qa)
        final_vote = _vote_samples(geom, cfg.vote_points, B) if use_vote else None
        terms = grasp_energies(hand, geom, pos, R, q, init, cfg.weights, ridx, vote_points=final_vote)
        terms = {k: v.detach() for k, v in terms.items()}
        terms["total"] = _total(terms, cfg.weights)
        st = hand.forward(pos, R, q, with_surface=True)
        terms["pen_depth"] = penetration_hand_into_object(st, geom.sdf, reduce="max")
        if geom.n_points:
            near = nearest_object_points(hand, all_points, pos, R, q, 16)
            terms["pen_obj_depth"] = penetration_object_into_hand(st, hand, near, reduce="max")
        else:
            terms["pen_obj_depth"] = torch.zeros(B, dtype=dt, device=dev)
    return OptimResult(pos.detach().clone(), R.detach().clone(), q.detach().clone(), terms, init)


def batch_key(init: InitialPoses) -> tuple:
    """What grasps must share to be optimised in one batch: everything of the configuration but the target part
    (the type, its designated regions, the joints that move)."""
    c = init.config
    return (c.feix_id, c.opposition, c.palm_contact, tuple(c.active_fingers), tuple(init.target_regions),
            tuple(init.active_joints.bool().tolist()), init.q.shape[1], init.target_points.shape[1])


def can_batch(inits: Sequence[InitialPoses]) -> bool:
    """Whether :func:`optimise_many` can optimise these units together (same type, regions and moving joints)."""
    return len({batch_key(i) for i in inits}) <= 1


def optimise_many(hand: "HandModel", units: Sequence[tuple["ObjectAsset", InitialPoses]],
                  cfg: OptimConfig | None = None) -> list[OptimResult]:
    """Optimise the initial poses of several units (each ``(asset, init)``: one grasp type on one object) in one
    batch and return one :class:`OptimResult` per unit. The units must share their configuration but for the
    target part (:func:`can_batch`); each row sees only its own object (a stacked geometry). The same energy and
    steps as :func:`optimise` on each unit alone; larger batches cost less per grasp (small ops are per-call
    bound on a CPU, and a GPU wants large batches)."""
    if not units:
        return []
    inits = [init for _, init in units]
    if not can_batch(inits):
        raise ValueError("optimise_many: the units differ in grasp type, designated regions or moving joints")
    if len(units) == 1:
        return [optimise(hand, units[0][0], inits[0], cfg)]
    cfg = cfg or OptimConfig()
    geoms = [_geometry(hand, asset, cfg) for asset, _ in units]
    if len({g.n_points for g in geoms}) != 1:  # an object with fewer surface samples: one unit at a time
        return [optimise(hand, asset, init, cfg, geom=g) for (asset, init), g in zip(units, geoms)]
    sizes = [i.q.shape[0] for i in inits]
    geom = ObjectGeometry.stack(geoms, [i.config.part for i in inits], sizes)
    res = optimise(hand, units[0][0], InitialPoses.concat(inits), cfg, geom=geom)
    out, start = [], 0
    for unit_init, n in zip(inits, sizes):
        out.append(res.rows(slice(start, start + n), unit_init))
        start += n
    return out
