"""Physics settle: a simulator-in-the-loop refinement of optimised grasps (optional, ``GenerateConfig.settle``).

The fc test floats the object without gravity, so whatever the squeeze presses unevenly moves it before any
disturbance is applied; the displacement limits count from the reset. The settle runs each grasp's closing
(pregrasp -> grasp -> squeeze, :meth:`FCProtocol.close`) once in a simulator, reads where the object came to rest
and re-expresses the three hand states in that object frame: the stored grasp is the one the squeeze actually
arrives at, relative to the object. Validation then starts from a fresh reset as always.

Measured on the optimiser benchmark set (docs/datagen.md): +2.5 to +7 points of MuJoCo fc success; a second settle
gives nothing more. It ties the stored grasps to one simulator's contact dynamics (the one named by
``GenerateConfig.sim``), which is why it is off by default.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from ..sim import GraspStates, HandPose, Pose
from ..sim.protocols import FCProtocol
from .states import quat_wxyz_to_rotmat, rotmat_to_quat_wxyz
from .types import GraspBatch

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.backend import SimBackend

__all__ = ["settle_batch", "in_object_frame"]


def in_object_frame(qpos: torch.Tensor, pos: torch.Tensor, rot: torch.Tensor) -> torch.Tensor:
    """Hand qpos (B, 7 + n) given in the world re-expressed in the frame of an object at ``pos`` (B, 3) with
    rotation ``rot`` (B, 3, 3): wrist position ``R^T (w - p)``, orientation ``R^T R_w``; joints unchanged."""
    Rw = quat_wxyz_to_rotmat(qpos[:, 3:7])
    Rt = rot.transpose(1, 2)
    out = qpos.clone()
    out[:, :3] = (Rt @ (qpos[:, :3] - pos)[..., None])[..., 0]
    out[:, 3:7] = rotmat_to_quat_wxyz(Rt @ Rw)
    return out


def _states(batch: GraspBatch, i: int) -> GraspStates:
    return GraspStates(*(HandPose.from_qpos(x[i].detach().cpu().double().numpy())
                         for x in (batch.pregrasp, batch.grasp, batch.squeeze)))


def settle_batch(batch: GraspBatch, backend: "SimBackend", protocol: FCProtocol | None = None
                 ) -> tuple[GraspBatch, list[Pose]]:
    """Settle every grasp of ``batch`` on a backend loaded with its object (see module doc). Returns the
    re-expressed states and, per grasp, where the closing left the object (relative to its reset pose)."""
    protocol = protocol or FCProtocol()
    rests: list[Pose] = []
    for i in range(batch.grasp.shape[0]):
        start = protocol.close(backend, _states(batch, i))
        now = backend.object_pose()
        if not np.isfinite(now.pos).all() or not np.isfinite(now.quat).all():
            now = start  # a diverged closing: keep the grasp as optimised (validation will reject it)
        rests.append(now)
    dtype, device = batch.grasp.dtype, batch.grasp.device
    pos = torch.tensor(np.array([p.pos for p in rests]), dtype=dtype, device=device)
    quat = torch.tensor(np.array([p.quat for p in rests]), dtype=dtype, device=device)
    rot = quat_wxyz_to_rotmat(quat / quat.norm(dim=-1, keepdim=True))
    return GraspBatch(*(in_object_frame(x, pos, rot) for x in (batch.pregrasp, batch.grasp, batch.squeeze))), rests
