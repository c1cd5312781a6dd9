"""The OmniDex hook of this package: registers the hand ``allegro``.

OmniDex finds this module through the entry point ``example_hand`` in the group ``omnidex`` (see pyproject.toml);
no OmniDex file names it.
"""

from __future__ import annotations

from pathlib import Path

from omnidex_core.hookspecs import hookimpl

__all__ = ["ANNOTATION", "make_allegro", "register_hands"]

ANNOTATION = Path(__file__).resolve().parent / "allegro_right.yaml"


def make_allegro(**kwargs):
    """The Allegro hand (right) as an OmniDex ``HandModel``; kwargs go to ``load_hand`` (device, dtype)."""
    from omnidex_core.hands import load_hand  # lazy: torch loads only when the hand is built

    from .locate import allegro_urdf

    return load_hand(ANNOTATION, urdf=allegro_urdf(), **kwargs)


@hookimpl
def register_hands(register):
    register("allegro", make_allegro, requires=["pytorch_kinematics", "trimesh"],
             description="Allegro hand, right (16 DoF); URDF from example-robot-data (BSD)")
