"""Import user meshes (OBJ, STL, PLY, GLB/GLTF) as ``ObjectAsset`` with part labels and checks.

Part labels come from one of:
- a per-face label file (``labels=``): ``.json`` (``{"face_labels": [...], "parts": {"handle": "HandleGrasp"}}``
  or a bare list), ``.npy`` or ``.txt`` (one label per face / line); labels are part names or integers;
- one mesh file per part in a folder (``parts_dir=``): the part name is the file stem; on its own the parts are
  united into the object (labels by source); with a whole-object ``path`` too, each face of the whole mesh takes
  the label of the nearest part mesh;
- nothing: one part ``body`` with affordance ``None`` (a warning says so).
Affordances per part come from the label file's ``parts`` mapping, ``affordances.json`` in the parts folder,
and ``affordances=`` (which wins); unmapped parts get ``None`` with a warning.

Checks (each error names the file and the problem): unsupported or unreadable file, no triangles, labels that do
not match the face count, likely millimetre (or other non-metre) units, degenerate faces (``repair=True`` drops
them), not watertight after automatic repair (merge vertices, fill holes, fix winding; the error says how to close
the mesh by hand).

Shells: a mesh made of several closed shells (a convex-hull set such as V-HACD's output, or parts modelled as
overlapping solids) is merged into one solid by a manifold3d boolean union, each output face keeping the part label
of the input face it lies on; a shell turned inside out and lying inside the others is a cavity and is subtracted.
Without the union the shells' overlaps are inside two surfaces at once and the signed distance is wrong there.

Scale: ``scale`` converts the file's units to metres (0.001 for millimetres). The object is stored at that size
and its ``ObjectAsset.scale`` is 1.0 (the factor is kept in ``params["unit_scale"]``): nothing downstream scales it
again. ``center=True`` moves the origin to the centre of the mesh's bounding box.

Warnings (not errors): the mesh's origin lies far from the mesh (``center`` fixes it), or every part is thicker in
every direction than the widest opening of any available hand plugin (likely wrong units).
"""

from __future__ import annotations

import functools
import json
import re
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .affordance import Affordance, parse_affordance
from .asset import ObjectAsset, PartInfo
from .errors import ObjectImportError
from .store import check_object_name

__all__ = ["import_mesh", "load_mesh_file", "ObjectImportWarning", "MESH_SUFFIXES", "DEFAULT_DENSITY",
           "widest_hand_opening"]

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb", ".gltf")
LABEL_SUFFIXES = (".json", ".npy", ".txt")
DEFAULT_DENSITY = 500.0  # kg/m^3, a middle value for household objects (hollow plastic .. solid wood)


class ObjectImportWarning(UserWarning):
    """Something was assumed or repaired during an import."""


def _warn(msg: str) -> None:
    warnings.warn(msg, ObjectImportWarning, stacklevel=3)


def load_mesh_file(path: str | Path) -> Any:
    """The triangles of a mesh file as one ``trimesh.Trimesh`` (scenes are flattened with their transforms)."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise ObjectImportError(f"{path}: no such file")
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise ObjectImportError(f"{path}: unsupported mesh format {path.suffix!r}; "
                                f"supported: {', '.join(MESH_SUFFIXES)}")
    try:
        loaded = trimesh.load(str(path), process=False)
    except Exception as exc:
        raise ObjectImportError(f"{path}: cannot be read as a mesh: {exc}") from None
    if isinstance(loaded, trimesh.Scene):
        geoms = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)] if loaded.geometry else []
        loaded = trimesh.util.concatenate(geoms) if geoms else None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ObjectImportError(f"{path}: contains no triangles (point clouds and lines cannot be imported)")
    return trimesh.Trimesh(np.asarray(loaded.vertices, float), np.asarray(loaded.faces, np.int64), process=False)


# -- labels ----------------------------------------------------------------------------------------------------
def _read_labels(path: Path) -> tuple[list[Any], dict[str, str]]:
    """(one label per face, part -> affordance mapping from the file)."""
    if not path.is_file():
        raise ObjectImportError(f"{path}: no such label file")
    suffix = path.suffix.lower()
    mapping: dict[str, str] = {}
    try:
        if suffix == ".json":
            data = json.loads(path.read_text())
            if isinstance(data, dict):
                if "face_labels" not in data:
                    raise ObjectImportError(f"{path}: a JSON label file needs a 'face_labels' list "
                                            f"(and optionally 'parts': {{name: affordance}})")
                raw, parts = data["face_labels"], data.get("parts", {})
                if isinstance(parts, list):  # [{"name":..., "affordance":...}] or [name, ...]
                    parts = {(p["name"] if isinstance(p, dict) else str(p)):
                             (p.get("affordance", "None") if isinstance(p, dict) else "None") for p in parts}
                if not isinstance(parts, dict):
                    raise ObjectImportError(f"{path}: 'parts' must map part names to affordances")
                mapping = {str(k): str(v) for k, v in parts.items()}
            else:
                raw = data
            if not isinstance(raw, list):
                raise ObjectImportError(f"{path}: face labels must be a list, got {type(raw).__name__}")
            labels = list(raw)
        elif suffix == ".npy":
            arr = np.load(path, allow_pickle=False)
            if arr.ndim != 1:
                raise ObjectImportError(f"{path}: labels must be a 1-D array, got shape {arr.shape}")
            labels = arr.tolist()
        elif suffix == ".txt":
            lines = [ln.strip() for ln in path.read_text().splitlines()]
            labels = [ln for ln in lines if ln and not ln.startswith("#")]
            labels = [int(x) if re.fullmatch(r"-?\d+", x) else x for x in labels]
        else:
            raise ObjectImportError(f"{path}: unsupported label file {path.suffix!r}; supported: "
                                    f"{', '.join(LABEL_SUFFIXES)}")
    except ObjectImportError:
        raise
    except Exception as exc:
        raise ObjectImportError(f"{path}: cannot read labels: {exc}") from None
    return labels, mapping


def _labels_to_index(labels: list[Any], mapping: Mapping[str, str], where: str) -> tuple[np.ndarray, list[str]]:
    """Face labels (names or ints) -> (int array, part names in label order)."""
    if all(isinstance(x, (int, np.integer)) and not isinstance(x, bool) for x in labels):
        ids = np.asarray(labels, np.int64)
        if ids.min() < 0:
            raise ObjectImportError(f"{where}: negative part label {int(ids.min())}")
        named = list(mapping)
        n = int(ids.max()) + 1
        if named and len(named) < n:
            raise ObjectImportError(f"{where}: labels go up to {n - 1} but 'parts' names only {len(named)} parts")
        names = named[:n] if named else [f"part_{i}" for i in range(n)]
        used = np.unique(ids)
        keep = [names[i] for i in used]  # drop parts no face uses
        remap = np.full(n, -1)
        remap[used] = np.arange(len(used))
        return remap[ids], keep
    if all(isinstance(x, str) for x in labels):
        order = [k for k in mapping if k in set(labels)]
        order += sorted(set(labels) - set(order))
        lut = {n: i for i, n in enumerate(order)}
        return np.array([lut[x] for x in labels], np.int64), order
    raise ObjectImportError(f"{where}: labels must be all integers or all part names")


# -- checks ----------------------------------------------------------------------------------------------------
def _check_units(mesh: Any, where: str, scale: float, max_extent: float) -> None:
    ext = float(np.ptp(mesh.vertices, axis=0).max())
    if ext > max_extent:
        hint = (" (this looks like millimetres; pass --scale 0.001)" if ext > 5 * max_extent else
                " (if it is in millimetres pass --scale 0.001, in centimetres --scale 0.01)")
        raise ObjectImportError(
            f"{where}: largest extent is {ext:.4g} m after scale {scale:g}, more than {max_extent:g} m; objects "
            f"must be in metres{hint}")
    if ext < 1e-3:
        raise ObjectImportError(f"{where}: largest extent is {ext:.3g} m after scale {scale:g}; objects must be "
                                f"in metres (pass --scale to convert)")


def _degenerate(mesh: Any) -> np.ndarray:
    f = mesh.faces
    ext = float(np.ptp(mesh.vertices, axis=0).max())
    repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
    return repeated | (mesh.area_faces <= (1e-10 * ext) ** 2)


def _make_watertight(mesh: Any, labels: np.ndarray, where: str) -> tuple[Any, np.ndarray]:
    """Merge vertices, fill holes, fix winding; new faces take the label of the nearest old face."""
    import trimesh
    from scipy.spatial import cKDTree

    mesh = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    mesh.merge_vertices()
    if not mesh.is_watertight:
        n_old = len(mesh.faces)
        old_centroids = mesh.triangles_center.copy()
        trimesh.repair.fill_holes(mesh)
        if len(mesh.faces) > n_old:
            _, nn = cKDTree(old_centroids).query(mesh.triangles_center[n_old:])
            labels = np.concatenate([labels, labels[nn]])
        if mesh.is_watertight:
            _warn(f"{where}: mesh was not watertight; filled {len(mesh.faces) - n_old} hole face(s)")
    if not mesh.is_watertight:
        edges = mesh.edges_sorted
        uniq, counts = np.unique(edges, axis=0, return_counts=True)
        open_edges, nonmanifold = int((counts == 1).sum()), int((counts > 2).sum())
        where_open = ""
        if open_edges:
            pts = mesh.vertices[np.unique(uniq[counts == 1])]
            lo, hi = pts.min(0), pts.max(0)
            where_open = (f"; the open edges lie within [{', '.join(f'{v:.3f}' for v in lo)}] .. "
                          f"[{', '.join(f'{v:.3f}' for v in hi)}] m")
        raise ObjectImportError(
            f"{where}: mesh is not watertight ({open_edges} open edge(s), {nonmanifold} non-manifold edge(s)"
            f"{where_open}) and automatic repair (merge vertices, fill small holes) failed. An open tube or "
            f"rim (a mug's handle, a cut-off spout) cannot be closed automatically: close it in a mesh editor "
            f"(Blender: select the boundary loop and Fill or Grid Fill, or 3D-Print Toolbox > Make Manifold; "
            f"MeshLab: Filters > Remeshing > Close Holes), or give each part as its own closed mesh in a folder "
            f"(--parts DIR; they are united on import), then import again")
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
    if mesh.volume < 0:
        mesh.invert()
        _warn(f"{where}: faces were inside out; flipped")
    mesh.remove_unreferenced_vertices()
    return mesh, labels


def _shells(mesh: Any) -> list[np.ndarray]:
    """Face indices of each connected shell of a watertight mesh."""
    import trimesh

    return [np.asarray(c, np.int64) for c in
            trimesh.graph.connected_components(mesh.face_adjacency, nodes=np.arange(len(mesh.faces)), min_len=1)]


def _merge_shells(mesh: Any, labels: np.ndarray, where: str) -> tuple[Any, np.ndarray]:
    """One solid from a watertight mesh of several closed shells: a manifold3d boolean union of the shells that
    enclose a positive volume, minus the inside-out shells lying inside them (cavities); an inside-out shell outside
    the others is flipped. Every output face keeps the label of the input face it lies on (manifold's face ids)."""
    import manifold3d
    import trimesh

    shells = _shells(mesh)
    if len(shells) <= 1:
        return mesh, labels

    def solid(idx: np.ndarray, flip: bool = False) -> Any:
        faces = mesh.faces[idx][:, ::-1] if flip else mesh.faces[idx]
        used, inverse = np.unique(faces, return_inverse=True)
        m = manifold3d.Manifold(manifold3d.Mesh64(np.ascontiguousarray(mesh.vertices[used], np.float64),
                                                  np.ascontiguousarray(inverse.reshape(-1, 3), np.uint64),
                                                  face_id=np.ascontiguousarray(idx, np.uint64)))
        if m.status() != manifold3d.Error.NoError:
            raise ObjectImportError(f"{where}: a shell of {len(idx)} faces is not a valid closed solid "
                                    f"({m.status()}); fix it in a mesh editor")
        return m

    def as_trimesh(m: Any) -> tuple[Any, np.ndarray]:
        out = m.to_mesh64()
        return (trimesh.Trimesh(np.asarray(out.vert_properties, np.float64)[:, :3],
                                np.asarray(out.tri_verts, np.int64), process=False),
                np.asarray(out.face_id, np.int64))

    volumes = [float(trimesh.Trimesh(mesh.vertices, mesh.faces[idx], process=False).volume) for idx in shells]
    positive = [idx for idx, v in zip(shells, volumes) if v > 0]
    inverted = [idx for idx, v in zip(shells, volumes) if v <= 0]
    union = manifold3d.Manifold.batch_boolean([solid(idx) for idx in positive], manifold3d.OpType.Add)
    cavities, flipped = [], []
    if inverted:
        outer, _ = as_trimesh(union)
        for idx in inverted:
            inside = outer.contains(mesh.vertices[np.unique(mesh.faces[idx])]).mean() > 0.5
            (cavities if inside else flipped).append(idx)
    if flipped:
        union = manifold3d.Manifold.batch_boolean([union] + [solid(idx, flip=True) for idx in flipped],
                                                  manifold3d.OpType.Add)
        _warn(f"{where}: {len(flipped)} shell(s) were inside out; flipped")
    if cavities:
        union = manifold3d.Manifold.batch_boolean([union] + [solid(idx, flip=True) for idx in cavities],
                                                  manifold3d.OpType.Subtract)
    if union.status() != manifold3d.Error.NoError or union.is_empty():
        raise ObjectImportError(f"{where}: the union of its {len(shells)} closed shells failed ({union.status()}); "
                                f"merge them into one closed surface in a mesh editor")
    merged, face_id = as_trimesh(union)  # manifold's output shares its vertices: no merging (it could pinch)
    if not merged.is_watertight or merged.volume <= 0:
        raise ObjectImportError(f"{where}: the union of its {len(shells)} closed shells is not a closed surface; "
                                f"merge them into one closed surface in a mesh editor")
    bodies = len(_shells(merged))
    before = sum(abs(v) for v in volumes)
    if bodies + len(cavities) < len(shells):
        _warn(f"{where}: {len(shells)} closed shells merged into {'one solid' if bodies == 1 else f'{bodies} solids'}"
              f" by a boolean union ({before * 1e6:.1f} -> {merged.volume * 1e6:.1f} cm^3"
              + (f", {len(cavities)} cavity shell(s) subtracted" if cavities else "") + ")"
              + ("; its separate solids move as one rigid body" if bodies > 1 else ""))
    elif bodies > 1:
        _warn(f"{where}: the object is {bodies} separate solids; they move as one rigid body")
    return merged, labels[face_id]


@functools.lru_cache(maxsize=1)
def widest_hand_opening() -> tuple[float, str] | None:
    """(metres, hand name): the largest distance between two fingertips of any available hand plugin, over its
    zero pose and its named poses; None when no hand plugin loads. Nothing thicker than this in every direction fits
    between the fingers of any hand. Computed once per process."""
    import torch

    from ..plugins import registry

    best: tuple[float, str] | None = None
    for entry in registry().entries("hands"):
        if not entry.available:
            continue
        try:
            hand = registry().shared("hands", entry.name)
            qs = [torch.zeros(hand.n_dof, dtype=hand.dtype)] + [hand.pose(p) for p in hand.meta.pose_names]
            tips = hand.fingertips_base(torch.stack(qs).to(hand.dtype))  # (P, F, 3)
            span = float(torch.cdist(tips, tips).max())
        except Exception:  # a broken third-party hand must not stop an import; it just does not count
            continue
        if best is None or span > best[0]:
            best = (span, entry.name)
    return best


def _thickness(points: np.ndarray) -> float:
    """The smallest extent of the points' minimum-volume oriented bounding box."""
    import trimesh

    if len(points) < 4:
        return 0.0
    try:
        _, extents = trimesh.bounds.oriented_bounds(points)
    except Exception:
        return float(np.ptp(points, axis=0).min())
    return float(np.min(extents))


def _check_graspable(mesh: Any, labels: np.ndarray, names: list[str], where: str) -> None:
    thinnest = min(_thickness(np.unique(mesh.vertices[mesh.faces[labels == i]].reshape(-1, 3), axis=0))
                   for i in range(len(names)))
    opening = widest_hand_opening()
    if opening is not None and thinnest > opening[0]:
        what = "the object" if len(names) == 1 else "every part"
        _warn(f"{where}: {what} is at least {thinnest:.3g} m thick in every direction, more than the widest "
              f"opening of any hand ({opening[0]:.3g} m, {opening[1]}): no hand can close around it. If the file "
              f"is not in metres pass --scale (0.01 for centimetres, 0.001 for millimetres)")


def _check_origin(mesh: Any, where: str) -> None:
    lo, hi = mesh.bounds
    off = float(np.linalg.norm((lo + hi) / 2))
    size = float(np.max(hi - lo))
    if off > size:
        _warn(f"{where}: the origin is {off:.3g} m from the centre of the mesh's bounding box (the mesh is "
              f"{size:.3g} m across); grasps are stored in this frame. Pass --center to move the origin to the "
              f"centre")


# -- import ----------------------------------------------------------------------------------------------------
def import_mesh(path: str | Path | None, name: str, *, labels: str | Path | None = None,
                parts_dir: str | Path | None = None, scale: float = 1.0, category: str | None = None,
                affordances: Mapping[str, str | Affordance] | None = None, mass: float | None = None,
                density: float | None = None, repair: bool = False, max_extent: float = 2.0,
                center: bool = False) -> ObjectAsset:
    """Read, check and label a user mesh; returns the asset (store it with ``MeshDirSource.add``).

    ``scale`` converts the file's units to metres (see the module docstring); ``center`` moves the origin to the centre of
    the bounding box (the offset is kept in ``params["center_offset"]``)."""
    import trimesh

    check_object_name(name)
    if scale <= 0:
        raise ObjectImportError(f"--scale must be positive, got {scale}")
    if path is not None and Path(path).is_dir():
        if parts_dir is not None:
            raise ObjectImportError(f"{path} is a folder; give either a folder of part meshes or --parts, not both")
        path, parts_dir = None, path
    if path is None and parts_dir is None:
        raise ObjectImportError("give a mesh file, or a folder of part meshes (--parts DIR)")
    if labels is not None and parts_dir is not None:
        raise ObjectImportError("give either --labels or --parts, not both")
    aff_map: dict[str, str] = {}
    part_meshes: dict[str, Any] = {}
    if parts_dir is not None:
        pdir = Path(parts_dir)
        if not pdir.is_dir():
            raise ObjectImportError(f"{pdir}: no such folder of part meshes")
        files = sorted(p for p in pdir.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
        if not files:
            raise ObjectImportError(f"{pdir}: no part meshes ({', '.join(MESH_SUFFIXES)}) in the folder")
        if (pdir / "affordances.json").is_file():
            try:
                aff_map.update({str(k): str(v) for k, v in json.loads((pdir / "affordances.json").read_text()).items()})
            except Exception as exc:
                raise ObjectImportError(f"{pdir / 'affordances.json'}: cannot read part affordances: {exc}") from None
        for f in files:
            m = load_mesh_file(f)
            m.apply_scale(scale)
            part_meshes[f.stem] = m
    where = str(path) if path is not None else str(parts_dir)

    # geometry and labels
    if path is not None:
        mesh = load_mesh_file(path)
        if labels is not None:
            raw, file_map = _read_labels(Path(labels))
            if len(raw) != len(mesh.faces):
                raise ObjectImportError(f"{labels}: {len(raw)} labels for {len(mesh.faces)} faces of {path}; "
                                        f"give exactly one label per face, in face order")
            aff_map.update(file_map)
            face_labels, names = _labels_to_index(raw, file_map, str(labels))
        elif part_meshes:
            names = list(part_meshes)
            face_labels = _nearest_part_labels(mesh.triangles_center * scale, list(part_meshes.values()))
        else:
            names, face_labels = ["body"], np.zeros(len(mesh.faces), np.int64)
            none = "" if affordances and "body" in affordances else " with affordance None"
            _warn(f"{path}: no part labels given; the whole mesh is one part 'body'{none}")
        mesh.apply_scale(scale)
    else:
        mesh, face_labels, names = _unite_parts(part_meshes, where)

    _check_units(mesh, where, scale, max_extent)
    bad = _degenerate(mesh)
    if bad.any():
        idx = np.nonzero(bad)[0]
        if not repair:
            shown = ", ".join(str(i) for i in idx[:5]) + (", ..." if len(idx) > 5 else "")
            raise ObjectImportError(f"{where}: {len(idx)} degenerate (zero-area) face(s) (faces {shown}); fix the "
                                    f"mesh, or pass --repair to drop them")
        mesh = trimesh.Trimesh(mesh.vertices, mesh.faces[~bad], process=False)
        face_labels = face_labels[~bad]
        _warn(f"{where}: dropped {len(idx)} degenerate face(s)")
    mesh, face_labels = _make_watertight(mesh, face_labels, where)
    mesh, face_labels = _merge_shells(mesh, face_labels, where)
    offset = np.zeros(3)
    if center:
        offset = -mesh.bounds.mean(axis=0)
        mesh.apply_translation(offset)
    else:
        _check_origin(mesh, where)

    # parts and affordances
    if affordances:
        aff_map.update({k: (v.value if isinstance(v, Affordance) else str(v)) for k, v in affordances.items()})
    unknown = sorted(set(affordances or {}) - set(names))
    if unknown:
        raise ObjectImportError(f"{where}: affordance given for unknown part(s) {', '.join(unknown)}; parts: "
                                f"{', '.join(names)}")
    unmapped = [n for n in names if n not in aff_map]
    if unmapped and names != ["body"]:
        _warn(f"{where}: no affordance for part(s) {', '.join(unmapped)}; using None")
    parts = tuple(PartInfo(name=n, affordance=parse_affordance(aff_map.get(n, "None"), f"{where}: part {n!r}"))
                  for n in names)
    areas = np.bincount(face_labels, weights=mesh.area_faces, minlength=len(parts))
    if (areas <= 0).any():
        empty = [p.name for p, a in zip(parts, areas) if a <= 0]
        raise ObjectImportError(f"{where}: part(s) {', '.join(empty)} have no surface left in the object")
    _check_graspable(mesh, face_labels, names, where)
    volume = float(mesh.volume)
    if mass is None:
        mass = (density or DEFAULT_DENSITY) * volume
    if category is None:
        category = re.sub(r"_\d+$", "", name)
    params = {"unit_scale": scale, "labels": str(labels) if labels else None,
              "parts_dir": str(parts_dir) if parts_dir else None, "density_given": density,
              "center_offset": [float(v) for v in offset] if center else None}
    # stored in metres at the size the user asked for: scale 1.0 (ObjectAsset.scale), never applied again
    return ObjectAsset(name=name, category=category, vertices=mesh.vertices, faces=mesh.faces,
                       face_labels=face_labels, parts=parts, mass=float(mass), scale=1.0,
                       source=str(Path(where).resolve()), params=params)


def _nearest_part_labels(centroids: np.ndarray, part_meshes: list[Any]) -> np.ndarray:
    from .distance import TriangleIndex

    best = np.full(len(centroids), np.inf)
    lab = np.zeros(len(centroids), np.int64)
    for i, pm in enumerate(part_meshes):
        edge = float(np.ptp(pm.vertices, axis=0).max()) / 20
        _, d = TriangleIndex.build(pm.vertices, pm.faces, max_edge=max(edge, 1e-4)).closest(centroids, k=8)
        better = d < best
        best[better], lab[better] = d[better], i
    return lab


def _unite_parts(part_meshes: dict[str, Any], where: str) -> tuple[Any, np.ndarray, list[str]]:
    """Parts that are closed solids are united with manifold (labels by source); otherwise the part surfaces
    are joined (they must close up into one watertight surface)."""
    import trimesh

    names = list(part_meshes)
    closed = {n: m for n, m in part_meshes.items() if m.is_watertight or _merged(m).is_watertight}
    if len(closed) == len(part_meshes):
        from .compose import PartBuilder, manifold_from_trimesh

        b = PartBuilder()
        for n in names:
            b.part(n, "None")
        for n in names:
            try:
                b.add(n, manifold_from_trimesh(_merged(part_meshes[n])))
            except Exception as exc:
                raise ObjectImportError(f"{where}: part {n!r} is not a valid closed solid: {exc}") from None
        lm = b.build()
        return trimesh.Trimesh(lm.vertices, lm.faces, process=False), lm.face_labels, list(lm.part_names)
    mesh = trimesh.util.concatenate([part_meshes[n] for n in names])
    labels = np.concatenate([np.full(len(part_meshes[n].faces), i) for i, n in enumerate(names)])
    return trimesh.Trimesh(mesh.vertices, mesh.faces, process=False), labels.astype(np.int64), names


def _merged(m: Any) -> Any:
    import trimesh

    out = trimesh.Trimesh(m.vertices, m.faces, process=False)
    out.merge_vertices()
    return out
