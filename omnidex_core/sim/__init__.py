"""Physics validation: a small simulator interface and protocols written once against it."""

from .backend import PhysicsSettings, SimBackend, SimScene
from .protocols import PROTOCOLS, FCProtocol, Gravity6Protocol, Protocol, get_protocol, interpolate
from .types import (DIRECTIONS, Contact, DirectionResult, GraspStates, HandPose, Penetration, Pose,
                    ValidationResult)

__all__ = [
    "SimBackend", "SimScene", "PhysicsSettings", "Protocol", "FCProtocol", "Gravity6Protocol", "PROTOCOLS",
    "get_protocol", "interpolate", "HandPose", "GraspStates", "Pose", "Penetration", "Contact",
    "DirectionResult", "ValidationResult", "DIRECTIONS",
]
