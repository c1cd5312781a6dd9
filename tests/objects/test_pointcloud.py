"""Partial point clouds: on the surface, on the visible side, labelled, seeded."""

from __future__ import annotations

import numpy as np
import pytest

from omnidex_core.objects.pointcloud import partial_point_cloud, write_ply


@pytest.fixture(scope="module")
def kettle(builtin):
    return builtin.load("kettle_000")


def test_points_on_surface_and_visible(kettle):
    import trimesh

    pc = partial_point_cloud(kettle, n_points=1500, n_views=3, seed=0)
    assert pc.points.shape == (1500, 3) and pc.normals.shape == (1500, 3)
    assert set(np.unique(pc.view_ids)) <= {0, 1, 2} and pc.camera_positions.shape == (3, 3)
    closest, dist, tri = trimesh.proximity.closest_point(kettle.mesh, pc.points)
    assert dist.max() < 1e-6
    # visible side: the surface normal faces the camera that saw the point
    to_cam = pc.camera_positions[pc.view_ids] - pc.points
    assert ((pc.normals * to_cam).sum(1) > 0).all()
    # nothing between the camera and the point (first hit)
    d = to_cam / np.linalg.norm(to_cam, axis=1, keepdims=True)
    origins = pc.points + d * 1e-5
    hit = kettle.mesh.ray.intersects_any(origins, d)
    assert hit.mean() < 0.01
    # labels are the part of the face hit
    assert np.array_equal(pc.labels, kettle.face_labels[tri]) or (pc.labels == kettle.face_labels[tri]).mean() > 0.99


def test_single_view_sees_one_side(kettle):
    pc = partial_point_cloud(kettle, n_points=800, n_views=1, seed=5)
    to_cam = pc.camera_positions[0] - kettle.center_mass
    # most points lie on the half of the object facing the camera
    side = (pc.points - kettle.center_mass) @ to_cam
    assert (side > 0).mean() > 0.8 and side.mean() > 0


def test_seeded_and_noise(kettle):
    a = partial_point_cloud(kettle, n_points=500, n_views=2, seed=3)
    b = partial_point_cloud(kettle, n_points=500, n_views=2, seed=3)
    c = partial_point_cloud(kettle, n_points=500, n_views=2, seed=4)
    assert np.array_equal(a.points, b.points) and not np.array_equal(a.points, c.points)
    n = partial_point_cloud(kettle, n_points=500, n_views=2, seed=3, noise_std=0.002)
    assert np.array_equal(n.labels, a.labels)
    off = np.linalg.norm(n.points - a.points, axis=1)
    assert 0.001 < off.mean() < 0.003


def test_every_part_seen_from_many_views(builtin):
    drill = builtin.load("drill_000")
    pc = partial_point_cloud(drill, n_points=4000, n_views=6, seed=0)
    assert set(np.unique(pc.labels)) == set(range(len(drill.parts)))


def test_write_ply(kettle, tmp_path):
    import trimesh

    pc = partial_point_cloud(kettle, n_points=300, seed=0)
    path = write_ply(pc, tmp_path / "pc.ply")
    head = path.read_bytes()[:400].decode("latin1")
    assert "element vertex 300" in head and "property int label" in head
    loaded = trimesh.load(path)
    np.testing.assert_allclose(np.asarray(loaded.vertices), pc.points, atol=1e-6)
