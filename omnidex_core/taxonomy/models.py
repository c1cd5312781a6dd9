"""Pydantic models of the knowledge-base data file (``data/feix.yaml``); every key is checked, unknown keys are
errors. Cross-record checks (ids 1..33 complete, look-alike references, VF digits covered by contacts) live in
:mod:`.loader` so their messages carry the field path.

One grasp type in the file (flow style shortened)::

    - id: 7
      name: Prismatic 3 Finger
      aliases: [three finger prismatic]
      coarse: precision            # power | intermediate | precision
      opposition: pad              # palm | pad | side
      thumb: abducted              # abducted | adducted
      vf1: [thumb]                 # digits or [palm]
      vf2: [index, middle, ring]
      vf3: []                      # digits countering a task force/torque
      vf3_optional: false          # Feix writes "(1)"
      palm_contact: false
      contacts:                    # every digit that touches: link roles and region kinds
        thumb: {links: [distal], regions: [pad]}
        index: {links: [distal], regions: [pad]}
      optional_digits: []          # may touch, not required (dropped on hands that lack them)
      object_size_mm: {dimension: width, min: 10, max: 60}
      pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed, finger_flexion: {}}
      force: "..."                 # the force directions in words
      description: "..."
      look_alikes:
        - {id: 8, by: [digit_count], rule: "..."}
      examples: [...]
      decision: null               # or {field, reference, chosen, reason} where we differ from / settle the reference
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .vocab import (PALM, Coarse, Criterion, Finger, Flexion, LinkRole, Opposition, Pregrasp, RegionKind,
                    SizeDimension, ThumbPlacement, ThumbPosition, VirtualDigit)

__all__ = ["DigitContact", "SizeRange", "PoseHints", "LookAlike", "Decision", "GraspType", "HandProfile",
           "TaxonomyFile"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class DigitContact(_Strict):
    """Which links of one digit touch the object, and with which kind of surface region."""

    links: tuple[LinkRole, ...] = Field(min_length=1)
    regions: tuple[RegionKind, ...] = Field(min_length=1)


class SizeRange(_Strict):
    """Characteristic object size in millimetres (what it measures: ``dimension``)."""

    dimension: SizeDimension
    min: float = Field(gt=0)
    max: float = Field(gt=0)

    @model_validator(mode="after")
    def _ordered(self) -> "SizeRange":
        if not self.min < self.max:
            raise ValueError(f"min ({self.min}) must be below max ({self.max})")
        return self

    def contains(self, size_mm: float) -> bool:
        return self.min <= size_mm <= self.max


class PoseHints(_Strict):
    """Canonical pose hints: the pregrasp to start from, how curled the contacting fingers end up (a default
    level plus per-finger exceptions) and where the thumb goes."""

    pregrasp: Pregrasp
    flexion: Flexion
    thumb_placement: ThumbPlacement
    finger_flexion: dict[Finger, Flexion] = Field(default_factory=dict)

    def flexion_of(self, finger: str) -> str:
        return self.finger_flexion.get(finger, self.flexion)  # type: ignore[call-overload]


class LookAlike(_Strict):
    """A type easily confused with this one, what separates them (``by``) and the rule in words."""

    id: int
    by: tuple[Criterion, ...] = Field(min_length=1)
    rule: str = Field(min_length=1)


class Decision(_Strict):
    """Where the data settles a disputed reference row or departs from the reference, and why."""

    field: str
    reference: str
    chosen: str
    reason: str = Field(min_length=1)


class GraspType(_Strict):
    """One of the 33 Feix grasp types with what generation and reasoning need."""

    id: int = Field(ge=1, le=33)
    name: str = Field(min_length=1)
    aliases: tuple[str, ...] = ()
    coarse: Coarse
    opposition: Opposition
    thumb: ThumbPosition
    vf1: tuple[VirtualDigit, ...] = Field(min_length=1)
    vf2: tuple[Finger, ...] = Field(min_length=1)
    vf3: tuple[Finger, ...] = ()
    vf3_optional: bool = False
    palm_contact: bool
    contacts: dict[Finger, DigitContact] = Field(min_length=1)
    optional_digits: tuple[Finger, ...] = ()
    object_size_mm: SizeRange
    pose: PoseHints
    force: str = Field(min_length=1)
    description: str = Field(min_length=1)
    look_alikes: tuple[LookAlike, ...] = ()
    examples: tuple[str, ...] = Field(min_length=1)
    decision: Decision | None = None

    # -- derived -----------------------------------------------------------------------------------------------
    @property
    def contact_digits(self) -> tuple[str, ...]:
        """Digits that touch the object, in thumb..little order (optional digits included)."""
        from .vocab import FINGERS

        return tuple(f for f in FINGERS if f in self.contacts)

    @property
    def required_digits(self) -> tuple[str, ...]:
        """Digits the type cannot do without: VF1/VF2 members, a non-optional VF3, and the other touching digits
        (optional digits and an optional VF3 excluded)."""
        from .vocab import FINGERS

        need = set(self.vf1) | set(self.vf2) | set(self.contacts)
        if self.vf3_optional:
            need -= set(self.vf3) - set(self.vf1) - set(self.vf2)
        else:
            need |= set(self.vf3)
        need -= set(self.optional_digits)
        need.discard(PALM)
        return tuple(f for f in FINGERS if f in need)

    @property
    def n_digits(self) -> int:
        """Number of digits that touch in the canonical (human) grasp, optional ones excluded."""
        return len([d for d in self.contact_digits if d not in self.optional_digits])

    @property
    def force_axis(self) -> str:
        """The opposition as a direction in the hand frame: ``palm_normal`` (palm vs fingers), ``thumb_to_fingers``
        (pad: roughly parallel to the palm) or ``radial_ulnar`` (side: across the palm)."""
        return {"palm": "palm_normal", "pad": "thumb_to_fingers", "side": "radial_ulnar"}[self.opposition]


class HandProfile(_Strict):
    """What the knowledge base knows about one hand: its finger names (as in its annotation), whether the thumb
    can oppose the fingers, explicit infeasible types (id -> reason) and explicit VF mappings."""

    fingers: tuple[Finger, ...] = Field(min_length=1)
    opposable_thumb: bool = True
    infeasible: dict[int, str] = Field(default_factory=dict)
    mappings: dict[int, dict[str, tuple[VirtualDigit, ...]]] = Field(default_factory=dict)


class TaxonomyFile(_Strict):
    """The whole data file."""

    schema_: Literal[1] = Field(alias="schema")
    taxonomy: str
    provenance: tuple[str, ...] = ()
    hands: dict[str, HandProfile] = Field(default_factory=dict)
    types: tuple[GraspType, ...]
