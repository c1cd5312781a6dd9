"""Fixtures for the objects tests: caches and the imported-object folder live in tmp dirs."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def _object_dirs(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNIDEX_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("OMNIDEX_OBJECTS", str(tmp_path / "objects"))


@pytest.fixture(scope="session")
def builtin():
    from omnidex_plugins.objects.builtin.source import BuiltinSource

    return BuiltinSource()


@pytest.fixture(scope="session")
def mug(builtin):
    return builtin.load("mug_000")


@pytest.fixture(scope="session")
def mug_sdf(mug, tmp_path_factory):
    from omnidex_core.objects.sdf import SDFGrid

    return SDFGrid.build(mug.mesh, resolution=48, padding=0.02)


def two_box_asset(name: str = "tiny_000"):
    """A 5 cm cube body with a 1.5 cm handle block on +x (two labelled parts), built with manifold."""
    from omnidex_core.objects.asset import ObjectAsset, PartInfo
    from omnidex_core.objects.compose import PartBuilder
    from omnidex_plugins.objects.builtin.shapes import box

    b = PartBuilder().part("body", "WrapGrasp").part("handle", "HandleGrasp")
    b.add("body", box((0.05, 0.05, 0.05), (0, 0, 0.025))).add("handle", box((0.03, 0.015, 0.015), (0.035, 0, 0.025)))
    lm = b.build()
    return ObjectAsset(name=name, category="tiny", vertices=lm.vertices, faces=lm.faces, face_labels=lm.face_labels,
                       parts=tuple(PartInfo(name=n, affordance=a) for n, a in zip(lm.part_names, lm.affordances)),
                       mass=0.1)


@pytest.fixture
def tiny():
    return two_box_asset()


def unit_box_mesh(size: float = 0.05):
    import trimesh

    return trimesh.creation.box((size, size, size))


@pytest.fixture
def make_two_box():
    return two_box_asset


@pytest.fixture
def make_box_mesh():
    return unit_box_mesh
