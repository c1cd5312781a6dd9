"""Pictures of a dataset's grasps: pick grasps of a dataset directory, caption them with their semantics and
render them on their objects (``omnidex grasps render``, the report's gallery)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..dataset.records import GRASPS_TABLE, GraspRecord
from ..dataset.store import DatasetStore
from ..errors import DatasetError

__all__ = ["DatasetGrasps", "grasp_caption"]


def _yes(v) -> str:
    return "-" if v is None else ("yes" if v else "no")


def grasp_caption(rec: GraspRecord, verdicts: Sequence[tuple[str, bool]] = ()) -> str:
    """Two or three lines: the grasp and its intended semantics; what it realised; the simulators' verdicts
    (``(table, success)`` pairs, e.g. ``("mujoco fc", True)``)."""
    kind = ", ".join(x for x in (rec.coarse, rec.opposition) if x)
    head = f"{rec.grasp_id}: Feix {rec.feix_id} {rec.feix_name}" + (f" ({kind})" if kind else "")
    target = f"{rec.object}/{rec.intended_part}" if rec.intended_part else rec.object
    aff = f" ({rec.intended_affordance})" if rec.intended_affordance else ""
    lines = [f"{head} on {target}{aff}, fingers {', '.join(rec.intended_fingers) or '-'}",
             f"contacts: {', '.join(rec.contact_links) or 'none'}" + (" + palm" if rec.palm_contact else "")
             + f"; affordance vote {rec.affordance_vote or '-'}; fingers match {_yes(rec.fingers_match)}, "
             f"affordance match {_yes(rec.affordance_match)}"]
    if verdicts:
        lines.append("; ".join(f"{t}: {'held' if ok else 'dropped'}" for t, ok in verdicts))
    return "\n".join(lines)


@dataclass
class DatasetGrasps:
    """A dataset directory's grasp records and validation verdicts, and pictures of them.

        grasps = DatasetGrasps.open("out/demo")
        rec = grasps.select(obj="mug_000", feix_id=1)[0]
        picture = grasps.picture(rec)                     # (H, W, 3) uint8, views tiled under the caption
    """

    store: DatasetStore
    records: list[GraspRecord]
    verdicts: dict[str, list[tuple[str, bool]]]
    _assets: dict = field(default_factory=dict, repr=False)  # (object, scale) -> ObjectAsset, loaded once

    @classmethod
    def open(cls, path: str | os.PathLike[str]) -> DatasetGrasps:
        store = DatasetStore.open(path)
        if GRASPS_TABLE not in store.tables():
            raise DatasetError(f"{path}: the dataset has no grasps")
        records = sorted((GraspRecord.from_row(r) for r in store.read(GRASPS_TABLE).to_pylist()),
                         key=lambda r: r.grasp_id)
        if not records:
            raise DatasetError(f"{path}: the dataset has no grasps")
        verdicts: dict[str, list[tuple[str, bool]]] = {}
        for table in store.tables():
            if table.startswith("validation."):
                label = table.removeprefix("validation.").replace(".", " ")
                for row in store.read(table, columns=["grasp_id", "success"]).to_pylist():
                    if row["success"] is not None:
                        verdicts.setdefault(row["grasp_id"], []).append((label, bool(row["success"])))
        return cls(store, records, verdicts)

    def get(self, grasp_id: str) -> GraspRecord:
        for r in self.records:
            if r.grasp_id == grasp_id:
                return r
        raise DatasetError(f"{self.store.root}: no grasp {grasp_id!r}; grasp ids look like "
                           f"{self.records[0].grasp_id!r} (omnidex export or the grasps table list them)")

    def held(self, rec: GraspRecord) -> bool:
        """Whether some simulator held the grasp (in any validation table of the dataset)."""
        return any(ok for _, ok in self.verdicts.get(rec.grasp_id, ()))

    def select(self, obj: str | None = None, feix_id: int | None = None, held: bool = False) -> list[GraspRecord]:
        """The grasps of object ``obj`` and / or Feix type ``feix_id`` (and, with ``held``, that a simulator
        held), in grasp id order; none is an error that names what the dataset has."""
        out = self.records
        if obj is not None:
            out = [r for r in out if r.object == obj]
            if not out:
                have = sorted({r.object for r in self.records})
                raise DatasetError(f"{self.store.root}: no grasps of object {obj!r}; objects: {', '.join(have)}")
        if feix_id is not None:
            pool = out
            out = [r for r in pool if r.feix_id == feix_id]
            if not out:
                have = sorted({r.feix_id for r in pool if r.feix_id is not None})
                where = f" on {obj}" if obj else ""
                raise DatasetError(f"{self.store.root}: no grasps of type {feix_id}{where}; types: "
                                   f"{', '.join(map(str, have))}")
        if held:
            out = [r for r in out if self.held(r)]
            if not out:
                raise DatasetError(f"{self.store.root}: none of the {'matching ' if obj or feix_id else ''}grasps "
                                   "was held in simulation (omnidex validate DIR validates them)")
        return out

    def caption(self, rec: GraspRecord) -> str:
        return grasp_caption(rec, self.verdicts.get(rec.grasp_id, ()))

    def views(self, rec: GraspRecord, **kwargs) -> list[np.ndarray]:
        """:func:`render_grasp_views` of the record's grasp state on its object (contact links highlighted)."""
        from ..plugins import registry
        from ..sim.validate import dataset_object
        from .grasp import render_grasp_views

        hand = registry().shared("hands", rec.hand)
        asset = self._asset(rec.object, rec.object_scale, dataset_object)
        kwargs.setdefault("highlight_links", rec.contact_links)
        return render_grasp_views(hand, asset, rec.grasp_qpos, **kwargs)

    def picture(self, rec: GraspRecord, **kwargs) -> np.ndarray:
        """The record's views tiled under its caption."""
        from .grasp import compose_views

        return compose_views(self.views(rec, **kwargs), self.caption(rec))

    def _asset(self, name: str, scale: float, load):
        if (name, scale) not in self._assets:
            asset = load(self.store, name)
            self._assets[(name, scale)] = asset.at_scale(scale)
        return self._assets[(name, scale)]
