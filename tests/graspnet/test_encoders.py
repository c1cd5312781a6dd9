"""Encoder plugins: registered through entry points, shapes, gradients, permutation invariance, the text cache."""

from __future__ import annotations

import pytest
import torch

from omnidex_core.graspnet.encoders import PointCloudEncoder, TextEncoder, point_encoder, text_encoder
from omnidex_core.errors import GraspNetError
from omnidex_core.plugins import registry


def _cloud(b=3, n=300, seed=0):
    g = torch.Generator().manual_seed(seed)
    return torch.randn(b, n, 3, generator=g) * torch.tensor([0.04, 0.03, 0.08])


def test_encoders_are_registered_plugins():
    names = registry().names("encoders")
    assert {"pointnet", "pointnet2", "minilm"} <= set(names)
    for e in registry().entries("encoders"):
        if e.name in ("pointnet", "pointnet2", "minilm"):
            assert e.distribution == "omnidex" and e.available


@pytest.mark.parametrize("name", ["pointnet", "pointnet2"])
def test_point_encoder_shapes_gradients_and_permutation_invariance(name):
    torch.manual_seed(0)
    enc = point_encoder(name, dim=32)
    assert isinstance(enc, PointCloudEncoder)
    x = _cloud().requires_grad_(True)
    tok = enc(x)
    assert tok.shape == (3, enc.n_tokens, 32)
    tok.square().sum().backward()
    assert x.grad is not None and torch.isfinite(x.grad).all() and x.grad.abs().sum() > 0
    assert all(p.grad is not None for p in enc.parameters() if p.requires_grad)
    with torch.no_grad():
        perm = torch.randperm(x.shape[1])
        a, b = enc(x.detach()), enc(x.detach()[:, perm])
    assert torch.allclose(a, b, atol=1e-5)
    # a different cloud gives different tokens
    with torch.no_grad():
        assert not torch.allclose(a, enc(_cloud(seed=1)), atol=1e-3)


@pytest.mark.parametrize("bad", [torch.zeros(1, 0, 3), torch.full((1, 10, 3), float("nan")), torch.zeros(1, 10, 2)])
def test_point_encoder_rejects_bad_clouds(bad):
    enc = point_encoder("pointnet")
    with pytest.raises(GraspNetError):
        enc(bad)


def test_fps_and_ball_query():
    from omnidex_plugins.encoders.pointnet2.ops import ball_query, farthest_point_sample

    pts = torch.tensor([[[0.0, 0, 0], [0.001, 0, 0], [1, 0, 0], [0, 1, 0], [0.002, 0, 0]]])
    idx = farthest_point_sample(pts, 3)
    chosen = {int(i) for i in idx[0]}
    assert {2, 3} <= chosen and len(chosen) == 3  # the two far corners are always picked
    b = ball_query(pts, pts[:, [0]], radius=0.0015, k=4)
    assert b.shape == (1, 1, 4)
    assert set(b[0, 0].tolist()) == {0, 1}  # only the points in the ball, the nearest repeated


def test_minilm_tokens_pooled_and_cache():
    enc = text_encoder("minilm")
    assert isinstance(enc, TextEncoder) and enc is text_encoder("minilm")
    texts = ["pinch the mug's handle with thumb and index finger", "wrap the whole hand around the bottle",
             "pinch the mug's handle with thumb and index finger"]
    out = enc.encode(texts)
    assert out.tokens.shape[0] == 3 and out.tokens.shape[2] == enc.dim == 384
    assert out.mask.shape == out.tokens.shape[:2] and out.mask.any(1).all()
    assert out.pooled.shape == (3, 384)
    assert torch.allclose(out.pooled.norm(dim=1), torch.ones(3), atol=1e-4)
    assert torch.equal(out.pooled[0], out.pooled[2])
    sim = out.pooled @ out.pooled.T
    assert sim[0, 1] < 0.9  # different instructions, different vectors
    n = enc.cache_size
    enc.encode(texts[:2])
    assert enc.cache_size == n  # read from the cache
    # similar instructions are closer than unrelated ones
    e = enc.encode(["pinch the handle of the mug", "use two fingers on the mug handle", "the weather is cold"]).pooled
    assert e[0] @ e[1] > e[0] @ e[2]
