"""The paper's 16 functional-affordance classes and the one table that maps part labels onto them.

The builtin object library labels each part with its class already (``PartInfo.affordance``); objects from other
sources (``mesh_dir``, imported meshes) often carry only a part *name*. :data:`PART_LABEL_AFFORDANCE` maps the
part names the library uses (and their common synonyms) onto the classes; :func:`part_affordance` prefers the
asset's own label and falls back to the table. :data:`AFFORDANCE_TASKS` is the task each class stands for, in the
words the descriptions use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, get_args

from ..objects.affordance import Affordance

if TYPE_CHECKING:  # pragma: no cover
    from ..objects.asset import ObjectAsset

__all__ = ["AFFORDANCE_CLASSES", "AffordanceClass", "PART_LABEL_AFFORDANCE", "AFFORDANCE_TASKS", "part_affordance",
           "category_prior"]

AffordanceClass = Literal["HandleGrasp", "WrapGrasp", "Press", "Pour", "Cut", "Stab", "Pull", "Push", "Open", "Twist",
                          "Hammer", "Pry", "Support", "Lift", "Lever", "None"]
AFFORDANCE_CLASSES: tuple[str, ...] = get_args(AffordanceClass)
assert AFFORDANCE_CLASSES == tuple(a.value for a in Affordance)  # one vocabulary: the objects package's enum

#: Part label -> affordance class (the library's part names first, then synonyms seen in other part-labelled sets).
PART_LABEL_AFFORDANCE: dict[str, str] = {
    "body": "WrapGrasp", "handle": "HandleGrasp", "spout": "Pour", "rim": "Lift", "lid": "Open", "cap": "Twist",
    "trigger": "Press", "nozzle": "Twist", "blade": "Cut", "head": "Hammer", "claw": "Pry", "shaft": "Pry",
    "barrel": "HandleGrasp", "chuck": "Twist", "battery": "Support", "grip": "HandleGrasp", "knob": "Twist",
    "button": "Press", "tip": "Stab", "point": "Stab", "lever": "Lever", "base": "Support", "neck": "WrapGrasp",
    "edge": "Cut", "bristles": "Push", "pull": "Pull", "drawer": "Pull", "door": "Open",
}

#: Affordance class -> the task phrase a description names.
AFFORDANCE_TASKS: dict[str, str] = {
    "HandleGrasp": "carrying or wielding it by the handle", "WrapGrasp": "holding and moving it",
    "Press": "pressing it", "Pour": "pouring from it", "Cut": "cutting with it", "Stab": "stabbing or piercing",
    "Pull": "pulling it out", "Push": "pushing it", "Open": "opening it", "Twist": "twisting it open",
    "Hammer": "hammering", "Pry": "prying something open", "Support": "supporting it from below",
    "Lift": "lifting it", "Lever": "levering it", "None": "holding it",
}


def part_affordance(asset: "ObjectAsset", part: str) -> str:
    """The affordance class of ``part``: the asset's own label unless it is ``None``, else the table's entry for
    the part name, else ``"None"``."""
    if not part:
        return "None"
    try:
        label = str(asset.part(part).affordance)
    except Exception:  # a part name the asset does not have
        label = "None"
    if label != "None":
        return label
    return PART_LABEL_AFFORDANCE.get(part.strip().lower(), "None")


def category_prior(part_names: list[str] | None) -> str:
    """The guess without part labels: the class of the first listed part (the object's main body), or WrapGrasp."""
    for p in part_names or []:
        if p.lower() in PART_LABEL_AFFORDANCE:
            return PART_LABEL_AFFORDANCE[p.lower()]
    return "WrapGrasp"
