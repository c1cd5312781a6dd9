"""Shared fixtures. Small batched torch ops run single-threaded (much faster on small CPUs)."""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

try:
    import torch

    torch.set_num_threads(1)
except ImportError:  # pragma: no cover - torch is a core dependency
    pass

from omnidex_core import plugins as _plugins


@pytest.fixture
def make_registry():
    """Build a registry from in-test plugin objects only (entry points off), installed as the process registry
    for the duration of the test."""
    created = []

    def _make(*plugin_objects, load_entrypoints: bool = False):
        reg = _plugins.discover(plugin_objects, load_entrypoints=load_entrypoints)
        _plugins.reset_registry(reg)
        created.append(reg)
        return reg

    try:
        yield _make
    finally:
        _plugins.reset_registry(None)
