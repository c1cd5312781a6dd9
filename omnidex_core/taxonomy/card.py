"""Retrieval-friendly text cards: one compact, self-contained paragraph block per grasp type.

The reasoner embeds and retrieves these (RAG), so each card repeats the key words a query would use (coarse
class, opposition, digits, links, regions, palm, size, flexion) and names look-alikes with their discrimination
rules.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .models import GraspType
from .vocab import FINGERS

if TYPE_CHECKING:
    from .kb import TaxonomyKB

__all__ = ["render_card"]


def _vf(digits: tuple[str, ...]) -> str:
    return "+".join(digits) if digits else "-"


def render_card(t: GraspType, kb: "TaxonomyKB | None" = None) -> str:
    """Render ``t`` as text (about 10 lines). ``kb`` resolves look-alike ids to names."""
    lines = [f"Grasp type {t.id}: {t.name}" + (f" (also: {', '.join(t.aliases)})" if t.aliases else "")]
    lines.append(f"Class: {t.coarse} grasp; {t.opposition} opposition; thumb {t.thumb}.")
    vf = f"Virtual fingers: VF1 {_vf(t.vf1)}; VF2 {_vf(t.vf2)}"
    if t.vf3:
        vf += f"; VF3 {_vf(t.vf3)}" + (" (optional)" if t.vf3_optional else "")
    lines.append(vf + ".")
    parts = []
    for f in FINGERS:
        c = t.contacts.get(f)
        if c is None:
            continue
        opt = " (optional)" if f in t.optional_digits else ""
        parts.append(f"{f} {'/'.join(c.links)} {'/'.join(c.regions)}{opt}")
    palm = "palm touches" if t.palm_contact else "palm does not touch"
    lines.append(f"Contacts ({t.n_digits} digits): " + "; ".join(parts) + f"; {palm}.")
    s = t.object_size_mm
    lines.append(f"Object: {s.dimension} {s.min:g}-{s.max:g} mm.")
    flex = t.pose.flexion
    if t.pose.finger_flexion:
        flex += " (" + ", ".join(f"{k} {v}" for k, v in t.pose.finger_flexion.items()) + ")"
    lines.append(f"Pose: from {t.pose.pregrasp}; finger flexion {flex}; thumb {t.pose.thumb_placement}.")
    lines.append(f"Force: {t.force}.")
    lines.append(f"Description: {t.description}")
    for la in t.look_alikes:
        other = kb.get(la.id).name if kb is not None else f"type {la.id}"
        lines.append(f"Versus {other} ({la.id}) [by {', '.join(la.by)}]: {la.rule}")
    lines.append("Examples: " + "; ".join(t.examples) + ".")
    return "\n".join(lines)

