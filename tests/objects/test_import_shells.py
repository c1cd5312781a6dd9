"""Importing meshes made of several closed shells (convex-hull sets such as V-HACD's output), badly sized meshes
and meshes whose origin is far off: the shells become one solid whose signed distance is negative inside the union
and whose part labels survive; the size and origin problems are said in a warning; an open mesh's error says what
to do."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import torch
import trimesh

from omnidex_core.objects.errors import ObjectImportError
from omnidex_core.objects.importer import ObjectImportWarning, import_mesh, widest_hand_opening

# Three overlapping boxes (extents, centre), each its own closed shell, like a convex-hull decomposition.
BOXES = [((0.08, 0.04, 0.04), (0.0, 0.0, 0.0)),
         ((0.04, 0.08, 0.04), (0.01, 0.01, 0.005)),
         ((0.03, 0.03, 0.07), (-0.015, 0.0, 0.01))]


def _shell_mesh(boxes=BOXES) -> trimesh.Trimesh:
    shells = []
    for ext, c in boxes:
        b = trimesh.creation.box(ext)
        b.apply_translation(c)
        shells.append(b)
    return trimesh.util.concatenate(shells)


def _depth_in_union(points: np.ndarray, boxes=BOXES) -> np.ndarray:
    """Exact for points inside (how deep in the deepest box, a lower bound of the depth in the union); > 0 inside."""
    return np.max([np.min(np.array(ext) / 2 - np.abs(points - np.array(c)), axis=1) for ext, c in boxes], axis=0)


def _import(path, name, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        asset = import_mesh(path, name, **kw)
    return asset, [str(w.message) for w in caught if issubclass(w.category, ObjectImportWarning)]


def test_overlapping_shells_are_united_and_inside_is_negative(tmp_path):
    path = tmp_path / "hulls.obj"
    _shell_mesh().export(path)
    asset, msgs = _import(path, "hulls")
    assert any("3 closed shells merged into one solid" in m for m in msgs), msgs
    m = asset.mesh
    assert m.is_watertight and m.body_count == 1
    union = trimesh.boolean.union([trimesh.creation.box(e).apply_translation(c) for e, c in BOXES],
                                  engine="manifold")
    assert np.isclose(asset.volume, union.volume, rtol=1e-6)  # not the shells' summed volume
    pts = np.random.default_rng(0).uniform(-0.05, 0.05, (6000, 3))
    depth = _depth_in_union(pts)
    inside = pts[depth > 0.003]
    assert len(inside) > 500
    d = asset.sdf(resolution=48).distance(torch.as_tensor(inside, dtype=torch.float32)).numpy()
    assert (d < 0).all(), f"{(d >= 0).mean():.1%} of the points 3 mm inside the union have a positive distance"
    far = pts[~union.contains(pts)]
    far = far[trimesh.proximity.closest_point(union, far)[1] > 0.003]
    assert (asset.sdf(resolution=48).distance(torch.as_tensor(far, dtype=torch.float32)).numpy() > 0).all()


def test_shell_part_labels_survive_the_union(tmp_path):
    mesh = _shell_mesh()
    path = tmp_path / "hulls.obj"
    mesh.export(path)
    labels = tmp_path / "labels.json"
    per_face = ["body"] * 12 + ["body"] * 12 + ["handle"] * 12  # trimesh boxes have 12 faces, in shell order
    labels.write_text(json.dumps({"face_labels": per_face, "parts": {"body": "WrapGrasp", "handle": "HandleGrasp"}}))
    asset, _ = _import(path, "hulls_labelled", labels=labels)
    assert asset.part_names == ["body", "handle"]
    # the handle's faces are those on the third box's surface outside the others, and only those
    handle = asset.part_mesh("handle")
    ext, c = BOXES[2]
    on_box = np.min(np.abs(np.abs(handle.triangles_center - np.array(c)) - np.array(ext) / 2), axis=1) < 1e-6
    assert on_box.all()
    assert handle.area > 0.003
    body_centres = asset.part_mesh("body").triangles_center
    inside_third = np.all(np.abs(body_centres - np.array(c)) < np.array(ext) / 2 - 1e-6, axis=1)
    assert not inside_third.any()


def test_inside_out_inner_shell_is_a_cavity(tmp_path):
    outer = trimesh.creation.box((0.06, 0.06, 0.06))
    inner = trimesh.creation.box((0.03, 0.03, 0.03))
    inner.invert()  # a hollow box: the inner wall faces inwards
    path = tmp_path / "hollow.obj"
    trimesh.util.concatenate([outer, inner]).export(path)
    asset, msgs = _import(path, "hollow")
    assert np.isclose(asset.volume, 0.06 ** 3 - 0.03 ** 3, rtol=1e-6)
    d = asset.sdf(resolution=48).distance(torch.tensor([[0.0, 0.0, 0.0], [0.0225, 0.0, 0.0]])).numpy()
    assert d[0] > 0.01 and d[1] < 0  # the cavity's centre is outside the solid, the wall inside


def test_a_single_shell_is_imported_as_it_is(tmp_path):
    box = trimesh.creation.box((0.05, 0.05, 0.05))
    path = tmp_path / "box.obj"
    box.export(path)
    asset, msgs = _import(path, "box")
    assert not any("shells" in m for m in msgs)
    assert len(asset.faces) == 12 and np.isclose(asset.volume, 0.05 ** 3)


def test_human_sized_object_warns_and_names_the_units(tmp_path):
    box = trimesh.creation.box((1.2, 0.9, 0.8))  # a 12 x 9 x 8 cm box written in decimetres-as-metres
    path = tmp_path / "big.obj"
    box.export(path)
    opening = widest_hand_opening()
    assert opening is not None and 0.05 < opening[0] < 0.8
    _, msgs = _import(path, "big")
    assert any("no hand can close around it" in m and "--scale" in m for m in msgs), msgs
    _, msgs = _import(path, "big_scaled", scale=0.1)
    assert not any("no hand can close" in m for m in msgs), msgs
    # a long thin object is graspable: no warning
    rod = trimesh.creation.cylinder(radius=0.015, height=1.5)
    rod.export(tmp_path / "rod.obj")
    _, msgs = _import(tmp_path / "rod.obj", "rod")
    assert not any("no hand can close" in m for m in msgs), msgs


def test_far_origin_warns_and_center_moves_it(tmp_path):
    box = trimesh.creation.box((0.05, 0.05, 0.05))
    box.apply_translation([0.4, 0.0, 0.3])
    path = tmp_path / "off.obj"
    box.export(path)
    asset, msgs = _import(path, "off")
    assert any("--center" in m for m in msgs), msgs
    assert np.allclose(asset.bounds.mean(0), [0.4, 0.0, 0.3])
    centred, msgs = _import(path, "off_c", center=True)
    assert not any("--center" in m for m in msgs)
    assert np.allclose(centred.bounds.mean(0), 0.0, atol=1e-9)
    assert np.allclose(centred.params["center_offset"], [-0.4, 0.0, -0.3])
    assert np.isclose(centred.volume, asset.volume)


def test_open_tube_error_says_what_to_do(tmp_path):
    tube = trimesh.creation.annulus(r_min=0.01, r_max=0.015, height=0.05)
    keep = np.abs(tube.face_normals[:, 2]) < 0.5  # drop the end caps: an open tube, like a mug's handle
    open_tube = trimesh.Trimesh(tube.vertices, tube.faces[keep])
    path = tmp_path / "tube.obj"
    open_tube.export(path)
    with pytest.raises(ObjectImportError) as e:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import_mesh(path, "tube")
    msg = str(e.value)
    assert "not watertight" in msg and "open edge" in msg and "--parts" in msg and "Fill" in msg


def test_separate_shells_stay_separate_solids(tmp_path):
    a, b = trimesh.creation.box((0.03, 0.03, 0.03)), trimesh.creation.box((0.03, 0.03, 0.03))
    b.apply_translation([0.05, 0.0, 0.0])
    path = tmp_path / "two.obj"
    trimesh.util.concatenate([a, b]).export(path)
    asset, msgs = _import(path, "two")
    assert any("2 separate solids" in m for m in msgs) and not any("merged" in m for m in msgs), msgs
    assert np.isclose(asset.volume, 2 * 0.03 ** 3) and asset.mesh.body_count == 2


@pytest.mark.parametrize("file", ["duck_vhacd.obj", "teddy2_VHACD_CHs.obj"])
def test_pybullet_convex_hull_sets_import_with_the_right_sign(tmp_path, file):
    """Public V-HACD outputs (pybullet_data: the duck's 5 shells, the teddy's 15), imported at 10-20 cm."""
    pybullet_data = pytest.importorskip("pybullet_data")
    from pathlib import Path

    path = Path(pybullet_data.getDataPath()) / file
    raw = trimesh.load(path, force="mesh", process=False)
    shells = raw.split(only_watertight=False)
    scale = 0.15 / float(raw.extents.max())
    asset, msgs = _import(path, file.split(".")[0].lower(), scale=scale)
    assert any("closed shells merged" in m for m in msgs), msgs
    pts = np.random.default_rng(1).uniform(asset.bounds[0], asset.bounds[1], (3000, 3))
    inside = np.zeros(len(pts), bool)
    for s in shells:
        s.merge_vertices()
        s.apply_scale(scale)
        inside |= s.contains(pts)
    depth = trimesh.proximity.closest_point(asset.mesh, pts)[1]
    deep = pts[inside & (depth > 0.003)]
    assert len(deep) > 100
    d = asset.sdf(resolution=48).distance(torch.as_tensor(deep, dtype=torch.float32)).numpy()
    assert (d < 0).all(), f"{(d >= 0).mean():.1%} of the points 3 mm inside the shells have a positive distance"
