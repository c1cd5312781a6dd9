"""Grasp taxonomy-aware configuration sampling: ``G = f_config(t_g)`` (the paper's S_f, S_l, S_c; v and c are per
sample and come from the AC-Sampler / Tax-DFCSampler).

From the taxonomy knowledge base (which digits touch, with which link roles and region kinds, the opposition, palm
contact, the pregrasp pose) and the hand's feasibility mapping (virtual fingers -> this hand's finger names) it
derives, for one hand:

- S_f ``active_fingers``: the hand's digits that touch (``VFMapping.contact_fingers``);
- S_l ``contact_links``: each digit's KB link roles mapped onto the hand's finger link list (see
  :func:`role_links`), plus ``"palm"`` -> the palm link when the palm touches;
- S_c ``contact_regions``: indices into ``hand.meta.regions`` on those links whose kind the KB names; a finger's
  *side* regions are narrowed to the side that faces the opposing digit (computed from the pregrasp pose FK, so
  it works for any naming: LEAP ``side_radial``, DLR ``..._side_z+``);
- the two primary regions: pad -> VF1 (thumb) distal pad vs the first VF2 digit's distal pad (tip regions for
  Tip Pinch); side -> thumb pad vs the first VF2 digit's side facing it (Adduction Grip: index side vs middle
  side); palm -> the palm region vs the pad of the central VF2 finger;
- the pregrasp pose and the target part, chosen among :func:`feasible_parts` (affordance compatibility table +
  the type's object-size range against the part's measured local thickness + with a hand, the part long enough
  for the digits that lie side by side on it, :func:`finger_row`) uniformly over affordance classes, then
  uniformly over parts with that affordance.

All random choices come from the numpy Generator passed in (deterministic given its seed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import OmniDexError
from .types import GraspConfiguration

if TYPE_CHECKING:  # pragma: no cover
    from ..hands.model import HandModel
    from ..objects.asset import ObjectAsset
    from ..taxonomy.models import GraspType

__all__ = ["DataGenError", "NoSuitablePartError", "f_config", "feasible_parts", "part_compatibility",
           "part_thickness", "part_spans", "part_length", "finger_row", "FIT_FACTOR", "separation_window",
           "role_links", "AFFORDANCE_RULES", "PartCheck",
           "joint_fingers", "spread_pose"]


class DataGenError(OmniDexError):
    """Root of the DataGen samplers' errors."""


class NoSuitablePartError(DataGenError):
    """A grasp type has no part of an object it can be applied to (affordance or size)."""

    def __init__(self, type_name: str, feix_id: int, obj: str, reasons: dict[str, str]):
        self.feix_id, self.object, self.reasons = feix_id, obj, dict(reasons)
        why = "; ".join(f"{p}: {r}" for p, r in reasons.items())
        super().__init__(f"grasp type {feix_id} {type_name!r} has no suitable part on object {obj!r} ({why}); "
                         f"skip this (object, type) pair (see datagen.configuration.feasible_parts)")


# Which coarse classes / oppositions may target a part of each affordance. ``None`` = every type.
# Blades and points are never grasped; pressing, pouring and prying parts are for fingers, not a palm wrap.
_ALL = None
AFFORDANCE_RULES: dict[str, dict[str, Any] | None] = {
    "HandleGrasp": _ALL, "WrapGrasp": _ALL, "Twist": _ALL, "Lift": _ALL, "Open": _ALL, "Pull": _ALL,
    "Push": _ALL, "Lever": _ALL, "Support": _ALL, "None": _ALL,
    "Press": {"coarse": ("precision", "intermediate"), "no_palm": True},
    "Pour": {"coarse": ("precision", "intermediate"), "no_palm": True},
    "Hammer": {"coarse": ("precision", "intermediate"), "no_palm": True},
    "Pry": {"coarse": ("precision", "intermediate"), "no_palm": True},
    "Cut": {"never": True}, "Stab": {"never": True},
}

# Size tolerance around the KB's human-hand size range (robot hands are larger and the optimiser adapts).
SIZE_TOLERANCE = (0.5, 1.5)
REACH_CLEARANCE = 0.008  # m, = the initial-pose sampler's default clearance
MIN_FRACTION = 0.05  # a part fits when at least this fraction of its thickness samples lies in the window
# Side-by-side digits: the part must be at least this fraction of the designated non-opposing fingers' spread at
# the type's pregrasp pose long (the fingers may adduct and converge somewhat from that pose).
FIT_FACTOR = 0.6
_THICKNESS_SAMPLES = 384

_thickness_cache: dict[tuple[str, str], np.ndarray] = {}
_extent_cache: dict[tuple[str, str], float] = {}
_hand_cache: dict[tuple[int, str], Any] = {}


def _grasp_type(t: "GraspType | int | str") -> "GraspType":
    from ..taxonomy import get_grasp_type
    from ..taxonomy.models import GraspType

    return t if isinstance(t, GraspType) else get_grasp_type(t)


# -- object side --------------------------------------------------------------------------------------------------
def part_spans(asset: "ObjectAsset", part: str, n: int = _THICKNESS_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Spans two opposing contacts on one part can have: for ``n`` area-uniform points on the part, the distances
    along the inward normal to every point where that ray LEAVES the object through the same part (the wall of
    a mug gives its wall thickness and its outer diameter; a handle bar its thickness). Returns
    ``(ray, span)``: (S,) ray index and (S,) span in metres. Deterministic, cached per (content hash, part)."""
    key = (asset.content_hash, part)
    if key not in _thickness_cache:
        s = asset.sample_surface(n, seed=1234, part=part)
        d = -s.normals
        locs, ray_idx, tri = asset.mesh.ray.intersects_location(s.points + 1e-5 * d, d, multiple_hits=True)
        exits = (np.asarray(asset.mesh.face_normals)[tri] * d[ray_idx]).sum(1) > 0
        same = asset.face_labels[tri] == asset.part_index(part)
        dist = np.linalg.norm(locs - s.points[ray_idx], axis=1)
        keep = exits & same & (dist > 1e-4)
        _thickness_cache[key] = (ray_idx[keep].astype(np.int64), dist[keep])
    return _thickness_cache[key]


def part_thickness(asset: "ObjectAsset", part: str) -> np.ndarray:
    """Sorted local thickness samples (metres) of one part: the first same-part exit of each inward ray."""
    ray, span = part_spans(asset, part)
    if not len(ray):
        return span
    order = np.lexsort((span, ray))
    r, sp = ray[order], span[order]
    first = np.ones(len(r), bool)
    first[1:] = r[1:] != r[:-1]
    return np.sort(sp[first])


def part_length(asset: "ObjectAsset", part: str, n: int = 512) -> float:
    """Longest edge (metres) of the oriented bounding box of ``n`` area-uniform samples of one part (how long a
    row of side-by-side fingers on it may be). Deterministic, cached per (content hash, part)."""
    key = (asset.content_hash, part)
    if key not in _extent_cache:
        import trimesh

        pts = asset.sample_surface(n, seed=1234, part=part).points
        _extent_cache[key] = float(max(trimesh.PointCloud(pts).bounding_box_oriented.primitive.extents))
    return _extent_cache[key]


def finger_row(grasp_type: "GraspType | int | str", hand: "HandModel") -> tuple[tuple[str, ...], float]:
    """The designated digits that lie side by side on the object (every contact digit except the thumb and the
    first virtual finger, which oppose them) and the largest distance (metres) between their contact regions'
    centres at the type's pregrasp pose (0 for fewer than two digits)."""
    t = _grasp_type(grasp_type)
    key = (id(hand), f"row:{t.id}")
    if key not in _hand_cache:
        s = _structure(t, hand)
        geo = region_geometry(hand, s["pose"])
        opposing = set(s["mapping"].vf1) | {"thumb", "palm"}
        row = tuple(f for f in s["fingers"] if f not in opposing)
        regs = hand.meta.regions
        cents = [geo.center[[i for i in s["regions"] if regs[i].finger == f]].mean(0) for f in row
                 if any(regs[i].finger == f for i in s["regions"])]
        spread = max((float(np.linalg.norm(a - b)) for i, a in enumerate(cents) for b in cents[i + 1:]), default=0.0)
        _hand_cache[key] = (row, spread)
    return _hand_cache[key]


def _fraction_in(asset: "ObjectAsset", part: str, lo: float, hi: float) -> float:
    ray, span = part_spans(asset, part)
    ok = np.unique(ray[(span >= lo) & (span <= hi)])
    return len(ok) / _THICKNESS_SAMPLES


def separation_window(grasp_type: "GraspType | int | str", hand: "HandModel | None" = None) -> tuple[float, float]:
    """Allowed distance (metres) between the two primary contacts: the type's object size range widened by
    ``SIZE_TOLERANCE``, capped by the hand's reach between its primary regions when a hand is given."""
    t = _grasp_type(grasp_type)
    lo = t.object_size_mm.min * SIZE_TOLERANCE[0] / 1000.0
    hi = t.object_size_mm.max * SIZE_TOLERANCE[1] / 1000.0
    if hand is not None:  # the regions must straddle the contacts with the sampler's clearance on both sides
        hi = min(hi, _hand_reach(hand, t) - 2 * REACH_CLEARANCE)
    return max(lo, 1e-4), max(hi, max(lo, 1e-4) * 1.01)


@dataclass(frozen=True)
class PartCheck:
    part: str
    affordance: str
    ok: bool
    reason: str  # "" when ok
    fraction: float  # share of the part's surface with an opposing span inside the separation window


def part_compatibility(grasp_type: "GraspType | int | str", asset: "ObjectAsset",
                       hand: "HandModel | None" = None) -> list[PartCheck]:
    """Per part of ``asset``: can ``grasp_type`` target it (affordance table + size), and why not."""
    t = _grasp_type(grasp_type)
    lo, hi = separation_window(t, hand)
    out = []
    for p in asset.parts:
        aff = p.affordance.value
        rule = AFFORDANCE_RULES.get(aff, _ALL)
        reason = ""
        if rule is not None:
            if rule.get("never"):
                reason = f"affordance {aff} is never grasped"
            elif "coarse" in rule and t.coarse not in rule["coarse"]:
                reason = f"affordance {aff} is for {'/'.join(rule['coarse'])} types, not {t.coarse}"
            elif rule.get("no_palm") and t.opposition == "palm":
                reason = f"affordance {aff} is not held with palm opposition"
        frac = _fraction_in(asset, p.name, lo, hi) if not reason else 0.0
        if not reason and frac < MIN_FRACTION:
            _, span = part_spans(asset, p.name)
            rng_mm = f"{span.min() * 1000:.0f}-{span.max() * 1000:.0f} mm" if len(span) else "none"
            reason = (f"size: spans across the part {rng_mm}, {frac:.0%} of the surface has one within "
                      f"{lo * 1000:.0f}-{hi * 1000:.0f} mm")
        if not reason and hand is not None:
            row, spread = finger_row(t, hand)
            length = part_length(asset, p.name)
            if length < FIT_FACTOR * spread:
                reason = (f"fit: {', '.join(row)} lie {spread * 1000:.0f} mm apart at the pregrasp pose, the part "
                          f"is {length * 1000:.0f} mm long (needs >= {FIT_FACTOR:.0%} of that)")
        out.append(PartCheck(p.name, aff, not reason, reason, frac))
    return out


def feasible_parts(grasp_type: "GraspType | int | str", asset: "ObjectAsset", hand: "HandModel | None" = None
                   ) -> list[str]:
    """Names of the parts of ``asset`` that ``grasp_type`` can target (empty: skip this pair). A part with
    affordance ``None`` counts only when the object has no other suitable part."""
    ok = [c for c in part_compatibility(grasp_type, asset, hand) if c.ok]
    functional = [c.part for c in ok if c.affordance != "None"]
    return functional or [c.part for c in ok]


def _choose_part(t: "GraspType", asset: "ObjectAsset", rng: np.random.Generator, hand: "HandModel | None",
                 part: str | None, require_fit: bool = True) -> str:
    if part is not None and not require_fit:
        asset.part_index(part)  # raises ObjectError listing the parts
        return part
    checks = part_compatibility(t, asset, hand)
    if part is not None:
        asset.part_index(part)  # raises ObjectError listing the parts
        c = next(c for c in checks if c.part == part)
        if not c.ok:
            raise NoSuitablePartError(t.name, t.id, asset.name, {c.part: c.reason})
        return part
    parts = feasible_parts(t, asset, hand)
    if not parts:
        raise NoSuitablePartError(t.name, t.id, asset.name, {c.part: c.reason for c in checks})
    by_aff: dict[str, list[str]] = {}
    for p in parts:
        by_aff.setdefault(asset.part(p).affordance.value, []).append(p)
    affs = sorted(by_aff)
    group = by_aff[affs[int(rng.integers(len(affs)))]]
    return group[int(rng.integers(len(group)))]


# -- hand side ----------------------------------------------------------------------------------------------------
def role_links(hand: "HandModel", finger: str, role: str) -> tuple[str, ...]:
    """The hand links of ``finger`` that play a KB link role, counted from the fingertip.

    Fingers: tip/distal = last link, middle = second last, proximal = every link before (LEAP's mcp_joint+pip).
    Thumb (a human thumb has two phalanges): tip/distal = last link, proximal and middle = second last."""
    links = hand.meta.finger_links[finger]
    n = len(links)
    if role in ("tip", "distal") or n == 1:
        return (links[-1],)
    if finger == "thumb" or role == "middle" or n == 2:
        return (links[-2],)
    return tuple(links[:-2])


@dataclass(frozen=True)
class _RegionGeo:
    center: np.ndarray  # (R_regions, 3) base frame at the pose
    normal: np.ndarray  # (R_regions, 3)


def region_geometry(hand: "HandModel", pose: str) -> _RegionGeo:
    """Centres and mean outward normals (base frame) of every contact region at a canonical pose (cached)."""
    key = (id(hand), pose)
    if key not in _hand_cache:
        import torch

        with torch.no_grad():
            st = hand.forward(None, None, hand.pose(pose)[None], with_surface=False)
        cp, cn = st.contact_points[0].double().cpu().numpy(), st.contact_normals[0].double().cpu().numpy()
        c = np.stack([cp[r.start:r.stop].mean(0) for r in hand.meta.regions])
        nr = np.stack([cn[r.start:r.stop].mean(0) for r in hand.meta.regions])
        nr /= np.linalg.norm(nr, axis=1, keepdims=True) + 1e-12
        _hand_cache[key] = _RegionGeo(c, nr)
    return _hand_cache[key]


def _pose_name(hand: "HandModel", t: "GraspType") -> str:
    return t.pose.pregrasp if t.pose.pregrasp in hand.meta.pose_names else "open"


def _regions_of(hand: "HandModel", finger: str, links: tuple[str, ...], kinds: tuple[str, ...]) -> list[int]:
    return [r.index for r in hand.meta.regions if r.finger == finger and r.link in links and r.kind in kinds]


def _facing(hand: "HandModel", geo: _RegionGeo, regions: list[int], toward: np.ndarray) -> list[int]:
    """Of the side regions in ``regions``, keep per link the one whose normal points most towards ``toward``."""
    out, sides = [], {}
    for i in regions:
        r = hand.meta.regions[i]
        if r.kind != "side":
            out.append(i)
            continue
        d = toward - geo.center[i]
        score = float(geo.normal[i] @ (d / (np.linalg.norm(d) + 1e-12)))
        if r.link not in sides or score > sides[r.link][1]:
            sides[r.link] = (i, score)
    return sorted(out + [i for i, _ in sides.values()])


def _digit_anchor(hand: "HandModel", geo: _RegionGeo, finger: str) -> np.ndarray:
    """A point on a digit's distal link (its pad centre, else any region on the last link)."""
    last = hand.meta.finger_links[finger][-1]
    idx = [r.index for r in hand.meta.regions if r.finger == finger and r.link == last]
    pads = [i for i in idx if hand.meta.regions[i].kind == "pad"] or idx
    return geo.center[pads].mean(0)


def _side_target(hand: "HandModel", geo: _RegionGeo, finger: str, vf1: tuple[str, ...], vf2: tuple[str, ...]
                 ) -> np.ndarray:
    """Where a digit's touching side must face: the thumb faces the index; a non-thumb VF1 (Adduction Grip)
    faces the first VF2 digit; every other finger faces the VF1 digit (the thumb, radial side)."""
    fingers = hand.meta.fingers
    if finger == "thumb":
        other = "index" if "index" in fingers else next(f for f in fingers if f != "thumb")
    elif finger in vf1 and vf2:
        other = vf2[0]
    elif vf1 and vf1[0] in fingers and vf1[0] != finger:
        other = vf1[0]
    else:
        other = "thumb" if "thumb" in fingers else fingers[0]
    return _digit_anchor(hand, geo, other)


_ROLE_ORDER = ("tip", "distal", "middle", "proximal")


def _primary_region(hand: "HandModel", geo: _RegionGeo, t: "GraspType", finger: str, kind_pref: tuple[str, ...],
                    role_pref: tuple[str, ...], toward: np.ndarray) -> int:
    spec = t.contacts.get(finger)  # type: ignore[call-overload]
    roles = tuple(spec.links) if spec is not None else ("distal",)
    kinds = tuple(spec.regions) if spec is not None else ("pad",)
    role = next((r for r in role_pref if r in roles), roles[0])
    kind = next((k for k in kind_pref if k in kinds), kinds[0])
    for r_try, k_try in ((role, kind), (role, "pad"), ("distal", kind), ("distal", "pad")):
        links = role_links(hand, finger, r_try)
        cand = _regions_of(hand, finger, links, (k_try,))
        if cand:
            cand = _facing(hand, geo, cand, toward) if k_try == "side" else cand
            # the region nearest the fingertip on the most distal of the candidate links
            order = hand.meta.finger_links[finger]
            return max(cand, key=lambda i: (order.index(hand.meta.regions[i].link),
                                            hand.meta.regions[i].kind == k_try,
                                            -i))
    raise DataGenError(f"hand {hand.name!r} has no contact region on finger {finger!r} for grasp type "
                       f"{t.id} {t.name!r}")


def _palm_region(hand: "HandModel", geo: _RegionGeo) -> int:
    palms = [r.index for r in hand.meta.regions if r.kind == "palm"]
    if not palms:
        raise DataGenError(f"hand {hand.name!r} has no palm contact region (annotation contact_regions)")
    c = np.asarray(hand.annotation.palm.center, float)
    return min(palms, key=lambda i: float(np.linalg.norm(geo.center[i] - c)))


def _mapping(t: "GraspType", hand: "HandModel"):
    from ..taxonomy import feasible_types, infeasible_types

    key = (id(hand), "feasible")
    if key not in _hand_cache:
        _hand_cache[key] = {ft.type.id: ft for ft in feasible_types(hand.meta.fingers, hand.name)}
    ft = _hand_cache[key].get(t.id)
    if ft is None:
        why = next((v.reason for v in infeasible_types(hand.meta.fingers, hand.name) if v.type.id == t.id), "")
        ok = ", ".join(str(i) for i in sorted(_hand_cache[key]))
        raise DataGenError(f"grasp type {t.id} {t.name!r} is infeasible on hand {hand.name!r}: {why}; "
                           f"feasible ids: {ok}")
    return ft


def _structure(t: "GraspType", hand: "HandModel") -> dict[str, Any]:
    """Everything of the configuration that depends on (type, hand) only (cached)."""
    key = (id(hand), f"structure:{t.id}")
    if key in _hand_cache:
        return _hand_cache[key]
    ft = _mapping(t, hand)
    m = ft.mapping
    pose = _pose_name(hand, t)
    geo = region_geometry(hand, pose)
    vf1, vf2 = tuple(m.vf1), tuple(m.vf2)
    fingers = [f for f in hand.meta.fingers if f in m.contact_fingers]
    fingers = [f for f in ("thumb", "index", "middle", "ring", "little") if f in fingers]
    links: dict[str, tuple[str, ...]] = {}
    regions: list[int] = []
    for f in fingers:
        spec = t.contacts.get(f)  # type: ignore[call-overload]
        roles, kinds = (tuple(spec.links), tuple(spec.regions)) if spec is not None else (("distal",), ("pad",))
        toward = _side_target(hand, geo, f, vf1, vf2)
        f_links: list[str] = []
        f_regions: list[int] = []
        for role in roles:
            for ln in role_links(hand, f, role):
                want = ("tip",) if role == "tip" else kinds
                cand = _regions_of(hand, f, (ln,), want)
                cand = _facing(hand, geo, cand, toward)
                if cand and ln not in f_links:
                    f_links.append(ln)
                    f_regions += [i for i in cand if i not in f_regions]
        if not f_regions:  # no region of the named kinds on the mapped links: their pads, else the distal pad
            ln = tuple(dict.fromkeys(x for role in roles for x in role_links(hand, f, role)))
            f_regions = _regions_of(hand, f, ln, ("pad",))
            if not f_regions:
                ln = role_links(hand, f, "distal")
                f_regions = _regions_of(hand, f, ln, ("pad", "tip"))
            f_links = sorted({hand.meta.regions[i].link for i in f_regions})
        order = hand.meta.finger_links[f]
        links[f] = tuple(sorted(f_links, key=order.index))
        regions += f_regions
    palm_contact = bool(t.palm_contact or "palm" in vf1)
    if palm_contact:
        links["palm"] = (hand.meta.palm_link,)
        regions += [r.index for r in hand.meta.regions if r.kind == "palm"]

    opposition = str(t.opposition)
    if "palm" in vf1:
        first = _palm_region(hand, geo)
        centre_f = vf2[(len(vf2) - 1) // 2]
        second = _primary_region(hand, geo, t, centre_f, ("pad",), ("middle", "distal", "proximal"),
                                 geo.center[first])
    else:
        f1, f2 = vf1[0], vf2[0]
        tip = lambda f: t.contacts.get(f) is not None and tuple(t.contacts[f].regions) == ("tip",)  # noqa: E731
        if opposition == "side":
            k1 = ("side",) if f1 != "thumb" else ("pad",)
            first = _primary_region(hand, geo, t, f1, k1, ("middle", "distal", "proximal"),
                                    _side_target(hand, geo, f1, vf1, vf2))
            second = _primary_region(hand, geo, t, f2, ("side",), ("middle", "distal", "proximal"),
                                     _side_target(hand, geo, f2, vf1, vf2))
        else:
            k1 = ("tip",) if tip(f1) else ("pad",)
            k2 = ("tip",) if tip(f2) else ("pad",)
            first = _primary_region(hand, geo, t, f1, k1, _ROLE_ORDER, geo.center[0])
            second = _primary_region(hand, geo, t, f2, k2, _ROLE_ORDER, geo.center[0])
    for i in (first, second):
        if i not in regions:
            regions.append(i)
    spread = opposition == "side" and bool(vf1) and vf1[0] != "thumb" and "palm" not in vf1
    out = dict(spread=spread, mapping=m, note=ft.note, pose=pose, fingers=tuple(fingers), links=links,
               regions=tuple(sorted(set(regions))), primary=(first, second), palm_contact=palm_contact,
               opposition="palm" if "palm" in vf1 else opposition)
    _hand_cache[key] = out
    return out


def joint_fingers(hand: "HandModel") -> list[str | None]:
    """Finger of each actuated joint (``hand.joint_names`` order), ``None`` for a joint outside every finger: the
    first finger link at or below the joint's child link in the URDF tree."""
    key = (id(hand), "joint_fingers")
    if key in _hand_cache:
        return list(_hand_cache[key])
    urdf = hand.description.urdf
    finger_of = {ln: f for f, links in hand.meta.finger_links.items() for ln in links}
    children: dict[str, list[str]] = {}
    for j in urdf.joints.values():
        children.setdefault(j.parent, []).append(j.child)
    out: list[str | None] = []
    for jn in hand.joint_names:
        stack, found = [urdf.joints[jn].child], None
        while stack and found is None:
            ln = stack.pop(0)
            found = finger_of.get(ln)
            stack += children.get(ln, [])
        out.append(found)
    _hand_cache[key] = tuple(out)
    return out


def spread_pose(hand: "HandModel", primary: tuple[int, int], steps: int = 20, step: float = 0.025) -> np.ndarray:
    """The ``open`` pose with the joints of the two primary regions' fingers moved to spread those regions apart
    side by side (projected sign-gradient ascent on their separation along the line joining them at ``open``,
    penalising motion out of the palm plane; at most ``steps * step`` rad per joint, within the limits): for
    Adduction Grip the object sits between two fingers, which ``open`` alone does not separate. Returns (n_dof,)."""
    import torch

    key = (id(hand), f"spread:{primary}")
    if key in _hand_cache:
        return _hand_cache[key]
    regs = hand.meta.regions
    fingers = {regs[i].finger for i in primary}
    mask = torch.tensor([f in fingers for f in joint_fingers(hand)], dtype=hand.dtype, device=hand.device)
    q = (hand.pose("open") if "open" in hand.meta.pose_names else hand.clamp(
        torch.zeros(1, hand.n_dof, dtype=hand.dtype, device=hand.device))[0]).clone()[None]
    n_palm = torch.as_tensor(hand.annotation.palm.normal, dtype=hand.dtype, device=hand.device)

    def gap(qq):
        st = hand.forward(None, None, qq, with_surface=False)
        a = st.contact_points[:, regs[primary[0]].start:regs[primary[0]].stop].mean(1)
        b = st.contact_points[:, regs[primary[1]].start:regs[primary[1]].stop].mean(1)
        return (b - a)[0]

    with torch.no_grad():
        u0 = torch.nn.functional.normalize(gap(q), dim=0)
    for _ in range(steps):
        with torch.enable_grad():
            q.requires_grad_(True)
            d = gap(q)
            (g,) = torch.autograd.grad((d * u0).sum() - 2.0 * (d * n_palm).sum().abs(), q)
        with torch.no_grad():
            q = hand.clamp(q + step * torch.sign(g) * mask)
    out = q.detach()[0].cpu().numpy().astype(float)
    _hand_cache[key] = out
    return out


def _hand_reach(hand: "HandModel", t: "GraspType") -> float:
    """Largest primary-contact separation the hand can straddle: the distance between the two primary regions
    along their opposition axis over the open and pregrasp poses (palm types: palm centre to the fingertips'
    reach, 2/pi of the finger length, as a wrap needs the fingers around half the object)."""
    s = _structure(t, hand)
    a, b = s["primary"]
    best = 0.0
    if s["spread"]:
        import torch

        with torch.no_grad():
            q = torch.as_tensor(spread_pose(hand, s["primary"]), dtype=hand.dtype, device=hand.device)[None]
            st = hand.forward(None, None, q, with_surface=False)
        ra, rb = hand.meta.regions[a], hand.meta.regions[b]
        best = float((st.contact_points[0, ra.start:ra.stop].mean(0) - st.contact_points[0, rb.start:rb.stop].mean(0)
                      ).norm())
    for pose in {s["pose"], "open"} & set(hand.meta.pose_names):
        g = region_geometry(hand, pose)
        if s["opposition"] == "palm":
            tip = g.center[b]
            best = max(best, 2.0 / np.pi * float(np.linalg.norm(tip - g.center[a])) * 1.5)
        else:
            best = max(best, float(np.linalg.norm(g.center[b] - g.center[a])))
    return best


def f_config(grasp_type: "GraspType | int | str", hand: "HandModel", asset: "ObjectAsset",
             rng: np.random.Generator, part: str | None = None, require_fit: bool = True) -> GraspConfiguration:
    """Sample a grasp configuration G for ``grasp_type`` on ``hand`` and ``asset`` (target part drawn from
    :func:`feasible_parts` unless ``part`` is given; a given part must suit the type unless ``require_fit`` is
    False: an instruction that names type and part is taken at its word).

    Raises ``DataGenError`` when the type is infeasible on the hand and ``NoSuitablePartError`` when no part of
    the object suits it. ``extra`` carries: vf1, vf2, vf3 (hand digits), separation_m (lo, hi) for the
    AC-Sampler, size_mm (dimension, min, max), mapping_note, open_q (None, or the joint vector the initial-pose
    sampler opens towards instead of ``open``: Adduction Grip spreads the two fingers apart)."""
    t = _grasp_type(grasp_type)
    s = _structure(t, hand)
    chosen = _choose_part(t, asset, rng, hand, part, require_fit)
    m = s["mapping"]
    extra = {"vf1": tuple(m.vf1), "vf2": tuple(m.vf2), "vf3": tuple(m.vf3),
             "separation_m": separation_window(t, hand),
             "size_mm": (str(t.object_size_mm.dimension), t.object_size_mm.min, t.object_size_mm.max),
             "mapping_note": s["note"], "hand": hand.name, "object": asset.name,
             # the pose the initial sampler opens the fingers towards ("open", or a spread pose for Adduction Grip)
             "open_q": tuple(spread_pose(hand, s["primary"]).tolist()) if s["spread"] else None}
    return GraspConfiguration(
        feix_id=t.id, feix_name=t.name, coarse=str(t.coarse), opposition=s["opposition"],
        active_fingers=s["fingers"], contact_links=dict(s["links"]), contact_regions=s["regions"],
        primary_regions=s["primary"], pregrasp_pose=s["pose"], part=chosen,
        affordance=asset.part(chosen).affordance.value, palm_contact=s["palm_contact"], extra=extra)
