"""Grasp pictures: the LEAP hand over a two-part cylinder, several views, highlighted links, composed with a
caption (MuJoCo offscreen, MUJOCO_GL=egl)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco")

from render_scenes import grasp_qpos  # noqa: E402

from omnidex_core.hands.errors import HandShapeError  # noqa: E402
from omnidex_core.render import FINGER_COLOURS, HIGHLIGHT, compose_views, render_grasp_views  # noqa: E402


def _qpos(hand) -> np.ndarray:
    return grasp_qpos(hand)


def _near(img: np.ndarray, rgba) -> int:
    """Pixels whose colour is a shade of ``rgba`` (same channel ratios within 4 %, not dark)."""
    rgb = np.asarray(rgba[:3], float)
    px = img.reshape(-1, 3).astype(float)
    bright = px.max(1) > 80
    a = px / np.maximum(px.max(1, keepdims=True), 1)
    b = rgb / rgb.max()
    return int((bright & (np.abs(a - b).max(1) < 0.04)).sum())


def test_views_differ_and_show_the_highlight(leap, cylinder_asset):
    q = _qpos(leap)
    tips = ["fingertip", "thumb_fingertip"]
    views = render_grasp_views(leap, cylinder_asset, q, n_views=3, width=160, height=120, highlight_links=tips)
    assert len(views) == 3
    assert all(v.shape == (120, 160, 3) and v.dtype == np.uint8 for v in views)
    for i in range(3):
        for j in range(i + 1, 3):
            assert np.abs(views[i].astype(int) - views[j].astype(int)).mean() > 2.0, (i, j)
    lit = [_near(v, HIGHLIGHT) for v in views]
    assert sum(lit) > 30, lit
    plain = render_grasp_views(leap, cylinder_asset, q, n_views=3, width=160, height=120, finger_colours=False)
    assert sum(_near(v, HIGHLIGHT) for v in plain) < 3
    # fingers coloured distinctly: the first finger's colour shows only with finger_colours
    assert sum(_near(v, FINGER_COLOURS[0]) for v in views) > 30
    assert sum(_near(v, FINGER_COLOURS[0]) for v in plain) < 3


def test_bad_state_and_unknown_link_are_errors(leap, cylinder_asset):
    with pytest.raises(HandShapeError, match="7 \\+ 16"):
        render_grasp_views(leap, cylinder_asset, _qpos(leap)[:-1])
    with pytest.raises(HandShapeError, match="no_such_link"):
        render_grasp_views(leap, cylinder_asset, _qpos(leap), highlight_links=["no_such_link"])


def test_compose_views_tiles_under_a_caption():
    views = [np.full((50, 80, 3), 40 * (i + 1), np.uint8) for i in range(3)]
    out = compose_views(views, "Large Diameter (power) on mug_000/body")
    assert out.dtype == np.uint8 and out.shape[1] == 160  # 2 columns
    band = out.shape[0] - 100
    assert band > 10
    assert (out[:band] < 100).any()  # caption text drawn
    assert (out[band:band + 50, :80] == 40).all() and (out[band + 50:, :80] == 120).all()
    with pytest.raises(ValueError):
        compose_views([], "x")
