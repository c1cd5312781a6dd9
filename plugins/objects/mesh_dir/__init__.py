"""Object source ``mesh_dir``: objects imported by the user (``omnidex objects import``), one folder each under
``$OMNIDEX_OBJECTS`` (default ``~/.local/share/omnidex/objects``)."""

from __future__ import annotations

from omnidex_core.hookspecs import hookimpl


def _make(**kwargs):
    from .source import MeshDirSource

    return MeshDirSource(**kwargs)


@hookimpl
def register_objects(register):
    register("mesh_dir", _make, requires=["trimesh"], extra="objects",
             description="user-imported meshes with part labels ($OMNIDEX_OBJECTS)")
