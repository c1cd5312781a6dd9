"""OmniDexGraspNet's denoiser: a diffusion transformer over the normalised grasp pose (``pose.PoseCodec``),
conditioned by cross-attention on point-cloud tokens and instruction tokens, with a timestep embedding.

    model = GraspDiffusion(ModelConfig(hand="leap", pose_dim=codec.dim))
    cond = model.condition(points, texts)                 # Condition: tokens (B, T, d), mask, pooled
    loss = model.loss(x0, cond)                           # DDPM noise-prediction loss (diffusers' DDPMScheduler)
    x0 = model.sample(cond, steps=10, guidance=1.0)       # DDIM / DPM-Solver++ with classifier-free guidance

Blocks (DiT-style): the pose is ``pose_tokens`` tokens; each block runs self-attention among them, cross-
attention to the condition tokens (points, then text; padding masked), and an MLP, each behind a pre-norm whose
shift / scale / gate come from the timestep embedding plus the pooled text (adaLN, gates zero at init).
Classifier-free guidance: in training a fraction ``p_uncond`` of the rows replace the text by learned null
tokens; sampling mixes ``eps_uncond + w (eps_text - eps_uncond)``. The empty-text baseline is the null condition.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, NamedTuple

import torch
from pydantic import BaseModel, ConfigDict, Field, field_validator
from torch import nn

from . import GUIDANCE, LOSS_WEIGHTS, SAMPLER_STEPS
from .encoders import PointCloudEncoder, TextEncoder, check_points, point_encoder, text_encoder

__all__ = ["ModelConfig", "Condition", "GraspDiffusion", "make_scheduler", "SAMPLERS", "check_loss_weights",
           "parse_loss_weights"]

SAMPLERS = ("ddim", "dpm")


class ModelConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    hand: str
    pose_dim: int = Field(gt=0)
    d_model: int = 128
    layers: int = 4
    heads: int = 4
    pose_tokens: int = 4
    mlp_ratio: float = 2.0
    point_encoder: str = "pointnet"
    point_encoder_config: dict = Field(default_factory=dict)
    text_encoder: str = "minilm"
    text_dim: int = 384
    p_uncond: float = Field(0.15, ge=0, le=1, description="training rows whose text is replaced by the null text")
    train_timesteps: int = 100
    prediction: Literal["epsilon", "sample"] = Field("sample", description="what the network predicts: the clean "
                                                     "pose (x0, as DexGYS; the shipped models) or the noise "
                                                     "(DDPM's epsilon)")
    beta_schedule: str = "linear"
    beta_end: float = Field(0.1, description="with 100 steps: alphas_cumprod[-1] = 0.006 (the cosine schedule's "
                            "2e-7 makes the first sampling steps divide the noise error by 5e-4)")
    clip: float = Field(2.5, description="DDIM clamps its clean-pose estimate to [-clip, clip] (0 = off)")
    loss_weights: dict[str, float] = Field(default_factory=lambda: dict(LOSS_WEIGHTS), description="weight of "
                                           "each pose slice (PoseCodec.layout: translation, rotation, joints, ...) "
                                           "in the training MSE, 1 where not given ({} = uniform); normalised to a "
                                           "mean of 1")

    @field_validator("loss_weights")
    @classmethod
    def _known_slices(cls, v: dict[str, float]) -> dict[str, float]:
        return check_loss_weights(v)

    def weight_vector(self) -> torch.Tensor | None:
        """Per-dimension weights (pose_dim,) of the training MSE, mean 1; None when all are 1."""
        from .pose import PoseCodec

        if not self.loss_weights:
            return None
        w = torch.ones(self.pose_dim)
        for name, sl in PoseCodec.layout_of_dim(self.pose_dim).items():
            w[sl] = float(self.loss_weights.get(name, 1.0))
        return w / w.mean()


def check_loss_weights(weights: dict[str, float]) -> dict[str, float]:
    """``weights`` if every name is a pose slice (``PoseCodec.layout``) and every weight >= 0, not all 0 (slices
    not named weigh 1); ``ValueError`` saying which is not."""
    from .pose import SLICES as known

    bad = sorted(set(weights) - set(known))
    if bad:
        raise ValueError(f"unknown pose slice {', '.join(bad)}; choose from {', '.join(known)}")
    neg = sorted(k for k, w in weights.items() if not w >= 0)
    if neg:
        raise ValueError(f"weight of {', '.join(neg)} must be a number >= 0")
    if set(weights) == set(known) and not any(weights.values()):
        raise ValueError("every slice weighs 0")
    return weights


def parse_loss_weights(text: str) -> dict[str, float]:
    """``"translation=10,rotation=4"`` -> its weights (checked); ``"uniform"`` -> {} (every slice 1)."""
    if text.strip() == "uniform":
        return {}
    out: dict[str, float] = {}
    for item in filter(None, (x.strip() for x in text.split(","))):
        name, _, val = item.partition("=")
        try:
            out[name.strip()] = float(val)
        except ValueError:
            raise ValueError(f"{item!r} is not NAME=NUMBER") from None
    return check_loss_weights(out)


class Condition(NamedTuple):
    tokens: torch.Tensor  # (B, T, d) point tokens then text tokens
    mask: torch.Tensor  # (B, T) bool, True = attend
    pooled: torch.Tensor  # (B, d) projected pooled text (or the null vector)

    def repeat(self, n: int) -> "Condition":
        """Each row n times (row-major: row 0 n times, then row 1, ...)."""
        return Condition(*(t.repeat_interleave(n, 0) for t in self))

    def cat(self, other: "Condition") -> "Condition":
        T = max(self.tokens.shape[1], other.tokens.shape[1])

        def pad(c: Condition) -> Condition:
            k = T - c.tokens.shape[1]
            if not k:
                return c
            return Condition(torch.cat([c.tokens, c.tokens.new_zeros(c.tokens.shape[0], k, c.tokens.shape[2])], 1),
                             torch.cat([c.mask, c.mask.new_zeros(c.mask.shape[0], k)], 1), c.pooled)

        a, b = pad(self), pad(other)
        return Condition(*(torch.cat([x, y]) for x, y in zip(a, b)))


def make_scheduler(kind: Literal["ddpm", "ddim", "dpm"], cfg: ModelConfig):
    """diffusers' scheduler for training (``ddpm``) or sampling (``ddim``, ``dpm`` = DPM-Solver++; "trailing"
    spacing, so the first sampling step is the last training step, pure noise)."""
    from diffusers import DDIMScheduler, DDPMScheduler, DPMSolverMultistepScheduler

    common = dict(num_train_timesteps=cfg.train_timesteps, beta_schedule=cfg.beta_schedule, beta_end=cfg.beta_end,
                  prediction_type=cfg.prediction)
    if kind == "ddpm":
        return DDPMScheduler(**common, clip_sample=False)
    if kind == "ddim":
        return DDIMScheduler(**common, clip_sample=cfg.clip > 0, clip_sample_range=cfg.clip or 1.0,
                             set_alpha_to_one=True, timestep_spacing="trailing")
    if kind == "dpm":
        return DPMSolverMultistepScheduler(**common, algorithm_type="dpmsolver++", solver_order=2,
                                           timestep_spacing="trailing")
    raise ValueError(f"unknown scheduler {kind!r}; choose ddpm, ddim or dpm")


class _Block(nn.Module):
    def __init__(self, d: int, heads: int, mlp_ratio: float):
        super().__init__()
        self.n1, self.n2, self.n3 = (nn.LayerNorm(d, elementwise_affine=False) for _ in range(3))
        self.self_attn = nn.MultiheadAttention(d, heads, batch_first=True)
        self.cross_attn = nn.MultiheadAttention(d, heads, batch_first=True)
        h = int(d * mlp_ratio)
        self.mlp = nn.Sequential(nn.Linear(d, h), nn.GELU(), nn.Linear(h, d))
        self.ada = nn.Linear(d, 9 * d)
        nn.init.zeros_(self.ada.weight)
        nn.init.zeros_(self.ada.bias)

    def forward(self, x: torch.Tensor, c: torch.Tensor, ctx: torch.Tensor, pad: torch.Tensor) -> torch.Tensor:
        m = self.ada(c)[:, None].chunk(9, -1)
        h = self.n1(x) * (1 + m[0]) + m[1]
        x = x + torch.tanh(m[2]) * self.self_attn(h, h, h, need_weights=False)[0]
        h = self.n2(x) * (1 + m[3]) + m[4]
        x = x + torch.tanh(m[5]) * self.cross_attn(h, ctx, ctx, key_padding_mask=pad, need_weights=False)[0]
        h = self.n3(x) * (1 + m[6]) + m[7]
        return x + torch.tanh(m[8]) * self.mlp(h)


class GraspDiffusion(nn.Module):
    """Point encoder (trained) + text projection (of a frozen text encoder) + the pose denoiser."""

    def __init__(self, cfg: ModelConfig, points: PointCloudEncoder | None = None):
        super().__init__()
        from diffusers.models.embeddings import TimestepEmbedding, Timesteps

        self.cfg = cfg
        d = cfg.d_model
        self.points = points if points is not None else point_encoder(cfg.point_encoder, **cfg.point_encoder_config)
        if not cfg.point_encoder_config:
            cfg.point_encoder_config = dict(self.points.config)
        self.point_proj = nn.Linear(self.points.dim, d)
        self.text_proj = nn.Linear(cfg.text_dim, d)
        self.pooled_proj = nn.Linear(cfg.text_dim, d)
        self.kind = nn.Parameter(torch.zeros(2, d))  # type embeddings: point tokens, text tokens
        self.null_tokens = nn.Parameter(torch.randn(1, d) * 0.02)
        self.null_pooled = nn.Parameter(torch.zeros(d))
        self.time_proj = Timesteps(d, flip_sin_to_cos=True, downscale_freq_shift=0)
        self.time_embed = TimestepEmbedding(d, d)
        self.inp = nn.Linear(cfg.pose_dim, cfg.pose_tokens * d)
        self.pos = nn.Parameter(torch.randn(cfg.pose_tokens, d) * 0.02)
        self.blocks = nn.ModuleList(_Block(d, cfg.heads, cfg.mlp_ratio) for _ in range(cfg.layers))
        self.norm = nn.LayerNorm(d)
        self.out = nn.Linear(cfg.pose_tokens * d, cfg.pose_dim)
        nn.init.zeros_(self.out.weight)
        nn.init.zeros_(self.out.bias)
        self._text: TextEncoder | None = None
        w = cfg.weight_vector()  # the loss's per-dimension weights, fixed by the config
        self.register_buffer("loss_weight", w if w is not None else torch.ones(cfg.pose_dim), persistent=False)

    # -- conditions ----------------------------------------------------------------------------------------
    @property
    def text(self) -> TextEncoder:
        if self._text is None:
            self._text = text_encoder(self.cfg.text_encoder)
        return self._text

    @property
    def device(self) -> torch.device:
        return self.out.weight.device

    def encode_points(self, points: torch.Tensor) -> torch.Tensor:
        """Centred clouds (B, N, 3) -> projected point tokens (B, Tp, d)."""
        points = check_points(points).to(self.device, torch.float32)
        return self.point_proj(self.points(points)) + self.kind[0]

    def condition(self, points: torch.Tensor | None, texts: Sequence[str | None], *,
                  point_tokens: torch.Tensor | None = None, drop: torch.Tensor | None = None) -> Condition:
        """The condition of B rows: centred clouds (B, N, 3) (or their ``point_tokens``) and B instructions
        (None = the null text). ``drop`` (B,) bool replaces those rows' text by the null text too."""
        pt = point_tokens if point_tokens is not None else self.encode_points(points)
        B, d = pt.shape[0], self.cfg.d_model
        null = torch.tensor([t is None for t in texts], device=self.device)
        if drop is not None:
            null = null | drop.to(self.device)
        enc = self.text.encode([t or "" for t in texts], device=self.device)
        tt = self.text_proj(enc.tokens) + self.kind[1]  # (B, Tt, d)
        tmask = enc.mask.clone()
        tt = torch.where(null[:, None, None], torch.zeros_like(tt), tt)
        tmask = tmask & ~null[:, None]
        tt = torch.cat([self.null_tokens.expand(B, 1, d), tt], 1)  # slot 0: the null token, used by null rows
        tmask = torch.cat([null[:, None], tmask], 1)
        pooled = torch.where(null[:, None], self.null_pooled.expand(B, d), self.pooled_proj(enc.pooled))
        mask = torch.cat([torch.ones(B, pt.shape[1], dtype=torch.bool, device=self.device), tmask], 1)
        return Condition(torch.cat([pt, tt], 1), mask, pooled)

    def null_condition(self, cond: Condition, n_point_tokens: int) -> Condition:
        """The same rows with the null text (for guidance): point tokens kept, text masked."""
        B, d = cond.pooled.shape
        mask = cond.mask.clone()
        mask[:, n_point_tokens:] = False
        mask[:, n_point_tokens] = True  # the null token's slot
        tokens = cond.tokens.clone()
        tokens[:, n_point_tokens] = self.null_tokens[0]
        return Condition(tokens, mask, self.null_pooled.expand(B, d))

    # -- denoiser ------------------------------------------------------------------------------------------
    def forward(self, x: torch.Tensor, t: torch.Tensor, cond: Condition) -> torch.Tensor:
        """Noisy poses (B, pose_dim), timesteps (B,) -> the predicted noise or clean pose (``cfg.prediction``)."""
        B, d = x.shape[0], self.cfg.d_model
        c = self.time_embed(self.time_proj(t.to(self.device)).to(x.dtype)) + cond.pooled
        h = self.inp(x).view(B, self.cfg.pose_tokens, d) + self.pos
        pad = ~cond.mask
        for blk in self.blocks:
            h = blk(h, c, cond.tokens, pad)
        return self.out(self.norm(h).reshape(B, -1))

    def loss(self, x0: torch.Tensor, cond: Condition, scheduler=None, generator: torch.Generator | None = None
             ) -> torch.Tensor:
        """DDPM training MSE for clean poses (B, pose_dim): of the noise, or of the clean pose."""
        sch = scheduler or make_scheduler("ddpm", self.cfg)
        B = x0.shape[0]
        t = torch.randint(0, self.cfg.train_timesteps, (B,), generator=generator).to(self.device)
        noise = torch.randn(x0.shape, generator=generator).to(self.device)
        xt = sch.add_noise(x0, noise, t)
        target = noise if self.cfg.prediction == "epsilon" else x0
        return (((self(xt, t, cond) - target) ** 2) * self.loss_weight).mean()

    @torch.no_grad()
    def sample(self, cond: Condition, *, steps: int = SAMPLER_STEPS, guidance: float = GUIDANCE, sampler: str = "ddim",
               n_point_tokens: int | None = None, generator: torch.Generator | None = None) -> torch.Tensor:
        """One clean pose per condition row (B, pose_dim). ``guidance`` w: 0 = the condition's own text only
        (no guidance pass); w > 0 mixes in the null-text prediction: out_u + (1 + w) (out_c - out_u)."""
        if sampler not in SAMPLERS:
            raise ValueError(f"unknown sampler {sampler!r}; choose {', '.join(SAMPLERS)}")
        sch = make_scheduler(sampler, self.cfg)
        sch.set_timesteps(steps)
        B = cond.pooled.shape[0]
        x = torch.randn((B, self.cfg.pose_dim), generator=generator).to(self.device)
        both = None
        if guidance:
            npt = n_point_tokens if n_point_tokens is not None else self.points.n_tokens
            both = cond.cat(self.null_condition(cond, npt))
        for t in sch.timesteps:
            tt = torch.full((B,), int(t), device=self.device, dtype=torch.long)
            if both is None:
                eps = self(x, tt, cond)
            else:
                e = self(torch.cat([x, x]), torch.cat([tt, tt]), both)
                ec, eu = e[:B], e[B:]
                eps = eu + (1 + guidance) * (ec - eu)
            x = sch.step(eps, t, x).prev_sample
        return x
