"""The functional affordance classes of the paper (OmniDexReasoner, affordance voting)."""

from __future__ import annotations

from enum import Enum

from .errors import ObjectError

__all__ = ["Affordance", "parse_affordance"]


class Affordance(str, Enum):
    """What a part of an object is for. Values are the paper's class names."""

    HANDLE_GRASP = "HandleGrasp"
    WRAP_GRASP = "WrapGrasp"
    PRESS = "Press"
    POUR = "Pour"
    CUT = "Cut"
    STAB = "Stab"
    PULL = "Pull"
    PUSH = "Push"
    OPEN = "Open"
    TWIST = "Twist"
    HAMMER = "Hammer"
    PRY = "Pry"
    SUPPORT = "Support"
    LIFT = "Lift"
    LEVER = "Lever"
    NONE = "None"

    def __str__(self) -> str:
        return self.value


_BY_KEY = {a.value.lower(): a for a in Affordance} | {a.name.lower(): a for a in Affordance}


def parse_affordance(text: "str | Affordance", where: str = "affordance") -> Affordance:
    """``"HandleGrasp"`` / ``"handle_grasp"`` / ``"handlegrasp"`` -> ``Affordance.HANDLE_GRASP``.

    ``where`` names the file/field for the error message, which lists the valid classes.
    """
    if isinstance(text, Affordance):
        return text
    key = str(text).strip().lower()
    found = _BY_KEY.get(key) or _BY_KEY.get(key.replace("_", "").replace("-", ""))
    if found is None:
        valid = ", ".join(a.value for a in Affordance)
        raise ObjectError(f"{where}: unknown affordance {text!r}; valid: {valid}")
    return found
