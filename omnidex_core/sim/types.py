"""Value objects exchanged between validation protocols and simulator backends.

Frames: the object rests at the world origin (identity pose) when a protocol starts, so a grasp's wrist pose in
the object frame is its world pose. Quaternions are ``w, x, y, z``; lengths in metres; angles in radians unless a
name says ``_deg``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["HandPose", "GraspStates", "Pose", "Penetration", "Contact", "DirectionResult", "ValidationResult",
           "DIRECTIONS", "direction_key"]

#: The six world directions of the disturbance tests, in the benchmark's order.
DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0),
}


def _vec(value: Any, n: int, what: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (n,):
        raise ValueError(f"{what} must have {n} values, got shape {np.shape(value)}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite, got {arr}")
    return arr


@dataclass(frozen=True)
class Pose:
    pos: np.ndarray  # (3,)
    quat: np.ndarray  # (4,) w x y z

    @classmethod
    def identity(cls) -> Pose:
        return cls(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))


@dataclass(frozen=True)
class HandPose:
    """One hand state: wrist position, wrist orientation (unit quaternion wxyz) and actuated joints (n_dof,)."""

    wrist_pos: np.ndarray
    wrist_quat: np.ndarray
    joints: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "wrist_pos", _vec(self.wrist_pos, 3, "wrist_pos"))
        q = _vec(self.wrist_quat, 4, "wrist_quat")
        norm = np.linalg.norm(q)
        if norm < 1e-9:
            raise ValueError("wrist_quat must be a non-zero quaternion (w, x, y, z)")
        object.__setattr__(self, "wrist_quat", q / norm)
        object.__setattr__(self, "joints", np.asarray(self.joints, dtype=float).reshape(-1))

    def as_qpos(self) -> np.ndarray:
        """The benchmark's layout: wrist xyz, wrist quaternion wxyz, then joints in actuator order."""
        return np.concatenate([self.wrist_pos, self.wrist_quat, self.joints])

    @classmethod
    def from_qpos(cls, qpos: Any) -> HandPose:
        qpos = np.asarray(qpos, dtype=float).reshape(-1)
        return cls(qpos[:3], qpos[3:7], qpos[7:])


@dataclass(frozen=True)
class GraspStates:
    """The three hand states a validator needs: opened and backed off, at contact, and closed further inward."""

    pregrasp: HandPose
    grasp: HandPose
    squeeze: HandPose


@dataclass(frozen=True)
class Penetration:
    """Deepest interpenetration (metres, >= 0) between the hand and the object and between hand links."""

    hand_object: float
    hand_hand: float

    @property
    def deepest(self) -> float:
        return max(self.hand_object, self.hand_hand)


@dataclass(frozen=True)
class Contact:
    hand_link: str
    other: str  # "object" or another hand link's name
    position: np.ndarray  # (3,) world
    distance: float  # signed: < 0 penetrating


@dataclass(frozen=True)
class DirectionResult:
    direction: str
    passed: bool
    translation_m: float  # object displacement at the end of the test (or when it failed)
    rotation_deg: float
    time_s: float  # simulated time under load when the test ended


@dataclass
class ValidationResult:
    """Outcome of one protocol on one grasp in one simulator."""

    protocol: str
    sim: str
    success: bool
    prefilter_passed: bool
    penetration_pregrasp: Penetration
    penetration_grasp: Penetration | None = None
    directions: list[DirectionResult] = field(default_factory=list)
    hand_bodies_in_contact: int | None = None  # hand bodies within 2 mm of the object at the grasp state
    note: str = ""

    def to_row(self, direction_names: list[str] | None = None) -> dict[str, Any]:
        """A flat record for the dataset store; ``direction_names`` fixes the columns (untested ones are None)."""
        row: dict[str, Any] = {
            "protocol": self.protocol, "sim": self.sim, "success": self.success,
            "prefilter_passed": self.prefilter_passed,
            "pen_pregrasp_hand_object_m": self.penetration_pregrasp.hand_object,
            "pen_pregrasp_hand_hand_m": self.penetration_pregrasp.hand_hand,
            "pen_grasp_hand_object_m": None if self.penetration_grasp is None else self.penetration_grasp.hand_object,
            "pen_grasp_hand_hand_m": None if self.penetration_grasp is None else self.penetration_grasp.hand_hand,
            "hand_bodies_in_contact": self.hand_bodies_in_contact,
            "note": self.note,
        }
        by_name = {d.direction: d for d in self.directions}
        for name in direction_names if direction_names is not None else list(by_name):
            key, d = direction_key(name), by_name.get(name)
            row[f"{key}_passed"] = None if d is None else d.passed
            row[f"{key}_translation_m"] = None if d is None else d.translation_m
            row[f"{key}_rotation_deg"] = None if d is None else d.rotation_deg
        return row


def direction_key(name: str) -> str:
    """A column-name-safe spelling of a direction name: '+x' -> 'pos_x', 'rz-90' -> 'rz_neg_90'."""
    out = name.replace("+", "pos_").replace("-", "neg_")
    return "".join(c if c.isalnum() or c == "_" else "_" for c in out)
