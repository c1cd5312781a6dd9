"""Atomic file writes, one implementation for every writer of the package.

A file is written under a hidden temporary name in its own folder (``.tmp-<hex>-<name>``, which every dataset
reader skips) and renamed into place, so a crash never leaves a half-written file under the real name. The file
gets the mode a plain ``open()`` gives (readable by others under the usual umask).
"""

from __future__ import annotations

import contextlib
import os
import uuid
from collections.abc import Iterator
from pathlib import Path

__all__ = ["TMP_PREFIX", "atomic_target", "atomic_write_bytes", "atomic_write_text"]

#: The prefix of the temporary files; readers of a folder skip names that start with it.
TMP_PREFIX = ".tmp-"


@contextlib.contextmanager
def atomic_target(path: str | os.PathLike[str], *, fsync: bool = False) -> Iterator[Path]:
    """A temporary path beside ``path`` for a writer that takes a file name (``pq.write_table``, ``torch.save``,
    ``np.save``): renamed to ``path`` when the block ends, removed when it raises. ``fsync`` flushes the file to
    disk before the rename (for manifests that must survive a power loss)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{TMP_PREFIX}{uuid.uuid4().hex}-{path.name}")
    try:
        yield tmp
        if fsync:
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes, *, fsync: bool = False) -> None:
    """Write ``data`` to ``path`` atomically (:func:`atomic_target`)."""
    with atomic_target(path, fsync=fsync) as tmp:
        tmp.write_bytes(data)


def atomic_write_text(path: str | os.PathLike[str], text: str, *, fsync: bool = False) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (:func:`atomic_target`)."""
    atomic_write_bytes(path, text.encode("utf-8"), fsync=fsync)
