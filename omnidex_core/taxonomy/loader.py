"""Read and validate the knowledge-base data file; cache the result.

:func:`load_taxonomy` parses the YAML, validates it with the pydantic models, then runs the cross-record checks
(ids 1..33 unique and complete, names unique, look-alike references, VF digits covered by contact entries, hand
profiles referring to real types). Every problem is reported at once as a :class:`TaxonomyDataError` whose
message names the file and each field path (``types[3].opposition: ...``).
"""

from __future__ import annotations

import functools
from collections import Counter
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from .errors import TaxonomyDataError
from .kb import TaxonomyKB, normalise_name
from .models import TaxonomyFile
from .vocab import PALM

__all__ = ["DEFAULT_PATH", "N_TYPES", "load_taxonomy", "parse_taxonomy", "clear_cache"]

#: The data file shipped inside the package.
DEFAULT_PATH = Path(__file__).with_name("data") / "feix.yaml"
#: Feix's grasp types are numbered 1..N_TYPES.
N_TYPES = 33


def _loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _pydantic_problems(exc: ValidationError) -> list[str]:
    problems = []
    for err in exc.errors(include_url=False):
        msg = err["msg"]
        if err["type"] not in ("missing", "extra_forbidden", "value_error"):
            msg += f" (got {err.get('input')!r})"
        problems.append(f"{_loc(err['loc'])}: {msg}")
    return problems


def _cross_checks(data: TaxonomyFile) -> list[str]:
    problems: list[str] = []
    types = data.types
    ids = [t.id for t in types]
    for tid, n in Counter(ids).items():
        if n > 1:
            where = ", ".join(f"types[{i}]" for i, t in enumerate(types) if t.id == tid)
            problems.append(f"types: duplicate id {tid} ({where})")
    missing = sorted(set(range(1, N_TYPES + 1)) - set(ids))
    if missing:
        problems.append(f"types: missing id(s) {missing}; the file must define every Feix type 1..{N_TYPES}")
    known = set(ids)

    seen_names: dict[str, str] = {}
    for i, t in enumerate(types):
        for j, label in enumerate((t.name, *t.aliases)):
            key = normalise_name(label)
            field = f"types[{i}].name" if j == 0 else f"types[{i}].aliases[{j - 1}]"
            if key in seen_names and seen_names[key] != f"types[{i}]":
                problems.append(f"{field}: {label!r} is already used by {seen_names[key]}")
            seen_names.setdefault(key, f"types[{i}]")

    for i, t in enumerate(types):
        at = f"types[{i}]"
        for k, la in enumerate(t.look_alikes):
            if la.id not in known:
                problems.append(f"{at}.look_alikes[{k}].id: no grasp type {la.id} (valid ids: 1..{N_TYPES})")
            elif la.id == t.id:
                problems.append(f"{at}.look_alikes[{k}].id: a type cannot be its own look-alike")
        if PALM in t.vf1 and len(t.vf1) > 1:
            problems.append(f"{at}.vf1: 'palm' cannot be combined with digits")
        if PALM in t.vf1 and not t.palm_contact:
            problems.append(f"{at}.palm_contact: must be true when vf1 is the palm")
        vf_digits = [d for d in t.vf1 if d != PALM] + list(t.vf2) + ([] if t.vf3_optional else list(t.vf3))
        for d in vf_digits:
            if d not in t.contacts:
                problems.append(f"{at}.contacts: virtual-finger digit {d!r} has no contact entry")
        overlap = (set(t.vf1) & set(t.vf2)) | (set(t.vf3) & (set(t.vf1) | set(t.vf2)))
        if overlap:
            problems.append(f"{at}: digit(s) {sorted(overlap)} appear in more than one virtual finger")
        for d in t.optional_digits:
            if d not in t.contacts:
                problems.append(f"{at}.optional_digits: {d!r} has no contact entry")
            if d in t.vf1 or d in t.vf2:
                problems.append(f"{at}.optional_digits: {d!r} is a VF1/VF2 digit and cannot be optional")
        for d in t.pose.finger_flexion:
            if d not in t.contacts:
                problems.append(f"{at}.pose.finger_flexion.{d}: {d!r} does not touch the object in this type")

    for hname, prof in data.hands.items():
        at = f"hands.{hname}"
        dup = [f for f, n in Counter(prof.fingers).items() if n > 1]
        if dup:
            problems.append(f"{at}.fingers: duplicate finger(s) {dup}")
        for tid in prof.infeasible:
            if tid not in known:
                problems.append(f"{at}.infeasible.{tid}: no grasp type {tid} (valid ids: 1..{N_TYPES})")
        for tid, m in prof.mappings.items():
            if tid not in known:
                problems.append(f"{at}.mappings.{tid}: no grasp type {tid} (valid ids: 1..{N_TYPES})")
            bad = sorted(set(m) - {"vf1", "vf2", "vf3"})
            if bad:
                problems.append(f"{at}.mappings.{tid}: unknown key(s) {bad}; valid: vf1, vf2, vf3")
            for vf, digits in m.items():
                for d in digits:
                    if d != PALM and d not in prof.fingers:
                        problems.append(f"{at}.mappings.{tid}.{vf}: {d!r} is not a finger of this hand")
    return problems


def parse_taxonomy(raw: Any, path: str | Path = "<data>") -> TaxonomyKB:
    """Validate already-parsed YAML content (a mapping) and build the knowledge base."""
    if not isinstance(raw, dict):
        raise TaxonomyDataError(path, [f"(top level): expected a mapping, got {type(raw).__name__}"])
    try:
        data = TaxonomyFile.model_validate(raw)
    except ValidationError as exc:
        raise TaxonomyDataError(path, _pydantic_problems(exc)) from None
    problems = _cross_checks(data)
    if problems:
        raise TaxonomyDataError(path, problems)
    return TaxonomyKB(data, Path(path))


@functools.lru_cache(maxsize=8)
def _load_cached(path: str, mtime_ns: int) -> TaxonomyKB:
    try:
        raw = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise TaxonomyDataError(path, [f"not valid YAML: {exc}"]) from None
    return parse_taxonomy(raw, path)


def load_taxonomy(path: str | Path | None = None) -> TaxonomyKB:
    """The knowledge base from ``path`` (default: the packaged ``data/feix.yaml``), validated and cached (a file
    edited on disk is re-read)."""
    p = Path(path) if path is not None else DEFAULT_PATH
    try:
        st = p.stat()
    except OSError as exc:
        raise TaxonomyDataError(p, [f"cannot read the file: {exc.strerror or exc}"]) from None
    return _load_cached(str(p.resolve()), st.st_mtime_ns)


def clear_cache() -> None:
    _load_cached.cache_clear()
