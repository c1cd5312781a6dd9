"""Written, checkable definitions of the grasp types, applied to a grasp as it is (the labelled set's labeller).

Each feasible type of a hand is defined by clauses over a :class:`GraspState` (what is observed of the realised
grasp), every clause derived from the type's entry in the taxonomy knowledge base (``omnidex_core/taxonomy``):

=========  =======================================================================================  ======
clause     holds when                                                                                weight
=========  =======================================================================================  ======
palm       the palm touches the object iff the type has palm contact                                 3
digits     every required digit of the type (on this hand) touches, and no digit outside its          3
           contact digits (optional ones allowed)
thumb      a type whose thumb touches: the thumb is abducted (in front of the palm) or adducted      2
           (beside it) as the type says; a type without the thumb: the thumb does not touch
phalanges  a type whose fingers touch with proximal phalanges (a wrap): some finger touches with a    1
           proximal or middle phalanx; with middle phalanges (no proximal): some finger touches with a
           middle phalanx and none with a proximal one; with the distal pads only: no finger touches
           with a proximal or middle phalanx
flexion    the mean flexion of the touching fingers lies in the band of the type's flexion level     1
           (extended 0-0.3, slight 0.1-0.5, medium 0.3-0.75, strong 0.55-1)
size       the touched part's size (its smallest oriented-box extent; for a ``width`` range the      1
           thumb-fingertip aperture) lies within the type's range, widened by 20 %
shape      a sphere or disc type: the touched part is ball-like (extents within 1.5x) or disc-like    1
           (two long extents, one short); a cylinder type (1-3): the part is elongated
regions    a digit the type has touch with its side only (or its tip only) touches with that kind     1
           of surface region (the hand annotation's pad / tip / side regions)
=========  =======================================================================================  ======

The label is the type with the smallest weighted sum of violated clauses (ties: the size closest to the range's
centre in log ratio, then the lower Feix id); its coarse class is the type's. A grasp is *human-like* when its
label violates no clause, at least two digits (or the palm and a digit) touch, and the thumb or the palm opposes
the fingers. :func:`definition_text` writes a type's clauses as the knowledge base's documents show them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..taxonomy import feasible_types, load_taxonomy
from ..taxonomy.models import GraspType

__all__ = ["phalanx_kind", "GraspState", "Clause", "TypeDefinition", "DefinitionLabel", "type_definitions", "apply_definitions",
           "definition_text", "FLEXION_BANDS", "part_shape"]

FLEXION_BANDS: dict[str, tuple[float, float]] = {"extended": (0.0, 0.3), "slight": (0.1, 0.5),
                                                 "medium": (0.3, 0.75), "strong": (0.55, 1.0)}
SIZE_SLACK = 0.2
WEIGHTS = {"palm": 3.0, "digits": 3.0, "thumb": 2.0, "phalanges": 1.0, "flexion": 1.0, "size": 1.0, "shape": 1.0,
           "regions": 1.0}
_SPHERES, _DISCS, _CYLINDERS = {11, 13, 26, 28}, {10, 12}, {1, 2, 3}


def phalanx_kind(t: GraspType) -> str:
    """How a type's fingers (not the thumb) touch: ``wrap`` (some with a proximal phalanx), ``middle`` (some with
    a middle phalanx, none with a proximal one) or ``distal`` (distal pads / tips only)."""
    links = {ln for d, c in t.contacts.items() if d != "thumb" for ln in c.links}
    return "wrap" if "proximal" in links else "middle" if "middle" in links else "distal"


def part_shape(size_mm: list[float]) -> str:
    """``ball`` / ``disc`` / ``elongated`` from sorted oriented-box extents."""
    a, b, c = (max(v, 1e-6) for v in sorted(size_mm)[:3])
    if c / a < 1.5:
        return "ball"
    if b / a > 2.0 and c / b < 1.5:
        return "disc"
    return "elongated"


@dataclass
class GraspState:
    """What is observed of one grasp: the facts the clauses test."""

    palm: bool
    digits: set[str]
    roles: dict[str, set[str]]  # digit -> phalanges touching (proximal / middle / distal)
    thumb_abducted: bool
    flexion: dict[str, float]  # finger -> 0..1
    part_size_mm: list[float]  # the touched part's oriented-box extents, smallest first
    aperture_mm: float
    regions: dict[str, set[str]] = field(default_factory=dict)  # digit -> region kinds touching (pad/tip/side)

    def mean_flexion(self) -> float:
        fs = [self.flexion[d] for d in self.digits if d != "thumb" and d in self.flexion]
        return sum(fs) / len(fs) if fs else 0.0


@dataclass(frozen=True)
class Clause:
    name: str
    text: str


@dataclass
class TypeDefinition:
    type: GraspType
    required: frozenset[str]
    allowed: frozenset[str]
    clauses: list[Clause] = field(default_factory=list)

    def size_value(self, s: GraspState) -> float:
        return s.aperture_mm if self.type.object_size_mm.dimension == "width" else (s.part_size_mm or [0.0])[0]

    def violated(self, s: GraspState) -> list[str]:
        t, out = self.type, []
        if s.palm != t.palm_contact:
            out.append("palm")
        if not (self.required <= s.digits <= self.allowed):
            out.append("digits")
        if "thumb" in t.contacts:
            if "thumb" in s.digits and s.thumb_abducted != (t.thumb == "abducted"):
                out.append("thumb")
        elif "thumb" in s.digits:
            out.append("thumb")
        fingers = [d for d in s.digits if d != "thumb"]
        kind = phalanx_kind(t)
        low = any(s.roles.get(d, set()) & {"proximal", "middle"} for d in fingers)
        mid = any("middle" in s.roles.get(d, set()) for d in fingers)
        prox = any("proximal" in s.roles.get(d, set()) for d in fingers)
        if fingers and ((kind == "wrap" and not low) or (kind == "middle" and (prox or not mid))
                        or (kind == "distal" and low)):
            out.append("phalanges")
        lo, hi = FLEXION_BANDS[t.pose.flexion]
        if not lo <= s.mean_flexion() <= hi:
            out.append("flexion")
        r, v = t.object_size_mm, self.size_value(s)
        if not r.min * (1 - SIZE_SLACK) <= v <= r.max * (1 + SIZE_SLACK):
            out.append("size")
        shape = part_shape(s.part_size_mm) if len(s.part_size_mm) >= 3 else "elongated"
        if (t.id in _SPHERES and shape != "ball") or (t.id in _DISCS and shape != "disc") or \
                (t.id in _CYLINDERS and shape != "elongated"):
            out.append("shape")
        for d, kind in self.special_regions():
            if d in s.digits and kind not in s.regions.get(d, set()):
                out.append("regions")
                break
        return out

    def special_regions(self) -> list[tuple[str, str]]:
        """(digit, kind) for the digits the type has touch with one kind only other than the pad."""
        return [(d, c.regions[0]) for d, c in self.type.contacts.items()
                if len(c.regions) == 1 and c.regions[0] != "pad" and d in self.allowed]

    def size_distance(self, s: GraspState) -> float:
        r = self.type.object_size_mm
        return abs(math.log(max(self.size_value(s), 0.1) / math.sqrt(r.min * r.max)))


@dataclass(frozen=True)
class DefinitionLabel:
    feix_id: int
    feix_name: str
    coarse: str
    violated: tuple[str, ...]
    human_like: bool


_DEFS: dict[tuple[str, tuple[str, ...]], list[TypeDefinition]] = {}


def type_definitions(hand_name: str, fingers: tuple[str, ...] | list[str]) -> list[TypeDefinition]:
    """The definitions of every type the hand can perform (from the taxonomy's feasible subset)."""
    key = (hand_name, tuple(fingers))
    if key in _DEFS:
        return _DEFS[key]
    out = []
    for ft in feasible_types(list(fingers), hand_name):
        t = ft.type
        allowed = frozenset(ft.mapping.contact_fingers) - {"palm"}
        required = allowed - set(t.optional_digits)
        d = TypeDefinition(t, required, allowed)
        d.clauses.extend(Clause(n, x) for n, x in _clause_texts(t, sorted(required), sorted(allowed)))
        out.append(d)
    _DEFS[key] = out
    return out


def _clause_texts(t: GraspType, required: list[str], allowed: list[str]) -> list[tuple[str, str]]:
    kind = phalanx_kind(t)
    r = t.object_size_mm
    lo, hi = FLEXION_BANDS[t.pose.flexion]
    out = [("palm", "palm touches" if t.palm_contact else "palm does not touch"),
           ("digits", f"digits touching: {', '.join(required)}"
            + (f" (optional: {', '.join(sorted(set(allowed) - set(required)))})" if set(allowed) - set(required)
               else "")),
           ("thumb", f"thumb {t.thumb}" if "thumb" in t.contacts else "thumb does not touch"),
           ("phalanges", {"wrap": "fingers wrap with proximal or middle phalanges",
                          "middle": "fingers touch with a middle phalanx, no proximal one",
                          "distal": "fingers touch with distal pads only"}[kind]),
           ("flexion", f"finger flexion {t.pose.flexion} ({lo:.2f}-{hi:.2f})"),
           ("size", f"{r.dimension} {r.min:g}-{r.max:g} mm")]
    special = [(d, c.regions[0]) for d, c in t.contacts.items() if len(c.regions) == 1 and c.regions[0] != "pad"
               and d in allowed]
    if special:
        out.append(("regions", ", ".join(f"{d} touches with its {k}" for d, k in special)))
    if t.id in _SPHERES:
        out.append(("shape", "ball-like part"))
    elif t.id in _DISCS:
        out.append(("shape", "disc-like part"))
    elif t.id in _CYLINDERS:
        out.append(("shape", "elongated part"))
    return out


def definition_text(d: TypeDefinition) -> str:
    return f"Definition of {d.type.id} {d.type.name} ({d.type.coarse}): " + "; ".join(c.text for c in d.clauses)


def apply_definitions(s: GraspState, defs: list[TypeDefinition]) -> DefinitionLabel:
    """The label of a grasp state: the closest definition (smallest weighted violations, see the module doc)."""
    best = min(defs, key=lambda d: (sum(WEIGHTS[c] for c in d.violated(s)), d.size_distance(s), d.type.id))
    v = tuple(best.violated(s))
    opposes = ("thumb" in s.digits and len(s.digits) >= 2) or (s.palm and len(s.digits) >= 1)
    human = not v and opposes
    return DefinitionLabel(best.type.id, best.type.name, best.type.coarse, v, human)


def kb_types() -> list[GraspType]:
    return list(load_taxonomy().types)
