"""Grasp datasets on disk: Parquet part files per table plus a manifest."""

from .store import MANIFEST_NAME, SCHEMA_VERSION, DatasetStore, Manifest, software_versions

__all__ = ["DatasetStore", "Manifest", "SCHEMA_VERSION", "MANIFEST_NAME", "software_versions"]
