"""The simulator interface: only the primitives a validation protocol needs.

A backend loads one hand + one object (``SimScene``) with the physics settings of a protocol, then the protocol
drives it through ``reset`` / ``set_targets`` / ``step`` / ``set_object_force`` / ``set_gravity`` and reads
``object_pose`` / ``penetration`` / ``contacts``. The hand is controlled by joint impedance (PD) control
``tau = kp (q* - q) - kd qdot + g`` with the gains of the hand plugin (or the protocol's override), and its wrist
follows a pose target (a free base welded to a kinematic target, or a fixed base).

Protocol logic (waypoints, disturbances, pass/fail) lives in ``omnidex_core.sim.protocols`` once; backends differ
only in these primitives.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .types import Contact, HandPose, Penetration, Pose

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

    from ..hands import HandModel

__all__ = ["PhysicsSettings", "SimScene", "SimBackend"]


class PhysicsSettings(BaseModel):
    """Physics constants of a protocol. Defaults are the MuJoCo grasp benchmark's ("fc", see docs/validation.md)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    timestep: float = Field(0.004, gt=0)
    integrator: str = "implicitfast"
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    cone: str = "elliptic"
    noslip_iterations: int = 2
    impratio: float = 10.0
    condim: int = 4
    friction: tuple[float, float] = (0.6, 0.02)  # tangential, torsional
    solimp: tuple[float, float, float] = (0.5, 0.99, 0.0001)
    solref: tuple[float, float] = (0.005, 1.0)
    object_mass: float | None = Field(0.1, gt=0, description="kg; None = from object_density")
    object_density: float | None = Field(None, gt=0, description="kg/m^3, used when object_mass is None")
    fixed_base: bool = Field(False, description="hand base fixed (else: free base following the wrist target)")
    hand_gravity: bool = Field(False, description="whether gravity acts on the hand bodies")
    joint_kp: float | None = Field(None, gt=0, description="override every joint's stiffness")
    joint_kd: float | None = Field(None, ge=0, description="override every joint's damping")


@dataclass
class SimScene:
    """What a backend loads: a hand, an object as convex pieces (object frame), and the physics settings."""

    hand: HandModel
    object_name: str
    object_pieces: list[trimesh.Trimesh]
    settings: PhysicsSettings

    def object_mass(self) -> float:
        s = self.settings
        if s.object_mass is not None:
            return float(s.object_mass)
        volume = float(sum(abs(p.volume) for p in self.object_pieces))
        return float(s.object_density or 1000.0) * volume

    def joint_gains(self) -> tuple[np.ndarray, np.ndarray]:
        """(kp, kd) per actuated joint, from the hand's annotation unless the settings override them."""
        ann = self.hand.annotation
        kp = np.array([ann.gains_for(j).kp for j in self.hand.joint_names], dtype=float)
        kd = np.array([ann.gains_for(j).kd for j in self.hand.joint_names], dtype=float)
        if self.settings.joint_kp is not None:
            kp[:] = self.settings.joint_kp
        if self.settings.joint_kd is not None:
            kd[:] = self.settings.joint_kd
        return kp, kd


class SimBackend(ABC):
    """One simulator. Implementations live in plugins (``register_sims``)."""

    name: str = "sim"

    @abstractmethod
    def load(self, scene: SimScene) -> None:
        """Build the world: hand (PD-controlled joints, wrist target), object at the origin, settings."""

    @abstractmethod
    def reset(self, hand: HandPose, object_pose: Pose | None = None) -> None:
        """Teleport hand and object (identity if None), zero velocities and external forces, targets = ``hand``,
        and update contacts so ``penetration``/``contacts`` describe this state without stepping."""

    @abstractmethod
    def set_targets(self, hand: HandPose) -> None:
        """New wrist pose target and joint position targets (actuated joints; couplings are the backend's job)."""

    @abstractmethod
    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps of ``settings.timestep``."""

    @abstractmethod
    def set_object_force(self, force: np.ndarray) -> None:
        """Apply a constant external force (N, world frame) at the object's centre of mass until changed."""

    @abstractmethod
    def set_gravity(self, gravity: np.ndarray) -> None:
        """World gravity (m/s^2); acts on the object, and on the hand only if ``settings.hand_gravity``."""

    @abstractmethod
    def object_pose(self) -> Pose:
        """The object's current pose (its mesh frame in the world)."""

    @abstractmethod
    def penetration(self) -> Penetration:
        """Deepest hand-object and hand-hand penetration (m, >= 0) in the current state."""

    @abstractmethod
    def contacts(self, margin: float = 0.0) -> list[Contact]:
        """Hand contacts (with the object or other hand links) with distance below ``margin``; with
        ``margin > 0``, one per hand link within ``margin`` of the object (its nearest point, object only)."""

    @abstractmethod
    def joint_positions(self) -> np.ndarray:
        """Current actuated joint angles (n_dof,), in the hand's joint order (where the fingers are, not where
        their targets are: a finger stopped by the object lags its target)."""

    def save_state(self) -> Any | None:
        """Optional: an opaque snapshot of the whole simulation state from which :meth:`restore_state` continues
        bit-for-bit as the original would. Backends that cannot restore exactly return None (the default), and
        protocols then re-simulate from a reset instead."""
        return None

    def restore_state(self, state: Any) -> None:
        """Return to a snapshot of :meth:`save_state` (only called with a non-None snapshot of this backend)."""
        raise NotImplementedError(f"{self.name} does not restore snapshots")

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release simulator resources."""

    def __enter__(self) -> SimBackend:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
