"""Value objects passed between the DataGen stages (the paper's OmniDexDataGen).

Pipeline for one work unit (object x grasp type x batch), each stage a plain function:

    G      = f_config(grasp_type, hand, asset, rng)            configuration.py   GraspConfiguration
    C      = sample_primary_contacts(asset, G, n, rng)          contacts.py        PrimaryContacts  (AC-Sampler)
    init   = sample_initial_poses(hand, asset, G, C, rng)       initial.py         InitialPoses     (Tax-DFCSampler)
    res    = optimise(hand, asset, init, cfg)                   optimize.py        OptimResult
    states = derive_states(hand, asset, res)                    states.py          GraspBatch (pregrasp/grasp/squeeze)
    sem    = realised_semantics(hand, asset, states)            semantics.py       RealisedSemantics
    -> validation (omnidex_core.sim) -> GraspRecord rows (omnidex_core.dataset.records)

Conventions: everything is in the OBJECT frame (object mesh as stored, metres); batches are torch tensors on the
hand's device/dtype; rotations are (B, 3, 3) matrices (6-D inside the optimiser); joints are the hand's actuated
vector (B, n_dof) in ``hand.joint_names`` order. Region indices index ``hand.meta.regions`` (ContactRegion:
name, finger, link, kind in pad|tip|side|palm, start/stop into ``HandState.contact_points``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import torch

__all__ = ["GraspConfiguration", "PrimaryContacts", "InitialPoses", "OptimResult", "GraspBatch",
           "RealisedSemantics"]


@dataclass(frozen=True)
class GraspConfiguration:
    """G = {S_f, S_l, S_c, v, c} for one grasp type on one hand (v and c are per sample: see InitialPoses).

    active_fingers: S_f, hand finger names that take part (e.g. ("thumb", "index")).
    contact_links:  S_l, finger -> the hand links of that finger that touch (palm link under key "palm").
    contact_regions: S_c, indices into hand.meta.regions that must touch the object.
    primary_regions: the two opposing regions whose contacts the AC-Sampler samples (first = thumb side /
        palm for palm opposition, second = the opposing digit).
    opposition: "pad" | "side" | "palm".
    pregrasp_pose: the canonical hand pose the sampler starts from ("pad_pregrasp", "side_pregrasp",
        "power_pregrasp", ...).
    part: the object part (name) the grasp targets; affordance: that part's affordance class.
    """

    feix_id: int
    feix_name: str
    coarse: str
    opposition: str
    active_fingers: tuple[str, ...]
    contact_links: dict[str, tuple[str, ...]]
    contact_regions: tuple[int, ...]
    primary_regions: tuple[int, int]
    pregrasp_pose: str
    part: str
    affordance: str
    palm_contact: bool = False
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class PrimaryContacts:
    """N sampled pairs of primary contact points on the target part (AC-Sampler output)."""

    points: torch.Tensor  # (N, 2, 3) object frame
    normals: torch.Tensor  # (N, 2, 3) outward unit surface normals
    dfc: torch.Tensor  # (N,) ||G c||^2 of each pair (lower = closer to force closure)
    part: str
    stats: dict[str, float] = field(default_factory=dict)  # sampler bookkeeping (candidates, acceptance, ...)


# InitialPoses fields that are one per unit rather than one per row (InitialPoses.concat keeps the first unit's)
_SHARED = ("target_regions", "active_joints", "config")


@dataclass
class InitialPoses:
    """B initial hand poses (Tax-DFCSampler output) with the contact targets the optimiser pulls towards."""

    wrist_pos: torch.Tensor  # (B, 3)
    wrist_rot: torch.Tensor  # (B, 3, 3)
    q: torch.Tensor  # (B, n_dof)
    center: torch.Tensor  # (B, 3) grasp centre c
    force_dir: torch.Tensor  # (B, 3) unit force direction v (from the first primary contact to the second)
    target_points: torch.Tensor  # (B, K, 3) one object target point per contact region in `target_regions`
    target_normals: torch.Tensor  # (B, K, 3) outward object normals at the targets
    target_regions: tuple[int, ...]  # (K,) region index (hand.meta.regions) each target belongs to
    active_joints: torch.Tensor  # (n_dof,) bool: joints the optimiser may move (active fingers)
    collisions: torch.Tensor  # (B,) long: skeleton-object collision count that passed the threshold
    config: GraspConfiguration
    stats: dict[str, float] = field(default_factory=dict)  # sampler bookkeeping (acceptance rate, rounds, ...)
    # (B, K) long: the object part each target's ray projection hit before snapping to the target part (-1: the
    # ray missed and the SDF projected it): where the designated regions land as placed (datagen.planning)
    target_labels: torch.Tensor | None = None

    @classmethod
    def concat(cls, inits: "list[InitialPoses]") -> "InitialPoses":
        """One batch of several units' poses, rows in order; the units must share the configuration's regions and
        moving joints (the first unit's ``target_regions``, ``active_joints`` and ``config`` are kept, ``stats``
        dropped)."""
        per_row = {}
        for f in fields(cls):
            if f.name in _SHARED or f.name == "stats":
                continue
            vals = [getattr(i, f.name) for i in inits]  # an optional one (target_labels) only if every unit has it
            per_row[f.name] = torch.cat(vals) if all(v is not None for v in vals) else None
        return cls(**per_row, **{n: getattr(inits[0], n) for n in _SHARED})


@dataclass
class OptimResult:
    """Optimised hand poses (grasp state) and the final energy terms per sample."""

    wrist_pos: torch.Tensor  # (B, 3)
    wrist_rot: torch.Tensor  # (B, 3, 3)
    q: torch.Tensor  # (B, n_dof)
    energies: dict[str, torch.Tensor]  # name -> (B,), e.g. align, dfc, pen, spen, joints, total
    init: InitialPoses | None = None
    # (B, K) long, indices into HandState.contact_points of each sample's final contacts when they are not given
    # by init.target_regions (the DexGraspNet-style baseline's 4 resampled contacts); None for ours
    contact_index: torch.Tensor | None = None

    def rows(self, sl: slice, init: InitialPoses | None = None) -> "OptimResult":
        """These rows of the result (copies), with ``init`` as their initial poses."""
        return OptimResult(self.wrist_pos[sl].clone(), self.wrist_rot[sl].clone(), self.q[sl].clone(),
                           {k: v[sl].clone() for k, v in self.energies.items()}, init,
                           None if self.contact_index is None else self.contact_index[sl].clone())


@dataclass
class GraspBatch:
    """The three hand states per grasp; qpos layout = wrist xyz, wrist quat wxyz, joints (benchmark layout)."""

    pregrasp: torch.Tensor  # (B, 7 + n_dof)
    grasp: torch.Tensor  # (B, 7 + n_dof)
    squeeze: torch.Tensor  # (B, 7 + n_dof)


@dataclass
class RealisedSemantics:
    """What each grasp actually touches (contact semantic map summary)."""

    contact_links: list[list[str]]  # per grasp: hand links within delta of the object
    contact_fingers: list[list[str]]  # per grasp: fingers with a link in contact
    palm_contact: list[bool]
    part_counts: list[dict[str, int]]  # per grasp: object part -> number of in-contact object points
    affordance_vote: list[str]  # per grasp: part with most in-contact points ("" when none)
    max_penetration: torch.Tensor  # (B,) metres, deepest hand-object interpenetration (>= 0)
