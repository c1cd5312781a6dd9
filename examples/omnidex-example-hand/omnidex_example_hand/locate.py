"""Find the Allegro URDF inside the installed ``example-robot-data`` distribution (never copied)."""

from __future__ import annotations

import importlib.metadata as md
from pathlib import Path

__all__ = ["DISTRIBUTION", "ALLEGRO_URDF_IN_DIST", "allegro_urdf"]

DISTRIBUTION = "example-robot-data"
#: Where the cmeel-built wheel puts the URDF, relative to the distribution's install root (site-packages).
ALLEGRO_URDF_IN_DIST = ("cmeel.prefix/share/example-robot-data/robots/allegro_hand_description/urdf/"
                        "allegro_right_hand.urdf")


def allegro_urdf() -> Path:
    """Absolute path of ``allegro_right_hand.urdf`` in the installed example-robot-data.

    Raises ``ImportError`` (which the OmniDex registry reports as "plugin unavailable") when the distribution is
    missing or does not contain the file.
    """
    try:
        dist = md.distribution(DISTRIBUTION)
    except md.PackageNotFoundError:
        raise ImportError(f"{DISTRIBUTION} is not installed: pip install {DISTRIBUTION}") from None
    path = Path(str(dist.locate_file(ALLEGRO_URDF_IN_DIST)))
    if not path.is_file():
        raise ImportError(f"{DISTRIBUTION} {dist.version} has no {ALLEGRO_URDF_IN_DIST} (looked at {path})")
    return path
