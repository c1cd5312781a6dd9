"""Example third-party OmniDex hand plugin: the Allegro hand (right), registered through an entry point only.

The hand's URDF and meshes come from the installed PyPI package ``example-robot-data`` (BSD); this package adds
only the semantic annotation (``allegro_right.yaml``) and the plugin hook (``plugin.py``).
"""

from .locate import ALLEGRO_URDF_IN_DIST, allegro_urdf

__all__ = ["ALLEGRO_URDF_IN_DIST", "allegro_urdf"]
