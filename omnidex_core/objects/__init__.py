"""Objects with functional affordance: assets, sources, SDF, convex pieces, partial point clouds, import.

Heavy libraries (trimesh, torch, coacd, manifold3d) are imported when used, not here.
"""

from __future__ import annotations

from .affordance import Affordance, parse_affordance
from .asset import ObjectAsset, PartInfo, SurfaceSample
from .errors import ObjectError, ObjectImportError, ObjectNotFoundError
from .source import ObjectSource, find_object

__all__ = [
    "Affordance", "parse_affordance", "ObjectAsset", "PartInfo", "SurfaceSample", "ObjectError",
    "ObjectImportError", "ObjectNotFoundError", "ObjectSource", "find_object", "object_source",
    # lazily imported (see __getattr__)
    "SDFGrid", "SDFQuery", "CoacdParams", "ConvexDecomposition", "decompose_convex", "PartialPointCloud",
    "partial_point_cloud", "write_ply", "import_mesh", "render_parts", "save_png", "PartBuilder",
]

_LAZY = {
    "SDFGrid": ".sdf", "SDFQuery": ".sdf", "CoacdParams": ".convex", "ConvexDecomposition": ".convex",
    "decompose_convex": ".convex", "PartialPointCloud": ".pointcloud", "partial_point_cloud": ".pointcloud",
    "write_ply": ".pointcloud", "import_mesh": ".importer", "render_parts": ".render", "save_png": ".render",
    "PartBuilder": ".compose",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def object_source(name: str = "builtin", **kwargs) -> ObjectSource:
    """The object source plugin ``name`` from the plugin registry (``registry().create("objects", name)``)."""
    from ..plugins import registry

    return registry().create("objects", name, **kwargs)
