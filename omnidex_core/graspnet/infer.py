"""Grasps from a trained GraspNet: sample, optionally refine with DataGen's energies, measure what they touch,
optionally validate in simulation.

    model, codec, info = load_checkpoint(ckpt, hand="leap")
    out = generate(model, codec, cloud, "pinch the mug's handle with thumb and index", n=16)
    out = refine(hand, out, cloud=cloud, asset=asset, fingers=("thumb", "index"), steps=30)
    sem = realised(hand, out.grasp, asset=asset, cloud=cloud)

Frames: ``cloud`` (N, 3) is in the object frame (metres); the model sees it centred on its mean and the decoded
poses are moved back, so grasps come out in the cloud's frame.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from ..errors import GraspNetError
from .encoders import check_points
from .pose import DecodedGrasps, PoseCodec

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset
    from .model import GraspDiffusion

__all__ = ["check_text", "read_ply_points", "object_cloud", "generate", "refine", "realised", "validate",
           "instructed_fingers"]


def check_text(text: str | None, where: str = "--text") -> str:
    if text is None or not str(text).strip():
        raise GraspNetError(f"{where}: the instruction is empty; say what to grasp and how, e.g. "
                            "\"pinch the mug's handle with thumb and index finger\"")
    return str(text).strip()


def read_ply_points(path: str | Path) -> np.ndarray:
    """The vertices (N, 3) of a PLY point cloud (metres, object frame); ``GraspNetError`` naming the file."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise GraspNetError(f"--points {path}: no such file")
    try:
        obj = trimesh.load(path, force=None, process=False)
    except Exception as exc:
        raise GraspNetError(f"--points {path}: not a readable PLY ({type(exc).__name__}: {exc})") from None
    pts = np.asarray(getattr(obj, "vertices", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    check_points(torch.as_tensor(pts), f"--points {path}")
    return pts


def object_cloud(asset: "ObjectAsset", n_points: int = 1024, seed: int = 0, noise_std: float = 0.002) -> np.ndarray:
    """A partial point cloud (N, 3) of ``asset`` from one seeded random camera (the Objects stage's)."""
    from ..objects.pointcloud import partial_point_cloud

    return partial_point_cloud(asset, n_points=n_points, n_views=1, seed=seed, noise_std=noise_std).points


@torch.no_grad()
def generate(model: "GraspDiffusion", codec: PoseCodec, cloud: np.ndarray | torch.Tensor, text: str | None,
             n: int = 16, *, steps: int = 10, guidance: float = 2.0, sampler: str = "ddim", seed: int = 0,
             n_points: int = 1024) -> DecodedGrasps:
    """``n`` grasps for one cloud and one instruction (None = no language: the null text, no guidance)."""
    pts = check_points(torch.as_tensor(np.asarray(cloud), dtype=torch.float32), "point cloud")[0]
    g = torch.Generator().manual_seed(seed)
    if len(pts) > n_points:
        pts = pts[torch.randperm(len(pts), generator=g)[:n_points]]
    centre = pts.mean(0)
    tokens = model.encode_points((pts - centre)[None])
    cond = model.condition(None, [text], point_tokens=tokens).repeat(n)
    x = model.sample(cond, steps=steps, guidance=guidance if text is not None else 0.0, sampler=sampler,
                     n_point_tokens=tokens.shape[1], generator=g)
    return codec.decode(x.double().cpu(), centre.double().expand(n, 3))


def instructed_fingers(text: str, fingers: Sequence[str]) -> tuple[str, ...]:
    """The hand's fingers an instruction names ("thumb and index finger" -> thumb, index); () when none."""
    words = set(re.findall(r"[a-z]+", text.lower()))
    named = tuple(f for f in fingers if f.lower() in words)
    if named:
        return named
    counts = {"all": len(fingers), "every": len(fingers), "whole": len(fingers), "five": len(fingers),
              "four": 4, "three": 3, "two": 2}
    if words & {"finger", "fingers", "fingertips", "hand"}:
        for word, k in counts.items():
            if word in words and k >= len(fingers):  # "four fingers" on a four-finger hand: every finger
                return tuple(fingers)
    return ()


def _near_fingers(hand: "HandModel", qpos: torch.Tensor, pts: torch.Tensor, within: float) -> list[tuple[str, ...]]:
    from ..datagen.semantics import state_from_qpos

    st = state_from_qpos(hand, qpos.float(), with_surface=False)
    d = hand.link_signed_distance(st, pts[None].expand(len(qpos), -1, -1).to(hand.dtype)).amin(1)  # (B, L)
    out = []
    for b in range(len(qpos)):
        out.append(tuple(f for f in hand.fingers
                         if min(float(d[b, hand.link_names.index(ln)]) for ln in hand.meta.finger_links[f]) < within))
    return out


def refine(hand: "HandModel", grasps: DecodedGrasps, *, cloud: np.ndarray, asset: "ObjectAsset | None" = None,
           fingers: Sequence[str] | None = None, steps: int = 30, lr: float = 2e-3) -> DecodedGrasps:
    """A few dozen Adam steps of DataGen's energies on the grasp state (wrist, 6-D rotation, joints): the
    ``finger`` touch term for ``fingers`` (default: per grasp, the fingers within 1 cm of the object), hand into
    object (the asset's SDF, when there is an asset), object into hand, self-penetration and joint limits, with
    ``EnergyWeights``' default weights. The squeeze keeps its joint offset from the grasp and the pregrasp its
    back-off and joints."""
    from ..datagen import EnergyWeights
    from ..datagen.energies import (finger_touch, joint_limits, penetration_hand_into_object,
                                    penetration_object_into_hand, self_penetration)
    from ..hands.rotation import matrix_to_rot6d, quat_wxyz_to_rotmat, rot6d_to_matrix, rotmat_to_quat_wxyz

    if steps <= 0:
        return grasps
    w = EnergyWeights()
    dt = hand.dtype
    pts = (torch.as_tensor(asset.sample_surface(1024, seed=0).points) if asset is not None
           else torch.as_tensor(np.asarray(cloud))).to(dt)
    sdf = asset.sdf(device=hand.device, geometry="mesh") if asset is not None else None
    g = grasps.grasp.to(dt)
    B = len(g)
    groups = ([tuple(fingers)] * B if fingers else _near_fingers(hand, g, pts, 0.01))
    pos = g[:, :3].clone().requires_grad_(True)
    r6 = matrix_to_rot6d(quat_wxyz_to_rotmat(g[:, 3:7])).clone().requires_grad_(True)
    q = g[:, 7:].clone().requires_grad_(True)
    opt = torch.optim.Adam([pos, r6, q], lr=lr)
    obj = pts[None].expand(B, -1, -1)
    keys = sorted(set(groups))
    rows = {k: torch.tensor([i for i, gr in enumerate(groups) if gr == k]) for k in keys}
    for _ in range(steps):
        st = hand.forward(pos, rot6d_to_matrix(r6), q, with_surface=sdf is not None)
        e = w.pen_obj * penetration_object_into_hand(st, hand, obj) + w.spen * self_penetration(st, hand) \
            + w.joints * joint_limits(q, hand)
        if sdf is not None:
            e = e + w.pen * penetration_hand_into_object(st, sdf)
        total = e.sum()
        for k in keys:
            if not k:
                continue
            idx = rows[k]
            sub = st if len(idx) == B else hand.forward(pos[idx], rot6d_to_matrix(r6[idx]), q[idx],
                                                        with_surface=False)  # one group: the batch's state
            total = total + w.touch * finger_touch(sub, hand, obj[idx], k, w.margin).sum()
        opt.zero_grad()
        total.backward()
        opt.step()
        with torch.no_grad():
            q.copy_(hand.clamp(q))
    with torch.no_grad():
        R = rot6d_to_matrix(r6)
        quat = rotmat_to_quat_wxyz(R)
        new_g = torch.cat([pos, quat, q], 1).double()
        old = grasps.grasp
        old_R = quat_wxyz_to_rotmat(old[:, 3:7].to(dt))
        back = (old_R.transpose(1, 2) @ (grasps.pregrasp[:, :3] - old[:, :3]).to(dt)[..., None])[..., 0]
        pre = torch.cat([pos + (R @ back[..., None])[..., 0], quat, grasps.pregrasp[:, 7:].to(dt)], 1).double()
        sq_q = hand.clamp((q + (grasps.squeeze[:, 7:] - old[:, 7:]).to(dt)))
        sq = torch.cat([pos, quat, sq_q], 1).double()
    return DecodedGrasps(pre, new_g, sq)


def realised(hand: "HandModel", qpos: torch.Tensor, *, asset: "ObjectAsset | None" = None,
             cloud: np.ndarray | None = None) -> list[dict[str, Any]]:
    """What each grasp (qpos (B, 7 + n_dof)) touches: contact links and fingers, palm contact, the part (the
    affordance vote; with an asset), and the deepest interpenetration (m). Without an asset the contacts are
    measured on the cloud's points and part / penetration are unknown."""
    from ..datagen.semantics import DEFAULT_DELTA, realised_semantics, state_from_qpos

    if asset is not None:
        sem = realised_semantics(hand, asset, qpos.to(hand.dtype))
        return [{"contact_links": sem.contact_links[i], "contact_fingers": sem.contact_fingers[i],
                 "palm_contact": bool(sem.palm_contact[i]), "part": sem.affordance_vote[i],
                 "affordance": (asset.part(sem.affordance_vote[i]).affordance.value
                                if sem.affordance_vote[i] else ""),
                 "penetration_m": float(sem.max_penetration[i])} for i in range(len(qpos))]
    pts = torch.as_tensor(np.asarray(cloud), dtype=hand.dtype)
    with torch.no_grad():
        st = state_from_qpos(hand, qpos.to(hand.dtype), with_surface=False)
        d = hand.link_signed_distance(st, pts[None].expand(len(qpos), -1, -1)).amin(1)  # (B, L)
    out = []
    for b in range(len(qpos)):
        links = [ln for i, ln in enumerate(hand.link_names) if float(d[b, i]) < DEFAULT_DELTA]
        fingers = [f for f in hand.fingers if set(hand.meta.finger_links[f]) & set(links)]
        out.append({"contact_links": links, "contact_fingers": fingers,
                    "palm_contact": hand.meta.palm_link in links, "part": None, "affordance": None,
                    "penetration_m": None})
    return out


def validate(hand_name: str, asset: "ObjectAsset", grasps: DecodedGrasps, sim: str = "mujoco",
             protocol: str = "fc") -> list[dict[str, Any]]:
    """The simulator's verdict on each grasp (``sim.validate.validate_records``): success and the rows' fields."""
    from ..dataset.records import GraspRecord
    from ..sim.validate import validate_records

    recs = [GraspRecord(grasp_id=f"g/{i}", unit="g", hand=hand_name, object=asset.name,
                        pregrasp_qpos=grasps.pregrasp[i].tolist(), grasp_qpos=grasps.grasp[i].tolist(),
                        squeeze_qpos=grasps.squeeze[i].tolist()) for i in range(len(grasps.grasp))]
    return validate_records(recs, sim, protocol, lambda name: asset)
