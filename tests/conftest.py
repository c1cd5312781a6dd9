"""Shared fixtures. Small batched torch ops run single-threaded (much faster on small CPUs)."""

from __future__ import annotations

import contextlib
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


@pytest.fixture(scope="session", autouse=True)
def _isolated_cache(tmp_path_factory):
    """Generated assets (hand MJCFs, SDF grids, convex pieces) and imported objects go to a session temp dir,
    never the user's ~/.cache (set OMNIDEX_TEST_CACHE to reuse a cache between local runs)."""
    saved = {k: os.environ.get(k) for k in ("OMNIDEX_CACHE", "OMNIDEX_OBJECTS")}
    os.environ["OMNIDEX_CACHE"] = os.environ.get("OMNIDEX_TEST_CACHE") or str(tmp_path_factory.mktemp("cache"))
    os.environ["OMNIDEX_OBJECTS"] = str(tmp_path_factory.mktemp("objects"))
    yield
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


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


@contextlib.contextmanager
def _as_nobody(on: bool = True):
    """Run as ``nobody`` (effective ids) when root, so that file permissions apply; otherwise as is."""
    if not on or os.geteuid() != 0:
        yield
        return
    os.setegid(65534)
    os.seteuid(65534)
    try:
        yield
    finally:
        os.seteuid(0)
        os.setegid(0)


@pytest.fixture
def as_nobody():
    """``with as_nobody(): ...`` runs the block without root's right to write anywhere (read-only cases)."""
    return _as_nobody
