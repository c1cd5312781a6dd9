"""Pictures of a grasp: the hand at its grasp state on the object, seen from several cameras around the grasp.

    from omnidex_core.render import render_grasp_views, compose_views
    views = render_grasp_views(hand, asset, record.grasp_qpos, highlight_links=record.contact_links)
    picture = compose_views(views, "LargeDiameter (power) on mug_000/handle")

Object parts keep their part colours (pale, from ``objects.render.PART_COLOURS``), each finger has its own colour
(``FINGER_COLOURS``, in the hand's finger order), and the highlighted links (e.g. the links in contact) are drawn in
``HIGHLIGHT``.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .scene import BACKGROUND, build_scene, free_camera, render_cameras

if TYPE_CHECKING:
    from ..hands.model import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["render_grasp_views", "compose_views", "HIGHLIGHT", "FINGER_COLOURS", "HAND_COLOUR"]

#: colour (RGBA 0-1) of the highlighted links
HIGHLIGHT = (1.0, 0.78, 0.0, 1.0)
#: colours of the fingers, in a hand's finger order (cycled for hands with more fingers)
FINGER_COLOURS = ((0.75, 0.22, 0.22, 1.0), (0.2, 0.55, 0.25, 1.0), (0.22, 0.35, 0.75, 1.0),
                  (0.55, 0.25, 0.65, 1.0), (0.15, 0.55, 0.55, 1.0))
#: colour of the links that belong to no finger (palm, wrist) and of every link without ``finger_colours``
HAND_COLOUR = (0.3, 0.3, 0.33, 1.0)
_PART_PALENESS = 0.25  # part colours blended this much toward white, so the hand stands out
_FOVY_DEG = 45.0  # MuJoCo's default free-camera field of view


def _link_colours(hand: "HandModel", highlight: set[str], finger_colours: bool):
    finger_of = {}
    if finger_colours:
        for i, f in enumerate(hand.fingers):
            for link in hand.meta.finger_links[f]:
                finger_of[link] = FINGER_COLOURS[i % len(FINGER_COLOURS)]

    def rgba(link: str):
        if link in highlight:
            return HIGHLIGHT
        return finger_of.get(link, HAND_COLOUR)

    return rgba


def _part_rgba(label: int):
    from ..objects.render import part_colour

    rgb = part_colour(label) / 255.0
    return (*(rgb + _PART_PALENESS * (1.0 - rgb)), 1.0)


def render_grasp_views(hand: "HandModel", asset: "ObjectAsset", qpos: Sequence[float], *, n_views: int = 4,
                       width: int = 320, height: int = 240, highlight_links: Iterable[str] | None = None,
                       finger_colours: bool = True, elevation_deg: float = 25.0) -> list[np.ndarray]:
    """``n_views`` (height, width, 3) uint8 images of ``hand`` at ``qpos`` on ``asset``.

    ``qpos`` is a stored hand state (wrist xyz in the object frame [m], wrist quaternion wxyz, then the actuated
    joints in the hand's order [rad]), e.g. a record's ``grasp_qpos``. The cameras sit at ``elevation_deg`` above
    the object's horizontal plane, their azimuths spread evenly around the grasp, the first one looking across the
    line from the object's centre to the hand, and each frames the hand and the object whole.
    """
    from ..hands.errors import HandShapeError

    q = np.asarray(qpos, float).ravel()
    if q.shape != (7 + hand.n_dof,):
        raise HandShapeError(f"a {hand.name} hand state has 7 + {hand.n_dof} values (wrist xyz, quaternion wxyz, "
                             f"joints), got {q.size}")
    if n_views < 1:
        raise ValueError(f"n_views must be at least 1, got {n_views}")
    highlight = set(highlight_links or ())
    unknown = highlight - set(hand.link_names)
    if unknown:
        raise HandShapeError(f"highlight_links names links {hand.name} does not have: {', '.join(sorted(unknown))}")
    scene = build_scene(hand, q[7:], wrist_pos=q[:3], wrist_quat=q[3:7], asset=asset,
                        link_rgba=_link_colours(hand, highlight, finger_colours), part_rgba=_part_rgba,
                        width=width, height=height)
    lo, hi = asset.bounds
    to_hand = np.asarray(q[:3]) - (np.asarray(lo) + np.asarray(hi)) / 2
    az0 = float(np.arctan2(to_hand[1], to_hand[0])) + np.pi / 2  # across the object-hand line
    el = np.radians(elevation_deg)
    half = np.radians(_FOVY_DEG) / 2 * min(1.0, width / height)
    distance = 0.85 * scene.radius / np.tan(half)  # the bounding sphere is loose
    cams = []
    for i in range(n_views):
        az = az0 + 2 * np.pi * i / n_views
        look = -np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        cams.append(free_camera(scene.centre, distance, look))
    return render_cameras(scene, cams, width, height)


def compose_views(images: Sequence[np.ndarray], caption: str, *, columns: int | None = None) -> np.ndarray:
    """Tile equally sized images in a grid (``columns`` per row; about square when None) under a caption band
    (none for an empty caption); returns one (H, W, 3) uint8 image."""
    from PIL import Image, ImageDraw, ImageFont

    if not images:
        raise ValueError("compose_views needs at least one image")
    h, w = images[0].shape[:2]
    if any(im.shape[:2] != (h, w) for im in images):
        raise ValueError("compose_views needs images of one size")
    n = len(images)
    cols = columns or int(np.ceil(np.sqrt(n)))
    rows = int(np.ceil(n / cols))
    try:
        font = ImageFont.load_default(size=14)
    except TypeError:  # Pillow < 10.1: the fixed bitmap font
        font = ImageFont.load_default()
    chars = max(20, int(cols * w / 7.5))
    lines = [ln for para in caption.splitlines() for ln in (textwrap.wrap(para, chars) or [""])]
    band = 10 + 18 * len(lines) if lines else 0  # no caption, no band
    bg = tuple(int(255 * c) for c in BACKGROUND)
    canvas = Image.new("RGB", (cols * w, band + rows * h), (255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    for i, line in enumerate(lines):
        draw.text((8, 5 + 18 * i), line, fill=(0, 0, 0), font=font)
    for i, im in enumerate(images):
        r, c = divmod(i, cols)
        canvas.paste(Image.fromarray(np.ascontiguousarray(im, dtype=np.uint8)), (c * w, band + r * h))
    for i in range(n, rows * cols):  # empty cells in the background colour
        r, c = divmod(i, cols)
        draw.rectangle([c * w, band + r * h, (c + 1) * w - 1, band + (r + 1) * h - 1], fill=bg)
    return np.asarray(canvas)
