"""Validation protocols, written once against :class:`SimBackend`.

``fc``        the MuJoCo grasp benchmark protocol used by BODex and Dexonomy (same constants): pregrasp -> grasp
              -> squeeze under PD control, then a force of 10 x mass (1 N at 0.1 kg) along each of the six world
              directions from a reset, held 2 s and checked every 50 steps; a direction fails at >= 5 cm or
              >= 15 deg of object motion; a grasp fails outright if the pregrasp penetrates deeper than 1 cm.
``gravity6``  the DexGraspNet-style test: hand base fixed, gravity along six directions relative to the grasp
              (identity, 180 deg about z, +-90 deg about z, +-90 deg about x), 100 control steps of 1/60 s,
              friction 3, object density 500; a copy passes if the hand still touches the object at the end.
              The grasp also needs a hand-penetration energy (object surface points inside the hand) under 1 mm.

See docs/validation.md for where each constant comes from and where a backend approximates one.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..errors import UnknownNameError
from .backend import PhysicsSettings, SimBackend, SimScene
from .types import DIRECTIONS, DirectionResult, GraspStates, HandPose, Pose, ValidationResult

__all__ = ["Protocol", "FCProtocol", "Gravity6Protocol", "PROTOCOLS", "get_protocol", "interpolate", "displacement",
           "quat_angle_deg"]


def _slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    d = float(np.dot(q0, q1))
    if d < 0.0:
        q1, d = -q1, -d
    if d > 0.9995:
        out = q0 + t * (q1 - q0)
        return out / np.linalg.norm(out)
    theta = np.arccos(d)
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def interpolate(a: HandPose, b: HandPose, t: float) -> HandPose:
    """Linear in wrist position and joints, slerp in wrist orientation."""
    return HandPose(a.wrist_pos + t * (b.wrist_pos - a.wrist_pos), _slerp(a.wrist_quat, b.wrist_quat, t),
                    a.joints + t * (b.joints - a.joints))


def quat_angle_deg(q0: np.ndarray, q1: np.ndarray) -> float:
    """Rotation angle between two orientations (degrees)."""
    d = abs(float(np.dot(q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1))))
    return float(np.degrees(2.0 * np.arccos(min(1.0, d))))


def displacement(start: Pose, now: Pose) -> tuple[float, float]:
    """How far the object moved from ``start`` to ``now``: translation (m) and rotation (degrees)."""
    return float(np.linalg.norm(now.pos - start.pos)), quat_angle_deg(start.quat, now.quat)


class Protocol(ABC):
    """A validation protocol: its physics settings and how it drives a loaded backend for one grasp."""

    name: ClassVar[str]
    #: The disturbance directions / orientations this protocol tests, in order (the result columns).
    direction_names: ClassVar[tuple[str, ...]]

    @property
    @abstractmethod
    def physics(self) -> PhysicsSettings:
        """Settings the backend must be loaded with."""

    @abstractmethod
    def run(self, backend: SimBackend, scene: SimScene, grasp: GraspStates) -> ValidationResult:
        """Validate one grasp on a backend already loaded with ``scene`` (whose settings are ``physics``)."""

    def _move(self, backend: SimBackend, a: HandPose, b: HandPose, waypoints: int, steps: int) -> None:
        for k in range(1, waypoints + 1):
            backend.set_targets(interpolate(a, b, k / waypoints))
            backend.step(steps)


class FCProtocol(BaseModel, Protocol):
    """The benchmark's force-closure disturbance protocol (defaults = the published constants)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: ClassVar[str] = "fc"
    direction_names: ClassVar[tuple[str, ...]] = tuple(DIRECTIONS)

    physics_settings: PhysicsSettings = Field(default_factory=PhysicsSettings)
    prefilter_penetration_m: float = 0.01
    waypoints: int = 10
    steps_per_waypoint: int = 10
    force_per_kg: float = 10.0  # N per kg of object mass (1 N at 0.1 kg)
    hold_s: float = 2.0
    check_every: int = 50
    max_translation_m: float = 0.05
    max_rotation_deg: float = 15.0
    contact_margin_m: float = 0.002
    steady_stop: bool = Field(False, description="end a direction early as passed once the object has come to rest "
                              "under the load: two successive checks each moved it less than steady_m / "
                              "steady_deg, and moving on at that rate for the rest of the hold stays under the "
                              "limits (an approximation of the full 2 s hold; off = the benchmark's protocol)")
    steady_m: float = Field(1e-4, gt=0)
    steady_deg: float = Field(0.05, gt=0)

    @property
    def physics(self) -> PhysicsSettings:
        return self.physics_settings

    def close(self, backend: SimBackend, grasp: GraspStates) -> Pose:
        """From a reset at the pregrasp, close the hand (pregrasp -> grasp -> squeeze) as every direction's test
        does; returns the object's pose at the reset (the reference of the displacement limits). ``run`` closes
        once per grasp on backends with exact snapshots (:meth:`SimBackend.save_state`), else once per direction."""
        start = self.approach(backend, grasp)
        self.squeeze(backend, grasp)
        return start

    def approach(self, backend: SimBackend, grasp: GraspStates) -> Pose:
        """The closing's first half: reset at the pregrasp, then pregrasp -> grasp; returns the object's pose at
        the reset."""
        backend.reset(grasp.pregrasp)
        start = backend.object_pose()
        self._move(backend, grasp.pregrasp, grasp.grasp, self.waypoints, self.steps_per_waypoint)
        return start

    def squeeze(self, backend: SimBackend, grasp: GraspStates) -> None:
        """The closing's second half, from where :meth:`approach` left the hand: grasp -> squeeze."""
        self._move(backend, grasp.grasp, grasp.squeeze, self.waypoints, self.steps_per_waypoint)

    def moved_too_far(self, start: Pose, now: Pose) -> bool:
        """Whether the object moved past the protocol's translation or rotation limit (or diverged)."""
        trans, rot = displacement(start, now)
        return trans >= self.max_translation_m or rot >= self.max_rotation_deg or not np.isfinite(trans)

    def run(self, backend: SimBackend, scene: SimScene, grasp: GraspStates) -> ValidationResult:
        backend.reset(grasp.grasp)
        pen_grasp = backend.penetration()
        touching = {c.hand_link for c in backend.contacts(self.contact_margin_m) if c.other == "object"}
        backend.reset(grasp.pregrasp)
        pen_pre = backend.penetration()
        result = ValidationResult(self.name, backend.name, False, pen_pre.deepest <= self.prefilter_penetration_m,
                                  pen_pre, pen_grasp, hand_bodies_in_contact=len(touching))
        if not result.prefilter_passed:
            result.note = f"pregrasp penetration {pen_pre.deepest * 1000:.1f} mm > " \
                          f"{self.prefilter_penetration_m * 1000:.0f} mm"
            return result
        force = self.force_per_kg * scene.object_mass()
        dt = self.physics.timestep
        n_checks = max(1, int(round(self.hold_s / (self.check_every * dt))))
        closed = None
        for name, direction in DIRECTIONS.items():
            if closed is None:
                start = self.close(backend, grasp)
                # every direction starts from the same reset and closing: simulate it once where the backend
                # can restore the closed state exactly
                closed = backend.save_state()
            else:
                backend.restore_state(closed)
            backend.set_object_force(force * np.asarray(direction))
            passed, trans, rot, t = True, 0.0, 0.0, 0.0
            prev, resting = backend.object_pose(), 0
            for k in range(n_checks):
                backend.step(self.check_every)
                t = (k + 1) * self.check_every * dt
                now = backend.object_pose()
                trans, rot = displacement(start, now)
                if self.moved_too_far(start, now):
                    passed = False
                    break
                if self.steady_stop:
                    d_trans, d_rot = displacement(prev, now)
                    resting = resting + 1 if d_trans < self.steady_m and d_rot < self.steady_deg else 0
                    left = n_checks - k - 1
                    if resting >= 2 and trans + left * self.steady_m < self.max_translation_m \
                            and rot + left * self.steady_deg < self.max_rotation_deg:
                        break
                prev = now
            backend.set_object_force(np.zeros(3))
            result.directions.append(DirectionResult(name, passed, trans, rot, t))
            if not passed:
                break  # success needs all six; the rest would not change the verdict
        result.success = len(result.directions) == len(DIRECTIONS) and all(d.passed for d in result.directions)
        return result


def _rot(axis: str, deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    if axis == "z":
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


#: The six relative orientations of DexGraspNet's test (hand and object rotated together).
GRAVITY6_ROTATIONS: dict[str, np.ndarray] = {
    "identity": np.eye(3), "rz180": _rot("z", 180), "rz+90": _rot("z", 90), "rz-90": _rot("z", -90),
    "rx+90": _rot("x", 90), "rx-90": _rot("x", -90),
}


def _gravity6_physics() -> PhysicsSettings:
    # 100 control steps of 1/60 s are simulated as 1000 steps of 1/600 s (same duration, stable contacts).
    return PhysicsSettings(timestep=1.0 / 600.0, gravity=(0.0, 0.0, -9.81), friction=(3.0, 0.02),
                           object_mass=None, object_density=500.0, fixed_base=True, hand_gravity=False,
                           joint_kp=1000.0, joint_kd=None)


class Gravity6Protocol(BaseModel, Protocol):
    """DexGraspNet-style gravity test in six relative orientations."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: ClassVar[str] = "gravity6"
    direction_names: ClassVar[tuple[str, ...]] = tuple(GRAVITY6_ROTATIONS)

    physics_settings: PhysicsSettings = Field(default_factory=_gravity6_physics)
    duration_s: float = 100.0 / 60.0
    settle_steps: int = 50
    gravity: float = 9.81
    contact_margin_m: float = 0.001
    max_penetration_energy_m: float = 0.001

    @property
    def physics(self) -> PhysicsSettings:
        return self.physics_settings

    def run(self, backend: SimBackend, scene: SimScene, grasp: GraspStates) -> ValidationResult:
        backend.reset(grasp.grasp)
        pen = backend.penetration()
        result = ValidationResult(self.name, backend.name, False, True, pen, pen)
        result.hand_bodies_in_contact = len({c.hand_link for c in backend.contacts(0.002) if c.other == "object"})
        steps = int(round(self.duration_s / self.physics.timestep))
        for name, R in GRAVITY6_ROTATIONS.items():
            backend.reset(grasp.grasp)
            backend.set_gravity(np.zeros(3))
            backend.set_targets(grasp.squeeze)  # close onto the object before gravity acts
            backend.step(self.settle_steps)
            start = backend.object_pose()
            # DexGraspNet puts gravity along -y of a world rotated by R (so the z-rotations differ too)
            backend.set_gravity(R.T @ np.array([0.0, -self.gravity, 0.0]))
            backend.step(steps)
            trans, rot = displacement(start, backend.object_pose())
            touching = any(c.other == "object" for c in backend.contacts(self.contact_margin_m))
            result.directions.append(DirectionResult(name, touching, trans, rot, self.duration_s))
        backend.set_gravity(np.zeros(3))
        energy_ok = pen.hand_object <= self.max_penetration_energy_m
        if not energy_ok:
            result.note = f"penetration {pen.hand_object * 1000:.2f} mm > 1 mm"
        result.success = energy_ok and all(d.passed for d in result.directions)
        return result


PROTOCOLS: dict[str, type[Protocol]] = {"fc": FCProtocol, "gravity6": Gravity6Protocol}


def get_protocol(name: str) -> Protocol:
    try:
        return PROTOCOLS[name]()
    except KeyError:
        raise UnknownNameError("validation protocol", name, PROTOCOLS) from None
