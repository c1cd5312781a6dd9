"""DLR/HIT Hand II (right): 5 identical fingers, 20 joints, 15 DoF (each distal joint coupled 1:1 to its middle
joint). Data only: ``dlr_hit2_right.urdf`` (kinematics + authored collision primitives) and
``dlr_hit2_right.yaml`` (semantic annotation). See README.md for how the model was derived.
"""

from __future__ import annotations

from pathlib import Path

from omnidex_core.hookspecs import hookimpl

__all__ = ["ANNOTATION", "URDF", "make_dlr_hit2", "register_hands"]

HERE = Path(__file__).resolve().parent
ANNOTATION = HERE / "dlr_hit2_right.yaml"
URDF = HERE / "dlr_hit2_right.urdf"


def make_dlr_hit2(**kwargs):
    """The DLR/HIT Hand II ``HandModel``; keyword arguments go to ``omnidex_core.hands.load_hand``."""
    from omnidex_core.hands import load_hand  # lazy: torch / pytorch-kinematics load only when the hand is built

    return load_hand(ANNOTATION, **kwargs)


@hookimpl
def register_hands(register):
    register("dlr_hit2", make_dlr_hit2, requires=["torch", "pytorch_kinematics", "trimesh"],
             description="DLR/HIT Hand II, right (5 fingers, 15 DoF, distal joints coupled 1:1)")
