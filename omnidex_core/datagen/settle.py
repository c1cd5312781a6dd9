"""Physics settle: a simulator-in-the-loop refinement of optimised grasps (optional, ``GenerateConfig.settle``).

The fc test floats the object without gravity, so whatever the squeeze presses unevenly moves it before any
disturbance is applied; the displacement limits count from the reset. The settle runs each grasp's closing
(pregrasp -> grasp -> squeeze, :meth:`FCProtocol.close`) once in a simulator, holds the squeeze ``hold_steps``
more steps, and stores the hand as the closing left it, relative to where the object came to rest:

* grasp: the grasp's wrist with the joints where the fingers actually stopped (``SimBackend.joint_positions``;
  a finger pressing on the object lags its squeeze target), so the stored grasp touches the object where the
  simulated squeeze found its balance;
* squeeze: the commanded squeeze (the same joint targets, so it presses with the forces that balanced there);
* pregrasp: the pregrasp shifted by the same joint change as the grasp (clamped to ``limits``), so the approach
  keeps its shape.

Validation then starts from a fresh reset as always. A settled grasp shows what the simulated closing did, which
is not always what was intended: a designated finger the object slid away from no longer touches it. The pipeline
therefore keeps a grasp's settled states only where :func:`keep_settled` says so (the settled grasp still touches
the object, and it realises the intended fingers and part wherever the optimised one did).

Measured on a 5-object LEAP run (1127 grasps, docs/experiments.md): MuJoCo fc 49.0 % as
optimised, 54.8 % with every grasp settled but realised fingers (kept grasps) 93.5 -> 77.7 %, 51.9 % with the
keep rule and fingers 95.4 %; on DLR-HIT II no gain (31.2 -> 30.4 %). It ties the stored grasps to one
simulator's contact dynamics (the one named by ``GenerateConfig.sim``), which is why it is off by default.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Iterable

import numpy as np
import torch

from ..hands.rotation import quat_wxyz_to_rotmat, rotmat_to_quat_wxyz
from ..sim import GraspStates, HandPose, Pose
from ..sim.protocols import FCProtocol
from .semantics import intent_realised
from .types import GraspBatch, RealisedSemantics

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.backend import SimBackend

__all__ = ["settle_batch", "in_object_frame", "keep_settled", "select_grasps"]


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


def settle_batch(batch: GraspBatch, backend: "SimBackend", protocol: FCProtocol | None = None,
                 hold_steps: int = 50, limits: tuple[torch.Tensor, torch.Tensor] | None = None
                 ) -> tuple[GraspBatch, list[Pose]]:
    """Settle every grasp of ``batch`` on a backend loaded with its object (see module doc). Returns the settled
    states and, per grasp, where the closing left the object (relative to its reset pose, which is the identity
    for the protocol's reset). ``limits``: the hand's (lower, upper) joint limits, for the shifted pregrasp."""
    protocol = protocol or FCProtocol()
    rests: list[Pose] = []
    joints: list[np.ndarray] = []
    for i in range(batch.grasp.shape[0]):
        states = _states(batch, i)
        start = protocol.close(backend, states)
        backend.step(hold_steps)
        now = backend.object_pose()
        q = np.asarray(backend.joint_positions(), dtype=float)
        if not (np.isfinite(now.pos).all() and np.isfinite(now.quat).all() and np.isfinite(q).all()):
            now, q = start, states.grasp.joints  # a diverged closing: keep the grasp (validation will reject it)
        rests.append(now)
        joints.append(q)
    dtype, device = batch.grasp.dtype, batch.grasp.device
    pos = torch.tensor(np.array([p.pos for p in rests]), dtype=dtype, device=device)
    quat = torch.tensor(np.array([p.quat for p in rests]), dtype=dtype, device=device)
    rot = quat_wxyz_to_rotmat(quat / quat.norm(dim=-1, keepdim=True))
    q_rest = torch.tensor(np.array(joints), dtype=dtype, device=device).reshape(batch.grasp.shape[0], -1)
    grasp = batch.grasp.clone()
    shift = q_rest - grasp[:, 7:]
    grasp[:, 7:] = q_rest
    pregrasp = batch.pregrasp.clone()
    pregrasp[:, 7:] = pregrasp[:, 7:] + shift
    if limits is not None:
        lo, hi = (x.to(dtype=dtype, device=device) for x in limits)
        pregrasp[:, 7:] = torch.maximum(torch.minimum(pregrasp[:, 7:], hi), lo)
    return GraspBatch(*(in_object_frame(x, pos, rot) for x in (pregrasp, grasp, batch.squeeze))), rests


def keep_settled(optimised: RealisedSemantics, settled: RealisedSemantics, fingers: Iterable[str],
                 part: str | None) -> list[bool]:
    """Per grasp, whether to store its settled states: the settled grasp still touches the object (a closing
    that lost it leaves nothing in contact), and it realises the intended ``fingers`` (all of them in contact)
    and ``part`` (the affordance vote) wherever the optimised grasp did.

    Whether the object moved past the fc limits while settling does not count: the settled grasp is expressed
    where the object came to rest, and a grasp that turned the object 20 deg while closing onto it may hold it
    from there on."""
    out = []
    for i in range(len(settled.contact_fingers)):
        touches = bool(settled.contact_fingers[i]) or bool(settled.palm_contact[i])
        (f_set, p_set), (f_opt, p_opt) = (intent_realised(s, i, fingers, part) for s in (settled, optimised))
        out.append(touches and (f_set or not f_opt) and (p_set or not p_opt))
    return out


def select_grasps(keep: list[bool], settled: tuple[GraspBatch, RealisedSemantics],
                  optimised: tuple[GraspBatch, RealisedSemantics]) -> tuple[GraspBatch, RealisedSemantics]:
    """Per grasp the settled states and semantics where ``keep``, else the optimised ones."""
    km = torch.tensor(keep, dtype=torch.bool)

    def pick(cls, a_obj, b_obj):  # every per-grasp field of a dataclass, tensors (B, ...) and lists alike
        out = {}
        for f in dataclasses.fields(cls):
            a, b = getattr(a_obj, f.name), getattr(b_obj, f.name)
            out[f.name] = (torch.where(km.to(a.device).reshape(-1, *[1] * (a.dim() - 1)), a, b)
                           if isinstance(a, torch.Tensor) else [x if k else y for k, x, y in zip(keep, a, b)])
        return cls(**out)

    (sb, ss), (ob, os_) = settled, optimised
    return pick(GraspBatch, sb, ob), pick(RealisedSemantics, ss, os_)
