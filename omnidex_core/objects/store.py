"""Objects on disk: one folder per object with ``object.json`` (metadata) and ``mesh.npz`` (arrays).

``mesh.npz`` holds ``vertices`` (V, 3) float64 metres, ``faces`` (F, 3) int64 and ``face_labels`` (F,) int64;
``object.json`` holds name, category, parts (name + affordance, in label order), mass, scale, source, params and
the content hash (checked on load). Folders are written under a temporary name and renamed into place.
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .asset import ObjectAsset, PartInfo
from .errors import ObjectError
from .paths import umask_mode

__all__ = ["save_object", "load_object", "check_object_name", "OBJECT_SCHEMA"]

OBJECT_SCHEMA = 1
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,127}$")


def check_object_name(name: str) -> str:
    if not _NAME.match(name or ""):
        raise ObjectError(f"object name {name!r} is not valid: use letters, digits, '_', '-', '.' "
                          f"(starting with a letter or digit), e.g. my_mug_000")
    return name


def save_object(asset: ObjectAsset, folder: str | Path, overwrite: bool = False) -> Path:
    """Write ``asset`` to ``folder`` (created atomically); returns the folder."""
    folder = Path(folder)
    if folder.exists() and not overwrite:
        raise ObjectError(f"{folder} already exists; choose another name or overwrite it")
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", suffix=".tmp", dir=folder.parent))
    tmp.chmod(umask_mode(0o777))  # a folder as mkdir() makes it, not tempfile's private one
    try:
        buf = io.BytesIO()
        np.savez(buf, vertices=asset.vertices, faces=asset.faces, face_labels=asset.face_labels)
        (tmp / "mesh.npz").write_bytes(buf.getvalue())
        meta = {
            "schema": OBJECT_SCHEMA,
            "name": asset.name,
            "category": asset.category,
            "parts": [{"name": p.name, "affordance": p.affordance.value} for p in asset.parts],
            "mass_kg": asset.mass,
            "scale": asset.scale,
            "source": asset.source,
            "params": asset.params,
            "content_hash": asset.content_hash,
        }
        (tmp / "object.json").write_text(json.dumps(meta, indent=2) + "\n")
        if folder.exists():
            old = folder.with_name(f".{folder.name}.old")
            if old.exists():
                shutil.rmtree(old)
            os.replace(folder, old)
            os.replace(tmp, folder)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return folder


def load_object(folder: str | Path) -> ObjectAsset:
    folder = Path(folder)
    meta_path = folder / "object.json"
    try:
        meta = json.loads(meta_path.read_text())
    except FileNotFoundError:
        raise ObjectError(f"{meta_path} does not exist (not an object folder)") from None
    except json.JSONDecodeError as exc:
        raise ObjectError(f"{meta_path}: not valid JSON: {exc}") from None
    if meta.get("schema") != OBJECT_SCHEMA:
        raise ObjectError(f"{meta_path}: schema {meta.get('schema')!r}, this version reads {OBJECT_SCHEMA}")
    with np.load(folder / "mesh.npz") as z:
        arrays = {k: z[k] for k in ("vertices", "faces", "face_labels")}
    try:
        asset = ObjectAsset(name=meta["name"], category=meta["category"],
                            parts=tuple(PartInfo(**p) for p in meta["parts"]), mass=meta["mass_kg"],
                            scale=meta.get("scale", 1.0), source=meta.get("source", ""),
                            params=meta.get("params", {}), **arrays)
    except (KeyError, ValueError) as exc:
        raise ObjectError(f"{meta_path}: invalid object: {exc}") from None
    if meta.get("content_hash") and meta["content_hash"] != asset.content_hash:
        raise ObjectError(f"{folder}: content hash mismatch (files changed after import); re-import the object")
    return asset
