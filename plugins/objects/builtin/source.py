"""``BuiltinSource``: seeded procedural objects with affordance-labelled parts."""

from __future__ import annotations

import re
import zlib
from functools import lru_cache

import numpy as np

from omnidex_core.objects.asset import ObjectAsset, PartInfo
from omnidex_core.objects.errors import ObjectError
from omnidex_core.objects.source import ObjectSource

from .catalog import CATEGORIES, Params

VARIANTS_LISTED = 2
BASE_SEED = 20240917
_NAME = re.compile(r"^(?P<cat>[a-z_]+?)_(?P<idx>\d{3,})$")


def variant_seed(category: str, index: int) -> list[int]:
    """The seed of variant ``index`` of ``category`` (independent of Python's hash randomisation)."""
    return [BASE_SEED, zlib.crc32(category.encode()), int(index)]


@lru_cache(maxsize=128)
def build_object(category: str, index: int) -> ObjectAsset:
    """Variant ``index`` of ``category``, resting on z = 0 and centred in x/y."""
    if category not in CATEGORIES:
        raise ObjectError(f"unknown builtin category {category!r}; categories: {', '.join(sorted(CATEGORIES))}")
    gen, _ = CATEGORIES[category]
    params = Params(np.random.default_rng(variant_seed(category, index)))
    builder, mass = gen(params)
    lm = builder.build()
    v = lm.vertices.copy()
    lo, hi = v.min(0), v.max(0)
    v -= np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    return ObjectAsset(
        name=f"{category}_{index:03d}", category=category, vertices=v, faces=lm.faces,
        face_labels=lm.face_labels,
        parts=tuple(PartInfo(name=n, affordance=a) for n, a in zip(lm.part_names, lm.affordances)),
        mass=mass, source="builtin", params={"variant": index, **params.values})


class BuiltinSource(ObjectSource):
    name = "builtin"

    def __init__(self, variants: int = VARIANTS_LISTED):
        self.variants = int(variants)

    @staticmethod
    def categories() -> dict[str, str]:
        return {k: d for k, (_, d) in sorted(CATEGORIES.items())}

    def names(self) -> list[str]:
        return [f"{c}_{i:03d}" for c in sorted(CATEGORIES) for i in range(self.variants)]

    def has(self, name: str) -> bool:
        m = _NAME.match(name)
        return bool(m) and m["cat"] in CATEGORIES

    def load(self, name: str) -> ObjectAsset:
        m = _NAME.match(name)
        if not m or m["cat"] not in CATEGORIES:
            raise self._not_found(name)
        return build_object(m["cat"], int(m["idx"]))
