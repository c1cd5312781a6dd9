"""Shared, cached objects for the sampler tests (hands and built-in objects load once per process)."""

from __future__ import annotations

import functools

import numpy as np


@functools.lru_cache(maxsize=None)
def hand(name: str):
    from omnidex_core.plugins import registry

    return registry().create("hands", name)


@functools.lru_cache(maxsize=None)
def obj(name: str):
    from omnidex_core.plugins import registry

    return registry().create("objects", "builtin").load(name)


@functools.lru_cache(maxsize=None)
def box_asset(size=(0.06, 0.04, 0.03)):
    """A plain one-part box (centred at the origin), watertight, no SDF needed for DFC/contact tests."""
    import trimesh

    from omnidex_core.objects.asset import ObjectAsset, PartInfo

    m = trimesh.creation.box(extents=size)
    return ObjectAsset(name="test_box", category="box", vertices=m.vertices, faces=m.faces,
                       face_labels=np.zeros(len(m.faces), dtype=np.int64),
                       parts=(PartInfo(name="body", affordance="WrapGrasp"),), mass=0.1)


def region_centres(state, regions, index):
    """(B, 3) centre and (B, 3) unit mean normal of region ``index`` in a HandState."""
    import torch

    r = regions[index]
    c = state.contact_points[:, r.start:r.stop].mean(1)
    n = torch.nn.functional.normalize(state.contact_normals[:, r.start:r.stop].mean(1), dim=-1)
    return c, n
