"""Hands: a URDF plus a semantic annotation become a batched, differentiable ``HandModel`` (torch).

Public API (everything else is private; see docs/hands.md)::

    from omnidex_core.hands import load_hand
    hand = load_hand("plugins/hands/leap/leap_right.yaml")      # or registry().create("hands", "leap")
    st = hand.forward(wrist_pos, wrist_rot6d, q)                 # HandState: (B, ...) world-frame tensors

Heavy modules (torch, pytorch-kinematics, trimesh) load on first use of the model names.
"""

from __future__ import annotations

from typing import Any

from .annotation import (HAND_REGION_KINDS, REQUIRED_POSES, HandAnnotation, dump_annotation, load_annotation,
                         parse_annotation)
from .errors import AnnotationError, HandDescriptionError, HandError, HandShapeError

__all__ = [
    "HandAnnotation", "load_annotation", "parse_annotation", "dump_annotation", "HAND_REGION_KINDS", "REQUIRED_POSES",
    "HandError", "HandDescriptionError", "AnnotationError", "HandShapeError",
    "HandModel", "HandState", "HandMeta", "ContactRegion", "load_hand",
    "HandDescription", "load_description", "generate_assets", "HandAssets",
    "rot6d_to_matrix", "matrix_to_rot6d",
]

_LAZY = {
    "HandModel": ".model", "HandState": ".model", "HandMeta": ".model", "ContactRegion": ".model",
    "load_hand": ".model", "HandDescription": ".description", "load_description": ".description",
    "generate_assets": ".assets", "HandAssets": ".assets",
    "rot6d_to_matrix": ".rotation", "matrix_to_rot6d": ".rotation",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        mod = importlib.import_module(_LAZY[name], __name__)
        return getattr(mod, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
