"""The physics settle (datagen.settle): hand states re-expressed in the frame where the closing left the object,
so that closing again from a reset no longer pushes the object there."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.datagen.settings import GenerateConfig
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


def test_settled_grasp_is_where_the_fingers_stopped(leap, power_grasp):
    """The settled grasp holds the joints the closing arrived at (lagging the squeeze targets where the fingers
    press), the squeeze keeps its targets, and the pregrasp moves with the grasp; closing the settled grasp again
    brings the fingers back to the same joints."""
    protocol = FCProtocol()
    batch = GraspBatch(*(torch.tensor(s.as_qpos())[None] for s in
                         (power_grasp.pregrasp, power_grasp.grasp, power_grasp.squeeze)))
    with registry().create("sims", "mujoco") as backend:
        backend.load(SimScene(leap, "cylinder", [cylinder()], protocol.physics))
        settled, _ = settle_batch(batch, backend, protocol, limits=(leap.lower, leap.upper))
        q_settled = settled.grasp[0, 7:].numpy()
        gap = power_grasp.squeeze.joints - q_settled
        assert np.abs(gap).max() > 0.05  # some finger is held back by the cylinder
        assert np.allclose(settled.squeeze[0, 7:].numpy(), power_grasp.squeeze.joints)
        assert np.allclose((settled.pregrasp - settled.grasp)[0, 7:].numpy(),
                           power_grasp.pregrasp.joints - power_grasp.grasp.joints, atol=1e-9)
        states = GraspStates(*(HandPose.from_qpos(x[0].numpy()) for x in
                               (settled.pregrasp, settled.grasp, settled.squeeze)))
        protocol.close(backend, states)
        backend.step(50)
        assert np.abs(backend.joint_positions() - q_settled).max() < 0.02


def _sem(fingers: list[list[str]], votes: list[str]):
    from omnidex_core.datagen.types import RealisedSemantics

    return RealisedSemantics([list(f) for f in fingers], fingers, [False] * len(fingers), [{} for _ in fingers],
                             votes, torch.zeros(len(fingers)))


def test_keep_settled_only_where_nothing_intended_is_lost():
    from omnidex_core.datagen.settle import keep_settled

    optimised = _sem([["index", "thumb"], ["index", "thumb"], ["index"], ["index", "thumb"], ["index"]],
                     ["handle", "handle", "handle", "body", "body"])
    settled = _sem([["index", "middle", "thumb"], ["thumb"], ["index"], ["index", "thumb"], []],
                   ["handle", "handle", "body", "handle", ""])
    keep = keep_settled(optimised, settled, {"index", "thumb"}, "handle")
    # 0: nothing lost (an extra finger is fine); 1: the index finger no longer touches; 2: never had the thumb,
    # but the part vote moved off the handle; 3: reaches the handle now; 4: the closing lost the object (nothing
    # touches it), although the optimised grasp had neither the fingers nor the part
    assert keep == [True, False, False, True, False]


def test_select_grasps_takes_rows_from_each_side():
    from omnidex_core.datagen.settle import select_grasps

    a = GraspBatch(*(torch.zeros(3, 9) for _ in range(3)))
    b = GraspBatch(*(torch.ones(3, 9) for _ in range(3)))
    batch, sem = select_grasps([True, False, True], (a, _sem([["a"]] * 3, ["x"] * 3)),
                               (b, _sem([["b"]] * 3, ["y"] * 3)))
    assert batch.grasp[:, 0].tolist() == [0.0, 1.0, 0.0] and batch.squeeze[:, 0].tolist() == [0.0, 1.0, 0.0]
    assert sem.contact_fingers == [["a"], ["b"], ["a"]] and sem.affordance_vote == ["x", "y", "x"]
