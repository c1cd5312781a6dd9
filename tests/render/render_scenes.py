"""Helpers of the picture and report tests (imported by conftest.py and the tests)."""

from __future__ import annotations

import numpy as np


def grasp_qpos(hand, pose: str = "power_pregrasp", dy: float = 0.0) -> np.ndarray:
    """The palm (fingers along +x, normal -z) just above the cylinder, shifted ``dy`` along its axis."""
    return np.concatenate([[0.045, 0.022 + dy, 0.0775], [1.0, 0.0, 0.0, 0.0], hand.pose(pose).numpy()])
