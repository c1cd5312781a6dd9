"""Built-in procedural object library (object source ``builtin``).

Names are ``<category>_<variant>`` (``mug_000``); the variant index seeds the shape parameters, so a name always
gives the same mesh. ``names()`` lists ``VARIANTS_LISTED`` variants per category; any index loads.
"""

from __future__ import annotations

from omnidex_core.hookspecs import hookimpl


def _make(**kwargs):
    from .source import BuiltinSource

    return BuiltinSource(**kwargs)


@hookimpl
def register_objects(register):
    register("builtin", _make, requires=["manifold3d", "trimesh"], extra="objects",
             description="procedural library: 15 categories of household objects and tools with labelled parts")
