"""Where objects and caches live on disk, and atomic writes."""

from __future__ import annotations

import os
from pathlib import Path

from ..fileio import atomic_write_bytes

__all__ = ["CACHE_ENV", "OBJECTS_ENV", "cache_root", "objects_root", "atomic_write_bytes", "umask_mode"]

CACHE_ENV = "OMNIDEX_CACHE"
OBJECTS_ENV = "OMNIDEX_OBJECTS"


def cache_root() -> Path:
    """``$OMNIDEX_CACHE`` (``~`` expanded), else ``~/.cache/omnidex``: every cache of the package (convex
    decompositions, SDF grids, generated hand assets, simulator pieces)."""
    env = os.environ.get(CACHE_ENV)
    return Path(env).expanduser() if env else Path.home() / ".cache" / "omnidex"


def objects_root() -> Path:
    """``$OMNIDEX_OBJECTS``, else ``~/.local/share/omnidex/objects`` (imported user objects)."""
    env = os.environ.get(OBJECTS_ENV)
    return Path(env) if env else Path.home() / ".local" / "share" / "omnidex" / "objects"


def umask_mode(mode: int = 0o666) -> int:
    """``mode`` less this process's umask: what ``open()`` (0o666) or ``mkdir()`` (0o777) would create. Temporary
    files and folders (``tempfile``) are private (0o600 / 0o700); what is renamed into place gets this mode."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mode & ~mask
