"""Offscreen picture of a hand at a joint vector (MuJoCo renderer on the generated MJCF; MUJOCO_GL=egl)."""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path

import numpy as np

__all__ = ["render_hand", "write_png"]


def write_png(path: str | Path, rgb: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 image as PNG (no imaging library needed)."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
    Path(path).write_bytes(png)


def render_hand(hand, q, out: str | Path, *, width: int = 640, height: int = 480) -> Path:
    """Render ``hand`` (a HandModel) at actuated joints ``q`` (n_dof,) to a PNG file; returns the path.

    The camera looks at the palm side, from between the palm normal and the side opposite ``normal x approach``
    (the thumb side for the built-in right hands).
    """
    import torch

    from .errors import HandError

    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        import mujoco
    except ImportError:
        raise HandError("rendering a hand needs MuJoCo: pip install omnidex[sims]") from None

    assets = hand.assets()
    spec = mujoco.MjSpec.from_file(str(assets.mjcf))
    spec.visual.global_.offwidth = max(width, 640)
    spec.visual.global_.offheight = max(height, 480)
    spec.visual.rgba.haze = [0.9, 0.9, 0.92, 1]
    spec.add_texture(name="bg", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT,
                     rgb1=[0.85, 0.87, 0.9], rgb2=[0.85, 0.87, 0.9], width=16, height=16)
    spec.worldbody.add_light(pos=[0, 0, 1.0], dir=[0, 0, -1], diffuse=[0.7, 0.7, 0.7])
    spec.worldbody.add_light(pos=[0.3, 0.3, -0.6], dir=[-0.3, -0.3, 0.6], diffuse=[0.5, 0.5, 0.5])
    tip_links = set(assets.tip_links)
    has_visuals = any(g.group == 1 for g in spec.geoms)
    for body in spec.bodies:
        for g in body.geoms:
            if has_visuals and g.group != 1 and g.type != mujoco.mjtGeom.mjGEOM_MESH:
                g.rgba = [0, 0, 0, 0]  # show the visual meshes (and collision meshes), hide collision primitives
            else:
                g.rgba = [0.92, 0.92, 0.92, 1] if body.name in tip_links else [0.25, 0.25, 0.28, 1]
    for site in spec.sites:
        site.rgba = [0, 0, 0, 0]
    model = spec.compile()
    data = mujoco.MjData(model)
    qt = torch.as_tensor([float(v) for v in (q.tolist() if hasattr(q, "tolist") else q)], dtype=hand.dtype)
    full = hand.expand(qt[None].to(hand.device))[0].tolist()
    for jn, v in zip(hand.meta.full_joint_names, full):
        data.qpos[model.joint(jn).qposadr[0]] = v
    mujoco.mj_forward(model, data)

    # Aim at the centre of the hand's bodies; look from the palm side.
    centre = data.xpos[1:].mean(axis=0)
    extent = float(np.linalg.norm(data.xpos[1:] - centre, axis=1).max()) + 0.06
    T = hand.palm_frame(hand.forward(None, None, hand.pose("open")[None], with_surface=False))
    normal = T[1][0].detach().cpu().numpy()
    approach = T[2][0].detach().cpu().numpy()
    side = np.cross(normal, approach)
    view = 0.75 * normal - 0.6 * side + 0.15 * approach
    view /= np.linalg.norm(view)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = centre
    cam.distance = 2.2 * extent
    cam.azimuth = float(np.degrees(np.arctan2(-view[1], -view[0])))
    cam.elevation = float(np.degrees(np.arcsin(-view[2])))
    try:
        with mujoco.Renderer(model, height=height, width=width) as r:
            r.update_scene(data, camera=cam)
            img = r.render()
    except Exception as exc:  # no OpenGL context (e.g. MUJOCO_GL unset on a machine without a display)
        raise HandError(f"offscreen rendering failed ({exc}); on a machine without a display set "
                        f"MUJOCO_GL=egl (or osmesa) before mujoco is first imported; "
                        f"MUJOCO_GL is {os.environ.get('MUJOCO_GL')!r}") from None
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_png(out, img)
    return out
