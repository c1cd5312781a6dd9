"""The physics settle (datagen.settle): hand states re-expressed in the frame where the closing left the object,
so that closing again from a reset no longer pushes the object there."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.datagen.pipeline import GenerateConfig
from omnidex_core.datagen.settle import in_object_frame, settle_batch
from omnidex_core.datagen.states import quat_wxyz_to_rotmat, rotmat_to_quat_wxyz
from omnidex_core.datagen.types import GraspBatch
from omnidex_core.plugins import registry
from omnidex_core.sim import FCProtocol, GraspStates, HandPose, SimScene

from sim_scenes import cylinder


def test_object_frame_round_trip():
    g = torch.Generator().manual_seed(0)
    qpos = torch.randn(5, 7 + 16, generator=g, dtype=torch.float64)
    qpos[:, 3:7] = qpos[:, 3:7] / qpos[:, 3:7].norm(dim=-1, keepdim=True)
    q = torch.randn(5, 4, generator=g, dtype=torch.float64)
    rot, pos = quat_wxyz_to_rotmat(q / q.norm(dim=-1, keepdim=True)), torch.randn(5, 3, generator=g,
                                                                                  dtype=torch.float64)
    rel = in_object_frame(qpos, pos, rot)
    back_pos = (rot @ rel[:, :3, None])[..., 0] + pos  # object pose composed with the relative wrist pose
    back_rot = rot @ quat_wxyz_to_rotmat(rel[:, 3:7])
    assert torch.allclose(back_pos, qpos[:, :3], atol=1e-12)
    assert torch.allclose(back_rot, quat_wxyz_to_rotmat(qpos[:, 3:7]), atol=1e-12)
    assert torch.equal(rel[:, 7:], qpos[:, 7:])
    assert torch.allclose(rotmat_to_quat_wxyz(back_rot).abs(), qpos[:, 3:7].abs(), atol=1e-9)


def _shifted(grasp: GraspStates, dy: float) -> GraspStates:
    return GraspStates(*(HandPose(s.wrist_pos + [0.0, dy, 0.0], s.wrist_quat, s.joints)
                         for s in (grasp.pregrasp, grasp.grasp, grasp.squeeze)))


def test_settled_grasp_no_longer_pushes_the_object_when_closing(leap, power_grasp):
    protocol = FCProtocol()
    off_centre = _shifted(power_grasp, 0.006)  # the hand 6 mm beside where it closes centred on the cylinder
    batch = GraspBatch(*(torch.tensor(s.as_qpos())[None] for s in
                         (off_centre.pregrasp, off_centre.grasp, off_centre.squeeze)))
    with registry().create("sims", "mujoco") as backend:
        backend.load(SimScene(leap, "cylinder", [cylinder()], protocol.physics))
        settled, rests = settle_batch(batch, backend, protocol)
        moved_before = float(np.linalg.norm(rests[0].pos))
        states = GraspStates(*(HandPose.from_qpos(x[0].numpy()) for x in
                               (settled.pregrasp, settled.grasp, settled.squeeze)))
        start = protocol.close(backend, states)
        moved_after = float(np.linalg.norm(backend.object_pose().pos - start.pos))
        assert protocol.run(backend, SimScene(leap, "cylinder", [cylinder()], protocol.physics), states).success
    assert moved_before > 0.002 and moved_after < 0.5 * moved_before, (moved_before, moved_after)


def test_settle_needs_a_simulator():
    with pytest.raises(ValueError, match="settle"):
        GenerateConfig(objects=["box_000"], types=[12], sim=None, settle=True)
