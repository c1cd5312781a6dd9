"""The batched torch signed distance to collision primitives against the per-shape numpy reference."""

from __future__ import annotations

import numpy as np
import torch

from omnidex_core.hands.geometry import primitive_table, signed_distance_np, signed_distance_torch
from omnidex_core.hands.urdf import Geom


def _pose(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    T = np.eye(4)
    T[:3, :3] = q * np.sign(np.linalg.det(q))
    T[:3, 3] = rng.uniform(-0.03, 0.03, 3)
    return T


def test_mixed_kinds_in_any_order_match_the_reference():
    # kinds interleaved, the majority kind not first: each column is its own shape's distance
    rng = np.random.default_rng(0)
    shapes = [("cylinder", (0.01, 0.04)), ("box", (0.02, 0.03, 0.01)), ("sphere", (0.012,)), ("box", (0.05, 0.01, 0.02)),
              ("cylinder", (0.006, 0.02)), ("box", (0.01, 0.01, 0.04)), ("sphere", (0.02,))]
    geoms = [Geom(k, p, _pose(rng)) for k, p in shapes]
    _, Tinv, kind, params = primitive_table([tuple(geoms)])
    pts = rng.uniform(-0.06, 0.06, size=(2, 500, 3))
    T = torch.tensor(Tinv, dtype=torch.float64)[None].expand(2, -1, -1, -1)
    d = signed_distance_torch(torch.tensor(pts), T, torch.tensor(kind), torch.tensor(params))
    assert d.shape == (2, 500, len(shapes))
    ref = np.stack([np.stack([signed_distance_np([g], p) for g in geoms], -1) for p in pts])
    np.testing.assert_allclose(d.numpy(), ref, atol=2e-6)  # sqrt(1e-12) inside: the gradient-safe epsilon
    assert (d < 0).any() and (d > 0).any()
