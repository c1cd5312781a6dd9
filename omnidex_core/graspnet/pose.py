"""The normalised grasp pose GraspNet denoises, and back.

One grasp is the three hand states a validator closes through (``sim.types.GraspStates``: pregrasp, grasp,
squeeze; qpos layout wrist xyz + quaternion wxyz + the hand's joints). Its vector, of ``PoseCodec(hand).dim =
12 + 3 * n_dof`` numbers (the size comes from the hand plugin: 60 for LEAP's 16 joints):

====================  ======  =====================================================================
slice                 size    what (each roughly in [-1, 1])
====================  ======  =====================================================================
``translation``       3       grasp wrist position in the object frame, minus the cloud's centre, / ``T_SCALE``
``rotation``          6       grasp wrist rotation, 6-D (first two matrix columns)
``joints``            n_dof   grasp joints scaled by the hand's limits: 2 (q - lo) / (hi - lo) - 1
``squeeze``           n_dof   (q_squeeze - q) / (hi - lo) * ``SQUEEZE_GAIN``
``pregrasp``          n_dof   pregrasp joints scaled by the limits
``backoff``           3       pregrasp wrist position minus the grasp's, in the grasp's wrist frame, / ``B_SCALE``
====================  ======  =====================================================================

The pregrasp keeps the grasp's wrist orientation and the squeeze its wrist pose (as DataGen's ``derive_states``
makes them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import torch

from ..hands.rotation import matrix_to_rot6d, quat_wxyz_to_rotmat, rot6d_to_matrix, rotmat_to_quat_wxyz

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel

__all__ = ["PoseCodec", "DecodedGrasps", "T_SCALE", "B_SCALE", "SQUEEZE_GAIN", "SLICES"]

T_SCALE = 0.2  # m
B_SCALE = 0.05  # m
SQUEEZE_GAIN = 4.0
SLICES = ("translation", "rotation", "joints", "squeeze", "pregrasp", "backoff")  # the vector's parts, in order


class DecodedGrasps(NamedTuple):
    """qpos (B, 7 + n_dof) of each state, object frame."""

    pregrasp: torch.Tensor
    grasp: torch.Tensor
    squeeze: torch.Tensor


class PoseCodec:
    """Encode / decode grasps of one hand (its joint limits and joint count)."""

    def __init__(self, hand: "HandModel | None" = None, *, lower=None, upper=None, hand_name: str | None = None):
        if hand is not None:
            lower, upper, hand_name = hand.lower.cpu().double(), hand.upper.cpu().double(), hand.name
        self.lower = torch.as_tensor(np.asarray(lower, dtype=np.float64))
        self.upper = torch.as_tensor(np.asarray(upper, dtype=np.float64))
        self.hand = hand_name or ""
        self.n_dof = int(self.lower.numel())
        self.slices = self.layout(self.n_dof)

    @staticmethod
    def layout(n_dof: int) -> dict[str, slice]:
        """The vector's slices (the table above, in the order of ``SLICES``) for a hand of ``n_dof`` joints."""
        n = n_dof
        return dict(zip(SLICES, (slice(0, 3), slice(3, 9), slice(9, 9 + n), slice(9 + n, 9 + 2 * n),
                                 slice(9 + 2 * n, 9 + 3 * n), slice(9 + 3 * n, 12 + 3 * n))))

    @staticmethod
    def layout_of_dim(dim: int) -> dict[str, slice]:
        """:meth:`layout` of the hand whose vectors have ``dim`` numbers."""
        if dim < 12 or (dim - 12) % 3:
            raise ValueError(f"{dim} is not a pose size (12 + 3 n_dof)")
        return PoseCodec.layout((dim - 12) // 3)

    @property
    def dim(self) -> int:
        return 12 + 3 * self.n_dof

    def _range(self, ref: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        lo, hi = self.lower.to(ref), self.upper.to(ref)
        return lo, (hi - lo).clamp_min(1e-6)

    def encode(self, pregrasp: torch.Tensor, grasp: torch.Tensor, squeeze: torch.Tensor, centre: torch.Tensor
               ) -> torch.Tensor:
        """qpos (B, 7 + n_dof) x 3 and cloud centres (B, 3) -> (B, dim)."""
        lo, span = self._range(grasp)
        R = quat_wxyz_to_rotmat(grasp[:, 3:7])
        q = grasp[:, 7:]
        back = (R.transpose(1, 2) @ (pregrasp[:, :3] - grasp[:, :3])[..., None])[..., 0]
        return torch.cat([(grasp[:, :3] - centre) / T_SCALE, matrix_to_rot6d(R), 2 * (q - lo) / span - 1,
                          (squeeze[:, 7:] - q) / span * SQUEEZE_GAIN, 2 * (pregrasp[:, 7:] - lo) / span - 1,
                          back / B_SCALE], -1)

    def decode(self, x: torch.Tensor, centre: torch.Tensor) -> DecodedGrasps:
        """(B, dim), centres (B, 3) -> the three states' qpos; joints clamped into the limits."""
        s = self.slices
        lo, span = self._range(x)
        hi = lo + span
        pos = x[:, s["translation"]] * T_SCALE + centre
        R = rot6d_to_matrix(x[:, s["rotation"]])
        quat = rotmat_to_quat_wxyz(R)
        q = torch.minimum(torch.maximum((x[:, s["joints"]] + 1) / 2 * span + lo, lo), hi)
        q_sq = torch.minimum(torch.maximum(q + x[:, s["squeeze"]] / SQUEEZE_GAIN * span, lo), hi)
        q_pre = torch.minimum(torch.maximum((x[:, s["pregrasp"]] + 1) / 2 * span + lo, lo), hi)
        pos_pre = pos + (R @ (x[:, s["backoff"]] * B_SCALE)[..., None])[..., 0]
        return DecodedGrasps(torch.cat([pos_pre, quat, q_pre], -1), torch.cat([pos, quat, q], -1),
                             torch.cat([pos, quat, q_sq], -1))

    def to_json(self) -> dict:
        return {"hand": self.hand, "lower": self.lower.tolist(), "upper": self.upper.tolist()}

    @classmethod
    def from_json(cls, d: dict) -> "PoseCodec":
        return cls(lower=d["lower"], upper=d["upper"], hand_name=d.get("hand"))
