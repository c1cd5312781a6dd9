"""The controlled vocabulary of the taxonomy knowledge base.

The words are the ones the hand annotations use (``omnidex_core.hands.annotation``): fingers ``thumb``, ``index``,
``middle``, ``ring``, ``little``; link roles ``proximal``, ``middle``, ``distal``, ``tip``; contact-region kinds
``pad``, ``tip``, ``side`` (a hand's regions add ``palm``); oppositions ``palm``, ``pad``, ``side``. Feix numbers
the digits 1 (thumb) to 5 (little); :data:`DIGIT_NUMBER` converts. Every other module imports these words from
here.
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = [
    "Finger", "VirtualDigit", "LinkRole", "RegionKind", "HandRegionKind", "Coarse", "Opposition", "ThumbPosition",
    "Pregrasp", "Flexion", "ThumbPlacement", "SizeDimension", "Criterion",
    "FINGERS", "PALM", "DIGIT_NUMBER", "NUMBER_DIGIT", "LINK_ROLES", "REGION_KINDS", "HAND_REGION_KINDS",
    "COARSE_CLASSES",
    "OPPOSITIONS", "THUMB_POSITIONS", "PREGRASPS", "FLEXION_LEVELS", "THUMB_PLACEMENTS", "CRITERIA",
    "parse_digit_range", "format_digits",
]

Finger = Literal["thumb", "index", "middle", "ring", "little"]
#: A member of a virtual finger: a digit or the palm.
VirtualDigit = Literal["palm", "thumb", "index", "middle", "ring", "little"]
LinkRole = Literal["proximal", "middle", "distal", "tip"]
RegionKind = Literal["pad", "tip", "side"]
#: A hand's contact region (the hand annotation's ``contact_regions[].kind``): a finger region or the palm, in the
#: order of the hand model's region-kind ids (``HandModel``'s ``contact_kind``).
HandRegionKind = Literal["pad", "tip", "side", "palm"]
Coarse = Literal["power", "intermediate", "precision"]
Opposition = Literal["palm", "pad", "side"]
ThumbPosition = Literal["abducted", "adducted"]
#: The hand annotation's canonical poses a generator starts from.
Pregrasp = Literal["open", "pad_pregrasp", "side_pregrasp", "power_pregrasp"]
#: How far the contacting fingers are curled in the final grasp (interphalangeal + MCP flexion, coarse levels).
Flexion = Literal["extended", "slight", "medium", "strong"]
#: Where the thumb goes: opposite the finger pads; wrapped round the object against the fingers; its pad pressing
#: the object onto the radial side of the index; adducted and lying along the object; not touching.
ThumbPlacement = Literal["opposed", "wrap", "lateral", "along", "idle"]
#: What the object size range measures: a cylinder/sphere diameter, the span between the opposing virtual
#: fingers, or the thickness of a flat object.
SizeDimension = Literal["diameter", "width", "thickness"]
#: What tells two look-alike types apart.
Criterion = Literal[
    "digit_count", "object_size", "object_shape", "flexion", "thumb_position", "opposition", "contact_location",
    "palm_contact", "finger_role", "coarse_class",
]

FINGERS: tuple[str, ...] = get_args(Finger)
PALM = "palm"
LINK_ROLES: tuple[str, ...] = get_args(LinkRole)
REGION_KINDS: tuple[str, ...] = get_args(RegionKind)
HAND_REGION_KINDS: tuple[str, ...] = get_args(HandRegionKind)
COARSE_CLASSES: tuple[str, ...] = get_args(Coarse)
OPPOSITIONS: tuple[str, ...] = get_args(Opposition)
THUMB_POSITIONS: tuple[str, ...] = get_args(ThumbPosition)
PREGRASPS: tuple[str, ...] = get_args(Pregrasp)
FLEXION_LEVELS: tuple[str, ...] = get_args(Flexion)
THUMB_PLACEMENTS: tuple[str, ...] = get_args(ThumbPlacement)
CRITERIA: tuple[str, ...] = get_args(Criterion)

#: Feix digit numbers.
DIGIT_NUMBER: dict[str, int] = {f: i + 1 for i, f in enumerate(FINGERS)}
NUMBER_DIGIT: dict[int, str] = {i: f for f, i in DIGIT_NUMBER.items()}


def parse_digit_range(text: str) -> tuple[str, ...]:
    """Feix notation to finger names: ``"2-5"`` -> index..little, ``"1"`` -> thumb, ``"(1)"`` -> thumb
    (the parentheses, "optional", are the caller's business), ``"palm"`` -> palm."""
    t = text.strip().strip("()").strip()
    if t.lower() == PALM:
        return (PALM,)
    if "-" in t:
        a, b = (int(x) for x in t.split("-"))
        return tuple(NUMBER_DIGIT[i] for i in range(a, b + 1))
    return (NUMBER_DIGIT[int(t)],)


def format_digits(digits: tuple[str, ...] | list[str]) -> str:
    """Finger names to Feix notation (``index, middle, ring`` -> ``"2-4"``); ``palm`` stays ``palm``."""
    if list(digits) == [PALM]:
        return PALM
    nums = sorted(DIGIT_NUMBER[d] for d in digits)
    if not nums:
        return ""
    if len(nums) > 1 and nums == list(range(nums[0], nums[-1] + 1)):
        return f"{nums[0]}-{nums[-1]}"
    return ",".join(str(n) for n in nums)
