"""Edge and corner samples of a link's collision geometry (``SurfaceSamples.edge_spacing``)."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
import torch

from omnidex_core.hands.errors import AnnotationError
from omnidex_core.hands.geometry import edge_samples, sample_surface, signed_distance_np
from omnidex_core.hands.urdf import Geom
from omnidex_core.plugins import registry


def _tilted(deg: float) -> np.ndarray:
    a = np.radians(deg)
    T = np.eye(4)
    ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    T[:3, :3] = rx @ ry  # tilted about two axes: one corner is the lowest point
    return T


def test_box_edges_hold_its_corners_at_the_spacing_with_outward_normals():
    g = Geom("box", (0.02, 0.03, 0.01), np.eye(4))
    p, n = edge_samples([g], 0.004)
    h = np.array([0.01, 0.015, 0.005])
    corners = np.array(list(itertools.product(*[(-x, x) for x in h])))
    for c in corners:  # every corner once
        assert (np.linalg.norm(p - c, axis=1) < 1e-12).sum() == 1
    assert np.abs(signed_distance_np([g], p)).max() < 1e-12  # on the surface
    on_faces = np.isclose(np.abs(p), h, atol=1e-12).sum(1)
    assert (on_faces >= 2).all()  # on an edge: two of the box's faces meet there
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    assert (np.einsum("ij,ij->i", n, p) > 0).all()  # outward
    # along the 3 cm edges the samples are at most 4 mm apart
    edge = p[np.isclose(p[:, 0], h[0]) & np.isclose(p[:, 2], h[2])]
    assert np.diff(np.sort(edge[:, 1])).max() <= 0.004 + 1e-12
    assert edge_samples([g], 0.0)[0].shape == (0, 3)  # off


def test_edges_inside_another_primitive_of_the_link_are_dropped():
    a = Geom("box", (0.02, 0.02, 0.02), np.eye(4))
    T = np.eye(4)
    T[:3, 3] = (0.015, 0.005, 0.005)  # a's corner (1, 1, 1) cm lies inside b
    b = Geom("box", (0.02, 0.02, 0.02), T)
    p, _ = edge_samples([a, b], 0.004)
    assert (signed_distance_np([a, b], p) > -1e-9).all()
    assert not (np.abs(p - [0.01, 0.01, 0.01]).max(1) < 1e-12).any()  # a's corner lies inside b


def test_a_corner_pressed_into_a_flat_object_is_seen_by_the_edge_samples_only():
    # a 2 x 3 x 1 cm box (a fingertip's size) tilted so that one corner dips 1 mm below the plane z = 0: the
    # area-spread samples of the hand model leave the deepest point between them, the edge samples contain it
    g = Geom("box", (0.02, 0.03, 0.01), _tilted(20.0))
    corners = np.array(list(itertools.product((-0.01, 0.01), (-0.015, 0.015), (-0.005, 0.005))))
    world = corners @ g.T_link_geom[:3, :3].T
    shift = -world[:, 2].min() - 0.001  # lowest corner at z = -1 mm

    def depth(p):  # deepest point below the plane, the box lowered by ``shift``
        return max(0.0, -float((p[:, 2] + shift).min()))

    area, _ = sample_surface([g], 96, seed=0)
    edges, _ = edge_samples([g], 0.004)
    assert abs(depth(edges) - 0.001) < 1e-9
    assert depth(area) < 0.0005


def test_hand_model_appends_edge_samples_to_the_surface_samples():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hand = registry().create("hands", "leap")
    edged = hand.with_annotation(surface_samples={"edge_spacing": 0.008})
    assert edged.annotation.surface_samples.edge_spacing == 0.008
    assert edged.annotation.surface_samples.default == hand.annotation.surface_samples.default
    q = torch.zeros(1, len(hand.meta.joint_names))
    a = hand.forward(torch.zeros(1, 3), torch.eye(3)[None], q, with_surface=True)
    b = edged.forward(torch.zeros(1, 3), torch.eye(3)[None], q, with_surface=True)
    assert b.surface_points.shape[1] > a.surface_points.shape[1]
    assert (hand.n_surface_samples, edged.n_surface_samples) == (a.surface_points.shape[1], b.surface_points.shape[1])
    # every area-spread sample is kept, on the same link; every sample lies on its own link's surface
    for li in range(len(hand.link_names)):
        pa, pb = a.surface_points[0, a.surface_link == li], b.surface_points[0, b.surface_link == li]
        assert len(pb) >= len(pa)
        torch.testing.assert_close(pb[:len(pa)], pa)
    d = edged.link_signed_distance(b, b.surface_points)[0]
    own = d.gather(1, b.surface_link[:, None])[:, 0]
    assert own.abs().max() < 1e-5


def test_with_annotation_rejects_unknown_sections_and_fields():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hand = registry().create("hands", "leap")
    with pytest.raises(ValueError, match="no section 'surface_sample'"):
        hand.with_annotation(surface_sample={"edge_spacing": 0.004})
    with pytest.raises(ValueError, match="edge_spacnig"):
        hand.with_annotation(surface_samples={"edge_spacnig": 0.004})
    with pytest.raises(AnnotationError, match=r"surface_samples\.links\.no_such_link: link 'no_such_link' is not in"):
        hand.with_annotation(surface_samples={"links": {"no_such_link": 8}})
