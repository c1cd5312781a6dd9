"""Which grasp types a hand can perform, and which of its digits play each virtual finger.

The generic rule is a function of the hand's finger names (the hand annotation's vocabulary) and whether its
thumb can oppose the fingers:

1. every VF1 digit, every non-optional VF3 digit and every touching digit outside the VFs must exist;
2. a VF2 of three or more fingers whose missing digits are all at the ulnar end (e.g. no little finger) *collapses*
   onto the fingers the hand has, if at least two remain (VF2 2-5 on a 4-finger hand -> index, middle, ring);
   any other missing VF2 digit makes the type infeasible;
3. a collapsed type is infeasible when it then has the same opposition, VF1 and VF2 as a type it differs from
   only by digit count (the knowledge base's ``look_alikes`` with ``by: [digit_count]``, followed transitively):
   on such a hand the two could not be told apart (Prismatic 4 Finger becomes Prismatic 3 Finger);
4. optional digits (``optional_digits``, an optional VF3) are simply dropped when absent.

A hand the knowledge base names (``hands:`` in the data file) adds explicit overrides: ``infeasible`` (id ->
reason) always wins, and ``mappings`` replace the generic VF mapping.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from .errors import UnknownHandFingersError
from .kb import TaxonomyKB
from .models import GraspType
from .vocab import FINGERS, PALM

__all__ = ["VFMapping", "FeasibleType", "TypeFeasibility", "assess_types", "feasible_types",
           "infeasible_types", "check_hand_fingers"]


@dataclass(frozen=True)
class VFMapping:
    """Concrete digits of the hand for each virtual finger (``("palm",)`` for a palm VF1), and every digit of the
    hand that touches the object in this type (VF digits plus extra contacts such as the wrapping thumb)."""

    vf1: tuple[str, ...]
    vf2: tuple[str, ...]
    vf3: tuple[str, ...]
    contact_fingers: tuple[str, ...]

    def to_json(self) -> dict[str, list[str]]:
        return {"vf1": list(self.vf1), "vf2": list(self.vf2), "vf3": list(self.vf3),
                "contact_fingers": list(self.contact_fingers)}


@dataclass(frozen=True)
class FeasibleType:
    """A type the hand can do and its digit mapping; ``note`` says how the mapping departs from the human one."""

    type: GraspType
    mapping: VFMapping
    note: str | None = None


@dataclass(frozen=True)
class TypeFeasibility:
    """The verdict for one type on one hand: feasible with a mapping, or not with a reason."""

    type: GraspType
    feasible: bool
    mapping: VFMapping | None
    reason: str | None
    source: Literal["generic", "override"]

    def to_json(self) -> dict[str, object]:
        return {"id": self.type.id, "name": self.type.name, "feasible": self.feasible,
                "mapping": self.mapping.to_json() if self.mapping else None, "reason": self.reason,
                "source": self.source}


def check_hand_fingers(hand_fingers: Sequence[str]) -> tuple[str, ...]:
    """Validate and normalise (lower-case, thumb..little order) a hand's finger names."""
    names = [str(f).strip().lower() for f in hand_fingers]
    bad = [f for f in names if f not in FINGERS]
    if bad:
        raise UnknownHandFingersError(f"unknown finger name(s) {bad}; valid: {', '.join(FINGERS)}")
    if len(set(names)) != len(names):
        raise UnknownHandFingersError(f"duplicate finger name(s) in {names}")
    if not names:
        raise UnknownHandFingersError(f"a hand needs at least one finger; valid names: {', '.join(FINGERS)}")
    return tuple(f for f in FINGERS if f in names)


def _order(digits: set[str] | Sequence[str]) -> tuple[str, ...]:
    return tuple(f for f in FINGERS if f in digits)


@dataclass(frozen=True)
class _Generic:
    mapping: VFMapping | None
    reason: str | None
    collapsed_from: int = 0  # nominal VF2 size when the VF2 collapsed, else 0


def _generic(t: GraspType, have: tuple[str, ...], opposable: bool) -> _Generic:
    hs = set(have)
    if not opposable and "thumb" in t.vf1 and t.opposition in ("pad", "side"):
        return _Generic(None, f"{t.opposition} opposition needs a thumb that opposes the fingers")
    for d in t.vf1:
        if d != PALM and d not in hs:
            return _Generic(None, f"VF1 digit {d!r} is missing")
    vf3: tuple[str, ...] = ()
    for d in t.vf3:
        if d in hs:
            vf3 += (d,)
        elif not t.vf3_optional:
            return _Generic(None, f"VF3 digit {d!r} (countering the task force) is missing")
    present = [d for d in t.vf2 if d in hs]
    missing = [d for d in t.vf2 if d not in hs]
    collapsed = 0
    if missing:
        ulnar_tail = list(t.vf2[len(t.vf2) - len(missing):]) == missing
        if len(t.vf2) >= 3 and ulnar_tail and len(present) >= 2:
            collapsed = len(t.vf2)
        else:
            return _Generic(None, f"VF2 digit(s) {missing} missing: VF2 {'+'.join(t.vf2)} cannot be formed")
    dropped = set(missing) | set(t.optional_digits)
    for d in t.contact_digits:
        if d not in hs and d not in dropped and d not in t.vf3:
            return _Generic(None, f"digit {d!r}, which touches the object in this type, is missing")
    contacts = _order([d for d in t.contact_digits if d in hs])
    return _Generic(VFMapping(tuple(t.vf1), tuple(present), vf3, contacts), None, collapsed)


def _digit_count_families(kb: TaxonomyKB) -> dict[int, int]:
    """Connected components of the 'differs only by digit count' relation: type id -> component id."""
    parent = {t.id: t.id for t in kb}

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for t in kb:
        for la in t.look_alikes:
            if tuple(la.by) == ("digit_count",):
                parent[find(t.id)] = find(la.id)
    return {tid: find(tid) for tid in parent}


def assess_types(hand_fingers: Sequence[str], hand_name: str | None = None, *, kb: TaxonomyKB | None = None,
                 opposable_thumb: bool | None = None) -> list[TypeFeasibility]:
    """Verdict for every type (id order) on a hand with these fingers; ``hand_name`` adds the knowledge base's
    overrides for that hand when it has a profile (unknown names just use the generic rule)."""
    if kb is None:
        from .loader import load_taxonomy

        kb = load_taxonomy()
    have = check_hand_fingers(hand_fingers)
    profile = kb.data.hands.get(hand_name) if hand_name else None
    if opposable_thumb is None:
        opposable_thumb = profile.opposable_thumb if profile is not None else "thumb" in have
    gen = {t.id: _generic(t, have, opposable_thumb) for t in kb}
    family = _digit_count_families(kb)

    out: list[TypeFeasibility] = []
    for t in kb:
        g = gen[t.id]
        mapping, reason, source = g.mapping, g.reason, "generic"
        note_twin = None
        if mapping is not None and g.collapsed_from:
            twins = [u for u in kb
                     if u.id != t.id and gen[u.id].mapping is not None and family[u.id] == family[t.id]
                     and u.opposition == t.opposition and gen[u.id].mapping.vf1 == mapping.vf1  # type: ignore[union-attr]
                     and gen[u.id].mapping.vf2 == mapping.vf2 and len(u.vf2) < len(t.vf2)]  # type: ignore[union-attr]
            if twins:  # name the twin whose own VF2 is native on this hand (the fewest nominal digits)
                note_twin = min(twins, key=lambda u: (len(u.vf2), u.id))
            if note_twin is not None:
                reason = (f"VF2 {'+'.join(t.vf2)} collapses to {'+'.join(mapping.vf2)} on this hand, the digits of "
                          f"{note_twin.name} ({note_twin.id}), from which this type differs only by digit count")
                mapping = None
        if profile is not None:
            if t.id in profile.infeasible:
                mapping, reason, source = None, profile.infeasible[t.id], "override"
            elif t.id in profile.mappings:
                m = profile.mappings[t.id]
                vf1 = tuple(m.get("vf1", t.vf1))
                vf2 = tuple(m.get("vf2", mapping.vf2 if mapping else t.vf2))
                vf3 = tuple(m.get("vf3", mapping.vf3 if mapping else t.vf3))
                touched = set(vf1) | set(vf2) | set(vf3) | set(mapping.contact_fingers if mapping else ())
                touched.discard(PALM)
                mapping, reason, source = VFMapping(vf1, vf2, vf3, _order(touched)), None, "override"
        out.append(TypeFeasibility(t, mapping is not None, mapping, reason, source))  # type: ignore[arg-type]
    return out


def feasible_types(hand_fingers: Sequence[str], hand_name: str | None = None, *,
                   kb: TaxonomyKB | None = None) -> list[FeasibleType]:
    """The types the hand can do, each with its concrete digit mapping (id order)."""
    out = []
    for v in assess_types(hand_fingers, hand_name, kb=kb):
        if not v.feasible or v.mapping is None:
            continue
        note = None
        if v.mapping.vf2 != v.type.vf2:
            note = f"VF2 {'+'.join(v.type.vf2)} mapped to {'+'.join(v.mapping.vf2)}"
        out.append(FeasibleType(v.type, v.mapping, note))
    return out


def infeasible_types(hand_fingers: Sequence[str], hand_name: str | None = None, *,
                     kb: TaxonomyKB | None = None) -> list[TypeFeasibility]:
    """The types the hand cannot do, each with the reason."""
    return [v for v in assess_types(hand_fingers, hand_name, kb=kb) if not v.feasible]
