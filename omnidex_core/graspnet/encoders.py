"""Encoder interfaces of GraspNet: point clouds and instructions become token sequences the denoiser attends to.

Implementations are ``encoders`` plugins (``register_encoders`` hook), built-in ``pointnet``, ``pointnet2`` and
``minilm``; a third party's encoder (e.g. a PointLLM- or LLaMA-based one) plugs in the same way::

    from omnidex_core.hookspecs import hookimpl

    @hookimpl
    def register_encoders(register):
        register("my_points", MyPointEncoder, requires=["torch"], description="...")

Shapes: ``B`` clouds / strings, ``N`` points, ``T`` tokens, ``D`` token width.

* :class:`PointCloudEncoder` ``(B, N, 3)`` object-frame points (metres, already centred by the caller) ->
  tokens ``(B, T, D)``. Trained with the denoiser (its weights live in the checkpoint); permutation invariant
  in the points.
* :class:`TextEncoder` list of ``B`` strings -> :class:`TextEncoding` (tokens ``(B, T, D)``, a padding mask
  ``(B, T)`` and a pooled vector ``(B, D)``). Frozen; it may cache per string.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, NamedTuple

import torch
from torch import nn

from ..errors import GraspNetError

__all__ = ["PointCloudEncoder", "TextEncoder", "TextEncoding", "point_encoder", "text_encoder",
           "check_points"]


class TextEncoding(NamedTuple):
    """Encoded instructions."""

    tokens: torch.Tensor  # (B, T, D)
    mask: torch.Tensor  # (B, T) bool, True = a real token (False = padding)
    pooled: torch.Tensor  # (B, D) sentence embedding


def check_points(points: torch.Tensor, where: str = "point cloud") -> torch.Tensor:
    """``points`` as a (B, N, 3) float tensor with N >= 1 and every value finite, else ``GraspNetError``."""
    if points.dim() == 2:
        points = points[None]
    if points.dim() != 3 or points.shape[-1] != 3:
        raise GraspNetError(f"{where}: points must be (B, N, 3), got shape {tuple(points.shape)}")
    if points.shape[1] == 0:
        raise GraspNetError(f"{where}: the point cloud is empty (0 points)")
    if not bool(torch.isfinite(points).all()):
        bad = int((~torch.isfinite(points)).any(-1).sum())
        raise GraspNetError(f"{where}: {bad} point(s) are NaN or infinite")
    return points


class PointCloudEncoder(nn.Module, ABC):
    """(B, N, 3) -> (B, T, D) tokens. Subclasses set ``dim`` (D) and ``n_tokens`` (T) and keep the constructor's
    keyword arguments in ``config`` (a checkpoint rebuilds the encoder from its plugin name and ``config``)."""

    dim: int
    n_tokens: int
    config: dict[str, Any]

    @abstractmethod
    def encode(self, points: torch.Tensor) -> torch.Tensor:
        """(B, N, 3) -> (B, T, D)."""

    def forward(self, points: torch.Tensor) -> torch.Tensor:
        return self.encode(check_points(points))


class TextEncoder(ABC):
    """Strings -> :class:`TextEncoding`. Frozen: no gradients, no training state (``dim`` = D)."""

    dim: int
    name: str = ""

    @abstractmethod
    def encode(self, texts: Sequence[str], device: str | torch.device = "cpu") -> TextEncoding:
        """B strings -> tokens (B, T, D), mask (B, T), pooled (B, D)."""


def point_encoder(name: str, **config: Any) -> PointCloudEncoder:
    """The point-cloud encoder plugin ``name`` built with ``config``; ``GraspNetError`` if it is not one."""
    from ..plugins import registry

    enc = registry().create("encoders", name, **config)
    if not isinstance(enc, PointCloudEncoder):
        raise GraspNetError(f"encoder {name!r} is not a point-cloud encoder (it is a {type(enc).__name__})")
    return enc


def text_encoder(name: str) -> TextEncoder:
    """The text encoder plugin ``name`` (one shared instance per process: its cache is kept)."""
    from ..plugins import registry

    enc = registry().shared("encoders", name)
    if not isinstance(enc, TextEncoder):
        raise GraspNetError(f"encoder {name!r} is not a text encoder (it is a {type(enc).__name__})")
    return enc
