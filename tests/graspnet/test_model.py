"""The pose codec, diffusers' schedulers round trip, and the denoiser learning a tiny set."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.graspnet.model import GraspDiffusion, ModelConfig, make_scheduler
from omnidex_core.graspnet.pose import PoseCodec
from omnidex_core.plugins import registry


@pytest.fixture(scope="module")
def leap():
    return registry().create("hands", "leap")


def _random_qpos(hand, n, seed=0):
    g = torch.Generator().manual_seed(seed)
    pos = (torch.rand(n, 3, generator=g) - 0.5) * 0.3
    quat = torch.nn.functional.normalize(torch.randn(n, 4, generator=g, dtype=torch.float64), dim=1)
    quat = quat * torch.sign(quat[:, :1])
    q = hand.random_q(n, g).double()
    return torch.cat([pos.double(), quat, q], 1)


def test_codec_round_trip_and_layout(leap):
    codec = PoseCodec(leap)
    assert codec.dim == 12 + 3 * leap.n_dof == 60
    g = _random_qpos(leap, 8)
    sq = g.clone()
    sq[:, 7:] = leap.clamp((g[:, 7:] + 0.05).float()).double()
    pre = _random_qpos(leap, 8, seed=1)
    pre[:, 3:7] = g[:, 3:7]
    centre = torch.randn(8, 3, dtype=torch.float64) * 0.02
    x = codec.encode(pre, g, sq, centre)
    assert x.shape == (8, 60)
    j = x[:, codec.slices["joints"]]
    assert j.min() >= -1 - 1e-9 and j.max() <= 1 + 1e-9  # joints scaled by the hand's limits
    d = codec.decode(x, centre)
    for got, want in zip(d, (pre, g, sq)):
        assert torch.allclose(got[:, :3], want[:, :3], atol=1e-9)
        assert torch.allclose(got[:, 7:], want[:, 7:], atol=1e-9)
        # quaternions up to sign
        assert torch.allclose((got[:, 3:7] * want[:, 3:7]).sum(1).abs(), torch.ones(8, dtype=torch.float64),
                              atol=1e-9)


@pytest.mark.parametrize("prediction", ["epsilon", "sample"])
@pytest.mark.parametrize("sampler", ["ddim", "dpm"])
def test_scheduler_round_trip(sampler, prediction):
    """Noise a pose to the last training step with the DDPM scheduler; a 10-step sampler fed the exact noise (or
    the exact clean pose, for a clean-pose model) comes back to it."""
    cfg = ModelConfig(hand="leap", pose_dim=60, prediction=prediction)
    ddpm = make_scheduler("ddpm", cfg)
    x0 = torch.rand(5, 60, dtype=torch.float64) * 2 - 1
    noise = torch.randn(5, 60, dtype=torch.float64)
    T = cfg.train_timesteps - 1
    xt = ddpm.add_noise(x0, noise, torch.full((5,), T))
    sch = make_scheduler(sampler, cfg)
    sch.set_timesteps(10)
    assert len(sch.timesteps) == 10 and int(sch.timesteps[0]) == T
    ab = ddpm.alphas_cumprod.double()
    x = xt
    for t in sch.timesteps:
        a = ab[int(t)]
        eps = (x - a.sqrt() * x0) / (1 - a).sqrt()  # the exact noise of the current sample
        x = sch.step(eps if prediction == "epsilon" else x0, t, x).prev_sample
    assert torch.allclose(x, x0, atol=1e-4)


def test_tiny_set_overfits():
    torch.manual_seed(0)
    cfg = ModelConfig(hand="leap", pose_dim=12, d_model=64, layers=2, heads=4, pose_tokens=2, p_uncond=0.0,
                      point_encoder_config={"dim": 32, "hidden": 32, "n_tokens": 4})
    model = GraspDiffusion(cfg)
    g = torch.Generator().manual_seed(0)
    x0 = torch.rand(4, 12, generator=g) * 1.6 - 0.8
    pts = torch.randn(4, 128, 3, generator=g) * 0.05
    texts = ["pinch the handle with thumb and index", "wrap the body with the whole hand",
             "press the trigger with the index finger", "lift the lid with three fingers"]
    opt = torch.optim.Adam(model.parameters(), lr=2e-3)
    sch = make_scheduler("ddpm", cfg)
    losses = []
    for step in range(600):
        cond = model.condition(None, texts, point_tokens=model.encode_points(pts))
        loss = model.loss(x0.repeat(4, 1), cond.repeat(1).cat(cond).cat(cond).cat(cond), sch, generator=g)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    assert np.mean(losses[-40:]) < 0.3 * np.mean(losses[:40])
    model.eval()
    with torch.no_grad():
        cond = model.condition(pts, texts).repeat(4)
        out = model.sample(cond, steps=10, guidance=0.0, generator=torch.Generator().manual_seed(1))
    target = x0.repeat_interleave(4, 0)
    err = (out - target).norm(dim=1)
    spread = torch.cdist(x0, x0)[~torch.eye(4, dtype=torch.bool)].min()
    nearest = torch.cdist(out, x0).argmin(1)
    # the samples land on the training pose their instruction was paired with
    assert float((nearest == torch.arange(4).repeat_interleave(4)).float().mean()) >= 0.75, (nearest, err)
    assert float(err.median()) < 0.25 * float(spread), (err, spread)


def test_loss_weights_weigh_the_pose_slices():
    """``loss_weights`` scale each slice's squared error (mean 1 over the vector): with the translation alone the
    loss is the MSE of its three numbers; unknown slices are refused."""
    from pydantic import ValidationError

    torch.manual_seed(0)
    base = dict(hand="leap", pose_dim=60, d_model=32, layers=1, heads=4, pose_tokens=2,
                point_encoder_config={"dim": 16, "hidden": 16, "n_tokens": 2})
    plain = GraspDiffusion(ModelConfig(**base, prediction="sample", loss_weights={}))
    only_t = GraspDiffusion(ModelConfig(**base, prediction="sample", loss_weights={
        "translation": 1.0, "rotation": 0, "joints": 0, "squeeze": 0, "pregrasp": 0, "backoff": 0}))
    only_t.load_state_dict(plain.state_dict())
    w = only_t.cfg.weight_vector()
    assert w is not None and abs(float(w.mean()) - 1) < 1e-6 and torch.count_nonzero(w) == 3
    assert ModelConfig(**base, loss_weights={}).weight_vector() is None  # uniform
    default = ModelConfig(**base).weight_vector()  # graspnet.LOSS_WEIGHTS: the translation weighs most
    assert default is not None and float(default[0]) > float(default[3]) > float(default[9]) > float(default[-1])
    x0 = torch.rand(8, 60) * 2 - 1
    cond = plain.condition(torch.randn(8, 64, 3) * 0.05, ["wrap the mug"] * 8)
    with torch.no_grad():
        sch = make_scheduler("ddpm", plain.cfg)
        full = plain.loss(x0, cond, sch, generator=torch.Generator().manual_seed(3))
        t_only = only_t.loss(x0, cond, sch, generator=torch.Generator().manual_seed(3))
        # the same draw by hand: the clean-pose error on the translation's three numbers
        g = torch.Generator().manual_seed(3)
        t = torch.randint(0, plain.cfg.train_timesteps, (8,), generator=g)
        xt = sch.add_noise(x0, torch.randn(x0.shape, generator=g), t)
        err = (plain(xt, t, cond) - x0) ** 2
    assert torch.allclose(full, err.mean(), atol=1e-6)
    assert torch.allclose(t_only, err[:, :3].mean(), atol=1e-6)
    with pytest.raises(ValidationError, match="unknown pose slice"):
        ModelConfig(**base, loss_weights={"wrist": 2.0})
    from omnidex_core.graspnet.model import parse_loss_weights

    assert parse_loss_weights("translation=10, rotation=4") == {"translation": 10.0, "rotation": 4.0}
    assert parse_loss_weights("uniform") == {}
    for bad, why in (("translation", "NAME=NUMBER"), ("wrist=1", "unknown"), ("joints=-1", ">= 0"),
                     ("translation=0,rotation=0,joints=0,squeeze=0,pregrasp=0,backoff=0", "every slice")):
        with pytest.raises(ValueError, match=why):
            parse_loss_weights(bad)
