"""The grasp record: one row of a dataset's ``grasps`` table, and the tables keyed by it.

Tables of a dataset (see ``store.py`` for the on-disk layout):

``grasps``                     one row per synthesised grasp (this module's ``GraspRecord``)
``validation.<sim>.<protocol>``  one row per grasp per simulator and protocol (``ValidationResult.to_row`` +
                               ``grasp_id``), written in the same units as the grasps they check
``annotations.<backend>``       reasoner labels and descriptions (added by the reasoner stage)

Hand states use the MuJoCo grasp benchmark's layout: wrist xyz (object frame, metres), wrist quaternion wxyz,
then the hand's actuated joints in its actuator order.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pyarrow as pa
from pydantic import BaseModel, ConfigDict, Field

from ..sim.types import GraspStates, HandPose

__all__ = ["GraspRecord", "GRASPS_TABLE", "validation_table", "grasp_schema"]

GRASPS_TABLE = "grasps"


def validation_table(sim: str, protocol: str) -> str:
    return f"validation.{sim}.{protocol}"


class GraspRecord(BaseModel):
    """One grasp with its intended and realised semantics."""

    model_config = ConfigDict(extra="forbid")

    grasp_id: str = Field(description="unique within the dataset: <unit>/<index>")
    unit: str
    hand: str
    object: str
    object_category: str = ""
    object_scale: float = 1.0
    pregrasp_qpos: list[float]
    grasp_qpos: list[float]
    squeeze_qpos: list[float]
    # intended semantics
    feix_id: int | None = None
    feix_name: str = ""
    coarse: str = ""
    opposition: str = ""
    intended_fingers: list[str] = Field(default_factory=list)
    intended_links: list[str] = Field(default_factory=list)
    intended_part: str = ""
    intended_affordance: str = ""
    # realised semantics (contact semantic map summary)
    contact_links: list[str] = Field(default_factory=list)
    contact_fingers: list[str] = Field(default_factory=list)
    palm_contact: bool = False
    part_contact_counts: dict[str, int] = Field(default_factory=dict)
    affordance_vote: str = ""
    fingers_match: bool | None = None
    affordance_match: bool | None = None
    # energies of the optimiser at the final state
    energies: dict[str, float] = Field(default_factory=dict)
    max_penetration_m: float | None = None
    method: str = ""
    seed: int = 0

    def states(self) -> GraspStates:
        return GraspStates(HandPose.from_qpos(self.pregrasp_qpos), HandPose.from_qpos(self.grasp_qpos),
                           HandPose.from_qpos(self.squeeze_qpos))

    def to_row(self) -> dict[str, Any]:
        row = self.model_dump()
        row["part_contact_counts"] = json.dumps(row["part_contact_counts"], sort_keys=True)
        row["energies"] = json.dumps(row["energies"], sort_keys=True)
        return row

    @classmethod
    def from_row(cls, row: dict[str, Any]) -> GraspRecord:
        row = dict(row)
        for key in ("part_contact_counts", "energies"):
            if isinstance(row.get(key), str):
                row[key] = json.loads(row[key])
        for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
            row[key] = [float(v) for v in np.asarray(row[key]).ravel()]
        return cls.model_validate(row)


def grasp_schema() -> pa.Schema:
    """The Parquet schema of the ``grasps`` table (dicts are stored as JSON text)."""
    f64, s, lst = pa.float64(), pa.string(), pa.list_
    return pa.schema([
        ("grasp_id", s), ("unit", s), ("hand", s), ("object", s), ("object_category", s), ("object_scale", f64),
        ("pregrasp_qpos", lst(f64)), ("grasp_qpos", lst(f64)), ("squeeze_qpos", lst(f64)),
        ("feix_id", pa.int64()), ("feix_name", s), ("coarse", s), ("opposition", s),
        ("intended_fingers", lst(s)), ("intended_links", lst(s)), ("intended_part", s), ("intended_affordance", s),
        ("contact_links", lst(s)), ("contact_fingers", lst(s)), ("palm_contact", pa.bool_()),
        ("part_contact_counts", s), ("affordance_vote", s), ("fingers_match", pa.bool_()),
        ("affordance_match", pa.bool_()), ("energies", s), ("max_penetration_m", f64), ("method", s),
        ("seed", pa.int64()),
    ])
