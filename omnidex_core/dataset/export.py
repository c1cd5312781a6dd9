"""Exporters of a dataset's grasps to the layouts other tools read.

``mujoco-bench``  the public MuJoCo grasp benchmark (DexGraspBench, used by BODex / Dexonomy): per grasp one
                  ``.npy`` file holding a dict with ``obj_path`` (absolute: the object's folder, or under
                  ``object_root``), ``obj_scale``, ``obj_pose`` [x y z qw qx qy qz], ``pregrasp_qpos``,
                  ``grasp_qpos``, ``squeeze_qpos`` (wrist xyz, wrist quaternion wxyz, then the joints in the hand
                  MJCF's actuator order) and ``wrist_frame`` (which frame the wrist pose is of), under
                  ``graspdata/<object>/``; per object a folder ``objects/<object>/`` with
                  ``urdf/meshes/convex_piece_<i>.obj`` (the convex pieces used in simulation),
                  ``mesh/simplified.obj`` (the watertight mesh) and ``info/simplified.json`` (mass, density, scale,
                  gravity_center, obb = {extents, transform (4x4)}).

                  The wrist pose is that of the *frame of the hand's model file* the benchmark loads, whose bodies
                  it puts under one free-floating body: for a hand in :data:`BENCH_HAND_FRAMES` (LEAP: MuJoCo
                  Menagerie's ``leap_hand/right_hand.xml``, which places its root body ``palm`` = our
                  ``palm_lower`` at (0, 0, 0.1) m turned 180 deg about x) our base-link pose composed with the
                  inverse of that fixed offset; for any other hand (DLR-HIT II has no Menagerie model) the pose of
                  our base link, i.e. a model file whose root body is our base link at its origin.

                  Scale: the mesh files are written at the size the dataset stores the object, so
                  ``info/simplified.json`` has ``scale`` 1.0 and the mass and density of those files; a grasp's
                  ``obj_scale`` is the factor from those files to the object the grasp was made on (the record's
                  ``object_scale`` over the stored asset's ``scale``; 1.0 unless DataGen scaled the object). A
                  reader's mass ``mass * (obj_scale / scale) ** 3`` is the object's mass.
``dexgraspnet``   DexGraspNet's layout: ``dataset/<object>.npy`` = a list of dicts {"scale", "qpos": {joint: value,
                  "WRJTx", "WRJTy", "WRJTz" (wrist translation), "WRJRx", "WRJRy", "WRJRz" (wrist rotation, static
                  xyz Euler angles)}, "grasp_id", "feix_id", "success"}; meshes under
                  ``meshdata/<object>/coacd/decomposed.obj`` (convex pieces merged); the wrist is our base link and
                  ``scale`` is the factor from the mesh written to the grasp's object, as ``obj_scale`` above.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DatasetError
from .records import GRASPS_TABLE, GraspRecord
from .store import DatasetStore

__all__ = ["export_dataset", "FORMATS", "BenchHandFrame", "BENCH_HAND_FRAMES", "bench_wrist_qpos"]

FORMATS = ("mujoco-bench", "dexgraspnet")


@dataclass(frozen=True)
class BenchHandFrame:
    """A benchmark hand model file and where it places our base link (its root body) in the file's frame."""

    model: str  # the model file the benchmark loads, in MuJoCo Menagerie
    root_body: str  # its root body: our base link
    root_pos: tuple[float, float, float]  # the root body's position in the file's frame, metres
    root_quat: tuple[float, float, float, float]  # and its orientation, wxyz

    def describe(self) -> str:
        return (f"frame of mujoco_menagerie/{self.model} (its body {self.root_body!r}, our base link, at "
                f"{list(self.root_pos)} m, quaternion wxyz {list(self.root_quat)})")


#: The hands with a MuJoCo Menagerie model the benchmark loads (checked against the installed Menagerie file in
#: tests/sim/test_export_mujoco_bench.py). ``leap_hifi`` is ``leap`` with other geometry: the same kinematics.
BENCH_HAND_FRAMES: dict[str, BenchHandFrame] = {
    "leap": BenchHandFrame("leap_hand/right_hand.xml", "palm", (0.0, 0.0, 0.1), (0.0, 1.0, 0.0, 0.0)),
}
BENCH_HAND_FRAMES["leap_hifi"] = BENCH_HAND_FRAMES["leap"]


def bench_wrist_qpos(hand: str, qpos: Any) -> np.ndarray:
    """A qpos (our base-link pose xyz + wxyz, then joints) with its wrist pose moved to the frame of the hand's
    benchmark model file: T_world_file = T_world_base @ inv(T_file_base). Hands without a benchmark model keep our
    base-link pose."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(qpos, float).copy()
    frame = BENCH_HAND_FRAMES.get(hand)
    if frame is None:
        return q
    w, x, y, z = q[3:7]
    R_wb = Rotation.from_quat([x, y, z, w])
    fw, fx, fy, fz = frame.root_quat
    R_fb = Rotation.from_quat([fx, fy, fz, fw])
    R_wf = R_wb * R_fb.inv()
    q[:3] = q[:3] - R_wf.apply(np.asarray(frame.root_pos, float))
    qx, qy, qz, qw = R_wf.as_quat()
    q[3:7] = np.array([qw, qx, qy, qz]) * (1.0 if qw >= 0 else -1.0)
    return q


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
    # the files above are at the stored size: their scale is 1 and mass / density are theirs (module docstring)
    info = {"mass": float(asset.mass), "density": float(asset.density), "scale": 1.0,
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
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_euler("xyz")


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    w, x, y, z = q
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def _wrist_frame(hand: str) -> str:
    frame = BENCH_HAND_FRAMES.get(hand)
    return frame.describe() if frame is not None else f"our base link of hand {hand!r} (no Menagerie model)"


def export_dataset(path: str | os.PathLike[str], fmt: str, out: str | os.PathLike[str],
                   object_root: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Write the dataset's grasps in format ``fmt`` under ``out``; returns counts. ``object_root`` (mujoco-bench):
    the absolute folder the benchmark will find ``out/objects`` at (``obj_path`` = ``object_root/<object>``);
    default: ``out/objects`` itself, absolute."""
    if fmt not in FORMATS:
        raise DatasetError(f"unknown export format {fmt!r}; choose from {', '.join(FORMATS)}")
    if object_root is not None and not Path(object_root).is_absolute():
        raise DatasetError(f"--object-root must be an absolute path (the benchmark reads obj_path from its own "
                           f"working directory), got {str(object_root)!r}")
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
    stored_scale: dict[str, float] = {}  # the scale of each object's mesh files (the stored asset's)

    def obj_scale(r: GraspRecord) -> float:
        return float(r.object_scale) / stored_scale[r.object]

    if fmt == "mujoco-bench":
        root = Path(object_root) if object_root is not None else (out / "objects").resolve()
        for name in objects:
            stored_scale[name] = float(_write_object(store, name, out / "objects" / _safe(name))["asset"].scale)
        for r in records:
            folder = out / "graspdata" / _safe(r.object)
            folder.mkdir(parents=True, exist_ok=True)
            data = {"obj_path": str(root / _safe(r.object)), "obj_scale": obj_scale(r),
                    "obj_pose": np.array([0, 0, 0, 1, 0, 0, 0], float),
                    "pregrasp_qpos": bench_wrist_qpos(r.hand, r.pregrasp_qpos),
                    "grasp_qpos": bench_wrist_qpos(r.hand, r.grasp_qpos),
                    "squeeze_qpos": bench_wrist_qpos(r.hand, r.squeeze_qpos), "wrist_frame": _wrist_frame(r.hand),
                    "hand": r.hand, "grasp_id": r.grasp_id, "feix_id": r.feix_id, "success": success.get(r.grasp_id)}
            np.save(folder / f"{_safe(r.grasp_id)}.npy", data, allow_pickle=True)
    else:
        from ..plugins import registry

        for name in objects:
            obj = _write_object(store, name, out / "meshdata" / _safe(name) / "_object")
            stored_scale[name] = float(obj["asset"].scale)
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
                entries.append({"scale": obj_scale(r), "qpos": {k: float(v) for k, v in qpos.items()},
                                "grasp_id": r.grasp_id, "feix_id": r.feix_id, "success": success.get(r.grasp_id)})
            np.save(out / "dataset" / f"{_safe(name)}.npy", np.array(entries, dtype=object), allow_pickle=True)
    return {"format": fmt, "out": str(out), "grasps": len(records), "objects": len(objects)}
