"""The report's plots as inline SVG text (matplotlib, no display needed)."""

from __future__ import annotations

import io
from collections.abc import Sequence

__all__ = ["bar_svg", "grouped_bar_svg"]

_BLUE, _ORANGE = "#4c78a8", "#f58518"


def _figure(n_bars: int, horizontal: bool):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "omnidex"  # the same SVG ids on every run
    if horizontal:
        return plt.subplots(figsize=(6.4, max(1.6, 0.26 * n_bars + 0.9)))
    return plt.subplots(figsize=(max(4.0, 0.32 * n_bars + 1.6), 3.2))


def _svg(fig) -> str:
    import matplotlib.pyplot as plt

    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]  # inline: without the XML prolog and doctype


def bar_svg(labels: Sequence[str], values: Sequence[float | None], *, title: str, xlabel: str,
            notes: Sequence[str] | None = None, percent: bool = False) -> str:
    """Horizontal bars, one per label (top to bottom); ``None`` values are left empty; ``notes`` are written at
    the bars' ends (e.g. "n=12")."""
    fig, ax = _figure(len(labels), horizontal=True)
    ys = list(range(len(labels)))[::-1]
    vals = [0.0 if v is None else float(v) * (100 if percent else 1) for v in values]
    ax.barh(ys, vals, color=_BLUE)
    ax.set_yticks(ys, labels, fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_title(title, fontsize=10)
    if percent:
        ax.set_xlim(0, 112)
    for y, v, raw, note in zip(ys, vals, values, notes or [""] * len(labels)):
        text = ("-" if raw is None else (f"{v:.0f} %" if percent else f"{v:g}")) + (f"  {note}" if note else "")
        ax.text(v, y, " " + text, va="center", fontsize=7)
    ax.spines[["top", "right"]].set_visible(False)
    return _svg(fig)


def grouped_bar_svg(labels: Sequence[str], series: dict[str, Sequence[float]], *, title: str, ylabel: str) -> str:
    """Vertical bars: one group per label, one bar per series (at most two series, blue then orange)."""
    import numpy as np

    fig, ax = _figure(len(labels), horizontal=False)
    x = np.arange(len(labels))
    width = 0.8 / max(1, len(series))
    for k, (name, vals) in enumerate(series.items()):
        ax.bar(x + (k - (len(series) - 1) / 2) * width, vals, width, label=name, color=(_BLUE, _ORANGE)[k % 2])
    ax.set_xticks(x, labels, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if len(series) > 1:
        ax.legend(fontsize=8, frameon=False)
    ax.spines[["top", "right"]].set_visible(False)
    return _svg(fig)
