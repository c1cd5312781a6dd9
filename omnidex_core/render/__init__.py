"""Offscreen pictures (MuJoCo, ``MUJOCO_GL=egl`` without a display): one scene builder (``scene``) for a hand,
optionally on an object; grasp pictures from several views (``grasp``)."""

from .grasp import FINGER_COLOURS, HIGHLIGHT, compose_views, render_grasp_views
from .scene import RenderError, Scene, build_scene, free_camera, render_cameras

__all__ = ["render_grasp_views", "compose_views", "HIGHLIGHT", "FINGER_COLOURS", "RenderError", "Scene",
           "build_scene", "free_camera", "render_cameras"]
