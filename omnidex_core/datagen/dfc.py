"""Differentiable force-closure energy E_fc = ||G c||^2 (DexGraspNet's E_fc, the paper's DFC term).

For K frictionless unit contact normals n_k at points p_k the grasp matrix is

    G = [ I3            ...  I3            ]      (6 x 3K)
        [ [p_1 - o]x    ...  [p_K - o]x    ]

and c = (n_1, ..., n_K) stacked (3K,). ``G c = (sum_k n_k, sum_k (p_k - o) x n_k)``: the net force and the net
torque about o of unit forces along the normals. ``G c = 0`` means the normals balance (e.g. two antipodal
contacts). The sign convention of the normals does not matter as long as it is consistent: ``G (-c) = -G c`` has
the same norm; OmniDex passes OUTWARD object surface normals (as stored in PrimaryContacts / InitialPoses).
"""

from __future__ import annotations

import torch
from torch import Tensor

__all__ = ["dfc_energy", "dfc_residual"]


def dfc_residual(points: Tensor, normals: Tensor, center: Tensor | None = None) -> Tensor:
    """G c as a (..., 6) wrench: net force (first 3) and net torque about ``center`` (last 3).

    points, normals: (..., K, 3); center: (..., 3) or None (mean of the points, translation invariant).
    """
    if points.shape != normals.shape or points.shape[-1] != 3:
        raise ValueError(f"dfc: points {tuple(points.shape)} and normals {tuple(normals.shape)} "
                         "must both be (..., K, 3)")
    if center is None:
        center = points.mean(dim=-2)
    rel = points - center.unsqueeze(-2)
    force = normals.sum(dim=-2)
    torque = torch.linalg.cross(rel, normals, dim=-1).sum(dim=-2)
    return torch.cat([force, torque], dim=-1)


def dfc_energy(points: Tensor, normals: Tensor, center: Tensor | None = None) -> Tensor:
    """E_fc = ||G c||^2 per grasp.

    points: (B, K, 3) contact points; normals: (B, K, 3) unit contact normals, consistently outward (or
    consistently inward: same value); center: (B, 3) torque reference, default the mean of the K points.
    Returns (B,). Differentiable in points, normals and center. Leading dims other than one B also work.
    """
    return dfc_residual(points, normals, center).square().sum(dim=-1)
