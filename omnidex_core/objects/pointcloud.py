"""Partial point clouds as a depth camera sees an object: ray-cast pixels from one or more viewpoints."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .asset import ObjectAsset
from .camera import cast_camera, look_at_camera, views_around
from .errors import ObjectError

__all__ = ["PartialPointCloud", "partial_point_cloud", "write_ply"]


@dataclass(frozen=True)
class PartialPointCloud:
    """N points seen by K cameras, in the object frame."""

    points: np.ndarray  # (N, 3) float64, metres (with depth noise if asked)
    normals: np.ndarray  # (N, 3) outward unit surface normals (of the noise-free hit)
    labels: np.ndarray  # (N,) int64 part index (into asset.parts)
    view_ids: np.ndarray  # (N,) int64 camera index
    camera_positions: np.ndarray  # (K, 3)

    def __len__(self) -> int:
        return len(self.points)


def partial_point_cloud(asset: ObjectAsset, n_points: int = 2048, n_views: int = 1, seed: int = 0,
                        noise_std: float = 0.0, image_size: int = 160, fov_deg: float = 45.0,
                        distance: float | None = None, camera_positions: np.ndarray | None = None,
                        elevation_deg: tuple[float, float] = (15.0, 60.0)) -> PartialPointCloud:
    """Sample ``n_points`` from the depth images of ``n_views`` cameras looking at the object's centre.

    Cameras sit on a sphere of radius ``distance`` (default: far enough for the object to fill the view) at
    seeded azimuths/elevations, unless ``camera_positions`` ``(K, 3)`` is given. Each camera casts
    ``image_size`` x ``image_size`` rays; the hits of all views are pooled and ``n_points`` drawn from them
    (without replacement when enough, so points are spread like a real depth camera's). ``noise_std`` (metres)
    adds Gaussian noise along each ray (depth noise). Deterministic in ``seed``.
    """
    if n_points < 1 or n_views < 1:
        raise ObjectError(f"need n_points >= 1 and n_views >= 1, got {n_points} and {n_views}")
    rng = np.random.default_rng(seed)
    lo, hi = asset.bounds
    center = (lo + hi) / 2
    radius = 0.5 * float(np.linalg.norm(hi - lo))
    if distance is None:
        distance = radius / np.sin(np.radians(fov_deg) / 2) * 1.1
    if camera_positions is None:
        camera_positions = views_around(center, distance, n_views, rng, elevation_deg)
    camera_positions = np.asarray(camera_positions, float).reshape(-1, 3)
    mesh = asset.mesh
    size = image_size
    while True:
        pts, faces, dirs, depth, views = [], [], [], [], []
        for k, pos in enumerate(camera_positions):
            hits = cast_camera(mesh, look_at_camera(pos, center, fov_deg, size, size))
            pts.append(hits.points), faces.append(hits.face), dirs.append(hits.directions)
            depth.append(hits.depth), views.append(np.full(len(hits.face), k))
        total = sum(len(f) for f in faces)
        if total >= n_points or size >= 1024:
            break
        size = int(size * 1.5)
    if total == 0:
        raise ObjectError(f"{asset.name}: no camera ray hit the object")
    points, face = np.concatenate(pts), np.concatenate(faces)
    dirs, view_ids = np.concatenate(dirs), np.concatenate(views)
    pick = rng.choice(total, size=n_points, replace=total < n_points)
    points, face, dirs, view_ids = points[pick], face[pick], dirs[pick], view_ids[pick]
    if noise_std > 0:
        points = points + dirs * rng.normal(0.0, noise_std, size=(n_points, 1))
    return PartialPointCloud(points=points, normals=np.asarray(mesh.face_normals)[face],
                             labels=asset.face_labels[face], view_ids=view_ids.astype(np.int64),
                             camera_positions=camera_positions)


def write_ply(cloud: PartialPointCloud, path: str | Path) -> Path:
    """Binary PLY with x y z nx ny nz red green blue label view (colours by part); written atomically."""
    from .paths import atomic_write_bytes
    from .render import part_colour

    n = len(cloud)
    dt = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4"),
                   ("red", "u1"), ("green", "u1"), ("blue", "u1"), ("label", "<i4"), ("view", "<i4")])
    rec = np.empty(n, dt)
    for i, k in enumerate("xyz"):
        rec[k] = cloud.points[:, i]
        rec["n" + k] = cloud.normals[:, i]
    col = part_colour(cloud.labels)
    rec["red"], rec["green"], rec["blue"] = col[:, 0], col[:, 1], col[:, 2]
    rec["label"], rec["view"] = cloud.labels, cloud.view_ids
    props = "".join(f"property {t} {name}\n" for name, t in [
        ("x", "float"), ("y", "float"), ("z", "float"), ("nx", "float"), ("ny", "float"), ("nz", "float"),
        ("red", "uchar"), ("green", "uchar"), ("blue", "uchar"), ("label", "int"), ("view", "int")])
    header = f"ply\nformat binary_little_endian 1.0\nelement vertex {n}\n{props}end_header\n"
    atomic_write_bytes(Path(path), header.encode() + rec.tobytes())
    return Path(path)
