"""V, the views: multi-view images of a grasp scene (MuJoCo offscreen, :func:`omnidex_core.render.grasp.
render_grasp_views`, fingers coloured), as PNG bytes, cached on disk by content hash (hand, object mesh, state,
view settings), so a rerun or a benchmark renders each grasp once.

    views = ViewSettings(n_views=4, width=320, height=240)
    pngs = grasp_views(hand, asset, qpos, views)
"""

from __future__ import annotations

import hashlib
import io
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..fileio import atomic_write_bytes
from .kb import cache_dir

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["ViewSettings", "grasp_views", "view_key", "to_png", "DatasetViews", "dataset_views"]


class ViewSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    n_views: int = Field(4, ge=1, le=12)
    width: int = Field(320, ge=32, le=2048)
    height: int = Field(240, ge=32, le=2048)


def view_key(hand: "HandModel", asset: "ObjectAsset", qpos: Sequence[float], settings: ViewSettings) -> str:
    q = np.round(np.asarray(qpos, float), 6)
    h = hashlib.sha256()
    for part in (hand.meta.name, asset.content_hash, q.tobytes(), settings.model_dump_json().encode()):
        h.update(part if isinstance(part, bytes) else str(part).encode())
    return h.hexdigest()


def to_png(image: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.asarray(image, dtype=np.uint8)).save(buf, format="PNG")
    return buf.getvalue()


def grasp_views(hand: "HandModel", asset: "ObjectAsset", qpos: Sequence[float],
                settings: ViewSettings | None = None, root: Path | None = None) -> list[bytes]:
    """The views of one grasp state as PNG bytes (from the cache when rendered before)."""
    settings = settings or ViewSettings()
    root = root or cache_dir() / "reasoner" / "views"
    key = view_key(hand, asset, qpos, settings)
    paths = [root / key[:2] / f"{key}-{i}.png" for i in range(settings.n_views)]
    if all(p.is_file() for p in paths):
        return [p.read_bytes() for p in paths]
    from ..render.grasp import render_grasp_views

    images = render_grasp_views(hand, asset, qpos, n_views=settings.n_views, width=settings.width,
                                height=settings.height, finger_colours=True)
    out = [to_png(im) for im in images]
    for p, data in zip(paths, out):
        atomic_write_bytes(p, data)
    return out


class DatasetViews:
    """The pipeline's ``views`` callable for a dataset run: :func:`reason_dataset` registers each grasp's hand,
    object and state before reasoning it; calling with the grasp's inputs renders (or reads) its views."""

    def __init__(self, settings: ViewSettings | None = None):
        self.settings = settings or ViewSettings()
        self._grasps: dict[str, tuple] = {}

    def register(self, grasp_id: str, hand, asset, qpos) -> None:
        self._grasps[grasp_id] = (hand, asset, [float(v) for v in qpos])

    def __call__(self, inputs) -> list[bytes]:
        hand, asset, qpos = self._grasps.pop(inputs.grasp_id)
        return grasp_views(hand, asset, qpos, self.settings)


def dataset_views(settings: ViewSettings | None = None) -> DatasetViews:
    return DatasetViews(settings)
