"""Build a part-labelled watertight mesh from solids with manifold3d booleans.

Labels survive the booleans exactly: every solid gets its own manifold "original id" and manifold reports, for
each output triangle, which input solid's surface it lies on. So a face on the seam between a mug's body and
its handle is labelled by the solid it came from, never guessed from proximity. Subtracted solids label the
faces they carve (a mug's inner wall is carved by the cavity, labelled ``body``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .affordance import Affordance, parse_affordance
from .errors import ObjectError

__all__ = ["PartBuilder", "LabelledMesh", "manifold_from_trimesh"]


@dataclass(frozen=True)
class LabelledMesh:
    vertices: np.ndarray  # (V, 3) float64
    faces: np.ndarray  # (F, 3) int64
    face_labels: np.ndarray  # (F,) int64 index into part_names
    part_names: tuple[str, ...]
    affordances: tuple[Affordance, ...]


def manifold_from_trimesh(mesh: Any) -> Any:
    """A ``manifold3d.Manifold`` from a watertight ``trimesh.Trimesh``."""
    import manifold3d

    m = manifold3d.Manifold(manifold3d.Mesh(np.asarray(mesh.vertices, dtype=np.float32),
                                            np.asarray(mesh.faces, dtype=np.uint32)))
    if m.status() != manifold3d.Error.NoError:
        raise ObjectError(f"mesh is not a valid manifold solid ({m.status()})")
    return m


@dataclass
class PartBuilder:
    """Accumulate ``add``/``subtract`` operations, each tagged with a part, then ``build()`` once.

    Operations apply in order: ``((s0 + s1) - s2) + s3 ...``. Parts are numbered in order of first mention.
    """

    _ops: list[tuple[str, str, Any]] = field(default_factory=list)
    _parts: dict[str, Affordance] = field(default_factory=dict)

    def part(self, name: str, affordance: Affordance | str) -> "PartBuilder":
        """Declare a part and its affordance (fixes the label order)."""
        self._parts[name] = parse_affordance(affordance, f"part {name!r}")
        return self

    def add(self, part: str, solid: Any) -> "PartBuilder":
        self._ops.append(("+", part, solid))
        return self

    def subtract(self, part: str, solid: Any) -> "PartBuilder":
        self._ops.append(("-", part, solid))
        return self

    def build(self) -> LabelledMesh:
        import manifold3d

        for _, part, _ in self._ops:
            if part not in self._parts:
                raise ObjectError(f"part {part!r} used before being declared with part(); "
                                  f"declared: {', '.join(self._parts) or '(none)'}")
        names = list(self._parts)
        id_to_label: dict[int, int] = {}
        result = None
        for op, part, solid in self._ops:
            s = solid.as_original()
            id_to_label[s.original_id()] = names.index(part)
            if result is None:
                if op == "-":
                    raise ObjectError("the first operation must add a solid")
                result = s
            else:
                result = result + s if op == "+" else result - s
        if result is None or result.is_empty():
            raise ObjectError("the parts build an empty solid")
        if result.status() != manifold3d.Error.NoError:
            raise ObjectError(f"boolean operations failed: {result.status()}")
        out = result.to_mesh()
        verts = np.asarray(out.vert_properties, dtype=np.float64)[:, :3]
        faces = np.asarray(out.tri_verts, dtype=np.int64)
        labels = np.empty(len(faces), dtype=np.int64)
        run_index = np.asarray(out.run_index, dtype=np.int64) // 3
        for i, oid in enumerate(np.asarray(out.run_original_id)):
            labels[run_index[i]:run_index[i + 1]] = id_to_label[int(oid)]
        # drop vertices that no face uses (manifold can keep a few after booleans)
        used = np.zeros(len(verts), bool)
        used[faces] = True
        remap = np.cumsum(used) - 1
        return LabelledMesh(verts[used], remap[faces], labels, tuple(names), tuple(self._parts[n] for n in names))

    @staticmethod
    def union_labelled(solids: Sequence[tuple[str, Any]], affordances: dict[str, Affordance]) -> LabelledMesh:
        """Union ``(part, solid)`` pairs in one go."""
        b = PartBuilder()
        for name, aff in affordances.items():
            b.part(name, aff)
        for name, s in solids:
            b.add(name, s)
        return b.build()
