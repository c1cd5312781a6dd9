"""Exporters of a dataset's grasps to the layouts other tools read.

``mujoco-bench``  the public MuJoCo grasp benchmark (BODex / Dexonomy): per grasp one ``.npy`` file holding a dict
                  with ``obj_path``, ``obj_scale``, ``obj_pose`` [x y z qw qx qy qz], ``pregrasp_qpos``,
                  ``grasp_qpos``, ``squeeze_qpos`` (wrist xyz, wrist quaternion wxyz, then the joints in the hand
                  MJCF's actuator order), under ``graspdata/<object>/``; per object a folder
                  ``objects/<object>/`` with ``urdf/meshes/convex_piece_<i>.obj`` (the convex pieces used in
                  simulation), ``mesh/simplified.obj`` (the watertight mesh) and ``info/simplified.json`` (mass,
                  density, scale, gravity_center, obb = {extents, transform (4x4)}).
``dexgraspnet``   DexGraspNet's layout: ``dataset/<object>.npy`` = a list of dicts {"scale", "qpos": {joint: value,
                  "WRJTx", "WRJTy", "WRJTz" (wrist translation), "WRJRx", "WRJRy", "WRJRz" (wrist rotation, static
                  xyz Euler angles)}, "grasp_id", "feix_id", "success"}; meshes under
                  ``meshdata/<object>/coacd/decomposed.obj`` (convex pieces merged).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DatasetError
from .records import GRASPS_TABLE, GraspRecord
from .store import DatasetStore

__all__ = ["export_dataset", "FORMATS"]

FORMATS = ("mujoco-bench", "dexgraspnet")


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def _success_by_id(store: DatasetStore) -> dict[str, bool]:
    out: dict[str, bool] = {}
    for table in store.tables():
        if table.startswith("validation.") and table.endswith(".fc"):
            t = store.read(table, columns=["grasp_id", "success"]).to_pydict()
            for gid, ok in zip(t["grasp_id"], t["success"]):
                out[gid] = out.get(gid, True) and bool(ok)
    return out


def _write_object(store: DatasetStore, name: str, folder: Path) -> dict[str, Any]:
    from ..sim.validate import dataset_object

    asset = dataset_object(store, name)
    (folder / "urdf" / "meshes").mkdir(parents=True, exist_ok=True)
    (folder / "mesh").mkdir(parents=True, exist_ok=True)
    (folder / "info").mkdir(parents=True, exist_ok=True)
    pieces = asset.convex_pieces()
    for i, piece in enumerate(pieces):
        piece.export(folder / "urdf" / "meshes" / f"convex_piece_{i}.obj")
    asset.mesh.export(folder / "mesh" / "simplified.obj")
    obb = asset.mesh.bounding_box_oriented
    info = {"mass": float(asset.mass), "density": float(asset.density), "scale": float(asset.scale),
            "gravity_center": np.asarray(asset.center_mass, float).tolist(),
            "obb": {"extents": np.asarray(obb.primitive.extents, float).tolist(),
                    "transform": np.asarray(obb.primitive.transform, float).tolist()},
            "convex_pieces": len(pieces), "category": asset.category,
            "parts": [{"name": p.name, "affordance": str(getattr(p.affordance, "value", p.affordance))}
                      for p in asset.parts]}
    (folder / "info" / "simplified.json").write_text(json.dumps(info, indent=2))
    return {"asset": asset, "pieces": pieces}


def _euler_sxyz(R: np.ndarray) -> np.ndarray:
    """Static-frame x-y-z Euler angles of R (R = Rz(c) Ry(b) Rx(a)), as DexGraspNet stores wrist rotations."""
    sy = -R[2, 0]
    b = np.arcsin(np.clip(sy, -1.0, 1.0))
    if abs(np.cos(b)) > 1e-8:
        a = np.arctan2(R[2, 1], R[2, 2])
        c = np.arctan2(R[1, 0], R[0, 0])
    else:  # gimbal lock
        a, c = np.arctan2(-R[1, 2], R[1, 1]), 0.0
    return np.array([a, b, c])


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def export_dataset(path: str | os.PathLike[str], fmt: str, out: str | os.PathLike[str]) -> dict[str, Any]:
    """Write the dataset's grasps in format ``fmt`` under ``out``; returns counts."""
    if fmt not in FORMATS:
        raise DatasetError(f"unknown export format {fmt!r}; choose from {', '.join(FORMATS)}")
    store = DatasetStore.open(path)
    rows = store.read(GRASPS_TABLE).to_pylist()
    if not rows:
        raise DatasetError(f"{path}: no grasps to export")
    records = [GraspRecord.from_row(r) for r in rows]
    success = _success_by_id(store)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    objects = sorted({r.object for r in records})
    hands = {}
    if fmt == "mujoco-bench":
        for name in objects:
            _write_object(store, name, out / "objects" / _safe(name))
        for r in records:
            folder = out / "graspdata" / _safe(r.object)
            folder.mkdir(parents=True, exist_ok=True)
            data = {"obj_path": str(Path("objects") / _safe(r.object)), "obj_scale": float(r.object_scale),
                    "obj_pose": np.array([0, 0, 0, 1, 0, 0, 0], float),
                    "pregrasp_qpos": np.asarray(r.pregrasp_qpos, float), "grasp_qpos": np.asarray(r.grasp_qpos, float),
                    "squeeze_qpos": np.asarray(r.squeeze_qpos, float), "hand": r.hand, "grasp_id": r.grasp_id,
                    "feix_id": r.feix_id, "success": success.get(r.grasp_id)}
            np.save(folder / f"{_safe(r.grasp_id)}.npy", data, allow_pickle=True)
    else:
        from ..plugins import registry

        for name in objects:
            obj = _write_object(store, name, out / "meshdata" / _safe(name) / "_object")
            import trimesh

            merged = trimesh.util.concatenate(obj["pieces"])
            (out / "meshdata" / _safe(name) / "coacd").mkdir(parents=True, exist_ok=True)
            merged.export(out / "meshdata" / _safe(name) / "coacd" / "decomposed.obj")
        (out / "dataset").mkdir(parents=True, exist_ok=True)
        for name in objects:
            entries = []
            for r in (r for r in records if r.object == name):
                if r.hand not in hands:
                    hands[r.hand] = registry().create("hands", r.hand).joint_names
                q = np.asarray(r.grasp_qpos, float)
                qpos = {j: float(v) for j, v in zip(hands[r.hand], q[7:])}
                rx, ry, rz = _euler_sxyz(_quat_to_mat(q[3:7]))
                qpos.update({"WRJTx": q[0], "WRJTy": q[1], "WRJTz": q[2], "WRJRx": rx, "WRJRy": ry, "WRJRz": rz})
                entries.append({"scale": float(r.object_scale), "qpos": {k: float(v) for k, v in qpos.items()},
                                "grasp_id": r.grasp_id, "feix_id": r.feix_id, "success": success.get(r.grasp_id)})
            np.save(out / "dataset" / f"{_safe(name)}.npy", np.array(entries, dtype=object), allow_pickle=True)
    return {"format": fmt, "out": str(out), "grasps": len(records), "objects": len(objects)}
