"""Hand-side quantities of a grasp state, from the hand model alone (no object, no contacts): per-finger flexion
(0..1 from the joint limits), the thumb's opposition (abducted in front of the palm or adducted beside it), the
aperture between thumb and fingertips, and the KB link role of every finger link.

Flexion joints are found per hand, not per name: a joint of a finger is a flexion joint when moving it changes the
fingertip's distance from the palm centre (an abduction joint swings the tip sideways, leaving it nearly
unchanged); its flexion is 0 at the limit where the finger is straightest and 1 at the other.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

from ..datagen.configuration import joint_fingers, role_links

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel

__all__ = ["HandGeometry", "hand_geometry", "finger_flexion", "thumb_opposition", "apertures", "link_role"]


@dataclass(frozen=True)
class HandGeometry:
    """Per-hand constants the features need (computed once per hand)."""

    flex_joints: dict[str, tuple[tuple[int, float], ...]]  # finger -> (joint index, +1 / -1 = q raises flexion)
    lower: np.ndarray
    upper: np.ndarray
    scale: float  # palm centre -> middle fingertip at the open pose (m)
    thumb_threshold: float  # thumb_opposition above it: abducted (midway between the pad and side pregrasps)
    max_aperture: float  # widest thumb-fingertip distance over the canonical poses (m)
    roles: dict[str, str]  # link -> KB role (proximal / middle / distal)


_CACHE: "weakref.WeakKeyDictionary[HandModel, HandGeometry]" = weakref.WeakKeyDictionary()  # per hand object


def _fk(hand: "HandModel", q: torch.Tensor):
    eye = torch.eye(3, dtype=hand.dtype)[None].expand(q.shape[0], -1, -1)
    return hand.forward(torch.zeros(q.shape[0], 3, dtype=hand.dtype), eye, q.to(hand.dtype), with_surface=False)


def _opp(hand: "HandModel", st, scale: float) -> np.ndarray:
    centre, normal, _ = hand.palm_frame(st)
    ti = hand.fingers.index("thumb")
    tip = st.fingertips[:, ti]
    return (((tip - centre) * normal).sum(-1) / scale).cpu().numpy()


def _aperture(hand: "HandModel", st) -> np.ndarray:
    tips = st.fingertips
    if "thumb" not in hand.fingers:
        return np.zeros(tips.shape[0])
    ti = hand.fingers.index("thumb")
    d = (tips - tips[:, ti:ti + 1]).norm(dim=-1)
    return d.max(-1).values.cpu().numpy()


def hand_geometry(hand: "HandModel") -> HandGeometry:
    if hand in _CACHE:
        return _CACHE[hand]
    lo, hi = hand.lower.cpu().double(), hand.upper.cpu().double()
    mid = (lo + hi) / 2
    jf = joint_fingers(hand)
    base = _fk(hand, mid[None])
    flex: dict[str, list[tuple[int, float]]] = {f: [] for f in hand.fingers}
    for fi, f in enumerate(hand.fingers):
        idx = [j for j, g in enumerate(jf) if g == f]
        centre, normal, approach = hand.palm_frame(base)
        root, lateral = centre[0], torch.linalg.cross(normal[0], approach[0])
        effects, sideways = [], []
        for j in idx:
            dq = torch.zeros_like(mid)
            dq[j] = 0.05 * float(hi[j] - lo[j])
            a = _fk(hand, (mid - dq)[None]).fingertips[0, fi]
            b = _fk(hand, (mid + dq)[None]).fingertips[0, fi]
            effects.append(float((b - root).norm() - (a - root).norm()))
            v = b - a
            sideways.append(float((v @ lateral).abs() / v.norm().clamp_min(1e-12)))
        top = max((abs(e) for e in effects), default=0.0)
        for j, e, side in zip(idx, effects, sideways):
            # abduction swings a finger's tip across the palm; the thumb's joints all count
            if top > 0 and abs(e) >= 0.25 * top and (f == "thumb" or side < 0.7):
                flex[f].append((j, 1.0 if e < 0 else -1.0))  # tip comes closer to the palm: q raises flexion
    poses = {n: hand.pose(n).double()[None] for n in hand.meta.pose_names}
    sts = {n: _fk(hand, q) for n, q in poses.items()}
    mi = hand.fingers.index("middle") if "middle" in hand.fingers else 0
    c, _, _ = hand.palm_frame(sts["open"])
    scale = float((sts["open"].fingertips[0, mi] - c[0]).norm())
    thr = 0.0
    if "thumb" in hand.fingers and "pad_pregrasp" in sts and "side_pregrasp" in sts:
        thr = float((_opp(hand, sts["pad_pregrasp"], scale)[0] + _opp(hand, sts["side_pregrasp"], scale)[0]) / 2)
    max_ap = float(max(_aperture(hand, s)[0] for s in sts.values()))
    roles: dict[str, str] = {}
    for f in hand.fingers:
        for role in ("proximal", "middle", "distal"):
            for ln in role_links(hand, f, role):
                roles.setdefault(ln, role)
        for ln in hand.meta.finger_links[f]:  # a link nearer the palm than the roles reach (a thumb's base)
            roles.setdefault(ln, "proximal")
    g = HandGeometry({f: tuple(v) for f, v in flex.items()}, lo.numpy(), hi.numpy(), scale, thr, max_ap, roles)
    _CACHE[hand] = g
    return g


def finger_flexion(hand: "HandModel", q: np.ndarray) -> dict[str, float]:
    """Flexion 0..1 of each finger at joints ``q`` (n_dof,): the mean over its flexion joints."""
    g = hand_geometry(hand)
    q = np.asarray(q, dtype=float)
    out = {}
    for f, joints in g.flex_joints.items():
        vals = []
        for j, sign in joints:
            span = g.upper[j] - g.lower[j]
            x = (q[j] - g.lower[j]) / span if span > 0 else 0.0
            vals.append(x if sign > 0 else 1.0 - x)
        out[f] = float(np.clip(np.mean(vals), 0.0, 1.0)) if vals else 0.0
    return out


def thumb_opposition(hand: "HandModel", q: np.ndarray) -> np.ndarray:
    """(B,) how far the thumb tip stands in front of the palm at joints ``q`` (B, n_dof), in hand lengths (above
    ``thumb_threshold``: abducted); one forward kinematics for the batch."""
    q = np.atleast_2d(np.asarray(q, float))
    if "thumb" not in hand.fingers:
        return np.zeros(len(q))
    return _opp(hand, _fk(hand, torch.as_tensor(q)), hand_geometry(hand).scale)


def apertures(hand: "HandModel", q: np.ndarray) -> np.ndarray:
    """(B,) the widest thumb-fingertip distance at joints ``q`` (B, n_dof) (m)."""
    return _aperture(hand, _fk(hand, torch.as_tensor(np.atleast_2d(np.asarray(q, float)))))


def link_role(hand: "HandModel", link: str) -> str:
    """The KB role of a hand link: proximal / middle / distal, or ``palm`` for the palm and other links."""
    return hand_geometry(hand).roles.get(link, "palm")
