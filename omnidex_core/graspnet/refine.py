"""Refine sampled grasps with DataGen's own optimiser and state derivation.

A network sample is an initial pose: close to a grasp, seldom touching the object exactly, often a few millimetres
to centimetres inside it. ``optimise_from`` treats the samples the way DataGen treats the Tax-DFCSampler's initial
poses: the grasp type's configuration (``datagen.configuration.f_config``: active fingers, designated contact
regions, part) gives each designated region a target on the object (its centre projected along its pad normal,
snapped onto the part), DataGen's energy (``datagen.optimize.optimise``: alignment to the targets, touch, wrench,
penetration both ways, self-penetration, limits, the part vote) runs for ``steps`` Adam steps from the sampled
pose, and ``datagen.states.derive_states`` derives the pregrasp (a clear approach) and the squeeze (joint targets
that press the contacts with balanced forces). So the network says where and how to grasp, and the physics of
holding comes from the same code as the dataset's grasps.

The grasp type and part come from the instruction when it names them (``instructed_type``, ``instructed_part``);
otherwise from each sample as it is (the Reasoner's classifier of the realised state, the affordance vote), so a
grasp without language is refined by what it already is.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import torch

from . import REFINE_STEPS
from .pose import DecodedGrasps

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset
    from ..taxonomy import GraspType

__all__ = ["instructed_type", "instructed_part", "initial_from_samples", "optimise_from", "optimise_with_energies",
           "refine_on_points"]

_WORD = re.compile(r"[a-z0-9]+")
_DIGIT_WORDS = {"finger", "fingers", "fingertip", "fingertips"}


def _words(text: str) -> list[str]:
    return _WORD.findall(text.lower())


def _find(words: list[str], phrase: list[str]) -> list[int]:
    n = len(phrase)
    return [i for i in range(len(words) - n + 1) if words[i:i + n] == phrase]


def instructed_type(text: str) -> "GraspType | None":
    """The Feix type an instruction names ("... a power Large Diameter grasp ..."), by its name or an alias of the
    taxonomy; the longest match wins. A one-word name followed by "finger" ("ring finger") is a digit, not the
    type. None when it names none."""
    from ..taxonomy import load_taxonomy

    words = _words(text)
    best: tuple[int, GraspType] | None = None
    for t in load_taxonomy():
        for label in (t.name, *t.aliases):
            phrase = _words(label)
            if not phrase:
                continue
            for i in _find(words, phrase):
                nxt = words[i + len(phrase)] if i + len(phrase) < len(words) else ""
                if len(phrase) == 1 and nxt in _DIGIT_WORDS:
                    continue
                size = sum(map(len, phrase))
                if best is None or size > best[0]:
                    best = (size, t)
    return None if best is None else best[1]


def instructed_part(text: str, asset: "ObjectAsset") -> str | None:
    """The part of ``asset`` an instruction names ("... by the handle ..."); the longest name wins; None if none."""
    words = _words(text)
    found = [p for p in asset.part_names if _find(words, _words(p))]
    return max(found, key=len) if found else None


def initial_from_samples(hand: "HandModel", asset: "ObjectAsset", config, wrist_pos: torch.Tensor,
                         wrist_rot: torch.Tensor, q: torch.Tensor):
    """DataGen's ``InitialPoses`` for sampled poses under a configuration: each designated region's target is
    its centre projected onto the object along the region's outward normal (first hit, else by the SDF;
    ``datagen.initial.project_onto_surface``), snapped to the nearest sample of the configuration's part when it
    lands elsewhere; the centre c is the targets' mean and the force direction v runs from the first primary
    target to the second."""
    from ..datagen.initial import active_joint_mask, project_onto_surface, region_centres, snap_to_part
    from ..datagen.types import InitialPoses

    dt, dev = hand.dtype, hand.device
    pos, R, q = (x.to(dev, dt) for x in (wrist_pos, wrist_rot, q))
    B = q.shape[0]
    regions = tuple(config.contact_regions)
    cen, nor = region_centres(hand, pos, R, q, regions)
    sdf = asset.sdf()
    tp, tn, lab = project_onto_surface(asset, sdf, cen.reshape(-1, 3).double().cpu().numpy(),
                                       nor.reshape(-1, 3).double().cpu().numpy())
    tp, tn = snap_to_part(asset, config.part, tp, tn, lab)  # the labels keep where the projection landed
    K = len(regions)
    tp_t = torch.as_tensor(tp, dtype=dt, device=dev).reshape(B, K, 3)
    tn_t = torch.as_tensor(tn, dtype=dt, device=dev).reshape(B, K, 3)
    a, b = (regions.index(r) for r in config.primary_regions)
    v = torch.nn.functional.normalize(tp_t[:, b] - tp_t[:, a], dim=-1)
    return InitialPoses(wrist_pos=pos.contiguous(), wrist_rot=R.contiguous(), q=q.contiguous(),
                        center=tp_t.mean(1), force_dir=v, target_points=tp_t, target_normals=tn_t,
                        target_regions=regions, active_joints=active_joint_mask(hand, config.active_fingers),
                        collisions=torch.zeros(B, dtype=torch.long, device=dev), config=config,
                        target_labels=torch.as_tensor(lab, device=dev).reshape(B, K))


def _realised_semantics(hand: "HandModel", asset: "ObjectAsset", grasps: DecodedGrasps
                        ) -> list[tuple[int | None, str | None]]:
    from ..datagen.semantics import realised_semantics
    from ..reasoner import classify_states

    sem = realised_semantics(hand, asset, grasps.grasp.to(hand.dtype))
    labels = classify_states(hand, asset, grasps.grasp.tolist())
    return [(lab.feix_id if lab.feix_id and lab.feix_id > 0 else None, vote or None)
            for lab, vote in zip(labels, sem.affordance_vote)]


def optimise_from(hand: "HandModel", asset: "ObjectAsset", grasps: DecodedGrasps, *,
                  grasp_type: "GraspType | int | str | None" = None, part: str | None = None,
                  steps: int = REFINE_STEPS, seed: int = 0, optim: dict | None = None,
                  states: dict | None = None) -> DecodedGrasps:
    """The samples ``grasps`` refined by DataGen's optimiser (:func:`optimise_with_energies`, without the
    energies)."""
    return optimise_with_energies(hand, asset, grasps, grasp_type=grasp_type, part=part, steps=steps, seed=seed,
                                  optim=optim, states=states)[0]


def optimise_with_energies(hand: "HandModel", asset: "ObjectAsset", grasps: DecodedGrasps, *,
                           grasp_type: "GraspType | int | str | None" = None, part: str | None = None,
                           steps: int = REFINE_STEPS, seed: int = 0, optim: dict | None = None,
                           states: dict | None = None) -> tuple[DecodedGrasps, dict[str, np.ndarray], np.ndarray]:
    """The samples ``grasps`` refined by DataGen's optimiser for ``steps`` steps and their pregrasp and squeeze
    derived by DataGen (module docstring). ``grasp_type`` / ``part``: the instructed ones (None: each sample's
    own, its realised type by the Reasoner's classifier and its affordance vote). The named part is taken even
    where DataGen's sampler would not pick it for the type (its size window); samples whose type the hand cannot
    do are returned unchanged. ``optim`` / ``states``: DataGen settings over the hand's
    (``datagen.hand_settings``). Also returns each sample's final energy terms (term -> (B,); NaN where a
    sample was not optimised or its configuration has no such term) and its configuration's active-finger count
    (0 where not optimised): the grasp critic's inputs (``graspnet.critic``)."""
    from ..datagen.configuration import f_config
    from ..datagen.hand_settings import optim_config, states_config
    from ..datagen.optimize import optimise
    from ..datagen.states import derive_states
    from ..errors import OmniDexError
    from ..hands.rotation import quat_wxyz_to_rotmat

    B = len(grasps.grasp)
    energies: dict[str, np.ndarray] = {}
    active = np.zeros(B, np.int64)
    if steps <= 0 or not B:
        return grasps, energies, active
    if grasp_type is not None:
        from ..taxonomy import GraspType, get_grasp_type

        grasp_type = (grasp_type if isinstance(grasp_type, GraspType) else get_grasp_type(grasp_type)).id
    if grasp_type is None or part is None:
        own = _realised_semantics(hand, asset, grasps)
        keys = [(grasp_type if grasp_type is not None else t, part if part is not None else p) for t, p in own]
    else:
        keys = [(grasp_type, part)] * B
    ocfg = optim_config({**(optim or {}), "steps": steps}, hand)
    scfg = states_config(states or {}, hand)
    out = [s.clone() for s in grasps]
    g = grasps.grasp.to(hand.dtype)
    for key in dict.fromkeys(keys):
        idx = [i for i, k in enumerate(keys) if k == key]
        t, p = key
        if t is None:
            continue
        try:
            config = f_config(t, hand, asset, np.random.default_rng(seed), part=p, require_fit=False)
        except OmniDexError:  # infeasible type on this hand, or no part suits it: left as sampled
            continue
        rows = torch.as_tensor(idx)
        init = initial_from_samples(hand, asset, config, g[rows, :3], quat_wxyz_to_rotmat(g[rows, 3:7]),
                                    g[rows, 7:])
        res = optimise(hand, asset, init, ocfg)
        batch = derive_states(hand, asset, res, scfg)
        for dst, src in zip(out, (batch.pregrasp, batch.grasp, batch.squeeze)):
            dst[rows] = src.to(dst.dtype)
        for k, v in res.energies.items():
            energies.setdefault(k, np.full(B, np.nan))[idx] = v.detach().double().cpu().numpy()
        active[idx] = len(config.active_fingers)
    return DecodedGrasps(*out), energies, active


def _near_fingers(hand: "HandModel", qpos: torch.Tensor, pts: torch.Tensor, within: float) -> list[tuple[str, ...]]:
    from ..datagen.semantics import state_from_qpos

    st = state_from_qpos(hand, qpos.float(), with_surface=False)
    d = hand.link_signed_distance(st, pts[None].expand(len(qpos), -1, -1).to(hand.dtype)).amin(1)  # (B, L)
    out = []
    for b in range(len(qpos)):
        out.append(tuple(f for f in hand.fingers
                         if min(float(d[b, hand.link_names.index(ln)]) for ln in hand.meta.finger_links[f]) < within))
    return out


def refine_on_points(hand: "HandModel", grasps: DecodedGrasps, *, cloud: np.ndarray,
                     fingers: Sequence[str] | None = None, steps: int = 30,
                     lr: float = 2e-3) -> DecodedGrasps:
    """A few dozen Adam steps of DataGen's energies on the grasp state (wrist, 6-D rotation, joints): the
    ``finger`` touch term for ``fingers`` (default: per grasp, the fingers within 1 cm of the object), the cloud's
    points into the hand, self-penetration and joint limits, with ``EnergyWeights``' default weights (there is no
    surface to measure the hand inside the object: with one, :func:`optimise_from` is the refinement). The
    squeeze keeps its joint offset from the grasp and the pregrasp its back-off and joints."""
    from ..datagen import EnergyWeights
    from ..datagen.energies import finger_touch, joint_limits, penetration_object_into_hand, self_penetration
    from ..hands.rotation import matrix_to_rot6d, quat_wxyz_to_rotmat, rot6d_to_matrix, rotmat_to_quat_wxyz

    if steps <= 0:
        return grasps
    w = EnergyWeights()
    dt = hand.dtype
    pts = torch.as_tensor(np.asarray(cloud)).to(dt)
    g = grasps.grasp.to(dt)
    B = len(g)
    groups = ([tuple(fingers)] * B if fingers else _near_fingers(hand, g, pts, 0.01))
    pos = g[:, :3].clone().requires_grad_(True)
    r6 = matrix_to_rot6d(quat_wxyz_to_rotmat(g[:, 3:7])).clone().requires_grad_(True)
    q = g[:, 7:].clone().requires_grad_(True)
    opt = torch.optim.Adam([pos, r6, q], lr=lr)
    obj = pts[None].expand(B, -1, -1)
    keys = sorted(set(groups))
    rows = {k: torch.tensor([i for i, gr in enumerate(groups) if gr == k]) for k in keys}
    for _ in range(steps):
        st = hand.forward(pos, rot6d_to_matrix(r6), q, with_surface=False)
        e = w.pen_obj * penetration_object_into_hand(st, hand, obj) + w.spen * self_penetration(st, hand) \
            + w.joints * joint_limits(q, hand)
        total = e.sum()
        for k in keys:
            if not k:
                continue
            idx = rows[k]
            sub = st if len(idx) == B else hand.forward(pos[idx], rot6d_to_matrix(r6[idx]), q[idx],
                                                        with_surface=False)  # one group: the batch's state
            total = total + w.touch * finger_touch(sub, hand, obj[idx], k, w.margin).sum()
        opt.zero_grad()
        total.backward()
        opt.step()
        with torch.no_grad():
            q.copy_(hand.clamp(q))
    with torch.no_grad():
        R = rot6d_to_matrix(r6)
        quat = rotmat_to_quat_wxyz(R)
        new_g = torch.cat([pos, quat, q], 1).double()
        old = grasps.grasp
        old_R = quat_wxyz_to_rotmat(old[:, 3:7].to(dt))
        back = (old_R.transpose(1, 2) @ (grasps.pregrasp[:, :3] - old[:, :3]).to(dt)[..., None])[..., 0]
        pre = torch.cat([pos + (R @ back[..., None])[..., 0], quat, grasps.pregrasp[:, 7:].to(dt)], 1).double()
        sq_q = hand.clamp((q + (grasps.squeeze[:, 7:] - old[:, 7:]).to(dt)))
        sq = torch.cat([pos, quat, sq_q], 1).double()
    return DecodedGrasps(pre, new_g, sq)
