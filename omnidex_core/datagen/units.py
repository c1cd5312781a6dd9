"""A DataGen job's work units: their keys, their seeds and the plan of their target parts.

A job = hand x objects x grasp types x ``per_type`` grasps, split into work units of at most ``batch`` grasps
(object x type x batch index). Each unit has its own seed, derived from the job seed and the unit key
(:func:`unit_seed`), so any worker produces the same grasps for the same unit and a re-run can skip the units a
dataset already holds. :func:`balance_parts` plans each unit's target part. Light (no torch): a later stage that
runs per-unit jobs (a Reasoner's labelling, GraspNet's sampling) can key and seed its units the same way.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .settings import PART_PLANS, GenerateConfig

__all__ = ["WorkUnit", "unit_key", "unit_seed", "plan_units", "balance_parts"]


@dataclass(frozen=True)
class WorkUnit:
    key: str
    object: str
    feix_id: int
    index: int  # batch index within (object, type)
    size: int  # grasps in this unit
    part: str | None = None  # planned target part (tried first; None = drawn by f_config)


def unit_key(obj: str, feix_id: int, index: int) -> str:
    return f"{obj}|t{feix_id:02d}|b{index:03d}"


def unit_seed(job_seed: int, key: str) -> int:
    """A per-unit seed: the same for the same job seed and unit, independent of scheduling."""
    digest = hashlib.sha256(f"{job_seed}:{key}".encode()).digest()
    return int.from_bytes(digest[:8], "little") & 0x7FFF_FFFF_FFFF_FFFF


def plan_units(cfg: GenerateConfig, feasible: Callable[[str, int], str] | None = None,
               parts: Callable[[str, int], Sequence[str]] | None = None,
               prior: Callable[[str, int, str], dict[str, float] | None] | None = None
               ) -> tuple[list[WorkUnit], list[tuple[str, int, str]]]:
    """All work units of a job, and the (object, type, reason) pairs skipped as infeasible.

    ``parts(object, type)``: the parts that type may target on that object; given (and ``cfg.balance_parts``),
    each unit is planned a part by :func:`balance_parts` (with ``prior``: by the votes it predicts)."""
    units, skipped = [], []
    n_batches = math.ceil(cfg.per_type / cfg.batch)
    for obj in cfg.objects:
        for t in cfg.types:
            if feasible is not None:
                reason = feasible(obj, t)
                if reason:
                    skipped.append((obj, t, reason))
                    continue
            for b in range(n_batches):
                size = min(cfg.batch, cfg.per_type - b * cfg.batch)
                units.append(WorkUnit(unit_key(obj, t, b), obj, t, b, size))
    if parts is not None and cfg.balance_parts and cfg.method == "omnidex":
        units = balance_parts(units, parts, cfg.seed, prior, cfg.part_plan)
    return units, skipped


def balance_parts(units: Sequence[WorkUnit], parts: Callable[[str, int], Sequence[str]], seed: int = 0,
                  prior: Callable[[str, int, str], dict[str, float] | None] | None = None,
                  mode: str = "match") -> list[WorkUnit]:
    """Plan a target part per unit so that each object's parts get grasps as evenly as possible.

    Greedy, most constrained first: per object, the units whose type can target the fewest parts choose first, each
    the feasible part with the fewest grasps planned so far, ties broken by a hash of the job seed, unit and part
    (so the plan is the same on every run and resume). Units keep their order; a unit with no feasible part keeps
    ``part=None``.

    ``prior(object, type, part)``: the predicted vote shares of that type's grasps on that part
    (:func:`~.planning.vote_prior`; None: the sampler finds no start there, so the part is planned only when no
    other is). With it (``mode`` "match" or "votes") the plan minimises sum(grasps per part ^ 2) + sum(size^2 *
    (1 - share)) over the units, the share being that of the unit's grasps predicted to vote for its part:
    "match" counts the grasps planned per part, so the balance comes first and among equally balanced plans
    each part goes to the types predicted to realise it (a mug's handle to the pinches, its body to the wraps
    that would touch the body from the handle); "votes" counts the grasps predicted to vote for each part, which
    balances the realised parts at the price of planning more types on parts they are predicted to miss. The
    greedy takes that cost unit by unit, then a local search (`_PartPlan.improve`) moves or swaps units while it
    falls. "count" (or no prior): the plain rule above."""
    if mode not in PART_PLANS:
        raise ValueError(f"mode must be one of {PART_PLANS}, got {mode!r}")
    if prior is None:
        mode = "count"
    planned: dict[str, str] = {}
    by_obj: dict[str, list[WorkUnit]] = {}
    for u in units:
        by_obj.setdefault(u.object, []).append(u)
    for obj, group in by_obj.items():
        options, shares = {}, {}
        for u in group:
            opts = list(parts(obj, u.feix_id))
            # a unit with one part has no choice: its prior is needed only to count its votes
            ask = mode != "count" and (len(opts) > 1 or mode == "votes")
            pr = {p: prior(obj, u.feix_id, p) if ask else {p: 1.0} for p in opts}
            # parts the sampler cannot start on: only when nothing else is left
            options[u.key] = [p for p in opts if pr[p] is not None] or opts
            shares[u.key] = {p: pr[p] or {p: 1.0} for p in opts}
        plan = _PartPlan(shares, planned, votes=mode == "votes")
        for u in sorted(group, key=lambda u: (len(options[u.key]), u.feix_id, u.index)):
            if options[u.key]:
                plan.place(u, min(options[u.key], key=lambda p: (round(plan.delta(u, p), 9),
                                                                 unit_seed(seed, f"{u.key}|{p}"))))
        if mode != "count":
            plan.improve([u for u in group if options[u.key]], options)
    return [dataclasses.replace(u, part=planned.get(u.key)) for u in units]


class _PartPlan:
    """One object's plan and its cost, sum over parts of counted grasps^2 + sum over units of size^2 * (1 - share
    of its grasps predicted to vote for its part) (:func:`balance_parts`)."""

    def __init__(self, shares: dict[str, dict[str, dict[str, float]]], planned: dict[str, str], votes: bool):
        self.shares, self.planned, self.votes = shares, planned, votes
        self.counts: dict[str, float] = {}

    def _counted(self, u: WorkUnit, p: str) -> dict[str, float]:
        return {q: u.size * s for q, s in self.shares[u.key][p].items()} if self.votes else {p: float(u.size)}

    def _miss(self, u: WorkUnit, p: str) -> float:
        return u.size ** 2 * (1.0 - self.shares[u.key][p].get(p, 0.0))

    def _shift(self, add: dict[str, float], sub: dict[str, float]) -> float:
        """Change of sum(counts^2) when ``add`` is counted and ``sub`` no longer is."""
        keys = set(add) | set(sub)
        return sum((self.counts.get(q, 0.0) + add.get(q, 0.0) - sub.get(q, 0.0)) ** 2 - self.counts.get(q, 0.0) ** 2
                   for q in keys)

    def _apply(self, add: dict[str, float], sub: dict[str, float]) -> None:
        for q in set(add) | set(sub):
            self.counts[q] = self.counts.get(q, 0.0) + add.get(q, 0.0) - sub.get(q, 0.0)

    def delta(self, u: WorkUnit, p: str) -> float:
        """Cost added by planning the (unplanned) unit ``u`` on ``p``."""
        return self._shift(self._counted(u, p), {}) + self._miss(u, p)

    def place(self, u: WorkUnit, p: str) -> None:
        self._apply(self._counted(u, p), {})
        self.planned[u.key] = p

    def improve(self, group: list[WorkUnit], options: dict[str, list[str]], max_passes: int = 50) -> None:
        """Local search: move a unit to another of its parts, or swap two units' parts, while the cost falls. The
        greedy alone is order-bound: a wrap planned on a handle before the pinches that realise it better would
        stay there."""
        for _ in range(max_passes):
            improved = False
            for u in group:
                old = self.planned[u.key]
                for p in options[u.key]:
                    if p == old:
                        continue
                    add, sub = self._counted(u, p), self._counted(u, old)
                    if self._shift(add, sub) + self._miss(u, p) - self._miss(u, old) < -1e-9:
                        self._apply(add, sub)
                        self.planned[u.key], improved, old = p, True, p
            for i, u in enumerate(group):
                for v in group[i + 1:]:
                    pu, pv = self.planned[u.key], self.planned[v.key]
                    if pu == pv or pv not in options[u.key] or pu not in options[v.key]:
                        continue
                    add = _merged(self._counted(u, pv), self._counted(v, pu))
                    sub = _merged(self._counted(u, pu), self._counted(v, pv))
                    gain = (self._shift(add, sub) + self._miss(u, pv) + self._miss(v, pu) - self._miss(u, pu)
                            - self._miss(v, pv))
                    if gain < -1e-9:
                        self._apply(add, sub)
                        self.planned[u.key], self.planned[v.key], improved = pv, pu, True
            if not improved:
                return


def _merged(a: dict[str, float], b: dict[str, float]) -> dict[str, float]:
    out = dict(a)
    for q, v in b.items():
        out[q] = out.get(q, 0.0) + v
    return out
