"""PointNet point-cloud encoder (Qi et al. 2017's shared per-point MLP), pooled into a few tokens.

Every point goes through the same MLP (xyz -> ``hidden`` -> ``dim``); the tokens are the max over points of the
features (one global token) and ``n_tokens - 1`` learned queries' softmax-attention pools over the points. Both
poolings are symmetric functions of the points, so the tokens do not depend on the points' order.
"""

from __future__ import annotations

import torch
from torch import nn

from omnidex_core.graspnet.encoders import PointCloudEncoder

__all__ = ["PointNetEncoder"]


class PointNetEncoder(PointCloudEncoder):
    def __init__(self, dim: int = 128, hidden: int = 64, n_tokens: int = 16, scale: float = 0.1):
        super().__init__()
        if n_tokens < 1:
            raise ValueError("n_tokens must be >= 1")
        self.dim, self.n_tokens, self.scale = dim, n_tokens, scale
        self.config = {"dim": dim, "hidden": hidden, "n_tokens": n_tokens, "scale": scale}
        self.mlp = nn.Sequential(nn.Linear(3, hidden), nn.GELU(), nn.Linear(hidden, hidden), nn.GELU(),
                                 nn.Linear(hidden, dim))
        self.queries = nn.Parameter(torch.randn(n_tokens - 1, dim) * dim ** -0.5)
        self.out = nn.LayerNorm(dim)

    def encode(self, points: torch.Tensor) -> torch.Tensor:
        f = self.mlp(points / self.scale)  # (B, N, D)
        tokens = [f.amax(1, keepdim=True)]
        if self.n_tokens > 1:
            att = torch.softmax(torch.einsum("bnd,td->btn", f, self.queries) * self.dim ** -0.5, dim=-1)
            tokens.append(att @ f)  # (B, T-1, D)
        return self.out(torch.cat(tokens, 1))
