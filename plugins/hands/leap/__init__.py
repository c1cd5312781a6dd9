"""Built-in hand plugin ``leap``: the LEAP Hand v1 (right), 16 DoF.

Kinematics identical to the public LEAP Hand v1 URDF, MuJoCo Menagerie joint names and actuator order, authored
collision primitives. See README.md in this folder for how the model was derived and the licence of the facts.
"""

from __future__ import annotations

from pathlib import Path

from omnidex_core.hookspecs import hookimpl

HERE = Path(__file__).parent
ANNOTATION = HERE / "leap_right.yaml"


def make_leap(**kwargs):
    """The LEAP hand as a ``HandModel`` (kwargs go to ``load_hand``: device, dtype)."""
    from omnidex_core.hands import load_hand

    return load_hand(ANNOTATION, **kwargs)


@hookimpl
def register_hands(register):
    register("leap", make_leap, requires=["pytorch_kinematics", "trimesh"],
             description="LEAP Hand v1, right (16 DoF); Menagerie joint names")
    from .hifi import MODULE, make_leap_hifi

    register("leap_hifi", make_leap_hifi, requires=["pytorch_kinematics", "trimesh", "mujoco", "manifold3d", MODULE],
             extra="hands-hifi", description="LEAP Hand v1 with MuJoCo Menagerie geometry (optional assets package)")
