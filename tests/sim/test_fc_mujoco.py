"""The fc protocol on MuJoCo, physically: a real grasp holds, an open hand does not, a heavy object slips,
a penetrating pregrasp is rejected before simulating."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from omnidex_core.plugins import registry
from omnidex_core.sim import DIRECTIONS, FCProtocol, GraspStates, HandPose, SimScene, get_protocol

from sim_scenes import cylinder

pytest.importorskip("mujoco")


def run(hand, grasp, protocol=None):
    protocol = protocol or get_protocol("fc")
    scene = SimScene(hand, "cylinder", [cylinder()], protocol.physics)
    with registry().create("sims", "mujoco") as backend:
        backend.load(scene)
        return protocol.run(backend, scene, grasp)


def test_power_grasp_holds_in_all_six_directions(leap, power_grasp):
    res = run(leap, power_grasp)
    assert res.success, res
    assert [d.direction for d in res.directions] == list(DIRECTIONS)
    assert all(d.translation_m < 0.05 and d.rotation_deg < 15 for d in res.directions)
    assert res.prefilter_passed and res.hand_bodies_in_contact >= 4


def test_opened_hand_fails(leap, power_grasp):
    open_q = leap.pose("open").numpy()
    opened = GraspStates(*(HandPose(s.wrist_pos, s.wrist_quat, open_q) for s in
                           (power_grasp.pregrasp, power_grasp.grasp, power_grasp.squeeze)))
    res = run(leap, opened)
    assert not res.success
    assert res.directions and not res.directions[-1].passed
    assert res.directions[-1].translation_m >= 0.05 or res.directions[-1].rotation_deg >= 15


def test_five_kilogram_object_fails(leap, power_grasp):
    fc = get_protocol("fc")
    heavy = FCProtocol(physics_settings=fc.physics.model_copy(update={"object_mass": 5.0}))
    res = run(leap, power_grasp, heavy)  # 50 N of disturbance
    assert not res.success


def test_penetrating_pregrasp_is_rejected_by_prefilter(leap, power_grasp):
    sunk = dataclasses.replace(power_grasp, pregrasp=HandPose(power_grasp.pregrasp.wrist_pos - [0, 0, 0.025],
                                                             power_grasp.pregrasp.wrist_quat,
                                                             power_grasp.pregrasp.joints))
    res = run(leap, sunk)
    assert not res.prefilter_passed and not res.success
    assert res.directions == []  # never simulated
    assert res.penetration_pregrasp.hand_object > 0.01
    assert "pregrasp penetration" in res.note


def test_result_row_is_flat_and_complete(leap, power_grasp):
    row = run(leap, power_grasp).to_row()
    assert row["success"] is True and row["sim"] == "mujoco" and row["protocol"] == "fc"
    for key in ("pos_x", "neg_x", "pos_y", "neg_y", "pos_z", "neg_z"):
        assert row[f"{key}_passed"] is True
        assert np.isfinite(row[f"{key}_translation_m"])


class _NoSnapshots:
    """The MuJoCo backend with snapshots switched off: the protocol then closes the hand again per direction."""

    def __init__(self, backend):
        self._b = backend

    def save_state(self):
        return None

    def __getattr__(self, name):
        return getattr(self._b, name)


def test_closing_once_per_grasp_gives_the_per_direction_results_exactly(leap, power_grasp):
    protocol = get_protocol("fc")
    scene = SimScene(leap, "cylinder", [cylinder()], protocol.physics)
    with registry().create("sims", "mujoco") as backend:
        backend.load(scene)
        fast = protocol.run(backend, scene, power_grasp)
        slow = protocol.run(_NoSnapshots(backend), scene, power_grasp)
    assert fast.success and slow.success and len(fast.directions) == 6
    for a, b in zip(fast.directions, slow.directions):
        assert a.direction == b.direction and a.translation_m > 0
        assert a.translation_m == pytest.approx(b.translation_m, rel=1e-9, abs=1e-12)
        assert a.rotation_deg == pytest.approx(b.rotation_deg, rel=1e-9, abs=1e-9)


def test_restore_state_returns_to_the_snapshot(leap, power_grasp):
    protocol = get_protocol("fc")
    scene = SimScene(leap, "cylinder", [cylinder()], protocol.physics)
    with registry().create("sims", "mujoco") as backend:
        backend.load(scene)
        protocol.close(backend, power_grasp)
        state, pose = backend.save_state(), backend.object_pose()
        backend.set_object_force(np.array([0.0, 0.0, 50.0]))
        backend.step(100)
        assert np.linalg.norm(backend.object_pose().pos - pose.pos) > 0.01
        backend.restore_state(state)
        assert np.allclose(backend.object_pose().pos, pose.pos, atol=1e-12)
        backend.step(50)  # and the applied force went with the snapshot: the object stays in the hand
        assert np.linalg.norm(backend.object_pose().pos - pose.pos) < 0.005


def test_steady_stop_keeps_the_verdicts_and_ends_directions_at_rest(leap, power_grasp):
    full, steady = get_protocol("fc"), FCProtocol(steady_stop=True)
    held, held_fast = run(leap, power_grasp, full), run(leap, power_grasp, steady)
    assert held.success and held_fast.success and len(held_fast.directions) == 6
    # the held object comes to rest well before the 2 s hold ends, and where it rests is where it would stay
    assert all(d.time_s < full.hold_s for d in held_fast.directions)
    for a, b in zip(held.directions, held_fast.directions):
        assert abs(a.translation_m - b.translation_m) < 0.002 and abs(a.rotation_deg - b.rotation_deg) < 1.0
    open_q = leap.pose("open").numpy()
    opened = GraspStates(*(HandPose(s.wrist_pos, s.wrist_quat, open_q) for s in
                           (power_grasp.pregrasp, power_grasp.grasp, power_grasp.squeeze)))
    assert not run(leap, opened, steady).success
