"""Importing user meshes: round trip through mesh_dir, label sources, and each bad-input error."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import trimesh

from omnidex_core.objects.errors import ObjectError, ObjectImportError
from omnidex_core.objects.importer import ObjectImportWarning, import_mesh



pytestmark = pytest.mark.filterwarnings("ignore::omnidex_core.objects.importer.ObjectImportWarning")


def _write(mesh, path):
    mesh.export(path)
    return path


def _source(tmp_path):
    from omnidex_plugins.objects.mesh_dir.source import MeshDirSource

    return MeshDirSource(tmp_path / "objects")


def test_round_trip_with_json_labels(tmp_path, make_two_box, make_box_mesh):
    src_asset = make_two_box()
    obj = _write(src_asset.mesh, tmp_path / "tiny.obj")
    labels = tmp_path / "tiny_labels.json"
    labels.write_text(json.dumps({"face_labels": src_asset.face_labels.tolist(),
                                  "parts": {"body": "WrapGrasp", "handle": "HandleGrasp"}}))
    a = import_mesh(obj, "tiny_001", labels=labels, mass=0.2)
    assert a.part_names == ["body", "handle"] and [p.affordance.value for p in a.parts] == ["WrapGrasp", "HandleGrasp"]
    for k, v in src_asset.part_areas().items():
        assert np.isclose(a.part_areas()[k], v, rtol=1e-6)
    assert a.is_watertight and a.mass == 0.2
    src = _source(tmp_path)
    folder = src.add(a)
    assert src.names() == ["tiny_001"] and (folder / "object.json").is_file()
    b = src.load("tiny_001")
    assert b.content_hash == a.content_hash and b.part_names == a.part_names
    with pytest.raises(ObjectError, match="already exists"):
        src.add(a)
    src.add(a, overwrite=True)
    assert not [p for p in (tmp_path / "objects").iterdir() if p.name.startswith(".")]  # no temp leftovers


@pytest.mark.parametrize("fmt", ["stl", "ply", "glb"])
def test_formats_and_npy_txt_labels(tmp_path, fmt, make_two_box, make_box_mesh):
    src_asset = make_two_box()
    path = _write(src_asset.mesh, tmp_path / f"tiny.{fmt}")
    npy = tmp_path / "labels.npy"
    np.save(npy, src_asset.face_labels)
    a = import_mesh(path, "t1", labels=npy, affordances={"part_1": "HandleGrasp", "part_0": "WrapGrasp"})
    assert a.part_names == ["part_0", "part_1"] and a.parts[1].affordance.value == "HandleGrasp"
    assert np.isclose(a.part_areas()["part_1"], src_asset.part_areas()["handle"], rtol=1e-5)
    txt = tmp_path / "labels.txt"
    txt.write_text("\n".join(src_asset.part_names[i] for i in src_asset.face_labels))
    b = import_mesh(path, "t2", labels=txt, affordances={"handle": "HandleGrasp"})
    assert b.part_names == ["body", "handle"]


def test_no_labels_gives_one_part_with_warning(tmp_path, make_two_box, make_box_mesh):
    path = _write(make_box_mesh(), tmp_path / "cube.stl")
    with pytest.warns(ObjectImportWarning, match="cube.stl: no part labels"):
        a = import_mesh(path, "cube")
    assert a.part_names == ["body"] and a.parts[0].affordance.value == "None"
    assert np.isclose(a.density, 500.0)


def test_parts_folder_is_united_with_labels_by_source(tmp_path, make_two_box, make_box_mesh):
    pdir = tmp_path / "parts"
    pdir.mkdir()
    body = trimesh.creation.box((0.05, 0.05, 0.05))
    handle = trimesh.creation.box((0.03, 0.015, 0.015))
    handle.apply_translation((0.035, 0, 0))
    body.export(pdir / "body.stl")
    handle.export(pdir / "handle.obj")
    (pdir / "affordances.json").write_text(json.dumps({"body": "WrapGrasp", "handle": "HandleGrasp"}))
    a = import_mesh(pdir, "united")
    assert a.is_watertight and a.part_names == ["body", "handle"]
    # the handle's visible area: 4 long sides (2.5 cm out of the body) + end cap
    expected = 4 * (0.025 * 0.015) + 0.015 * 0.015
    assert np.isclose(a.part_areas()["handle"], expected, rtol=1e-5)
    # whole mesh + parts folder: faces take the nearest part's label
    whole = _write(a.mesh, tmp_path / "whole.ply")
    b = import_mesh(whole, "whole", parts_dir=pdir)
    assert np.isclose(b.part_areas()["handle"], expected, rtol=1e-5)


def test_error_not_watertight(tmp_path, make_two_box, make_box_mesh):
    m = make_box_mesh()
    side = np.nonzero(np.abs(m.face_normals[:, 0] - 1) < 1e-9)[0]
    top = np.nonzero(np.abs(m.face_normals[:, 2] - 1) < 1e-9)[0]
    keep = np.setdiff1d(np.arange(len(m.faces)), np.concatenate([side, top]))  # a big bent hole
    path = _write(trimesh.Trimesh(m.vertices, m.faces[keep], process=False), tmp_path / "open_box.obj")
    with pytest.raises(ObjectImportError, match=r"open_box\.obj: mesh is not watertight \(\d+ open edge"):
        import_mesh(path, "open")
    # a single missing triangle is repaired (with a warning)
    path2 = _write(trimesh.Trimesh(m.vertices, m.faces[1:], process=False), tmp_path / "one_hole.obj")
    with pytest.warns(ObjectImportWarning, match="filled 1 hole"):
        a = import_mesh(path2, "fixed")
    assert a.is_watertight


def test_error_millimetres(tmp_path, make_two_box, make_box_mesh):
    path = _write(make_box_mesh(50.0), tmp_path / "mm_cube.stl")  # 50 "m" = 50 mm cube
    with pytest.raises(ObjectImportError, match=r"mm_cube\.stl: largest extent is 50 m.*millimetres; pass --scale 0.001"):
        import_mesh(path, "mm")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ObjectImportWarning)
        a = import_mesh(path, "mm", scale=0.001)
    assert np.isclose(a.extents.max(), 0.05)


def test_error_degenerate_faces(tmp_path, make_two_box, make_box_mesh):
    m = make_box_mesh()
    faces = np.vstack([m.faces, [[0, 0, 1]], [[2, 3, 3]]])
    path = _write(trimesh.Trimesh(m.vertices, faces, process=False), tmp_path / "degen.ply")
    with pytest.raises(ObjectImportError, match=r"degen\.ply: 2 degenerate \(zero-area\) face\(s\) \(faces 12, 13\).*--repair"):
        import_mesh(path, "degen")
    labels = tmp_path / "l.npy"
    np.save(labels, np.r_[np.zeros(6, int), np.ones(6, int), [1, 1]])
    with pytest.warns(ObjectImportWarning, match="dropped 2 degenerate"):
        a = import_mesh(path, "degen", labels=labels, repair=True)
    assert len(a.faces) == 12 and a.is_watertight


def test_error_label_count(tmp_path, make_two_box, make_box_mesh):
    path = _write(make_box_mesh(), tmp_path / "cube.obj")
    labels = tmp_path / "bad_labels.json"
    labels.write_text(json.dumps([0] * 11))
    with pytest.raises(ObjectImportError, match=r"bad_labels\.json: 11 labels for 12 faces of .*cube\.obj"):
        import_mesh(path, "c", labels=labels)


def test_error_messages_for_other_bad_input(tmp_path, make_two_box, make_box_mesh):
    with pytest.raises(ObjectImportError, match=r"nope\.obj: no such file"):
        import_mesh(tmp_path / "nope.obj", "x")
    bad = tmp_path / "cube.fbx"
    bad.write_text("x")
    with pytest.raises(ObjectImportError, match=r"cube\.fbx: unsupported mesh format '\.fbx'; supported: \.obj"):
        import_mesh(bad, "x")
    path = _write(make_box_mesh(), tmp_path / "cube.obj")
    with pytest.raises(ObjectError, match="unknown affordance 'Grab'; valid: HandleGrasp"):
        import_mesh(path, "x", affordances={"body": "Grab"})
    with pytest.raises(ObjectImportError, match="unknown part"):
        import_mesh(path, "x", affordances={"spout": "Pour"})
    with pytest.raises(ObjectError, match="object name 'bad name' is not valid"):
        import_mesh(path, "bad name")
