"""PointNet++ (Qi et al. 2017, single-scale grouping) as a token encoder: two set-abstraction levels, one token
per second-level centroid (its feature plus an embedding of where it is)."""

from __future__ import annotations

import torch
from torch import nn

from omnidex_core.graspnet.encoders import PointCloudEncoder

from .ops import ball_query, farthest_point_sample, gather_points

__all__ = ["SetAbstraction", "PointNet2Encoder"]


def _mlp(widths: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in zip(widths[:-1], widths[1:]):
        layers += [nn.Linear(a, b), nn.GELU()]
    return nn.Sequential(*layers[:-1])


class SetAbstraction(nn.Module):
    """Sample ``m`` centroids (FPS), group ``k`` neighbours within ``radius`` (ball query), run a shared MLP on
    each neighbour's offset (scaled by 1 / radius) and feature, max-pool per group."""

    def __init__(self, m: int, radius: float, k: int, in_dim: int, widths: list[int]):
        super().__init__()
        self.m, self.radius, self.k = m, radius, k
        self.mlp = _mlp([in_dim + 3, *widths])

    def forward(self, xyz: torch.Tensor, feats: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor]:
        centres_idx = farthest_point_sample(xyz, self.m)  # (B, M)
        centres = gather_points(xyz, centres_idx)  # (B, M, 3)
        group = ball_query(xyz, centres, self.radius, self.k)  # (B, M, K)
        rel = (gather_points(xyz, group) - centres[:, :, None]) / self.radius  # (B, M, K, 3)
        x = rel if feats is None else torch.cat([rel, gather_points(feats, group)], -1)
        return centres, self.mlp(x).amax(2)  # (B, M, 3), (B, M, C)


class PointNet2Encoder(PointCloudEncoder):
    def __init__(self, dim: int = 128, n_tokens: int = 32, n_centres: int = 128, radii: tuple[float, float] = (0.03, 0.08),
                 k: int = 16, width: int = 64, scale: float = 0.1):
        super().__init__()
        self.dim, self.n_tokens, self.scale = dim, n_tokens, scale
        self.config = {"dim": dim, "n_tokens": n_tokens, "n_centres": n_centres, "radii": list(radii), "k": k,
                       "width": width, "scale": scale}
        self.sa1 = SetAbstraction(n_centres, radii[0], k, 0, [width, width])
        self.sa2 = SetAbstraction(n_tokens, radii[1], k, width, [2 * width, dim])
        self.pos = nn.Sequential(nn.Linear(3, dim), nn.GELU(), nn.Linear(dim, dim))
        self.out = nn.LayerNorm(dim)

    def encode(self, points: torch.Tensor) -> torch.Tensor:
        c1, f1 = self.sa1(points, None)
        c2, f2 = self.sa2(c1, f1)
        tokens = f2 + self.pos(c2 / self.scale)
        if tokens.shape[1] < self.n_tokens:  # fewer points than tokens: repeat the last ones
            tokens = torch.cat([tokens, tokens[:, -1:].expand(-1, self.n_tokens - tokens.shape[1], -1)], 1)
        return self.out(tokens)
