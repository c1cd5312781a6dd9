"""Success tables: success, penetration and match rates of a set of grasps, and the same per group of grasps.

:func:`quality_rates` is the success / penetration / match part of :func:`.metrics.dataset_metrics`;
:func:`breakdown` gives it per grasp type, opposition, object or intended part (``omnidex metrics --by``), so a
missed success target says which types or objects miss it. Tables in, numbers out.
"""

from __future__ import annotations

from typing import Any, Literal, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict

from .diversity import is_missing

__all__ = ["match_rate", "quality_rates", "BreakdownBy", "BREAKDOWNS", "GroupMetrics", "breakdown"]


def match_rate(values) -> float | None:
    """Fraction of True among the values that are set (None when none is)."""
    vals = [bool(v) for v in values if not is_missing(v)]
    return float(np.mean(vals)) if vals else None


def quality_rates(df, validation_df) -> dict[str, Any]:
    """Success, penetration and match rates over every grasp of the table."""
    out: dict[str, Any] = {}
    if "max_penetration_m" in df:
        pen = df["max_penetration_m"].dropna().to_numpy(dtype=float)
        if pen.size:
            out.update(mean_penetration_mm=float(pen.mean() * 1e3), max_penetration_mm=float(pen.max() * 1e3))

    success = None
    if validation_df is not None and len(validation_df):
        val = validation_df.drop_duplicates("grasp_id", keep="last").set_index("grasp_id")
        in_val = df["grasp_id"].isin(val.index)
        success = df["grasp_id"].map(val["success"]).where(in_val)
        ok = success.dropna().astype(bool)
        out.update(n_validated=int(ok.size), success_rate=float(ok.mean()) if ok.size else None)
        for col, name in (("pen_grasp_hand_object_m", "penetration"), ("pen_grasp_hand_hand_m", "self_penetration")):
            sp = df["grasp_id"].map(val[col]).dropna().to_numpy(dtype=float) if col in val else np.zeros(0)
            if sp.size:
                out.update({f"sim_mean_{name}_mm": float(sp.mean() * 1e3), f"sim_max_{name}_mm": float(sp.max() * 1e3)})

    for col, key in (("fingers_match", "fingers_match_rate"), ("affordance_match", "affordance_match_rate")):
        if col in df:
            out[key] = match_rate(df[col].tolist())
            if success is not None:
                kept = (success == True).to_numpy()  # noqa: E712 (NaN-safe elementwise test)
                out[f"{key}_kept"] = match_rate(df.loc[kept, col].tolist())
    return out


# -- breakdown -------------------------------------------------------------------------------------------------------
BreakdownBy = Literal["type", "opposition", "object", "part"]


BREAKDOWNS: tuple[str, ...] = get_args(BreakdownBy)


class GroupMetrics(BaseModel):
    """Success, penetration and match rates of one group of grasps (``omnidex metrics DIR --by ...``); the fields
    are :class:`DatasetMetrics`' of the same names, over the group's grasps."""

    model_config = ConfigDict(extra="forbid")

    group: str
    n_grasps: int
    n_validated: int = 0
    success_rate: float | None = None
    mean_penetration_mm: float | None = None
    fingers_match_rate: float | None = None
    affordance_match_rate: float | None = None
    fingers_match_rate_kept: float | None = None
    affordance_match_rate_kept: float | None = None


def _group_keys(df, by: str):
    """One key per row: ``"09 Palmar Pinch"`` (type), ``"mug_000/handle"`` (part), else the column's value."""
    def text(col: str):
        if col not in df:
            return df["grasp_id"].map(lambda _: "-")
        return df[col].map(lambda v: "-" if is_missing(v) or v == "" else str(v))

    if by == "type":
        ids = df["feix_id"].map(lambda v: "--" if is_missing(v) else f"{int(v):02d}")
        names = df["feix_name"].map(lambda v: "" if is_missing(v) else str(v)) if "feix_name" in df else ""
        return (ids + " " + names).str.rstrip()
    if by == "part":
        return text("object") + "/" + text("intended_part")
    return text(by)


def breakdown(grasps_df, validation_df=None, by: BreakdownBy = "type") -> list[GroupMetrics]:
    """:func:`dataset_metrics`' success, penetration and match rates per group of grasps: per grasp type
    (``"type"``: Feix id and name), opposition (pad / side / palm), object, or intended part of each object
    (``"part"``: ``object/part``); groups in key order. Where the success target is missed, this says which types
    or objects miss it."""
    if by not in BREAKDOWNS:
        raise ValueError(f"breakdown by {by!r}: expected one of {', '.join(BREAKDOWNS)}")
    df = grasps_df.reset_index(drop=True)
    val = None if validation_df is None else validation_df.drop_duplicates("grasp_id", keep="last")
    out = []
    for key, sub in df.groupby(_group_keys(df, by), sort=True):
        rows = sub.reset_index(drop=True)
        q = quality_rates(rows, None if val is None else val[val["grasp_id"].isin(rows["grasp_id"])])
        out.append(GroupMetrics(group=str(key), n_grasps=len(rows),
                                **{k: q[k] for k in GroupMetrics.model_fields if k in q}))
    return out
