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
them), not watertight after automatic repair (merge vertices, fill holes, fix winding).
"""

from __future__ import annotations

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

__all__ = ["import_mesh", "load_mesh_file", "ObjectImportWarning", "MESH_SUFFIXES", "DEFAULT_DENSITY"]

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
        _, counts = np.unique(edges, axis=0, return_counts=True)
        open_edges, nonmanifold = int((counts == 1).sum()), int((counts > 2).sum())
        raise ObjectImportError(
            f"{where}: mesh is not watertight ({open_edges} open edge(s), {nonmanifold} non-manifold edge(s)) "
            f"and automatic repair (merge vertices, fill holes) failed; close the mesh in a mesh editor and "
            f"import again")
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
    if mesh.volume < 0:
        mesh.invert()
        _warn(f"{where}: faces were inside out; flipped")
    mesh.remove_unreferenced_vertices()
    return mesh, labels


# -- import ----------------------------------------------------------------------------------------------------
def import_mesh(path: str | Path | None, name: str, *, labels: str | Path | None = None,
                parts_dir: str | Path | None = None, scale: float = 1.0, category: str | None = None,
                affordances: Mapping[str, str | Affordance] | None = None, mass: float | None = None,
                density: float | None = None, repair: bool = False, max_extent: float = 2.0) -> ObjectAsset:
    """Read, check and label a user mesh; returns the asset (store it with ``MeshDirSource.add``)."""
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
    volume = float(mesh.volume)
    if mass is None:
        mass = (density or DEFAULT_DENSITY) * volume
    if category is None:
        category = re.sub(r"_\d+$", "", name)
    params = {"scale": scale, "labels": str(labels) if labels else None,
              "parts_dir": str(parts_dir) if parts_dir else None, "density_given": density}
    return ObjectAsset(name=name, category=category, vertices=mesh.vertices, faces=mesh.faces,
                       face_labels=face_labels, parts=parts, mass=float(mass), scale=scale,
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
