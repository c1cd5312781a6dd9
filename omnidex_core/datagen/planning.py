"""Which part each work unit targets: the votes a type's start poses predict on each part (the plan's prior).

A hand placed for a type on a part touches more than the part where the part sits beside others: a wrap around a
mug's handle lays its fingers on the mug's body, whose contact samples then outvote the handle. Where the
Tax-DFCSampler puts the hand shows this before any optimisation, in two ways that :func:`vote_prior` averages:

- **the regions' rays**: the sampler casts each designated contact region onto the object along the force
  direction (``InitialPoses.target_labels``) and snaps the targets that land on another part back onto the
  intended one; predicted share ``1 - RAY_SLOPE * (share of the hits on other parts)``;
- **the relaxed vote**: the dataset's affordance vote (``semantics.contact_map``: object samples per part within
  ``delta`` of the hand) cast on the start poses with ``delta`` = ``PRIOR_DELTA`` (the hand stands a clearance
  off the object there); predicted share ``PRIOR_FLOOR + (1 - PRIOR_FLOOR) * (share of poses voting for the
  part)`` (the optimiser's vote term realises some of the rest).

The rest of each share goes to the other parts as the hits / votes did. Over 191 (object, type, part) units of
three 5-object LEAP runs at 8 grasps per unit (``benchmarks/diagnostics/bench_vote_prior.py`` on one run per
plan; docs/experiments.md), correlation
with the unit's realised affordance match: rays 0.61, relaxed vote 0.78, average 0.78; among the parts of one type
on one object (what the plan chooses between) 0.52 / 0.87 / 0.87; among the types planned on one part 0.24 /
0.28 / 0.35. :func:`~.units.balance_parts` plans with them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from .configuration import DataGenError

if TYPE_CHECKING:
    from ..hands.model import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["PRIOR_DELTA", "PRIOR_FLOOR", "RAY_SLOPE", "vote_prior", "prior_components", "shares_from_rays",
           "shares_from_votes"]

#: Contact distance of the relaxed vote on the start poses (m).
PRIOR_DELTA = 0.02
#: Share of grasps that realise the part when no start pose votes for it (0.40 over the 40 such units of the runs
#: above, printed by benchmarks/bench_vote_prior.py).
PRIOR_FLOOR = 0.4
#: Realised share = 1 - RAY_SLOPE * (ray hits on other parts), fitted by eye to the same runs (the bench prints
#: the realised match by bins of this prediction: <= 0.5 -> 0.38, 0.5-0.7 -> 0.58, 0.7-0.85 -> 0.77, above 0.94).
RAY_SLOPE = 0.8


def _split(part: str, match: float, others: list[str]) -> dict[str, float]:
    shares = {part: match}
    for v in sorted(set(others)):
        shares[v] = (1.0 - match) * others.count(v) / len(others)
    return shares


def shares_from_rays(labels: np.ndarray, part_names: list[str], part: str) -> dict[str, float]:
    """Predicted vote shares of a unit targeting ``part`` from its regions' ray-hit part labels (-1: no hit)."""
    hits = np.asarray(labels).ravel()
    hits = hits[hits >= 0]
    pid = list(part_names).index(part)
    others = [part_names[int(i)] for i in hits if i != pid]
    if not len(hits) or not others:
        return {part: 1.0}
    return _split(part, 1.0 - RAY_SLOPE * len(others) / len(hits), others)


def shares_from_votes(votes: list[str], part: str) -> dict[str, float]:
    """Predicted vote shares of a unit targeting ``part`` from its start poses' relaxed votes ("" = no vote; such
    a pose counts for the part: nothing else is near either)."""
    votes = [v or part for v in votes]
    others = [v for v in votes if v != part]
    if not others:
        return {part: 1.0}
    return _split(part, PRIOR_FLOOR + (1.0 - PRIOR_FLOOR) * (1.0 - len(others) / len(votes)), others)


def prior_components(hand: "HandModel", asset: "ObjectAsset", grasp_type: Any, part: str, seed: int, n: int,
                     contacts: dict | None = None, initial: dict | None = None
                     ) -> tuple[dict[str, float], dict[str, float]] | None:
    """The two predictions :func:`vote_prior` averages, (regions' rays, relaxed vote), from the sampler's initial
    poses drawn with ``seed``; None when the sampler finds no admissible start on the part."""
    from .initial import sample_starts
    from .semantics import affordance_votes, contact_map, part_counts
    from ..hands.rotation import rotmat_to_quat_wxyz

    try:
        _, _, init = sample_starts(hand, asset, grasp_type, n, np.random.default_rng(seed), part=part,
                                   contacts=contacts, initial=initial)
    except DataGenError:
        return None
    qpos = torch.cat([init.wrist_pos, rotmat_to_quat_wxyz(init.wrist_rot), init.q], dim=1).to(hand.dtype)
    cm = contact_map(hand, asset, qpos, delta=PRIOR_DELTA)
    names = asset.part_names
    votes = affordance_votes(part_counts(cm, len(names)).cpu().numpy(), names)
    return shares_from_rays(init.target_labels.cpu().numpy(), names, part), shares_from_votes(votes, part)


def vote_prior(hand: "HandModel", asset: "ObjectAsset", grasp_type: Any, part: str, seed: int, n: int,
               contacts: dict | None = None, initial: dict | None = None) -> dict[str, float] | None:
    """Predicted vote shares (part -> share, summing to 1) of ``n`` grasps of ``grasp_type`` on ``part``, from the
    sampler's initial poses drawn with ``seed`` (a unit's seed: the poses that unit starts from when it is planned
    this part); None when the sampler finds no admissible start on the part (the unit would fall back)."""
    both = prior_components(hand, asset, grasp_type, part, seed, n, contacts, initial)
    if both is None:
        return None
    rays, relaxed = both
    return {p: 0.5 * (rays.get(p, 0.0) + relaxed.get(p, 0.0)) for p in dict.fromkeys([*rays, *relaxed])}
