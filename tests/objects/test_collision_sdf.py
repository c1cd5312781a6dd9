"""The object's collision geometry (the union of its convex pieces) and a signed-distance grid of it."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

from omnidex_core.objects.convex import CoacdParams
from omnidex_core.objects.errors import ObjectError


def _bridged(two_box_asset):
    """The two-box object with convex pieces that bridge the notch under its handle (as coacd's pieces bridge a
    cavity): the body's cube and one box spanning the handle down to the floor (not coacd's output, set directly
    so no decomposition runs)."""
    asset = two_box_asset()
    body = trimesh.creation.box((0.05, 0.05, 0.05), trimesh.transformations.translation_matrix((0, 0, 0.025)))
    bridge = trimesh.creation.box((0.03, 0.015, 0.0325), trimesh.transformations.translation_matrix(
        (0.035, 0, 0.01625)))
    asset._memo[("convex", CoacdParams())] = [body, bridge]
    return asset


def test_collision_mesh_is_the_closed_union_of_the_pieces(make_two_box):
    asset = _bridged(make_two_box)
    union = asset.collision_mesh()
    assert union.is_watertight
    # cube + bridge minus their 0.5 cm overlap inside the cube
    expected = 0.05 ** 3 + 0.03 * 0.015 * 0.0325 - 0.005 * 0.015 * 0.0325
    assert union.volume == pytest.approx(expected, rel=1e-6)
    assert union.volume > asset.mesh.volume


def test_collision_sdf_sees_the_bridged_notch_and_the_default_stays_the_mesh(make_two_box):
    asset = _bridged(make_two_box)
    notch = torch.tensor([[0.04, 0.0, 0.005]])  # under the handle: outside the mesh, inside the bridge piece
    face = torch.tensor([[0.0, 0.0, 0.055]])  # 5 mm above the cube's top: the same outside either way
    mesh_sdf = asset.sdf(resolution=32)
    coll = asset.with_sdf_geometry("collision")
    assert coll.sdf_geometry == "collision" and asset.sdf_geometry == "mesh"
    # one copy per geometry, sharing the trimesh (a job asks for it once per unit)
    assert asset.with_sdf_geometry("collision") is coll and coll.mesh is asset.mesh
    coll_sdf = coll.sdf(resolution=32)
    assert float(mesh_sdf.distance(notch)) > 0.005  # the handle's underside is 1.75 cm above the floor
    assert float(coll_sdf.distance(notch)) < -0.003
    assert float(coll_sdf.distance(face)) == pytest.approx(float(mesh_sdf.distance(face)), abs=1e-3)
    # the explicit argument wins over the asset's default; both share one cache
    assert coll.sdf(resolution=32, geometry="mesh") is asset.sdf(resolution=32)
    assert np.allclose(asset.sdf(resolution=32, geometry="collision").values, coll_sdf.values)


def test_unknown_sdf_geometry_names_the_object(tiny):
    asset = tiny
    with pytest.raises(ObjectError, match="tiny_000.*sdf geometry"):
        asset.with_sdf_geometry("hull")
    with pytest.raises(ObjectError, match="tiny_000.*sdf geometry"):
        asset.sdf(geometry="hull")


def test_the_optimisers_object_geometry_follows_the_assets_sdf_geometry(make_two_box):
    from omnidex_core.datagen.optimize import object_geometry

    asset = _bridged(make_two_box)
    notch = torch.tensor([[0.04, 0.0, 0.005]])
    assert float(object_geometry(asset, n_points=64, resolution=32).sdf.distance(notch)) > 0.005
    coll = object_geometry(asset.with_sdf_geometry("collision"), n_points=64, resolution=32)
    assert float(coll.sdf.distance(notch)) < -0.003
    # the surface samples (and their part labels) stay the mesh's
    assert np.allclose(coll.points.numpy(), object_geometry(asset, n_points=64, resolution=32).points.numpy())

