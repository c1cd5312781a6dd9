"""Offscreen part-coloured images of an object by ray casting (no GL context needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .asset import ObjectAsset
from .camera import cast_camera, look_at_camera

__all__ = ["PART_COLOURS", "part_colour", "render_parts", "save_png"]

#: distinct colours (RGB 0-255) for part labels 0, 1, 2, ...
PART_COLOURS = np.array([
    [66, 135, 245], [245, 130, 48], [60, 180, 75], [230, 25, 75], [145, 30, 180], [70, 240, 240],
    [240, 50, 230], [210, 245, 60], [250, 190, 190], [0, 128, 128], [170, 110, 40], [128, 128, 0],
], dtype=np.uint8)


def part_colour(label: int | np.ndarray) -> np.ndarray:
    return PART_COLOURS[np.asarray(label) % len(PART_COLOURS)]


def render_parts(asset: ObjectAsset, width: int = 480, height: int = 480, azimuth_deg: float = -50.0,
                 elevation_deg: float = 30.0, fov_deg: float = 35.0, legend: bool = True) -> np.ndarray:
    """``(H, W, 3)`` uint8 image: faces coloured by part, Lambert-shaded with a head light, white background."""
    lo, hi = asset.bounds
    center = (lo + hi) / 2
    radius = 0.5 * float(np.linalg.norm(hi - lo))
    dist = radius / np.sin(np.radians(fov_deg) / 2) * 1.05
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    pos = center + dist * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    cam = look_at_camera(pos, center, fov_deg, width, height)
    hits = cast_camera(asset.mesh, cam)
    img = np.full((height * width, 3), 255.0)
    n = np.asarray(asset.mesh.face_normals)[hits.face]
    light = np.abs((n * -hits.directions).sum(1))  # head light; abs tolerates inward-facing rays
    shade = 0.35 + 0.65 * light
    img[hits.pixel] = part_colour(asset.face_labels[hits.face]) * shade[:, None]
    img = img.reshape(height, width, 3).clip(0, 255).astype(np.uint8)
    if legend:
        img = _legend(img, [f"{p.name} ({p.affordance.value})" for p in asset.parts], asset.name)
    return img


def _legend(img: np.ndarray, labels: list[str], title: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    im = Image.fromarray(img)
    d = ImageDraw.Draw(im)
    d.text((8, 6), title, fill=(0, 0, 0))
    for i, text in enumerate(labels):
        y = 24 + 16 * i
        d.rectangle([8, y, 20, y + 12], fill=tuple(int(c) for c in part_colour(i)))
        d.text((26, y), text, fill=(0, 0, 0))
    return np.asarray(im)


def save_png(img: np.ndarray, path: str | Path) -> Path:
    """Write an image as PNG atomically; returns the path."""
    import io

    from PIL import Image

    from .paths import atomic_write_bytes

    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    atomic_write_bytes(Path(path), buf.getvalue())
    return Path(path)
