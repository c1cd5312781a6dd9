"""Rotation representations used for the wrist pose (torch, batched, differentiable)."""

from __future__ import annotations

import torch

__all__ = ["rot6d_to_matrix", "matrix_to_rot6d", "as_rotation_matrix"]


def rot6d_to_matrix(r6: torch.Tensor) -> torch.Tensor:
    """6-D rotation (B, 6) -> rotation matrices (B, 3, 3).

    The 6 numbers are the first two *columns* of the rotation matrix, ``(R[:, 0], R[:, 1])`` (Zhou et al. 2019),
    made orthonormal by Gram-Schmidt: ``b1 = a1/|a1|``, ``b2 = normalise(a2 - (b1.a2) b1)``, ``b3 = b1 x b2``.
    """
    a1, a2 = r6[..., 0:3], r6[..., 3:6]
    b1 = torch.nn.functional.normalize(a1, dim=-1, eps=1e-9)
    b2 = torch.nn.functional.normalize(a2 - (b1 * a2).sum(-1, keepdim=True) * b1, dim=-1, eps=1e-9)
    b3 = torch.cross(b1, b2, dim=-1)
    return torch.stack([b1, b2, b3], dim=-1)


def matrix_to_rot6d(R: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (B, 3, 3) -> 6-D representation (B, 6) (first two columns)."""
    return torch.cat([R[..., :, 0], R[..., :, 1]], dim=-1)


def as_rotation_matrix(rot: torch.Tensor) -> torch.Tensor:
    """Accept (B, 6) 6-D rotations or (B, 3, 3) matrices; return (B, 3, 3)."""
    if rot.shape[-1] == 6 and rot.dim() == 2:
        return rot6d_to_matrix(rot)
    if rot.dim() == 3 and rot.shape[-2:] == (3, 3):
        return rot
    from .errors import HandShapeError

    raise HandShapeError(f"wrist rotation must be (B, 6) 6-D or (B, 3, 3) matrices, got {tuple(rot.shape)}")
