"""The loaded knowledge base: grasp types by id or name, hand profiles, text cards, JSON views."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ..errors import UnknownNameError
from .errors import UnknownGraspTypeError
from .models import GraspType, HandProfile, TaxonomyFile
from .vocab import format_digits

__all__ = ["TaxonomyKB", "normalise_name", "type_to_json"]

_SEP = re.compile(r"[\s_\-]+")
_ID_PREFIX = re.compile(r"^(\d+)[\s_\-]+(.+)$")  # Dexonomy file stems: "7_Prismatic_3_Finger"


def normalise_name(name: str) -> str:
    """Lookup key of a name: case-insensitive, spaces/underscores/hyphens ignored."""
    return _SEP.sub("", name.strip().lower())


class TaxonomyKB:
    """The 33 grasp types plus per-hand profiles, as read from one data file."""

    def __init__(self, data: TaxonomyFile, path: Path):
        self.data = data
        self.path = path
        self.types: tuple[GraspType, ...] = tuple(sorted(data.types, key=lambda t: t.id))
        self._by_id = {t.id: t for t in self.types}
        self._by_key: dict[str, GraspType] = {}
        for t in self.types:
            for label in (t.name, *t.aliases):
                self._by_key.setdefault(normalise_name(label), t)

    # -- container --------------------------------------------------------------------------------------------
    def __iter__(self) -> Iterator[GraspType]:
        return iter(self.types)

    def __len__(self) -> int:
        return len(self.types)

    def __contains__(self, key: object) -> bool:
        try:
            self.get(key)  # type: ignore[arg-type]
        except UnknownGraspTypeError:
            return False
        return True

    @property
    def ids(self) -> list[int]:
        return [t.id for t in self.types]

    @property
    def names(self) -> list[str]:
        return [t.name for t in self.types]

    def choices(self) -> list[str]:
        """``"7 Prismatic 3 Finger"`` for every type, in id order (what error messages list)."""
        return [f"{t.id} {t.name}" for t in self.types]

    # -- lookup -----------------------------------------------------------------------------------------------
    def get(self, key: int | str) -> GraspType:
        """A type by Feix id (``7`` or ``"7"``), name or alias (``"prismatic_3-finger"``), or Dexonomy stem
        (``"7_Prismatic_3_Finger"``). Unknown keys raise :class:`UnknownGraspTypeError` listing the choices."""
        t: GraspType | None = None
        if isinstance(key, bool):
            t = None
        elif isinstance(key, int):
            t = self._by_id.get(key)
        elif isinstance(key, str):
            s = key.strip()
            if s.isdigit():
                t = self._by_id.get(int(s))
            else:
                t = self._by_key.get(normalise_name(s))
                m = _ID_PREFIX.match(s)
                if t is None and m:
                    cand = self._by_key.get(normalise_name(m.group(2)))
                    if cand is not None and cand.id == int(m.group(1)):
                        t = cand
        if t is None:
            raise UnknownGraspTypeError(key, self.choices())
        return t

    def resolve(self, keys: str | list[int | str]) -> list[GraspType]:
        """``"all"``, ``"1,2,7"`` or a list of ids/names to types (id order kept as given, duplicates dropped)."""
        if isinstance(keys, str):
            if keys.strip().lower() == "all":
                return list(self.types)
            keys = [k for k in keys.split(",") if k.strip()]
        out: list[GraspType] = []
        for k in keys:
            t = self.get(k)
            if t not in out:
                out.append(t)
        return out

    # -- hands ------------------------------------------------------------------------------------------------
    @property
    def hand_names(self) -> list[str]:
        return sorted(self.data.hands)

    def hand(self, name: str) -> HandProfile:
        try:
            return self.data.hands[name]
        except KeyError:
            raise UnknownNameError("hand profile", name, self.data.hands) from None

    # -- text / JSON ------------------------------------------------------------------------------------------
    def card(self, key: int | str) -> str:
        """The type as a compact retrieval card (see :func:`omnidex_core.taxonomy.card.render_card`)."""
        from .card import render_card

        return render_card(self.get(key), self)

    def cards(self) -> list[str]:
        return [self.card(t.id) for t in self.types]

    def to_json(self, key: int | str) -> dict[str, Any]:
        return type_to_json(self.get(key))


def type_to_json(t: GraspType) -> dict[str, Any]:
    """Everything in the data file for one type plus derived fields (Feix notation, digit sets, force axis)."""
    d = t.model_dump(mode="json")
    d["feix"] = {"vf1": format_digits(t.vf1), "vf2": format_digits(t.vf2),
                 "vf3": (f"({format_digits(t.vf3)})" if t.vf3_optional else format_digits(t.vf3)) if t.vf3 else None}
    d["contact_digits"] = list(t.contact_digits)
    d["required_digits"] = list(t.required_digits)
    d["n_digits"] = t.n_digits
    d["force_axis"] = t.force_axis
    return d
