"""Small scenes for the optimiser / states / semantics tests: a labelled box asset and hand-built initial poses
(the pad-pregrasp hand placed so that two pad regions face each other across a chosen object axis)."""

from __future__ import annotations

import warnings

import numpy as np
import torch
import trimesh

from omnidex_core.datagen.types import GraspConfiguration, InitialPoses
from omnidex_core.objects.asset import ObjectAsset, PartInfo
from omnidex_core.plugins import registry


def make_leap():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return registry().create("hands", "leap")


def box_asset(extents=(0.04, 0.05, 0.06), name="test_box") -> ObjectAsset:
    """A box centred at the origin; faces whose normal points up (+z) are the part "lid", the rest "body"."""
    mesh = trimesh.creation.box(extents=extents)
    labels = (np.asarray(mesh.face_normals)[:, 2] > 0.5).astype(np.int64)
    return ObjectAsset(name=name, category="box", vertices=mesh.vertices, faces=mesh.faces, face_labels=labels,
                       parts=(PartInfo(name="body", affordance="WrapGrasp"), PartInfo(name="lid", affordance="Open")),
                       mass=0.1, source="test")


def region_id(hand, name: str) -> int:
    return next(r.index for r in hand.meta.regions if r.name == name)


def _frame(a, b):
    a = a / np.linalg.norm(a)
    b = b - a * (a @ b)
    b = b / np.linalg.norm(b)
    return np.stack([a, b, np.cross(a, b)], 1)


def surface_hit(asset: ObjectAsset, center: np.ndarray, direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where the ray from outside towards ``center`` against ``direction`` first hits the surface (point, normal)."""
    d = direction / np.linalg.norm(direction)
    origin = center + d * 0.5
    loc, _, tri = asset.mesh.ray.intersects_location([origin], [-d])
    k = int(np.argmin(np.linalg.norm(loc - origin, axis=1)))
    return loc[k], np.asarray(asset.mesh.face_normals)[tri[k]]


def pinch_init(hand, asset: ObjectAsset, center, axis, approach, regions=("thumb.thumb_fingertip.pad",
               "index.fingertip.pad"), pose="pad_pregrasp", batch=1, noise=0.0, seed=0, extra_active=()) -> InitialPoses:
    """The hand in ``pose`` placed so that the midpoint of the first two regions sits at ``center`` (object
    frame), the first region (thumb) lies along +``axis`` from the second, and the palm normal points along
    ``approach``. Targets: the surface points hit along +-axis from the centre. ``noise`` (m) jitters the wrist."""
    q = hand.pose(pose)[None]
    st = hand.forward(None, None, q)
    rid = [region_id(hand, r) for r in regions[:2]]
    cen = [st.contact_points[0, hand.meta.regions[r].start:hand.meta.regions[r].stop].mean(0).numpy() for r in rid]
    d_b = cen[0] - cen[1]
    n_b = hand.palm_frame(st)[1][0].numpy()
    R = _frame(np.asarray(axis, float), np.asarray(approach, float)) @ _frame(d_b, n_b).T
    mid_b = 0.5 * (cen[0] + cen[1])
    center = np.asarray(center, float)
    pos = center - R @ mid_b
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    hits = [surface_hit(asset, center, axis), surface_hit(asset, center, -axis)]
    tps, tns = [hits[0][0], hits[1][0]], [hits[0][1], hits[1][1]]
    for r in regions[2:]:  # extra regions: target next to the second (e.g. middle beside index)
        rr = region_id(hand, r)
        c = st.contact_points[0, hand.meta.regions[rr].start:hand.meta.regions[rr].stop].mean(0).numpy()
        p, n = surface_hit(asset, R @ c + pos - axis * 0.0, -axis)
        tps.append(p)
        tns.append(n)
        rid.append(rr)
    g = torch.Generator().manual_seed(seed)
    f = lambda a: torch.tensor(np.asarray(a), dtype=torch.float32)
    wp = f(pos)[None].repeat(batch, 1) + noise * torch.randn(batch, 3, generator=g)
    fingers = {hand.meta.regions[r].finger for r in rid}
    active = torch.tensor([any(j.startswith(p) for p in _prefixes(fingers)) for j in hand.joint_names])
    for j in extra_active:
        active[hand.joint_names.index(j)] = True
    cfg = GraspConfiguration(feix_id=0, feix_name="test", coarse="precision", opposition="pad",
                             active_fingers=tuple(sorted(fingers)), contact_links={}, contact_regions=tuple(rid),
                             primary_regions=(rid[0], rid[1]), pregrasp_pose=pose, part="body", affordance="WrapGrasp")
    return InitialPoses(wrist_pos=wp, wrist_rot=f(R)[None].repeat(batch, 1, 1), q=q.repeat(batch, 1),
                        center=f(center)[None].repeat(batch, 1), force_dir=f(-axis)[None].repeat(batch, 1),
                        target_points=f(np.stack(tps))[None].repeat(batch, 1, 1),
                        target_normals=f(np.stack(tns))[None].repeat(batch, 1, 1), target_regions=tuple(rid),
                        active_joints=active, collisions=torch.zeros(batch, dtype=torch.long), config=cfg)


def _prefixes(fingers):
    table = {"index": "if_", "middle": "mf_", "ring": "rf_", "thumb": "th_"}
    return [table[f] for f in fingers if f in table]


def palm_at(hand, offset):
    """The hand in its open pose with its palm centre at ``offset`` (1, 3) (object frame, with_surface)."""
    q = hand.pose("open")[None]
    palm = hand.palm_frame(hand.forward(None, None, q))[0]
    return hand.forward(-palm + torch.tensor([offset], dtype=palm.dtype), None, q)


def capped_box_asset(split_z: float = 0.01, name="test_capped_box") -> ObjectAsset:
    """A 4 x 5 x 6 cm box (finely triangulated) whose surface above ``split_z`` is the part "cap", the rest "body"."""
    mesh = trimesh.creation.box(extents=(0.04, 0.05, 0.06)).subdivide_to_size(0.004)
    labels = (np.asarray(mesh.triangles_center)[:, 2] > split_z).astype(np.int64)
    return ObjectAsset(name=name, category="box", vertices=mesh.vertices, faces=mesh.faces, face_labels=labels,
                       parts=(PartInfo(name="body", affordance="WrapGrasp"), PartInfo(name="cap", affordance="Twist")),
                       mass=0.1, source="test")
