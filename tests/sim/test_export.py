"""Export round trip: the files load and carry the benchmark's keys and shapes."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from omnidex_core.cli.main import app

runner = CliRunner()


def test_mujoco_bench_export(dataset, leap, tmp_path):
    out = tmp_path / "bench"
    result = runner.invoke(app, ["export", str(dataset.root), str(out), "--format", "mujoco-bench", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["grasps"] == 3
    files = sorted((out / "graspdata" / "test_cylinder").glob("*.npy"))
    assert len(files) == 3
    d = np.load(files[0], allow_pickle=True).item()
    n = 7 + leap.n_dof
    for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
        assert d[key].shape == (n,)
        assert abs(np.linalg.norm(d[key][3:7]) - 1) < 1e-9  # unit quaternion wxyz
    assert d["obj_pose"].tolist() == [0, 0, 0, 1, 0, 0, 0] and d["obj_scale"] == 1.0
    obj = out / d["obj_path"]
    assert sorted(p.name for p in (obj / "urdf" / "meshes").glob("convex_piece_*.obj"))
    info = json.loads((obj / "info" / "simplified.json").read_text())
    assert abs(info["mass"] - 0.1) < 1e-9 and len(info["gravity_center"]) == 3
    assert len(info["obb"]["extents"]) == 3


def test_dexgraspnet_export(dataset, leap, tmp_path):
    out = tmp_path / "dgn"
    result = runner.invoke(app, ["export", str(dataset.root), str(out), "--format", "dexgraspnet"])
    assert result.exit_code == 0, result.output
    entries = np.load(out / "dataset" / "test_cylinder.npy", allow_pickle=True)
    assert len(entries) == 3
    qpos = entries[0]["qpos"]
    assert set(leap.joint_names) <= set(qpos) and {"WRJTx", "WRJRz"} <= set(qpos)
    assert (out / "meshdata" / "test_cylinder" / "coacd" / "decomposed.obj").is_file()


def test_unknown_format_is_an_error(dataset, tmp_path):
    result = runner.invoke(app, ["export", str(dataset.root), str(tmp_path / "x"), "--format", "urdf"])
    assert result.exit_code == 2 and "unknown export format 'urdf'" in result.stderr


def test_dexgraspnet_euler_convention_round_trips():
    from scipy.spatial.transform import Rotation

    from omnidex_core.dataset.export import _euler_sxyz

    for angles in ([0.3, -0.7, 2.0], [-2.5, 1.2, -0.4], [0.0, 0.0, 0.0]):
        R = Rotation.from_euler("xyz", angles).as_matrix()  # static axes x, then y, then z
        assert np.allclose(Rotation.from_euler("xyz", _euler_sxyz(R)).as_matrix(), R, atol=1e-9)
