"""A known-good grasp built physically: the LEAP hand closed around a cylinder lying under its palm.

The grasp is found by closing the hand in MuJoCo (wrist fixed) against the cylinder held immovable (1e7 kg), reading the joint
angles where the fingers stopped, and deriving pregrasp (opened 0.25 rad, backed off 5 mm along the palm normal)
and squeeze (closed 0.2 rad further), the three states the validators use.
"""

from __future__ import annotations

import warnings

import numpy as np
import trimesh

from omnidex_core.plugins import registry
from omnidex_core.sim import GraspStates, HandPose, SimScene, get_protocol

RADIUS = 0.04
PALM_X = -0.045  # cylinder axis under the palm, in the palm_lower frame (fingers point +x, palm normal -z)


def cylinder(radius: float = RADIUS, length: float = 0.16) -> trimesh.Trimesh:
    mesh = trimesh.creation.cylinder(radius=radius, height=length, sections=32)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))  # axis along world y
    return mesh


def make_leap():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return registry().create("hands", "leap")


def make_power_grasp(hand) -> GraspStates:
    # Closing against an immovable cylinder on a fixed wrist: the stored states then touch without sinking in.
    physics = get_protocol("fc").physics.model_copy(update={"object_mass": 1e7, "fixed_base": True})
    backend = registry().create("sims", "mujoco")
    backend.load(SimScene(hand, "cylinder", [cylinder()], physics))
    lo, hi = hand.lower.numpy(), hand.upper.numpy()
    open_q = hand.pose("open").numpy()
    closed = np.clip(hand.pose("power_pregrasp").numpy() * 2.5, lo, hi)
    close_dir = np.sign(closed - open_q)
    quat = np.array([1.0, 0.0, 0.0, 0.0])
    wrist = np.array([-PALM_X, 0.022, RADIUS + 0.003 + 0.0345])  # palm surface 3 mm above the cylinder
    backend.reset(HandPose(wrist, quat, open_q))
    backend.set_targets(HandPose(wrist, quat, closed))
    backend.step(400)
    grasp = HandPose(wrist, quat, backend.joint_positions())
    touching = {c.hand_link for c in backend.contacts() if c.other == "object"}
    assert any(t.startswith("thumb") for t in touching) and len(touching & {"fingertip", "fingertip_2",
                                                                           "fingertip_3"}) >= 2, touching
    pre = HandPose(wrist + [0, 0, 0.005], quat, np.clip(grasp.joints - 0.25 * close_dir, lo, hi))
    squeeze = HandPose(wrist, quat, np.clip(grasp.joints + 0.2 * close_dir, lo, hi))
    backend.close()
    return GraspStates(pre, grasp, squeeze)
