"""What ``omnidex metrics`` reports of a dataset's ``reasoning`` table: how often the reasoning agrees with
DataGen's realised semantics (contact fingers, palm contact, the voted part) and with what DataGen intended
(Feix type, coarse class, part), and the dataset's type and affordance distributions measured from the reasoning
labels: KL(type) over the hand's feasible types and KL(affordance) over each object's candidate parts (DataGen's
:func:`~omnidex_core.datagen.diversity.kl_from_uniform` and :func:`~omnidex_core.datagen.diversity.affordance_kl`,
with the reasoning's part in place of the vote).

    m = reasoning_metrics("out/demo")        # None when the dataset has no reasoning table
"""

from __future__ import annotations

import os
from typing import Any, Mapping, Sequence

import numpy as np
from pydantic import BaseModel

from .dataset import REASONING_TABLE

__all__ = ["ReasoningMetrics", "reasoning_metrics", "format_reasoning_metrics"]


class ReasoningMetrics(BaseModel):
    table: str
    grasps: int
    answered: int
    failed: int
    fingers_agree: float | None  # reasoning's contact fingers == DataGen's realised ones
    palm_agree: float | None
    part_agree: float | None  # reasoning's part == the affordance vote
    type_agree_intended: float | None  # reasoning's Feix type == the intended one
    coarse_agree_intended: float | None
    part_agree_intended: float | None
    kl_type: float | None
    kl_affordance: float | None


def _rate(flags: list[bool]) -> float | None:
    return float(np.mean(flags)) if flags else None


def reasoning_metrics(path: str | os.PathLike[str], table: str = REASONING_TABLE,
                      target_parts: Mapping[str, Sequence[str]] | None = None) -> ReasoningMetrics | None:
    from ..datagen import affordance_kl, kl_from_uniform
    from ..dataset import DatasetStore
    from ..taxonomy import feasible_types

    store = DatasetStore.open(path)
    if not store.part_files(table):
        return None
    r = store.to_pandas(table)
    g = store.to_pandas("grasps")
    df = g.merge(r, on="grasp_id", how="inner", suffixes=("", "_r"))
    ok = df[df["error"].isna()]
    fingers = [set(a) == set(b) for a, b in zip(ok["contact_fingers"], ok["contact_fingers_r"])]
    palm = [bool(a) == bool(b) for a, b in zip(ok["palm_contact"], ok["palm_contact_r"])]
    part = [a == b for a, b in zip(ok["affordance_vote"], ok["part"])]
    intended = ok[ok["feix_id"].notna()]
    t_int = [int(a) == int(b) for a, b in zip(intended["feix_id"], intended["feix_id_r"])]
    c_int = [a == b for a, b in zip(ok["coarse"], ok["coarse_r"]) if a]
    p_int = [a == b for a, b in zip(ok["intended_part"], ok["part"]) if a]
    kl_t = None
    if len(ok):
        hand = str(ok["hand"].iloc[0])
        from ..plugins import registry

        ids = [ft.type.id for ft in feasible_types(list(registry().create("hands", hand).fingers), hand)]
        counts = [int((ok["feix_id_r"] == i).sum()) for i in ids]
        kl_t = kl_from_uniform(counts) if sum(counts) else None
    kl_a = None
    if len(ok):
        frame = ok.assign(reasoning_part=ok["part"])
        kl_a = affordance_kl(frame, target_parts, column="reasoning_part")[0]
    return ReasoningMetrics(table=table, grasps=len(r), answered=len(ok), failed=int(r["error"].notna().sum()),
                            fingers_agree=_rate(fingers), palm_agree=_rate(palm), part_agree=_rate(part),
                            type_agree_intended=_rate(t_int), coarse_agree_intended=_rate(c_int),
                            part_agree_intended=_rate(p_int), kl_type=kl_t, kl_affordance=kl_a)


def format_reasoning_metrics(m: ReasoningMetrics):
    from rich.table import Table

    t = Table(title=f"reasoning ({m.table}: {m.answered} of {m.grasps} answered, {m.failed} failed)")
    for col in ("fingers = DataGen", "palm = DataGen", "part = vote", "type = intended", "coarse = intended",
                "part = intended", "KL type (reasoned)", "KL aff (reasoned)"):
        t.add_column(col, justify="right")

    def pct(v: Any) -> str:
        return "-" if v is None else f"{100 * v:.1f} %"

    def num(v: Any) -> str:
        return "-" if v is None else f"{v:.3f}"

    t.add_row(pct(m.fingers_agree), pct(m.palm_agree), pct(m.part_agree), pct(m.type_agree_intended),
              pct(m.coarse_agree_intended), pct(m.part_agree_intended), num(m.kl_type), num(m.kl_affordance))
    return t
