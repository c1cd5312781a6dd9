"""The metrics as tables: the ablation's and one dataset's (rich, Markdown) and the per-group breakdown.

Formatting only: the numbers come from :func:`.metrics.dataset_metrics` (:class:`.metrics.DatasetMetrics` rows)
and :func:`.success.breakdown` (:class:`.success.GroupMetrics` rows).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from .metrics import DatasetMetrics
    from .success import GroupMetrics

__all__ = ["METRIC_COLUMNS", "DATASET_COLUMNS", "format_cell", "format_table", "markdown_table", "format_breakdown"]


#: (header, field, arrow, format) of the ablation table: the paper's dataset-table columns, then ours.
METRIC_COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    ("KL type", "kl_type", "↓", "{:.3f}"),
    ("STD trans (cm)", "std_translation_cm", "↑", "{:.3f}"),
    ("STD rot (rad)", "std_orientation_rad", "↑", "{:.3f}"),
    ("STD joint (rad)", "std_joint_rad", "↑", "{:.3f}"),
    ("AHD (cm)", "ahd_cm", "↓", "{:.3f}"),
    ("KL aff", "kl_affordance", "↓", "{:.3f}"),
    ("PCA1/3/5", "pca_cumulative", "↓", ""),
    ("success", "success_rate", "↑", "{:.1%}"),
    ("pen mean/max (mm)", "mean_penetration_mm", "↓", ""),
    ("fingers ok", "fingers_match_rate", "↑", "{:.1%}"),
    ("aff ok", "affordance_match_rate", "↑", "{:.1%}"),
    ("n", "n_grasps", "", "{}"),
)


def format_cell(m: DatasetMetrics, field: str, fmt: str) -> str:
    """One table cell: ``m``'s ``field`` in ``fmt`` ("-" when not computed; PCA as 1/3/5, penetration as mean/max)."""
    if field == "pca_cumulative":
        v = m.pca_cumulative
        return "/".join(f"{v[i]:.2f}" for i in (0, 2, 4) if i < len(v)) or "-"
    if field == "mean_penetration_mm":
        if m.mean_penetration_mm is None:
            return "-"
        return f"{m.mean_penetration_mm:.2f}/{m.max_penetration_mm:.2f}"
    v = getattr(m, field)
    return "-" if v is None else fmt.format(v)


#: One dataset's table (``omnidex metrics``): the ablation's columns and the plan's own KL(affordance), which a
#: method without a plan (the baseline) does not have.
_AFTER_KL_AFF = [f for _, f, _, _ in METRIC_COLUMNS].index("kl_affordance") + 1


DATASET_COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    METRIC_COLUMNS[:_AFTER_KL_AFF] + (("KL aff planned", "kl_affordance_planned", "↓", "{:.3f}"),)
    + METRIC_COLUMNS[_AFTER_KL_AFF:])


def format_table(rows: Mapping[str, DatasetMetrics], title: str = "Dataset metrics",
                 columns: Sequence[tuple[str, str, str, str]] = METRIC_COLUMNS):
    """A rich Table with one column per method (label -> metrics) and one row per ``columns`` entry (the
    ablation's ``METRIC_COLUMNS`` by default; transposed, so four methods fit a terminal)."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("metric")
    for label in rows:
        table.add_column(label, justify="right")
    for header, f, arrow, fmt in columns:
        table.add_row(f"{header} {arrow}".rstrip(), *(format_cell(m, f, fmt) for m in rows.values()))
    return table


def markdown_table(rows: Mapping[str, DatasetMetrics]) -> str:
    """The same table as Markdown, one row per method (for the README)."""
    head = "| method | " + " | ".join(f"{h} {a}".rstrip() for h, _, a, _ in METRIC_COLUMNS) + " |"
    sep = "|---" * (len(METRIC_COLUMNS) + 1) + "|"
    body = ["| " + label + " | " + " | ".join(format_cell(m, f, fmt) for _, f, _, fmt in METRIC_COLUMNS) + " |"
            for label, m in rows.items()]
    return "\n".join([head, sep, *body])


def format_breakdown(groups: Sequence[GroupMetrics], by: str, title: str = ""):
    """A rich Table with one row per group: grasps, success, realised fingers / affordance match (all grasps, and
    the kept ones), mean penetration (mm)."""
    from rich import box
    from rich.table import Table

    pct = lambda v: "-" if v is None else f"{v * 100:.1f}"  # noqa: E731
    table = Table(title=title or f"By {by} (rates in %)", box=box.SIMPLE_HEAD)
    table.add_column(by, no_wrap=True)
    for name in ("n", "success", "fingers", "aff", "kept\nfingers", "kept\naff", "pen\nmm"):
        table.add_column(name, justify="right", no_wrap=True)
    for g in groups:
        table.add_row(g.group, str(g.n_grasps), pct(g.success_rate), pct(g.fingers_match_rate),
                      pct(g.affordance_match_rate), pct(g.fingers_match_rate_kept), pct(g.affordance_match_rate_kept),
                      "-" if g.mean_penetration_mm is None else f"{g.mean_penetration_mm:.2f}")
    return table
