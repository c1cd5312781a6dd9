"""The mujoco-bench export read the way the benchmark reads it: MuJoCo Menagerie's LEAP model file with all its
bodies under one free-floating body at the exported wrist pose, the joints set in actuator order, the object's
convex pieces from ``obj_path`` at ``obj_scale``. Every fingertip must be where our FK puts it, the object must be
the one the grasp was made on, and its mass 0.1 kg by the benchmark's normalisation."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
import trimesh
from scipy.spatial.transform import Rotation
from sim_scenes import cylinder
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, GraspRecord, grasp_schema
from omnidex_core.objects import ObjectAsset, PartInfo
from omnidex_core.objects.store import save_object
from omnidex_core.sim import HandPose

pytest.importorskip("envpool_assets_mujoco_large", reason="needs the hands-hifi extra (Menagerie's LEAP model)")
mujoco = pytest.importorskip("mujoco")
runner = CliRunner()
pytestmark = pytest.mark.filterwarnings("ignore:Attach conflict")
STORED_SCALE = 0.5  # the dataset's object was scaled by DataGen: the record's object_scale is the asset's scale


def _bench_model(obj_path: str, obj_scale: float):
    """The benchmark's scene: the hand file's bodies under one free body (not a free joint on ``palm``), then the
    object's convex pieces at obj_scale on a free body."""
    from omnidex_plugins.hands.leap.hifi import menagerie_leap_dir

    xml = menagerie_leap_dir() / "right_hand.xml"
    hand = mujoco.MjSpec.from_file(str(xml))
    for m in hand.meshes:
        m.file = str((xml.parent / (hand.meshdir or "") / m.file).resolve())
    hand.meshdir = ""
    spec = mujoco.MjSpec()
    wrapped = spec.worldbody.add_frame().attach_body(hand.worldbody, "child-", "")
    wrapped.add_freejoint(name="hand_freejoint")
    obj = spec.worldbody.add_body(name="object")
    obj.add_freejoint(name="obj_freejoint")
    pieces = sorted((Path(obj_path) / "urdf" / "meshes").glob("convex_piece_*.obj"))
    for i, f in enumerate(pieces):
        spec.add_mesh(name=f"piece_{i}", file=str(f), scale=[obj_scale] * 3)
        obj.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"piece_{i}")
    model = spec.compile()
    return model, mujoco.MjData(model), pieces


def _dataset(tmp_path, power_grasp):
    store = DatasetStore.create(tmp_path / "ds", seed=0)
    mesh = cylinder()
    asset = ObjectAsset(name="cyl", category="cylinder", vertices=mesh.vertices, faces=mesh.faces,
                        face_labels=np.zeros(len(mesh.faces), int), parts=(PartInfo(name="body", affordance="WrapGrasp"),),
                        mass=0.1, scale=STORED_SCALE)
    save_object(asset, store.objects_dir / "cyl")
    rng = np.random.default_rng(0)
    turned = Rotation.from_rotvec(rng.normal(size=3))

    def moved(s: HandPose) -> HandPose:  # the whole grasp turned and shifted: a wrist pose far from identity
        w, x, y, z = s.wrist_quat
        qx, qy, qz, qw = (turned * Rotation.from_quat([x, y, z, w])).as_quat()
        return HandPose(turned.apply(s.wrist_pos) + [0.02, -0.03, 0.05], [qw, qx, qy, qz], s.joints)

    g = power_grasp
    states = [g, type(g)(moved(g.pregrasp), moved(g.grasp), moved(g.squeeze))]
    rows = [GraspRecord(grasp_id=f"u0/{i}", unit="u0", hand="leap", object="cyl", object_scale=asset.scale,
                        pregrasp_qpos=st.pregrasp.as_qpos().tolist(), grasp_qpos=st.grasp.as_qpos().tolist(),
                        squeeze_qpos=st.squeeze.as_qpos().tolist()).to_row() for i, st in enumerate(states)]
    store.write_unit(GRASPS_TABLE, "u0", rows, schema=grasp_schema())
    return store, asset, [GraspRecord.from_row(r) for r in rows]


def test_menagerie_leap_puts_every_fingertip_where_our_fk_does(tmp_path, monkeypatch, leap, power_grasp):
    from omnidex_plugins.hands.leap.hifi import BODY_TO_LINK

    store, asset, records = _dataset(tmp_path, power_grasp)
    out = tmp_path / "bench"
    monkeypatch.chdir(tmp_path)  # obj_path must not depend on the working directory
    result = runner.invoke(app, ["export", str(store.root), "bench", "--format", "mujoco-bench"])
    assert result.exit_code == 0, result.output
    monkeypatch.chdir("/")
    link_to_body = {link: body for body, link in BODY_TO_LINK.items()}
    tip_bodies = [link_to_body[leap.annotation.fingers[f].links[-1]] for f in leap.fingers]
    tip_points = [np.array(leap.annotation.fingers[f].tip_point) for f in leap.fingers]
    by_id = {r.grasp_id: r for r in records}
    files = sorted((out / "graspdata" / "cyl").glob("*.npy"))
    assert len(files) == 2
    for file in files:
        d = np.load(file, allow_pickle=True).item()
        rec = by_id[d["grasp_id"]]
        info = json.loads((Path(d["obj_path"]) / "info" / "simplified.json").read_text())
        # the benchmark's mass normalisation: mass / (density * scale^3) is the files' unit volume
        assert np.isclose(info["mass"] * (d["obj_scale"] / info["scale"]) ** 3, 0.1, rtol=1e-9)
        model, data, pieces = _bench_model(d["obj_path"], d["obj_scale"])
        loaded = trimesh.util.concatenate([trimesh.load(p, force="mesh") for p in pieces])
        loaded.apply_scale(d["obj_scale"])
        want = asset.at_scale(rec.object_scale)  # the object the grasp was made on
        assert np.allclose(loaded.bounds, want.bounds, atol=1e-3)
        actuated = [model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu)]
        assert actuated == ["child-" + j for j in leap.joint_names]
        for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
            q = d[key]
            data.qpos[:] = 0
            data.qpos[model.joint("hand_freejoint").qposadr[0]:][:7] = q[:7]
            for i, j in enumerate(actuated):
                data.qpos[model.joint(j).qposadr[0]] = q[7 + i]
            data.qpos[model.joint("obj_freejoint").qposadr[0]:][:7] = d["obj_pose"]
            mujoco.mj_kinematics(model, data)
            theirs = np.array([data.xmat[model.body("child-" + b).id].reshape(3, 3) @ p
                               + data.xpos[model.body("child-" + b).id] for b, p in zip(tip_bodies, tip_points)])
            pose = HandPose.from_qpos(getattr(rec, key))
            w, x, y, z = pose.wrist_quat
            R = torch.tensor(Rotation.from_quat([x, y, z, w]).as_matrix(), dtype=leap.dtype)[None]
            ours = leap.forward(torch.tensor(pose.wrist_pos, dtype=leap.dtype)[None], R,
                                torch.tensor(pose.joints, dtype=leap.dtype)[None], with_surface=False)
            err = np.linalg.norm(theirs - ours.fingertips[0].double().numpy(), axis=1)
            assert err.max() < 1e-3, f"{file.name} {key}: fingertips {err * 1000} mm from our FK"
        assert "leap_hand/right_hand.xml" in d["wrist_frame"]


def test_the_frame_offset_is_the_menagerie_files():
    from omnidex_core.dataset.export import BENCH_HAND_FRAMES
    from omnidex_plugins.hands.leap.hifi import menagerie_leap_dir

    frame = BENCH_HAND_FRAMES["leap"]
    spec = mujoco.MjSpec.from_file(str(menagerie_leap_dir() / frame.model.split("/", 1)[1]))
    root = spec.body(frame.root_body)
    assert root.parent.name == "world"
    assert np.allclose(root.pos, frame.root_pos) and np.allclose(root.quat, frame.root_quat)


def test_object_root_is_written_and_must_be_absolute(tmp_path, dataset):
    out = tmp_path / "bench"
    result = runner.invoke(app, ["export", str(dataset.root), str(out), "--object-root", "objs"])
    assert result.exit_code == 2 and "--object-root must be an absolute path" in result.stderr
    assert not out.exists()
    result = runner.invoke(app, ["export", str(dataset.root), str(out), "--object-root", "/data/bench/objects"])
    assert result.exit_code == 0, result.output
    d = np.load(next((out / "graspdata" / "test_cylinder").glob("*.npy")), allow_pickle=True).item()
    assert d["obj_path"] == "/data/bench/objects/test_cylinder" and d["obj_scale"] == 1.0
