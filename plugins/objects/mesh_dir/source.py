"""``MeshDirSource``: a folder of imported objects (``<root>/<name>/object.json`` + ``mesh.npz``)."""

from __future__ import annotations

import shutil
from pathlib import Path

from omnidex_core.objects.asset import ObjectAsset
from omnidex_core.objects.errors import ObjectError
from omnidex_core.objects.paths import objects_root
from omnidex_core.objects.source import ObjectSource
from omnidex_core.objects.store import check_object_name, load_object, save_object


class MeshDirSource(ObjectSource):
    name = "mesh_dir"

    def __init__(self, root: str | Path | None = None):
        self.root = Path(root) if root is not None else objects_root()

    def names(self) -> list[str]:
        if not self.root.is_dir():
            return []
        return sorted(p.name for p in self.root.iterdir()
                      if not p.name.startswith(".") and (p / "object.json").is_file())

    def has(self, name: str) -> bool:
        try:
            check_object_name(name)
        except ObjectError:
            return False
        return (self.root / name / "object.json").is_file()

    def load(self, name: str) -> ObjectAsset:
        if not self.has(name):
            raise self._not_found(name)
        return load_object(self.root / name)

    def add(self, asset: ObjectAsset, overwrite: bool = False) -> Path:
        """Store ``asset`` under its name; returns its folder."""
        check_object_name(asset.name)
        if self.has(asset.name) and not overwrite:
            raise ObjectError(f"object {asset.name!r} already exists in {self.root}; pass --overwrite to replace it")
        return save_object(asset, self.root / asset.name, overwrite=overwrite)

    def remove(self, name: str) -> None:
        if not self.has(name):
            raise self._not_found(name)
        shutil.rmtree(self.root / name)
