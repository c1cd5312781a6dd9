"""Rotations (torch, batched, differentiable): the wrist pose's 6-D representation, quaternions (w, x, y, z, the
benchmark layout's order) and rotation matrices, rotation vectors, a quaternion mean and axis-angle rotations.

The one home of these conversions: the hand model, DataGen (states, samplers, metrics) and the later stages import
them from here."""

from __future__ import annotations

import torch

__all__ = ["rot6d_to_matrix", "matrix_to_rot6d", "as_rotation_matrix", "rotmat_to_quat_wxyz", "quat_wxyz_to_rotmat",
           "quat_mul", "quat_to_rotvec", "quat_mean", "rotation_between", "axis_angle_to_matrix"]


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


def rotmat_to_quat_wxyz(R: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (B, 3, 3) -> unit quaternions (B, 4) w, x, y, z with w >= 0 (batched, no branches)."""
    m = R
    t = torch.stack([1 + m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2], 1 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2],
                     1 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2], 1 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2]], 1)
    k = t.argmax(1)
    cands = torch.stack([
        torch.stack([t[:, 0], m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], 1),
        torch.stack([m[:, 2, 1] - m[:, 1, 2], t[:, 1], m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0]], 1),
        torch.stack([m[:, 0, 2] - m[:, 2, 0], m[:, 0, 1] + m[:, 1, 0], t[:, 2], m[:, 1, 2] + m[:, 2, 1]], 1),
        torch.stack([m[:, 1, 0] - m[:, 0, 1], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1], t[:, 3]], 1),
    ], 1)  # (B, 4 candidates, 4)
    q = cands[torch.arange(len(k), device=k.device), k]
    q = torch.nn.functional.normalize(q, dim=-1)
    return torch.where(q[:, :1] < 0, -q, q)


def quat_wxyz_to_rotmat(q: torch.Tensor) -> torch.Tensor:
    """Quaternions (B, 4) w, x, y, z -> rotation matrices (B, 3, 3)."""
    w, x, y, z = torch.nn.functional.normalize(q, dim=-1).unbind(-1)
    return torch.stack([
        torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        torch.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        torch.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product of quaternions (..., 4) w, x, y, z."""
    aw, ax, ay, az = a.unbind(-1)
    bw, bx, by, bz = b.unbind(-1)
    return torch.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                        aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], -1)


def quat_to_rotvec(q: torch.Tensor) -> torch.Tensor:
    """Unit quaternions (N, 4) wxyz -> rotation vectors (N, 3) = axis * angle, angle in [0, pi]."""
    q = torch.nn.functional.normalize(q, dim=-1)
    q = torch.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    s = v.norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(s, q[..., :1])
    scale = torch.where(s > 1e-8, angle / s.clamp_min(1e-12), 2.0 / q[..., :1].clamp_min(1e-12))
    return v * scale


def quat_mean(q: torch.Tensor) -> torch.Tensor:
    """Markley mean of unit quaternions (N, 4): the principal eigenvector of sum q q^T (sign-invariant)."""
    q = torch.nn.functional.normalize(q, dim=-1)
    _, vecs = torch.linalg.eigh(q.T @ q)
    m = vecs[:, -1]
    return m if m[0] >= 0 else -m


def rotation_between(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Rotations (..., 3, 3) taking unit vectors a to unit vectors b (180 degrees about a perpendicular axis
    when they are opposite)."""
    v = torch.linalg.cross(a, b, dim=-1)
    c = (a * b).sum(-1, keepdim=True)
    s = v.norm(dim=-1, keepdim=True)
    # axis: v/|v|, or any perpendicular to a when a ~ -b or a ~ b
    helper = torch.where(a[..., :1].abs() < 0.9, torch.tensor([1.0, 0, 0], dtype=a.dtype, device=a.device),
                         torch.tensor([0, 1.0, 0], dtype=a.dtype, device=a.device))
    perp = torch.nn.functional.normalize(torch.linalg.cross(a, helper, dim=-1), dim=-1)
    axis = torch.where(s > 1e-6, v / s.clamp_min(1e-12), perp)
    angle = torch.atan2(s, c)[..., 0]
    return axis_angle_to_matrix(axis, angle)


def axis_angle_to_matrix(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rodrigues: unit axis (..., 3), angle (...,) -> (..., 3, 3)."""
    x, y, z = axis.unbind(-1)
    zero = torch.zeros_like(x)
    K = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], -1).reshape(*axis.shape[:-1], 3, 3)
    s, c = torch.sin(angle)[..., None, None], torch.cos(angle)[..., None, None]
    eye = torch.eye(3, dtype=axis.dtype, device=axis.device).expand_as(K)
    return eye + s * K + (1 - c) * (K @ K)
