"""The built-in procedural library: watertight, labelled parts, plausible sizes and masses, seeded variants."""

from __future__ import annotations

import numpy as np
import pytest

from omnidex_core.objects import Affordance, ObjectAsset

# parts each category must have (the real object's parts), with their affordance
EXPECTED_PARTS = {
    "mug": {"body": "WrapGrasp", "handle": "HandleGrasp"},
    "cup": {"body": "WrapGrasp", "rim": "Pour"},
    "bowl": {"body": "WrapGrasp", "rim": "Lift"},
    "kettle": {"body": "WrapGrasp", "handle": "HandleGrasp", "spout": "Pour", "lid": "Open"},
    "teapot": {"body": "WrapGrasp", "handle": "HandleGrasp", "spout": "Pour", "lid": "Open"},
    "pan": {"body": "Support", "handle": "HandleGrasp"},
    "bottle": {"body": "WrapGrasp", "cap": "Twist"},
    "spray_bottle": {"body": "WrapGrasp", "trigger": "Press", "nozzle": "Twist"},
    "knife": {"blade": "Cut", "handle": "HandleGrasp"},
    "spatula": {"handle": "HandleGrasp", "head": "Lift"},
    "hammer": {"head": "Hammer", "claw": "Pry", "handle": "HandleGrasp"},
    "screwdriver": {"handle": "Twist", "shaft": "Pry"},
    "marker": {"barrel": "HandleGrasp", "cap": "Pull"},
    "drill": {"body": "WrapGrasp", "handle": "HandleGrasp", "trigger": "Press", "chuck": "Twist",
              "battery": "Support"},
    "box": {"body": "WrapGrasp", "lid": "Open"},
}
# largest extent (m) and mass (kg) ranges a real object of the category has
SIZE = {"marker": (0.10, 0.17), "knife": (0.18, 0.35), "screwdriver": (0.15, 0.30), "spatula": (0.22, 0.36),
        "hammer": (0.22, 0.36), "mug": (0.08, 0.14), "cup": (0.07, 0.13), "bowl": (0.10, 0.20),
        "bottle": (0.17, 0.30), "spray_bottle": (0.17, 0.28), "kettle": (0.20, 0.32), "teapot": (0.15, 0.28),
        "pan": (0.30, 0.50), "drill": (0.18, 0.30), "box": (0.08, 0.28)}
MASS = {"marker": (0.005, 0.03), "knife": (0.05, 0.25), "screwdriver": (0.04, 0.2), "spatula": (0.03, 0.15),
        "hammer": (0.3, 1.0), "mug": (0.2, 0.5), "cup": (0.1, 0.35), "bowl": (0.15, 0.6), "bottle": (0.15, 0.6),
        "spray_bottle": (0.05, 0.25), "kettle": (0.6, 1.6), "teapot": (0.3, 1.0), "pan": (0.5, 1.6),
        "drill": (0.8, 2.0), "box": (0.05, 0.6)}

NAMES = [f"{c}_{i:03d}" for c in sorted(EXPECTED_PARTS) for i in range(2)]


def test_catalogue_size(builtin):
    names = builtin.names()
    assert len(names) >= 16
    assert len({n.rsplit("_", 1)[0] for n in names}) >= 10
    assert set(builtin.categories()) == set(EXPECTED_PARTS)
    assert sorted(names) == sorted(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_builtin_object(builtin, name):
    a = builtin.load(name)
    assert isinstance(a, ObjectAsset) and a.name == name
    assert a.is_watertight and a.volume > 0
    assert a.mesh.is_winding_consistent
    # advertised parts, with affordances, each with surface
    expected = EXPECTED_PARTS[a.category]
    assert {p.name: p.affordance.value for p in a.parts} == expected
    assert all(isinstance(p.affordance, Affordance) for p in a.parts)
    assert all(area > 1e-5 for area in a.part_areas().values()), a.part_areas()  # > 0.1 cm^2
    # real-world size and mass (metres, kilograms); resting on z = 0, centred in x/y
    lo, hi = SIZE[a.category]
    assert lo <= a.extents.max() <= hi
    mlo, mhi = MASS[a.category]
    assert mlo <= a.mass <= mhi
    assert 50 <= a.density <= 9000
    assert abs(a.bounds[0, 2]) < 1e-9
    np.testing.assert_allclose((a.bounds[0, :2] + a.bounds[1, :2]) / 2, 0, atol=1e-9)


def test_span_small_to_large(builtin):
    sizes = {n: builtin.load(n).extents.max() for n in builtin.names()}
    assert min(sizes.values()) < 0.15  # pen-sized
    assert max(sizes.values()) > 0.35  # pan


def test_variants_differ_and_seeds_reproduce(builtin):
    from omnidex_plugins.objects.builtin.source import build_object

    a, b = builtin.load("kettle_000"), builtin.load("kettle_001")
    assert a.content_hash != b.content_hash and a.params != b.params
    build_object.cache_clear()
    again = builtin.load("kettle_000")
    assert again is not a and again.content_hash == a.content_hash
    # any variant index loads (seeded), beyond the listed ones
    c = builtin.load("mug_017")
    assert c.content_hash != builtin.load("mug_000").content_hash and c.is_watertight


def test_unknown_name_lists_choices(builtin):
    from omnidex_core.objects import ObjectNotFoundError

    with pytest.raises(ObjectNotFoundError, match="no object 'teacup_000'.*available: bottle_000"):
        builtin.load("teacup_000")


def test_labels_correct_at_seams(mug):
    """Faces labelled handle lie on the handle tube outside the body; body faces stay on the body's cylinder."""
    r_body = mug.params["radius"]
    c = mug.mesh.triangles_center
    radial = np.linalg.norm(c[:, :2], axis=1)
    body, handle = mug.part_face_mask("body"), mug.part_face_mask("handle")
    # bounding box is centred in x/y, so the body axis sits at x = -(extent_x - 2 r)/2
    axis_x = mug.bounds[0, 0] + r_body
    radial = np.hypot(c[:, 0] - axis_x, c[:, 1])
    assert radial[body].max() <= r_body + 1e-6
    assert radial[handle].min() >= r_body - mug.params["wall"] - 1e-6
    # every vertex of a handle face lies outside the body's outer radius minus the wall (no handle faces inside)
    v = mug.vertices[mug.faces[handle]].reshape(-1, 3)
    assert (np.hypot(v[:, 0] - axis_x, v[:, 1]) >= r_body - mug.params["wall"] - 1e-6).all()


def test_registry_creates_builtin():
    from omnidex_core.plugins import registry

    src = registry().create("objects", "builtin")
    assert src.has("mug_000") and src.load("mug_000").category == "mug"


def test_surface_sampling_on_part(mug):
    s = mug.sample_surface(500, seed=1, part="handle")
    assert (s.labels == mug.part_index("handle")).all()
    assert s.points.shape == (500, 3) and np.allclose(np.linalg.norm(s.normals, axis=1), 1)
    assert np.array_equal(mug.sample_surface(50, seed=3).points, mug.sample_surface(50, seed=3).points)


def test_scaled_keeps_density(mug):
    big = mug.scaled(2.0)
    assert big.scale == 2.0 and np.isclose(big.density, mug.density) and np.isclose(big.mass, 8 * mug.mass)


def test_crease_points_follow_sharp_convex_edges_only():
    import trimesh

    from omnidex_core.objects.asset import ObjectAsset, PartInfo

    def asset(mesh):
        return ObjectAsset(name="t", category="t", vertices=mesh.vertices, faces=mesh.faces,
                           face_labels=np.zeros(len(mesh.faces), dtype=np.int64),
                           parts=(PartInfo(name="body", affordance="WrapGrasp"),), mass=0.1, source="test")

    box = asset(trimesh.creation.box(extents=(0.04, 0.05, 0.06)))
    c = box.crease_points(spacing=0.001)
    on_edge = (np.abs(np.abs(c) - [0.02, 0.025, 0.03]) < 1e-9).sum(1)
    assert (on_edge >= 2).all()  # on two faces at once: an edge of the box
    assert len(c) >= 4 * (40 + 50 + 60) - 8  # the 12 edges at 1 mm spacing (corners shared)
    # a finely tessellated sphere has no crease; a cylinder's two rims are creases, its side is not
    assert len(asset(trimesh.creation.icosphere(subdivisions=3, radius=0.03)).crease_points()) == 0
    cyl = asset(trimesh.creation.cylinder(radius=0.02, height=0.05, sections=64)).crease_points()
    assert np.allclose(np.abs(cyl[:, 2]), 0.025) and np.allclose(np.linalg.norm(cyl[:, :2], axis=1), 0.02, atol=2e-4)
