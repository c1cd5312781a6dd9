"""One MuJoCo scene builder for every offscreen picture: a hand (its generated MJCF) at a wrist pose and joint
vector, optionally with an object mesh coloured by part, lit on a flat background, seen by free cameras.

``hands/render.py`` (a hand alone) and ``render/grasp.py`` (a hand on an object) both build their scenes here.
Rendering needs an OpenGL context: set ``MUJOCO_GL=egl`` (or osmesa) on a machine without a display.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import OmniDexError

if TYPE_CHECKING:
    from ..hands.model import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["RenderError", "Scene", "build_scene", "free_camera", "render_cameras", "BACKGROUND"]

#: background (sky box) colour, RGB 0-1
BACKGROUND = (0.85, 0.87, 0.9)
_HAND_PREFIX = "hand/"


class RenderError(OmniDexError):
    """Offscreen rendering is unavailable or failed."""


def _mujoco():
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        import mujoco
    except ImportError:
        raise RenderError("rendering needs MuJoCo: pip install omnidex[sims]") from None
    return mujoco


@dataclass
class Scene:
    """A compiled scene at its state: ``model``/``data`` (MuJoCo), the hand's link bodies by link name, and a
    bounding sphere of everything drawn (``centre``, ``radius``)."""

    model: object
    data: object
    link_bodies: dict[str, int]
    centre: np.ndarray
    radius: float

    def link_position(self, name: str) -> np.ndarray:
        return np.asarray(self.data.xpos[self.link_bodies[name]], float).copy()


def build_scene(hand: "HandModel", joints, *, wrist_pos=None, wrist_quat=None, asset: "ObjectAsset | None" = None,
                link_rgba: Callable[[str], Sequence[float]] | None = None,
                part_rgba: Callable[[int], Sequence[float]] | None = None,
                width: int = 640, height: int = 480) -> Scene:
    """The hand at actuated joints ``joints`` (n_dof,) with its base at ``wrist_pos`` (3,) / ``wrist_quat`` (wxyz)
    (identity when None) and, when given, ``asset`` at the origin of the world (the object frame of a grasp).

    ``link_rgba(link)`` colours each hand link (dark grey when None); ``part_rgba(label)`` each object part.
    Only the visual meshes of the hand are drawn when it has any (collision primitives hidden).
    """
    mujoco = _mujoco()
    import torch

    assets = hand.assets()
    child = mujoco.MjSpec.from_file(str(assets.mjcf))
    for key in list(child.keys):  # the hand's keyframes do not fit the world's joints
        child.delete(key)
    child.nkey = 0
    has_visuals = any(g.group == 1 for g in child.geoms)
    for body in child.bodies:
        rgba = list(link_rgba(body.name)) if link_rgba is not None else [0.25, 0.25, 0.28, 1]
        for g in body.geoms:
            if has_visuals and g.group != 1 and g.type != mujoco.mjtGeom.mjGEOM_MESH:
                g.rgba = [0, 0, 0, 0]  # show the visual meshes (and collision meshes), hide collision primitives
            else:
                g.rgba = rgba
    for site in child.sites:
        site.rgba = [0, 0, 0, 0]

    spec = mujoco.MjSpec()
    spec.modelname = child.modelname  # same name and options: nothing for attach to reconcile
    spec.option.cone, spec.option.impratio = child.option.cone, child.option.impratio
    spec.visual.global_.offwidth = max(width, 640)
    spec.visual.global_.offheight = max(height, 480)
    spec.visual.rgba.haze = [*BACKGROUND, 1]
    spec.add_texture(name="bg", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT,
                     rgb1=list(BACKGROUND), rgb2=list(BACKGROUND), width=16, height=16)
    spec.worldbody.add_light(pos=[0, 0, 1.0], dir=[0, 0, -1], diffuse=[0.6, 0.6, 0.6])
    spec.worldbody.add_light(pos=[0.3, 0.3, -0.6], dir=[-0.3, -0.3, 0.6], diffuse=[0.4, 0.4, 0.4])
    if asset is not None:
        _add_object(spec, asset, part_rgba)
    frame = spec.worldbody.add_frame()
    if wrist_pos is not None:
        frame.pos = [float(v) for v in np.asarray(wrist_pos, float)]
    if wrist_quat is not None:
        frame.quat = [float(v) for v in np.asarray(wrist_quat, float)]
    spec.attach(child, prefix=_HAND_PREFIX, frame=frame)
    model = spec.compile()
    data = mujoco.MjData(model)
    q = torch.as_tensor(np.asarray(joints, float), dtype=hand.dtype)
    full = hand.expand(q[None].to(hand.device))[0].tolist()
    for jn, v in zip(hand.meta.full_joint_names, full):
        data.qpos[model.joint(_HAND_PREFIX + jn).qposadr[0]] = v
    mujoco.mj_forward(model, data)

    links = {}
    for b in range(model.nbody):
        name = model.body(b).name
        if name.startswith(_HAND_PREFIX):
            links[name[len(_HAND_PREFIX):]] = b
    pts = [data.xpos[list(links.values())]]
    if asset is not None:
        pts.append(np.asarray(asset.mesh.vertices, float))
    pts = np.concatenate(pts)
    centre = (pts.min(0) + pts.max(0)) / 2
    radius = float(np.linalg.norm(pts - centre, axis=1).max()) + 0.03  # link origins: pad for their geometry
    return Scene(model, data, links, centre, radius)


def _add_object(spec, asset: "ObjectAsset", part_rgba) -> None:
    from ..objects.render import part_colour

    mujoco = _mujoco()
    body = spec.worldbody.add_body(name="object")
    verts = np.asarray(asset.mesh.vertices, float)
    faces = np.asarray(asset.mesh.faces, int)
    labels = np.asarray(asset.face_labels, int)
    for label in np.unique(labels):
        sub = faces[labels == label]
        used, inverse = np.unique(sub.ravel(), return_inverse=True)
        name = f"object_part_{int(label)}"
        spec.add_mesh(name=name, uservert=verts[used].ravel().tolist(), userface=inverse.ravel().tolist())
        rgba = list(part_rgba(int(label))) if part_rgba is not None else [*(part_colour(int(label)) / 255.0), 1.0]
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, rgba=rgba, contype=0, conaffinity=0)


def free_camera(lookat, distance: float, view_dir):
    """A free camera at ``lookat - distance * view_dir`` looking along ``view_dir`` (any length)."""
    mujoco = _mujoco()
    v = np.asarray(view_dir, float)
    v = v / np.linalg.norm(v)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = np.asarray(lookat, float)
    cam.distance = float(distance)
    cam.azimuth = float(np.degrees(np.arctan2(v[1], v[0])))
    cam.elevation = float(np.degrees(np.arcsin(np.clip(v[2], -1, 1))))
    return cam


def render_cameras(scene: Scene, cameras: Sequence, width: int, height: int) -> list[np.ndarray]:
    """One (height, width, 3) uint8 image per camera."""
    mujoco = _mujoco()
    try:
        with mujoco.Renderer(scene.model, height=height, width=width) as r:
            out = []
            for cam in cameras:
                r.update_scene(scene.data, camera=cam)
                out.append(r.render().copy())
            return out
    except Exception as exc:  # no OpenGL context (e.g. MUJOCO_GL unset on a machine without a display)
        raise RenderError(f"offscreen rendering failed ({exc}); on a machine without a display set "
                          f"MUJOCO_GL=egl (or osmesa) before mujoco is first imported; "
                          f"MUJOCO_GL is {os.environ.get('MUJOCO_GL')!r}") from None
