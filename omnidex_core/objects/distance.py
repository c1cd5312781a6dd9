"""Exact point-to-mesh distance on the CPU (numpy): closest point on triangles, candidates from a k-d tree.

The mesh is first subdivided so no edge is longer than ``max_edge``; candidate triangles for a query point are
the ``k`` triangles with the nearest centroids. The result is the exact distance to the closest candidate (an
upper bound on the true distance, off by at most ``max_edge`` in the worst case and far less in practice).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["closest_point_on_triangles", "TriangleIndex"]


def closest_point_on_triangles(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """``(M, 3)`` closest point on triangle (a_i, b_i, c_i) to p_i (all ``(M, 3)``), by Voronoi regions."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp = p - b
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    cp = p - c
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    eps = 1e-300
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = vb / np.where(np.abs(denom) > eps, denom, eps)
        w = vc / np.where(np.abs(denom) > eps, denom, eps)
        q = a + ab * v[:, None] + ac * w[:, None]  # interior
        # edges and vertices; Ericson's order of tests is A, B, AB, C, AC, BC, so apply in reverse
        wbc = (d4 - d3) / np.maximum((d4 - d3) + (d5 - d6), eps)
        m = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
        q[m] = (b + (c - b) * wbc[:, None])[m]
        wac = d2 / np.where(np.abs(d2 - d6) > eps, d2 - d6, eps)
        m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        q[m] = (a + ac * wac[:, None])[m]
        m = (d6 >= 0) & (d5 <= d6)
        q[m] = c[m]
        vab = d1 / np.where(np.abs(d1 - d3) > eps, d1 - d3, eps)
        m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        q[m] = (a + ab * vab[:, None])[m]
        m = (d3 >= 0) & (d4 <= d3)
        q[m] = b[m]
        m = (d1 <= 0) & (d2 <= 0)
        q[m] = a[m]
    return q


@dataclass
class TriangleIndex:
    """Subdivided triangles of a mesh and a k-d tree on their centroids, for closest-point queries."""

    triangles: np.ndarray  # (T, 3, 3)
    tree: Any  # scipy.spatial.cKDTree on centroids
    max_edge: float

    @classmethod
    def build(cls, vertices: np.ndarray, faces: np.ndarray, max_edge: float) -> "TriangleIndex":
        import trimesh
        from scipy.spatial import cKDTree

        v, f = trimesh.remesh.subdivide_to_size(np.asarray(vertices, float), np.asarray(faces), max_edge,
                                                max_iter=12)
        tri = v[f]
        return cls(tri, cKDTree(tri.mean(1)), max_edge)

    def closest(self, points: np.ndarray, k: int = 8, chunk: int = 200_000) -> tuple[np.ndarray, np.ndarray]:
        """(closest points ``(N, 3)``, distances ``(N,)``) to the mesh surface."""
        points = np.asarray(points, float)
        k = min(k, len(self.triangles))
        out_q = np.empty_like(points)
        out_d = np.empty(len(points))
        step = max(1, chunk // k)
        for s in range(0, len(points), step):
            p = points[s:s + step]
            _, idx = self.tree.query(p, k=k, workers=1)
            idx = idx.reshape(len(p), k)
            t = self.triangles[idx.reshape(-1)]
            pp = np.repeat(p, k, axis=0)
            q = closest_point_on_triangles(pp, t[:, 0], t[:, 1], t[:, 2])
            d = np.linalg.norm(q - pp, axis=1).reshape(len(p), k)
            best = d.argmin(1)
            rows = np.arange(len(p))
            out_d[s:s + step] = d[rows, best]
            out_q[s:s + step] = q.reshape(len(p), k, 3)[rows, best]
        return out_q, out_d
