"""``ObjectAsset``: a watertight triangle mesh in metres whose faces are labelled with functional parts.

Frame convention for built-in objects: z up, resting on z = 0, centred in x/y; handles point along +x.
Imported objects keep the frame of their file (times ``scale``).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

from .affordance import Affordance
from .errors import ObjectError

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

    from .convex import CoacdParams
    from .pointcloud import PartialPointCloud
    from .sdf import SDFGrid

__all__ = ["PartInfo", "ObjectAsset", "SurfaceSample", "SdfGeometry", "SDF_GEOMETRIES", "check_sdf_geometry"]

#: What an object's signed-distance grid can be of: its mesh, or the union of its convex pieces
#: (``ObjectAsset.collision_mesh``).
SdfGeometry = Literal["mesh", "collision"]
SDF_GEOMETRIES: tuple[str, ...] = get_args(SdfGeometry)


def check_sdf_geometry(geometry: str, name: str) -> str:
    """``geometry`` if it is one of :data:`SDF_GEOMETRIES`, else an ``ObjectError`` naming the object."""
    if geometry not in SDF_GEOMETRIES:
        raise ObjectError(f"{name}: sdf geometry must be one of {SDF_GEOMETRIES}, got {geometry!r}")
    return geometry


class PartInfo(BaseModel):
    """One functional part: a name (handle, body, spout, ...) and its affordance class."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = Field(min_length=1)
    affordance: Affordance = Affordance.NONE


class SurfaceSample(BaseModel):
    """Points sampled on the surface (area-uniform)."""

    model_config = ConfigDict(arbitrary_types_allowed=True, frozen=True)

    points: np.ndarray  # (N, 3) float64, metres
    normals: np.ndarray  # (N, 3) outward unit normals
    labels: np.ndarray  # (N,) int64 part index


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


class ObjectAsset(BaseModel):
    """A graspable object: mesh (metres), per-face part labels, parts with affordances, mass.

    Fields:
        name: unique id within its source, e.g. ``"mug_000"``.
        category: e.g. ``"mug"``.
        vertices: ``(V, 3)`` float64, metres, object frame.
        faces: ``(F, 3)`` int64 vertex indices (outward winding).
        face_labels: ``(F,)`` int64, index into ``parts``.
        parts: the parts, in label order.
        mass: kilograms (``density`` = mass / volume is derived).
        scale: the size of these vertices relative to the object's own geometry in its source (1.0 = as
            generated / as imported; ``scaled(f)`` multiplies it by f). The vertices are always at that size
            already: nothing scales them again by ``scale``. A grasp record's ``object_scale`` has the same meaning,
            so the object of a record is ``asset.at_scale(record.object_scale)``. An import's unit conversion
            (``--scale``) is not a scale in this sense: the imported mesh is stored in metres with scale 1.0 (the
            factor is kept in ``params["unit_scale"]``).
        source: where it came from (``"builtin"``, a file path, ...).
        params: generator parameters (built-ins) or import settings.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)

    name: str = Field(min_length=1)
    category: str = Field(min_length=1)
    vertices: np.ndarray
    faces: np.ndarray
    face_labels: np.ndarray
    parts: tuple[PartInfo, ...]
    mass: float = Field(gt=0)
    scale: float = Field(1.0, gt=0)
    source: str = ""
    params: dict[str, Any] = Field(default_factory=dict)

    _mesh: Any = PrivateAttr(None)
    _hash: str | None = PrivateAttr(None)
    _mesh_hash: str | None = PrivateAttr(None)
    _memo: dict = PrivateAttr(default_factory=dict)  # in-process SDF grids and convex pieces
    _sdf_geometry: str = PrivateAttr("mesh")  # what sdf() is of by default (with_sdf_geometry)

    # -- validation ------------------------------------------------------------------------------------------
    @field_validator("vertices", mode="before")
    @classmethod
    def _v(cls, v: Any) -> np.ndarray:
        a = np.asarray(v, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 3 or len(a) < 4:
            raise ValueError(f"vertices must have shape (V>=4, 3), got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError("vertices contain NaN or inf")
        return _readonly(a)

    @field_validator("faces", mode="before")
    @classmethod
    def _f(cls, v: Any) -> np.ndarray:
        a = np.asarray(v, dtype=np.int64)
        if a.ndim != 2 or a.shape[1] != 3 or len(a) < 4:
            raise ValueError(f"faces must have shape (F>=4, 3), got {a.shape}")
        return _readonly(a)

    @field_validator("face_labels", mode="before")
    @classmethod
    def _l(cls, v: Any) -> np.ndarray:
        a = np.asarray(v)
        if a.ndim != 1 or not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"face_labels must be a 1-D integer array, got {a.dtype} {a.shape}")
        return _readonly(a.astype(np.int64))

    @model_validator(mode="after")
    def _consistent(self) -> "ObjectAsset":
        if self.faces.min() < 0 or self.faces.max() >= len(self.vertices):
            raise ValueError(f"faces index vertices outside 0..{len(self.vertices) - 1}")
        if len(self.face_labels) != len(self.faces):
            raise ValueError(f"{len(self.face_labels)} face labels for {len(self.faces)} faces")
        if not self.parts:
            raise ValueError("an object needs at least one part")
        names = [p.name for p in self.parts]
        if len(set(names)) != len(names):
            raise ValueError(f"part names must be unique, got {names}")
        if self.face_labels.min() < 0 or self.face_labels.max() >= len(self.parts):
            raise ValueError(f"face labels must lie in 0..{len(self.parts) - 1} (one per part {names})")
        return self

    # -- geometry --------------------------------------------------------------------------------------------
    @property
    def mesh(self) -> "trimesh.Trimesh":
        """The mesh as a ``trimesh.Trimesh`` (shared, do not modify; faces in label order)."""
        if self._mesh is None:
            import trimesh

            self._mesh = trimesh.Trimesh(self.vertices, self.faces, process=False, validate=False)
        return self._mesh

    @property
    def bounds(self) -> np.ndarray:
        """``(2, 3)`` min and max corner, metres."""
        return np.stack([self.vertices.min(0), self.vertices.max(0)])

    @property
    def extents(self) -> np.ndarray:
        """``(3,)`` bounding-box size, metres."""
        b = self.bounds
        return b[1] - b[0]

    @property
    def volume(self) -> float:
        return float(self.mesh.volume)

    @property
    def density(self) -> float:
        """kg / m^3 (mass over enclosed volume)."""
        return self.mass / self.volume

    @property
    def center_mass(self) -> np.ndarray:
        """``(3,)`` centre of mass for uniform density."""
        return np.asarray(self.mesh.center_mass)

    @property
    def inertia(self) -> np.ndarray:
        """``(3, 3)`` inertia tensor about the centre of mass, kg m^2, for uniform density."""
        return np.asarray(self.mesh.moment_inertia) * self.density

    @property
    def is_watertight(self) -> bool:
        return bool(self.mesh.is_watertight)

    # -- parts -----------------------------------------------------------------------------------------------
    @property
    def part_names(self) -> list[str]:
        return [p.name for p in self.parts]

    def part_index(self, name: str) -> int:
        try:
            return self.part_names.index(name)
        except ValueError:
            raise ObjectError(f"object {self.name!r} has no part {name!r}; parts: "
                              f"{', '.join(self.part_names)}") from None

    def part(self, name: str) -> PartInfo:
        return self.parts[self.part_index(name)]

    def parts_with(self, affordance: Affordance | str) -> list[str]:
        """Names of the parts whose affordance is ``affordance``."""
        from .affordance import parse_affordance

        a = parse_affordance(affordance)
        return [p.name for p in self.parts if p.affordance == a]

    def part_face_mask(self, name: str) -> np.ndarray:
        """``(F,)`` bool: faces of part ``name``."""
        return self.face_labels == self.part_index(name)

    def part_areas(self) -> dict[str, float]:
        """Surface area (m^2) of each part."""
        areas = np.bincount(self.face_labels, weights=self.mesh.area_faces, minlength=len(self.parts))
        return {p.name: float(a) for p, a in zip(self.parts, areas)}

    def part_mesh(self, name: str) -> "trimesh.Trimesh":
        """The faces of one part as an (open) mesh."""
        return self.mesh.submesh([np.nonzero(self.part_face_mask(name))[0]], append=True)

    def crease_points(self, angle_deg: float = 30.0, spacing: float = 0.001) -> np.ndarray:
        """``(E, 3)`` points at most ``spacing`` apart along the mesh's convex edges whose faces meet at more than
        ``angle_deg`` (a box's edges, a rim's corners): where a contact's normal is not defined, so a finger
        pressing there is pushed one way in the optimiser's model and another in a simulator's. Empty if none."""
        m = self.mesh
        sharp = (m.face_adjacency_angles > np.radians(angle_deg)) & m.face_adjacency_convex
        edges = m.face_adjacency_edges[sharp]
        if not len(edges):
            return np.zeros((0, 3))
        a, b = m.vertices[edges[:, 0]], m.vertices[edges[:, 1]]
        n = np.maximum(1, np.ceil(np.linalg.norm(b - a, axis=1) / spacing).astype(int))
        seg = np.repeat(np.arange(len(edges)), n + 1)
        t = np.concatenate([np.linspace(0.0, 1.0, k + 1) for k in n])[:, None]
        return np.unique(np.round(a[seg] + t * (b[seg] - a[seg]), 6), axis=0)

    def face_affordances(self) -> np.ndarray:
        """``(F,)`` object array of ``Affordance`` per face (the paper's affordance label map M_a)."""
        table = np.array([p.affordance for p in self.parts], dtype=object)
        return table[self.face_labels]

    def sample_surface(self, n: int, seed: int = 0, part: str | None = None) -> SurfaceSample:
        """``n`` area-uniform surface points (optionally on one part), with normals and part labels."""
        rng = np.random.default_rng(seed)
        area = self.mesh.area_faces.copy()
        if part is not None:
            area = area * self.part_face_mask(part)
        p = area / area.sum()
        face = rng.choice(len(area), size=n, p=p)
        tri = self.vertices[self.faces[face]]  # (n, 3, 3)
        u, v = rng.random(n), rng.random(n)
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        pts = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
        return SurfaceSample(points=pts, normals=np.asarray(self.mesh.face_normals)[face],
                             labels=self.face_labels[face])

    # -- identity --------------------------------------------------------------------------------------------
    @property
    def mesh_hash(self) -> str:
        """sha256 of the geometry only (vertices + faces); keys the convex-decomposition and SDF caches."""
        if self._mesh_hash is None:
            h = hashlib.sha256()
            h.update(np.ascontiguousarray(self.vertices, dtype="<f8").tobytes())
            h.update(np.ascontiguousarray(self.faces, dtype="<i8").tobytes())
            self._mesh_hash = h.hexdigest()
        return self._mesh_hash

    @property
    def content_hash(self) -> str:
        """sha256 of geometry, face labels and parts (what a dataset records next to a grasp)."""
        if self._hash is None:
            h = hashlib.sha256(self.mesh_hash.encode())
            h.update(np.ascontiguousarray(self.face_labels, dtype="<i8").tobytes())
            h.update(json.dumps([[p.name, p.affordance.value] for p in self.parts]).encode())
            self._hash = h.hexdigest()
        return self._hash

    # -- derived objects -------------------------------------------------------------------------------------
    def scaled(self, factor: float) -> "ObjectAsset":
        """The same object ``factor`` times bigger (same density, so mass scales by factor^3)."""
        if factor <= 0:
            raise ObjectError(f"scale factor must be positive, got {factor}")
        return self.replace(vertices=self.vertices * factor, mass=self.mass * factor ** 3,
                            scale=self.scale * factor)

    def at_scale(self, scale: float) -> "ObjectAsset":
        """This object at size ``scale`` relative to its source's geometry (the meaning of ``scale`` and of a grasp
        record's ``object_scale``): itself when it is at that size already, else ``scaled(scale / self.scale)``."""
        if scale <= 0:
            raise ObjectError(f"scale must be positive, got {scale}")
        factor = scale / self.scale
        return self if abs(factor - 1.0) < 1e-9 else self.scaled(factor)

    def replace(self, **changes: Any) -> "ObjectAsset":
        """A new, validated asset with some fields changed (caches are not carried over)."""
        data = {k: getattr(self, k) for k in type(self).model_fields}
        data.update(changes)
        return type(self)(**data)

    def convex_pieces(self, params: "CoacdParams | None" = None) -> list["trimesh.Trimesh"]:
        """Convex decomposition (coacd) for simulators; computed once per mesh and cached on disk."""
        from .convex import CoacdParams, decompose_convex

        key = ("convex", params or CoacdParams())
        if key not in self._memo:
            self._memo[key] = decompose_convex(self, params).pieces
        return list(self._memo[key])

    def write_convex_objs(self, out_dir: str | Path, params: "CoacdParams | None" = None) -> list[Path]:
        """Write the convex pieces as ``<out_dir>/<name>_convex_<i>.obj``; returns the paths."""
        from .convex import write_obj_pieces

        return write_obj_pieces(self.convex_pieces(params), out_dir, f"{self.name}_convex")

    def collision_mesh(self, params: "CoacdParams | None" = None) -> "trimesh.Trimesh":
        """The union of the convex pieces (``convex_pieces``): the surface the simulators collide with, which on
        hollow or concave objects lies outside the mesh where the pieces bridge a cavity. Watertight (manifold3d
        boolean union); computed once per process."""
        import trimesh

        from .convex import CoacdParams

        key = ("collision_mesh", params or CoacdParams())
        if key not in self._memo:
            pieces = self.convex_pieces(params)
            union = pieces[0].copy() if len(pieces) == 1 else trimesh.boolean.union(pieces, engine="manifold")
            if not union.is_watertight or union.volume <= 0:
                raise ObjectError(f"{self.name}: the union of its {len(pieces)} convex pieces is not a closed "
                                  "surface (collision_mesh)")
            self._memo[key] = union
        return self._memo[key]

    def with_sdf_geometry(self, geometry: str) -> "ObjectAsset":
        """This asset whose ``sdf()`` is of ``geometry`` by default: ``"mesh"`` (the object's surface) or
        ``"collision"`` (``collision_mesh``, what the simulators collide with). Made once per asset and geometry;
        it shares this asset's caches, trimesh and hashes."""
        if check_sdf_geometry(geometry, self.name) == self._sdf_geometry:
            return self
        key = ("with_sdf_geometry", geometry)
        if key not in self._memo:
            _ = self.mesh, self.content_hash  # built here, so the copy holds these objects, not its own
            other = self.model_copy()
            other._sdf_geometry = geometry
            self._memo[key] = other
        return self._memo[key]

    @property
    def sdf_geometry(self) -> str:
        return self._sdf_geometry

    def sdf(self, resolution: int = 96, padding: float = 0.02, max_voxel: float = 0.002, device: Any = "cpu",
            geometry: str | None = None) -> "SDFGrid":
        """Signed-distance grid (negative inside), built once per mesh and cached on disk; see ``sdf.SDFGrid``.
        ``geometry``: ``"mesh"`` or ``"collision"`` (``collision_mesh``); None = the asset's default
        (``with_sdf_geometry``; ``"mesh"`` unless set)."""
        from .sdf import SDFGrid

        geometry = check_sdf_geometry(geometry or self._sdf_geometry, self.name)
        key = ("sdf", resolution, padding, max_voxel, geometry)
        if key not in self._memo:
            self._memo[key] = SDFGrid.for_asset(self, resolution=resolution, padding=padding, max_voxel=max_voxel,
                                                geometry=geometry)
        return self._memo[key].to(device)

    def partial_point_cloud(self, n_points: int = 2048, n_views: int = 1, **kwargs: Any) -> "PartialPointCloud":
        """What a depth camera sees; see ``omnidex_core.objects.pointcloud.partial_point_cloud``."""
        from .pointcloud import partial_point_cloud

        return partial_point_cloud(self, n_points=n_points, n_views=n_views, **kwargs)

    # -- summaries -------------------------------------------------------------------------------------------
    def summary(self) -> dict[str, Any]:
        """Small JSON-able description (no arrays)."""
        areas = self.part_areas()
        return {
            "name": self.name,
            "category": self.category,
            "parts": [{"name": p.name, "affordance": p.affordance.value, "area_m2": areas[p.name]}
                      for p in self.parts],
            "size_m": [float(x) for x in self.extents],
            "bounds_m": self.bounds.tolist(),
            "watertight": self.is_watertight,
            "mass_kg": self.mass,
            "density_kg_m3": self.density,
            "volume_m3": self.volume,
            "scale": self.scale,
            "n_vertices": len(self.vertices),
            "n_faces": len(self.faces),
            "content_hash": self.content_hash,
            "source": self.source,
        }

    def __repr__(self) -> str:
        size = "x".join(f"{x * 100:.1f}" for x in self.extents)
        return (f"ObjectAsset({self.name!r}, category={self.category!r}, parts={self.part_names}, "
                f"size={size} cm, mass={self.mass:.3f} kg, faces={len(self.faces)})")

    __str__ = __repr__
