"""A hand's finger names by registry name: from its hand plugin when one is installed and says them, else from
the knowledge base's own hand profiles (``leap``, ``dlr_hit2``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from .errors import UnknownHandFingersError
from .kb import TaxonomyKB
from .vocab import FINGERS

__all__ = ["HandFingers", "hand_finger_names"]


@dataclass(frozen=True)
class HandFingers:
    name: str
    fingers: tuple[str, ...]
    source: Literal["plugin", "knowledge_base"]


def _fingers_of(hand: Any) -> tuple[str, ...] | None:
    """Finger names a hand object exposes, if it exposes them in our vocabulary."""
    candidates = []
    for path in ("finger_names", "fingers", "annotation.fingers", "meta.fingers", "meta.finger_names"):
        obj = hand
        try:
            for attr in path.split("."):
                obj = getattr(obj, attr)
        except AttributeError:
            continue
        candidates.append(obj)
    for c in candidates:
        if callable(c):
            try:
                c = c()
            except Exception:
                continue
        try:
            names = [str(k).lower() for k in (c.keys() if hasattr(c, "keys") else c)]
        except TypeError:
            continue
        if names and all(n in FINGERS for n in names):
            return tuple(f for f in FINGERS if f in names)
    return None


def hand_finger_names(name: str, kb: TaxonomyKB | None = None, *, use_plugins: bool = True) -> HandFingers:
    """Finger names of the hand registered as ``name``; plugin first, knowledge-base profile as fallback."""
    if kb is None:
        from .loader import load_taxonomy

        kb = load_taxonomy()
    if use_plugins:
        try:
            from ..plugins import registry

            reg = registry()
            if reg.has("hands", name):
                fingers = _fingers_of(reg.create("hands", name))
                if fingers:
                    return HandFingers(name, fingers, "plugin")
        except Exception:  # a hand plugin still being built, or failing: fall back to the KB profile
            pass
    if name in kb.data.hands:
        return HandFingers(name, tuple(kb.data.hands[name].fingers), "knowledge_base")
    known = sorted(set(kb.hand_names))
    raise UnknownHandFingersError(
        f"no finger list for hand {name!r}: no installed hand plugin provides one and the taxonomy knowledge base "
        f"has profiles only for: {', '.join(known)}")
