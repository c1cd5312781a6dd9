"""Grasp datasets on disk: Parquet part files per table plus a manifest."""

from .records import GRASPS_TABLE, GraspRecord, grasp_schema, validation_table
from .store import MANIFEST_NAME, SCHEMA_VERSION, DatasetStore, Manifest, software_versions

__all__ = ["DatasetStore", "Manifest", "SCHEMA_VERSION", "MANIFEST_NAME", "software_versions", "GraspRecord",
           "GRASPS_TABLE", "grasp_schema", "validation_table"]
