"""Pinhole cameras around an object, and ray casting against its mesh (embree through trimesh)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Camera", "look_at_camera", "views_around", "RayHits", "cast_camera"]


@dataclass(frozen=True)
class Camera:
    """A pinhole camera. ``R_world_cam`` columns are the camera axes (x right, y down, z forward)."""

    position: np.ndarray  # (3,) world
    R_world_cam: np.ndarray  # (3, 3)
    fov_deg: float
    width: int
    height: int

    def ray_directions(self) -> np.ndarray:
        """``(H*W, 3)`` unit ray directions in the world, row-major from the top-left pixel."""
        f = 0.5 * self.width / np.tan(np.radians(self.fov_deg) / 2)
        u, v = np.meshgrid(np.arange(self.width) + 0.5, np.arange(self.height) + 0.5)
        d_cam = np.stack([(u - self.width / 2) / f, (v - self.height / 2) / f, np.ones_like(u)], -1).reshape(-1, 3)
        d = d_cam @ self.R_world_cam.T
        return d / np.linalg.norm(d, axis=1, keepdims=True)


def look_at_camera(position: np.ndarray, target: np.ndarray, fov_deg: float = 40.0, width: int = 256,
                   height: int = 256, up: np.ndarray = np.array([0.0, 0.0, 1.0])) -> Camera:
    position, target = np.asarray(position, float), np.asarray(target, float)
    z = target - position
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-6:  # looking straight up/down
        x = np.cross(z, np.array([1.0, 0.0, 0.0]))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return Camera(position, np.stack([x, y, z], 1), fov_deg, width, height)


def views_around(center: np.ndarray, radius: float, n_views: int, rng: np.random.Generator | None = None,
                 elevation_deg: tuple[float, float] = (15.0, 60.0)) -> np.ndarray:
    """``(K, 3)`` camera positions on a sphere around ``center``: evenly spaced azimuths (random offset when a
    generator is given) at elevations in the given range (above the table)."""
    rng = rng or np.random.default_rng(0)
    az0 = rng.uniform(0, 2 * np.pi)
    az = az0 + 2 * np.pi * np.arange(n_views) / max(n_views, 1)
    el = np.radians(rng.uniform(*elevation_deg, size=n_views))
    d = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], 1)
    return np.asarray(center)[None] + radius * d


@dataclass(frozen=True)
class RayHits:
    """First hits of a camera's rays."""

    pixel: np.ndarray  # (M,) int64 flat pixel index of each hit
    points: np.ndarray  # (M, 3) world
    face: np.ndarray  # (M,) int64 hit triangle
    depth: np.ndarray  # (M,) distance along the ray
    directions: np.ndarray  # (M, 3) unit ray directions


def cast_camera(mesh: Any, cam: Camera) -> RayHits:
    """First intersection of every pixel ray with ``mesh`` (embree when available)."""
    dirs = cam.ray_directions()
    origins = np.broadcast_to(cam.position, dirs.shape).copy()
    locs, ray_idx, tri = mesh.ray.intersects_location(origins, dirs, multiple_hits=False)
    ray_idx = np.asarray(ray_idx, np.int64)
    locs = np.asarray(locs, float)
    depth = np.linalg.norm(locs - cam.position, axis=1)
    # keep the nearest hit per ray (intersectors may still return more than one)
    order = np.lexsort((depth, ray_idx))
    ray_idx, locs, tri, depth = ray_idx[order], locs[order], np.asarray(tri, np.int64)[order], depth[order]
    first = np.ones(len(ray_idx), bool)
    first[1:] = ray_idx[1:] != ray_idx[:-1]
    return RayHits(ray_idx[first], locs[first], tri[first], depth[first], dirs[ray_idx[first]])
