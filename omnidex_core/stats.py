"""Small statistics shared by the stages' benchmarks."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["wilson", "auc"]


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a rate of ``k`` successes in ``n`` trials (95 % for the default ``z``); (0, 0)
    for no trials."""
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def auc(score, label) -> float | None:
    """Area under the ROC curve of ``score`` for the boolean ``label`` (the probability that a positive scores
    above a negative, ties counting half); None without both classes."""
    from scipy.stats import rankdata

    s, y = np.asarray(score, np.float64), np.asarray(label, bool)
    pos, neg = int(y.sum()), int((~y).sum())
    if not pos or not neg:
        return None
    r = rankdata(s)
    return float((r[y].sum() - pos * (pos + 1) / 2) / (pos * neg))
