"""PointNet++'s point operations in plain torch (no CUDA extension, no compiled op).

* :func:`farthest_point_sample` (B, N, 3) -> (B, M) indices: greedy farthest-point sampling, started at the point
  farthest from the centroid (so the choice does not depend on the points' order, ties aside).
* :func:`ball_query` (B, N, 3), centres (B, M, 3) -> (B, M, K) indices: the K nearest points of each centre within
  ``radius``; slots with no point that close repeat the nearest point (the ball's centre is one of the points,
  so every ball holds at least one). Nearest-first rather than PointNet++'s first-K-in-index-order keeps the
  result independent of the order of the points.
* :func:`gather_points` (B, N, C), (B, ...) indices -> (B, ..., C).
"""

from __future__ import annotations

import torch

__all__ = ["farthest_point_sample", "ball_query", "gather_points"]


def gather_points(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """x (B, N, C), idx (B, *S) long -> (B, *S, C)."""
    B = x.shape[0]
    flat = idx.reshape(B, -1)
    out = x.gather(1, flat[..., None].expand(-1, -1, x.shape[-1]))
    return out.reshape(*idx.shape, x.shape[-1])


@torch.no_grad()
def farthest_point_sample(points: torch.Tensor, m: int) -> torch.Tensor:
    """(B, N, 3) -> (B, m) long indices of m points, each the farthest from those chosen before it."""
    B, N, _ = points.shape
    m = min(m, N)
    idx = torch.empty(B, m, dtype=torch.long, device=points.device)
    centroid = points.mean(1, keepdim=True)
    far = ((points - centroid) ** 2).sum(-1).argmax(-1)  # (B,)
    dist = torch.full((B, N), float("inf"), dtype=points.dtype, device=points.device)
    rows = torch.arange(B, device=points.device)
    for i in range(m):
        idx[:, i] = far
        d = ((points - points[rows, far][:, None]) ** 2).sum(-1)
        dist = torch.minimum(dist, d)
        far = dist.argmax(-1)
    return idx


@torch.no_grad()
def ball_query(points: torch.Tensor, centres: torch.Tensor, radius: float, k: int) -> torch.Tensor:
    """(B, N, 3), (B, M, 3) -> (B, M, k) long: each centre's k nearest points within ``radius`` (nearest first),
    the nearest point repeated in the slots beyond the ball's population."""
    d = torch.cdist(centres, points)  # (B, M, N)
    k = min(k, points.shape[1])
    dk, ik = d.topk(k, dim=-1, largest=False)  # sorted nearest first
    return torch.where(dk <= radius, ik, ik[..., :1].expand_as(ik))
