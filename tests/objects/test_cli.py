"""``omnidex objects ...`` driven in-process with typer's CliRunner."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.plugins import reset_registry


@pytest.fixture(autouse=True)
def _fresh_registry():
    reset_registry(None)
    yield
    reset_registry(None)


runner = CliRunner()


def _ok(args):
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    return res


def test_list_json():
    data = json.loads(_ok(["objects", "list", "--json"]).stdout)
    objs = {o["name"]: o for o in data["objects"]}
    assert data["schema"] == 1 and len(objs) >= 16
    mug = objs["mug_000"]
    assert mug["source"] == "builtin" and mug["category"] == "mug" and mug["watertight"] is True
    assert [p["name"] for p in mug["parts"]] == ["body", "handle"] and len(mug["size_m"]) == 3
    assert "kettle_000" in _ok(["objects", "list"]).stdout


def test_show_json_builtin_without_convex():
    data = json.loads(_ok(["objects", "show", "kettle_000", "--json", "--no-convex"]).stdout)
    assert data["name"] == "kettle_000" and data["convex_pieces"] is None
    parts = {p["name"]: p for p in data["parts"]}
    assert parts["spout"]["affordance"] == "Pour" and parts["spout"]["area_m2"] > 0
    assert 0.6 < data["mass_kg"] < 1.6 and np.array(data["bounds_m"]).shape == (2, 3)


def test_import_show_render_pointcloud(tmp_path, make_two_box):
    a = make_two_box()
    mesh_path = tmp_path / "tiny.stl"
    a.mesh.export(mesh_path)
    labels = tmp_path / "tiny.json"
    labels.write_text(json.dumps({"face_labels": a.face_labels.tolist(), "parts": ["body", "handle"]}))
    res = _ok(["objects", "import", str(mesh_path), "--name", "tiny_001", "--labels", str(labels),
               "-a", "handle=HandleGrasp", "-a", "body=WrapGrasp", "--json"])
    imported = json.loads(res.stdout)
    assert imported["name"] == "tiny_001" and (tmp_path / "objects" / "tiny_001" / "object.json").is_file()
    # show: convex decomposition of the tiny mesh, then a cache hit
    first = json.loads(_ok(["objects", "show", "tiny_001", "--json"]).stdout)
    assert first["convex_pieces"] >= 1 and first["convex_cached"] is False
    assert [p["affordance"] for p in first["parts"]] == ["WrapGrasp", "HandleGrasp"]
    second = json.loads(_ok(["objects", "show", "tiny_001", "--json"]).stdout)
    assert second["convex_cached"] is True and second["convex_pieces"] == first["convex_pieces"]
    assert "tiny_001" in {o["name"] for o in json.loads(_ok(["objects", "list", "--json", "--source", "mesh_dir"]).stdout)["objects"]}
    # render: a PNG with the two part colours
    from PIL import Image

    from omnidex_core.objects.render import part_colour

    png = tmp_path / "tiny.png"
    _ok(["objects", "render", "tiny_001", "--out", str(png), "--size", "160"])
    img = np.asarray(Image.open(png).convert("RGB")).reshape(-1, 3).astype(int)
    for label in (0, 1):  # shaded colours are multiples of the part colour
        c = part_colour(label).astype(float)
        ratio = img / c
        assert (np.ptp(ratio, axis=1) < 0.03).sum() > 50
    # point cloud
    ply = tmp_path / "tiny.ply"
    data = json.loads(_ok(["objects", "pointcloud", "tiny_001", "--views", "2", "--points", "500", "--out", str(ply),
                           "--json"]).stdout)
    assert data["points"] == 500 and len(data["camera_positions"]) == 2 and ply.is_file()
    assert b"element vertex 500" in ply.read_bytes()[:300]


def test_import_error_is_one_line(tmp_path, make_box_mesh):
    p = tmp_path / "huge.obj"
    make_box_mesh(80.0).export(p)
    res = runner.invoke(app, ["objects", "import", str(p), "--name", "huge"])
    assert res.exit_code == 2
    assert "huge.obj" in res.output and "--scale 0.001" in res.output and "Traceback" not in res.output


def test_import_refuses_builtin_name(tmp_path, make_box_mesh):
    p = tmp_path / "cube.obj"
    make_box_mesh().export(p)
    res = runner.invoke(app, ["objects", "import", str(p), "--name", "mug_005"])
    assert res.exit_code == 2 and "taken by the 'builtin' object source" in res.output


def test_unknown_object():
    res = runner.invoke(app, ["objects", "show", "nothing_000", "--no-convex"])
    assert res.exit_code == 2 and "no object 'nothing_000'" in res.output
