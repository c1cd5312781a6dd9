"""Offscreen picture of a hand at a joint vector (the shared MuJoCo scene of ``omnidex_core.render.scene``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["render_hand", "write_png"]


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    """Write an (H, W, 3) uint8 image as PNG (atomically); returns the path."""
    from ..objects.render import save_png

    return save_png(np.ascontiguousarray(rgb, dtype=np.uint8), path)


def render_hand(hand, q, out: str | Path, *, width: int = 640, height: int = 480) -> Path:
    """Render ``hand`` (a HandModel) at actuated joints ``q`` (n_dof,) to a PNG file; returns the path.

    The camera looks at the palm side, from between the palm normal and the side opposite ``normal x approach``
    (the thumb side for the built-in right hands). Fingertip links are light, the rest dark.
    """
    from ..render.scene import build_scene, free_camera, render_cameras

    tips = set(hand.assets().tip_links)
    scene = build_scene(hand, q, width=width, height=height,
                        link_rgba=lambda link: (0.92, 0.92, 0.92, 1) if link in tips else (0.25, 0.25, 0.28, 1))
    T = hand.palm_frame(hand.forward(None, None, hand.pose("open")[None], with_surface=False))
    normal = T[1][0].detach().cpu().numpy()
    approach = T[2][0].detach().cpu().numpy()
    side = np.cross(normal, approach)
    view = -(0.75 * normal - 0.6 * side + 0.15 * approach)  # the camera looks back along this offset
    (img,) = render_cameras(scene, [free_camera(scene.centre, 2.0 * scene.radius, view)], width, height)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    return write_png(out, img)
