"""Train one GraspNet model per hand on a data directory (``data.py``); resumable, deterministic in the seed.

    omnidex graspnet train DATA --hand leap --out CKPT [--epochs N] [--device cpu|cuda] [--seed S]

Files next to ``CKPT`` (e.g. ``leap.pt``):

``CKPT``                the EMA weights with everything inference needs (model config, pose codec, hand, data
                        fingerprint, epochs, losses); rewritten atomically after every epoch.
``CKPT.state``          the training state after the last finished epoch: weights, EMA, optimiser, epoch, log.
``CKPT.log.jsonl``      one line per epoch: train loss, validation loss (held-out grasps of the training
                        objects), instruction loss (training grasps with held-out instructions), test loss
                        (held-out objects), EMA validation loss, seconds.

Every random draw of epoch ``e`` (order, clouds, instructions, text drop-out, timesteps, noise) comes from one
generator seeded with ``(seed, e)``, so a run killed at any point and started again resumes from its last
finished epoch and ends with the same weights as a run never interrupted.
"""

from __future__ import annotations

import copy
import json
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from ..errors import CheckpointError, GraspNetError
from ..fileio import atomic_target, atomic_write_text
from .data import GraspNetData, load_data
from .model import GraspDiffusion, ModelConfig, make_scheduler
from .pose import PoseCodec

__all__ = ["TrainConfig", "train", "save_checkpoint", "load_checkpoint", "batch_tensors", "CHECKPOINT_FORMAT",
           "state_path", "log_path", "read_model_file", "save_model_file"]

CHECKPOINT_FORMAT = "omnidex-graspnet-checkpoint"


class TrainConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    epochs: int = Field(40, ge=1)
    batch: int = Field(64, ge=1)
    lr: float = 1e-3
    lr_final: float = 0.05
    weight_decay: float = 1e-4
    ema: float = Field(0.995, ge=0, lt=1)
    seed: int = 0
    repeats: int = Field(1, ge=1, description="passes over the training grasps per epoch")
    eval_batches: int = 4


def state_path(ckpt: Path) -> Path:
    return ckpt.with_name(ckpt.name + ".state")


def log_path(ckpt: Path) -> Path:
    return ckpt.with_name(ckpt.name + ".log.jsonl")


def save_model_file(obj: Any, path: Path) -> None:
    """``torch.save`` to ``path`` atomically (a crash leaves the previous file or none)."""
    with atomic_target(path) as tmp:
        torch.save(obj, tmp)


def batch_tensors(data: GraspNetData, df, idx: np.ndarray, codec: PoseCodec, g: torch.Generator,
                  instructions: str = "instructions", n_points: int | None = None
                  ) -> tuple[torch.Tensor, torch.Tensor, list[str]]:
    """Rows ``idx`` of ``df`` -> clean poses (B, dim), centred clouds (B, N, 3) and one instruction each, the
    cloud and instruction drawn with ``g`` (row by row, in the order of ``idx``)."""
    idx = np.asarray(idx, dtype=np.int64)
    objects = df["object"].to_numpy()[idx]
    asked, default = df[instructions].to_numpy()[idx], df["instructions"].to_numpy()[idx]
    pts, texts = [], []
    for obj, ins, base in zip(objects, asked, default):
        cl = data.clouds[obj]
        c = cl[int(torch.randint(len(cl), (1,), generator=g))]
        if n_points is not None and n_points < len(c):
            c = c[torch.randperm(len(c), generator=g)[:n_points].numpy()]
        pts.append(c)
        ins = list(ins) or list(base)
        texts.append(ins[int(torch.randint(len(ins), (1,), generator=g))])
    points = torch.as_tensor(np.stack(pts), dtype=torch.float32)
    centre = points.mean(1)
    pose = lambda col: torch.as_tensor(np.stack(df[col].to_numpy()[idx]).astype(np.float64))  # noqa: E731
    x0 = codec.encode(pose("pregrasp_qpos"), pose("grasp_qpos"), pose("squeeze_qpos"), centre.double()).float()
    return x0, points - centre[:, None], texts


def save_checkpoint(path: Path, model: GraspDiffusion, codec: PoseCodec, info: dict[str, Any]) -> None:
    save_model_file({"format": CHECKPOINT_FORMAT, "version": 1, "hand": codec.hand,
                  "model_config": model.cfg.model_dump(), "codec": codec.to_json(),
                  "state_dict": {k: v.detach().cpu() for k, v in model.state_dict().items()}, "info": info}, path)


def read_model_file(path: str | os.PathLike[str], fmt: str, what: str, kind: str, hand: str | None = None
                    ) -> dict[str, Any]:
    """The dict a model file of format ``fmt`` holds (a checkpoint, a critic); ``CheckpointError`` naming the
    file if it is missing (``no such {what}``), unreadable, not ``kind``, or for a hand other than ``hand``."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such {what}")
    try:
        ck = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:
        raise CheckpointError(f"{path}: not a readable {what} ({type(exc).__name__}: {exc})") from None
    if not isinstance(ck, dict) or ck.get("format") != fmt:
        raise CheckpointError(f"{path}: not {kind}")
    if hand is not None and ck["hand"] != hand:
        raise CheckpointError(f"{path}: {what} for hand {ck['hand']!r}, not {hand!r}")
    return ck


def load_checkpoint(path: str | os.PathLike[str], hand: str | None = None, device: str = "cpu"
                    ) -> tuple[GraspDiffusion, PoseCodec, dict[str, Any]]:
    """A checkpoint's model (eval mode), pose codec and info; ``CheckpointError`` if it is not one, or is for a
    hand other than ``hand``."""
    ck = read_model_file(path, CHECKPOINT_FORMAT, "checkpoint", "an OmniDex GraspNet checkpoint", hand)
    mc = dict(ck["model_config"])
    mc.setdefault("loss_weights", {})  # written before the weights existed: trained with the uniform loss
    cfg = ModelConfig.model_validate(mc)
    model = GraspDiffusion(cfg)
    model.load_state_dict(ck["state_dict"])
    model.eval()
    return model.to(device), PoseCodec.from_json(ck["codec"]), ck.get("info", {})


def _ema_update(ema: GraspDiffusion, model: GraspDiffusion, decay: float) -> None:
    with torch.no_grad():
        for pe, pm in zip(ema.parameters(), model.parameters()):
            pe.mul_(decay).add_(pm.detach(), alpha=1 - decay)
        for be, bm in zip(ema.buffers(), model.buffers()):
            be.copy_(bm)


@torch.no_grad()
def _eval_loss(model: GraspDiffusion, data: GraspNetData, df, codec: PoseCodec, cfg: TrainConfig, seed: int,
               instructions: str = "instructions") -> float | None:
    if not len(df):
        return None
    g = torch.Generator().manual_seed(seed)
    sch = make_scheduler("ddpm", model.cfg)
    losses = []
    for b in range(cfg.eval_batches):
        idx = torch.randint(len(df), (min(cfg.batch, len(df)),), generator=g).numpy()
        x0, pts, texts = batch_tensors(data, df, idx, codec, g, instructions)
        cond = model.condition(pts, texts)
        losses.append(float(model.loss(x0.to(model.device), cond, sch, generator=g)))
    return float(np.mean(losses))


def train(data_dir: str | os.PathLike[str], hand_name: str, out: str | os.PathLike[str], cfg: TrainConfig,
          model_cfg: dict[str, Any] | None = None, device: str = "cpu",
          progress: Callable[[int, int, dict[str, Any]], None] | None = None,
          stop_after_steps: int | None = None) -> dict[str, Any]:
    """Train (or resume) a checkpoint; returns its info. ``stop_after_steps`` stops the run abruptly after that
    many optimiser steps of this call (as a kill would: nothing of the unfinished epoch is saved)."""
    from ..plugins import registry

    hand = registry().create("hands", hand_name)  # UnknownNameError lists the hands
    data = load_data(data_dir)
    if data.hand != hand.name:
        raise GraspNetError(f"{data_dir}: data of hand {data.hand!r}, not {hand.name!r}")
    train_df = data.split("train")
    if not len(train_df):
        raise GraspNetError(f"{data_dir}: no training rows")
    codec = PoseCodec(hand)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    mcfg = ModelConfig(hand=hand.name, pose_dim=codec.dim, **(model_cfg or {}))
    fingerprint = data.fingerprint()
    torch.manual_seed(cfg.seed)
    model = GraspDiffusion(mcfg).to(device)
    ema = copy.deepcopy(model)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    steps_per_epoch = math.ceil(len(train_df) * cfg.repeats / cfg.batch)
    total = steps_per_epoch * cfg.epochs
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda s: cfg.lr_final + (1 - cfg.lr_final) * 0.5 * (1 + math.cos(math.pi * min(s, total) / total)))
    start, log = 0, []
    sp = state_path(out)
    identity = {"data": fingerprint, "hand": hand.name, "train": cfg.model_dump(exclude={"epochs"}),
                "model": mcfg.model_dump()}
    if sp.is_file():
        st = torch.load(sp, map_location="cpu", weights_only=False)
        if st["identity"] != identity:
            diff = sorted(k for k in identity if st["identity"].get(k) != identity[k])
            raise CheckpointError(f"{sp}: cannot resume, {', '.join(diff)} differ from this run's; "
                                  "use another --out or delete the state file")
        model.load_state_dict(st["model"])
        ema.load_state_dict(st["ema"])
        opt.load_state_dict(st["opt"])
        sched.load_state_dict(st["sched"])
        start, log = st["epoch"], st["log"]
    ddpm = make_scheduler("ddpm", mcfg)
    val_df, test_df = data.split("val"), data.split("test")
    steps_done = 0
    for epoch in range(start, cfg.epochs):
        t0 = time.perf_counter()
        model.train()
        g = torch.Generator().manual_seed(cfg.seed * 1_000_003 + epoch)
        order = torch.cat([torch.randperm(len(train_df), generator=g) for _ in range(cfg.repeats)]).numpy()
        losses = []
        for s in range(steps_per_epoch):
            idx = order[s * cfg.batch:(s + 1) * cfg.batch]
            x0, pts, texts = batch_tensors(data, train_df, idx, codec, g)
            drop = torch.rand(len(idx), generator=g) < mcfg.p_uncond
            cond = model.condition(pts, texts, drop=drop)
            loss = model.loss(x0.to(device), cond, ddpm, generator=g)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            opt.step()
            sched.step()
            _ema_update(ema, model, cfg.ema)
            losses.append(float(loss.detach()))
            steps_done += 1
            if progress:
                progress(epoch * steps_per_epoch + s + 1, total, {"epoch": epoch + 1, "loss": losses[-1]})
            if stop_after_steps is not None and steps_done >= stop_after_steps:
                raise KeyboardInterrupt(f"stopped after {steps_done} steps")
        model.eval()
        ev = cfg.seed * 7919 + 17
        row = {"epoch": epoch + 1, "train_loss": float(np.mean(losses)),
               "val_loss": _eval_loss(model, data, val_df, codec, cfg, ev),
               "instruction_loss": _eval_loss(model, data, train_df[train_df["heldout_instructions"].map(len) > 0]
                                              .reset_index(drop=True), codec, cfg, ev, "heldout_instructions"),
               "test_loss": _eval_loss(model, data, test_df, codec, cfg, ev),
               "ema_val_loss": _eval_loss(ema, data, val_df, codec, cfg, ev),
               "seconds": round(time.perf_counter() - t0, 2)}
        log.append(row)
        info = {"epochs": epoch + 1, "data": fingerprint, "data_dir": str(Path(data_dir).resolve()),
                "seed": cfg.seed, "train_config": cfg.model_dump(), "log": log,
                "objects": data.meta.get("objects", {}), "rows": data.meta.get("rows", {})}
        save_checkpoint(out, ema, codec, info)
        save_model_file({"identity": identity, "model": model.state_dict(), "ema": ema.state_dict(),
                      "opt": opt.state_dict(), "sched": sched.state_dict(), "epoch": epoch + 1, "log": log}, sp)
        atomic_write_text(log_path(out), "".join(json.dumps(r) + "\n" for r in log))
    if start >= cfg.epochs and not out.is_file():
        raise CheckpointError(f"{sp}: training state past epoch {cfg.epochs} but no {out}")
    return torch.load(out, map_location="cpu", weights_only=False)["info"]
