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
