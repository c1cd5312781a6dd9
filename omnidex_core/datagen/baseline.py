"""The paper's baseline row (1), DexGraspNet-style synthesis without semantics, and the ablation rows (2), (3).

Row (1) ``dexgraspnet`` (init ``dexgraspnet``, contacts ``global``, energy ``dexgraspnet``):

* **Initialisation** (:func:`dexgraspnet_init`): the object's convex hull is inflated by ``hull_inflate`` (every
  hull vertex pushed away from the hull centroid), ``hull_oversample * B`` points are sampled on the inflated
  hull and thinned to B by farthest-point sampling; for each point p the closest point c of the original hull gives
  the approach direction n = (c - p) / |c - p|. The palm normal is aimed along n tilted by an angle uniform in
  [0, ``deviate_deg``] about a random axis perpendicular to n, the hand is rolled by a uniform angle about that
  direction, and the palm centre is put at p backed off by a distance uniform in ``back_off``. Joints: the
  canonical ``init_pose`` plus a normal jitter of ``joint_jitter`` x (upper - lower), truncated at 2 sigma and
  clamped into the limits.
* **Contacts**: ``n_contacts`` (4) indices into the hand's contact candidates (``HandState.contact_points``, every
  region's points), uniform at start; at every step each index is redrawn uniformly with probability
  ``switch_prob`` (0.5).
* **Energy**: ``energies.dexgraspnet_energy`` -- E = E_fc + 100 E_dis + 100 E_pen + 10 E_spen + E_joints.
* **Optimiser** (:func:`anneal`): parameters x = [translation (3), 6-D rotation (6), joints (n_dof)];
  one RMSProp-normalised step x' = x - s g / (sqrt(r') + 1e-6), r' = ``rms_decay`` r + (1 - ``rms_decay``) g^2
  (per sample and coordinate; DexGraspNet weighs the new squared gradient by 0.98, i.e. ``rms_decay`` = 0.02),
  with the contact switch, then Metropolis: accept with probability min(1, exp((E - E') / T)); a rejected sample
  keeps its pose, contacts and gradient. s = ``step_size`` x ``step_decay`` ^ floor(t / ``step_period``)
  (0.005, x0.95 every 50 steps), T = ``temperature`` x ``temperature_decay`` ^ floor(t / ``temperature_period``)
  (18, x0.95 every 30 steps). ``steps`` defaults to 6000 (DexGraspNet); the ablation runs the same step budget as
  ours. The returned joints are clamped into the limits and the energies re-evaluated there.

Ablation hooks (:class:`AblationSpec` = init x contacts x energy):

* init ``tax_dfc`` -- row (2): the annealing optimiser and energy start from the Tax-DFCSampler's
  ``InitialPoses`` (with contacts ``global`` the AC-Sampler and Tax-DFCSampler see the object as one part,
  :func:`whole_object_view`, so primary contacts and targets lie anywhere on it); the contact candidates are the
  points of the configuration's designated regions (``init.target_regions``) and only ``init.active_joints`` move
  (``contact_pool`` / ``move_joints`` = ``"auto"``; ``"all"`` gives DexGraspNet's choices).
* contacts ``affordance`` -- row (3): DexGraspNet's initialisation restricted to inflated-hull points whose nearest
  object surface sample lies on the target part (``config.part``), and its contact points pulled onto that part:
  E_dis gains sum_k relu(d_part(c_k) - h) (weight ``weights.dis``), d_part = distance to the nearest of
  ``n_part_points`` samples of the part, h = their mean spacing sqrt(area / n) -- so a contact on the part pays
  exactly DexGraspNet's |sdf|, one off the part is pulled towards it. The energy term is reported as ``part``.
* energy ``ours`` -- our optimiser (``optimize.optimise``); it needs the Tax-DFCSampler's targets, so it requires
  init ``tax_dfc`` (that cell with contacts ``affordance`` is the full method, row (4)).

The pipeline's method names map to cells through :data:`METHOD_SPECS`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field

from ..hands.rotation import matrix_to_rot6d, rot6d_to_matrix
from .configuration import DataGenError
from .energies import (dexgraspnet_energy, object_sdf, penetration_hand_into_object,
                       penetration_object_into_hand, region_point_index)
from .initial import farthest_points
from .optimize import ObjectGeometry, object_geometry
from .settings import BaselineConfig
from .types import GraspConfiguration, InitialPoses, OptimResult

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset

__all__ = ["BaselineConfig", "AblationSpec", "METHOD_SPECS", "dexgraspnet_init", "anneal", "metropolis_accept",
           "run_baseline", "run_ablation", "PartTarget", "part_target", "AnnealTrace", "whole_object_view",
           "WHOLE_OBJECT"]


class AblationSpec(BaseModel):
    """One cell of the ablation grid: init x contacts x energy/optimiser."""

    model_config = ConfigDict(extra="forbid")

    init: Literal["dexgraspnet", "tax_dfc"] = "dexgraspnet"
    contacts: Literal["global", "affordance"] = "global"
    energy: Literal["dexgraspnet", "ours"] = "dexgraspnet"

    def check(self) -> "AblationSpec":
        if self.energy == "ours" and self.init != "tax_dfc":
            raise DataGenError(f"ablation cell {self.model_dump()}: energy 'ours' needs init 'tax_dfc' (our "
                               "optimiser pulls designated regions to the Tax-DFCSampler's targets); valid cells: "
                               "init dexgraspnet|tax_dfc x contacts global|affordance with energy dexgraspnet, "
                               "or init tax_dfc with energy ours")
        return self


#: The paper's table rows as the pipeline names them.
METHOD_SPECS: dict[str, AblationSpec] = {
    "dexgraspnet": AblationSpec(init="dexgraspnet", contacts="global", energy="dexgraspnet"),
    "dexgraspnet+tax_dfc": AblationSpec(init="tax_dfc", contacts="global", energy="dexgraspnet"),
    "dexgraspnet+ac": AblationSpec(init="dexgraspnet", contacts="affordance", energy="dexgraspnet"),
    "omnidex": AblationSpec(init="tax_dfc", contacts="affordance", energy="ours"),
}


# -- affordance part target ----------------------------------------------------------------------------------------
class PartTarget:
    """Surface samples (N, 3) of the target part and their mean spacing h (m)."""

    def __init__(self, name: str, points: torch.Tensor, spacing: float):
        self.name, self.points, self.spacing = name, points, spacing

    def excess(self, points: torch.Tensor) -> torch.Tensor:
        """sum_k relu(d_part(points_k) - h) for points (B, K, 3) -> (B,)."""
        d = torch.cdist(points, self.points[None].expand(points.shape[0], -1, -1)).amin(-1)
        return torch.relu(d - self.spacing).sum(-1)


def part_target(asset: "ObjectAsset", part: str, n: int = 512, seed: int = 0, dtype=torch.float32,
                device: Any = "cpu") -> PartTarget:
    if part not in asset.part_names:
        raise DataGenError(f"object {asset.name!r} has no part {part!r}; parts: {', '.join(asset.part_names)}")
    s = asset.sample_surface(n, seed=seed, part=part)
    area = asset.part_areas()[part]
    return PartTarget(part, torch.as_tensor(s.points, dtype=dtype, device=device), math.sqrt(area / n))


# -- initialisation ----------------------------------------------------------------------------------------------
def _perpendicular(v: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A random unit vector perpendicular to each row of v (B, 3)."""
    r = rng.normal(size=v.shape)
    r = r - (r * v).sum(-1, keepdims=True) * v
    bad = np.linalg.norm(r, axis=-1) < 1e-6
    if bad.any():
        alt = np.where(np.abs(v[bad, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        r[bad] = alt - (alt * v[bad]).sum(-1, keepdims=True) * v[bad]
    return r / np.linalg.norm(r, axis=-1, keepdims=True)


def dexgraspnet_init(hand: "HandModel", asset: "ObjectAsset", batch: int, rng: np.random.Generator,
                     cfg: BaselineConfig | None = None, part: str | None = None,
                     config: GraspConfiguration | None = None) -> InitialPoses:
    """B DexGraspNet-style initial poses around the object (module doc); ``part`` restricts the hull points to
    those over that part (affordance contacts). Returned as ``InitialPoses`` with no targets: ``center`` = the
    closest hull point, ``force_dir`` = the approach direction n, every joint active."""
    import trimesh

    cfg = cfg or BaselineConfig()
    dt, dev = hand.dtype, hand.device
    hull = asset.mesh.convex_hull
    cen = np.asarray(hull.vertices).mean(0)
    v = np.asarray(hull.vertices) - cen
    v = v + cfg.hull_inflate * v / np.linalg.norm(v, axis=1, keepdims=True).clip(1e-9)
    inflated = trimesh.convex.convex_hull(v + cen)
    dense, _ = trimesh.sample.sample_surface(inflated, batch * cfg.hull_oversample,
                                             seed=int(rng.integers(2 ** 31)))
    dense = np.asarray(dense)
    if part is not None:
        s = asset.sample_surface(4096, seed=int(rng.integers(2 ** 31)))
        near = torch.cdist(torch.as_tensor(dense), torch.as_tensor(s.points)).argmin(1).numpy()
        on_part = s.labels[near] == asset.part_index(part)
        if on_part.any():
            dense = dense[on_part]
    pick = farthest_points(torch.as_tensor(dense), batch, int(rng.integers(len(dense)))).numpy()
    if len(pick) < batch:  # fewer candidates than samples: reuse them (different tilts/rolls/joints below)
        pick = pick[rng.integers(len(pick), size=batch)]
    p = dense[pick]
    c, _, _ = trimesh.proximity.closest_point(hull, p)
    n = c - p
    n = n / np.linalg.norm(n, axis=1, keepdims=True).clip(1e-9)
    # tilt n by a uniform angle about a random perpendicular axis, then roll about the tilted direction
    tilt = np.deg2rad(cfg.deviate_deg) * rng.random(batch)
    axis = _perpendicular(n, rng)
    w = np.cross(axis, n)
    d = n * np.cos(tilt)[:, None] + w * np.sin(tilt)[:, None]
    roll = _perpendicular(d, rng)  # the hand's approach axis (roll about d is uniform)
    st0 = hand.forward(None, None, hand.pose(cfg.init_pose)[None].to(dev, dt), with_surface=False)
    pc_b, pn_b, pa_b = (x[0].detach().cpu().double().numpy() for x in hand.palm_frame(st0))
    a_b = pa_b - (pa_b @ pn_b) * pn_b
    F_b = np.stack([pn_b, a_b / np.linalg.norm(a_b), np.cross(pn_b, a_b / np.linalg.norm(a_b))], 1)  # (3, 3)
    F_w = np.stack([d, roll, np.cross(d, roll)], 2)  # (B, 3, 3)
    R = F_w @ F_b.T
    back = cfg.back_off[0] + (cfg.back_off[1] - cfg.back_off[0]) * rng.random(batch)
    palm = p - back[:, None] * d
    pos = palm - R @ pc_b
    lo, hi = hand.lower.double().cpu().numpy(), hand.upper.double().cpu().numpy()
    q0 = hand.pose(cfg.init_pose).double().cpu().numpy()
    jit = np.clip(rng.normal(size=(batch, hand.n_dof)), -2, 2) * cfg.joint_jitter * (hi - lo)
    q = np.clip(q0 + jit, lo, hi)
    if config is None:
        config = GraspConfiguration(feix_id=0, feix_name="", coarse="", opposition="",
                                    active_fingers=tuple(hand.meta.fingers), contact_links={}, contact_regions=(),
                                    primary_regions=(0, 0), pregrasp_pose=cfg.init_pose, part=part or "",
                                    affordance="")
    T = (lambda a: torch.as_tensor(a, dtype=dt, device=dev))
    return InitialPoses(wrist_pos=T(pos), wrist_rot=T(R), q=T(q), center=T(c), force_dir=T(n),
                        target_points=torch.zeros(batch, 0, 3, dtype=dt, device=dev),
                        target_normals=torch.zeros(batch, 0, 3, dtype=dt, device=dev), target_regions=(),
                        active_joints=torch.ones(hand.n_dof, dtype=torch.bool, device=dev),
                        collisions=torch.zeros(batch, dtype=torch.long, device=dev), config=config)


# -- annealing -----------------------------------------------------------------------------------------------------
def metropolis_accept(energy: torch.Tensor, new_energy: torch.Tensor, temperature: float,
                      generator: torch.Generator | None = None) -> torch.Tensor:
    """(B,) bool: accept each proposal with probability min(1, exp((E - E') / T)); at T = 0 only E' <= E."""
    if temperature <= 0:
        return new_energy <= energy
    u = torch.rand(energy.shape, generator=generator, dtype=energy.dtype).to(energy.device)
    return u < torch.exp(((energy - new_energy) / temperature).clamp(max=50.0))


class AnnealTrace(BaseModel):
    """Diagnostics of one annealing run."""

    energy_start: list[float] = Field(default_factory=list)  # (B,) total energy of each sample at the start
    energy_end: list[float] = Field(default_factory=list)  # (B,) at the end (of the accepted state)
    accept_rate: float = 0.0  # accepted proposals / (steps x B)


def anneal(hand: "HandModel", geom: ObjectGeometry, init: InitialPoses, cfg: BaselineConfig,
           generator: torch.Generator, part: PartTarget | None = None, pool: torch.Tensor | None = None,
           move: torch.Tensor | None = None, trace: AnnealTrace | None = None
           ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """DexGraspNet's annealing (module doc) from ``init``; returns wrist_pos (B, 3), rot6d (B, 6), q (B, n_dof)
    and the final contact indices (B, n_contacts).

    pool: (P,) long contact-candidate indices the contacts are drawn from (default: all); move: (n_dof,) bool,
    the joints that may move (default: all)."""
    dt, dev = hand.dtype, hand.device
    B, n_dof = init.q.shape
    n_cand = int(hand.forward(None, None, init.q[:1].to(dev, dt), with_surface=False).contact_points.shape[1])
    pool = torch.arange(n_cand, device=dev) if pool is None else pool.to(dev)
    move_mask = torch.ones(3 + 6 + n_dof, dtype=dt, device=dev)
    if move is not None:
        move_mask[9:] = move.to(dev).to(dt)
    K = cfg.n_contacts

    def draw(shape) -> torch.Tensor:
        return pool[torch.randint(len(pool), shape, generator=generator).to(dev)]

    def energy_and_grad(x: torch.Tensor, idx: torch.Tensor):
        x = x.detach().requires_grad_(True)
        st = hand.forward(x[:, :3], x[:, 3:9], x[:, 9:], with_surface=False)
        total, _ = dexgraspnet_energy(st, hand, idx, geom.sdf, geom.points, cfg.weights)
        if part is not None:
            cp = st.contact_points.gather(1, idx[..., None].expand(*idx.shape, 3))
            total = total + cfg.weights.dis * part.excess(cp)
        (g,) = torch.autograd.grad(total.sum(), x)
        return total.detach(), g * move_mask

    x = torch.cat([init.wrist_pos.to(dev, dt), matrix_to_rot6d(init.wrist_rot.to(dev, dt)),
                   init.q.to(dev, dt)], 1).detach()
    idx = draw((B, K))
    E, g = energy_and_grad(x, idx)
    r = torch.zeros_like(x)
    accepted = 0
    if trace is not None:
        trace.energy_start = E.tolist()
    for t in range(cfg.steps):
        s = cfg.step_size * cfg.step_decay ** (t // cfg.step_period)
        T = cfg.temperature * cfg.temperature_decay ** (t // cfg.temperature_period)
        r = cfg.rms_decay * r + (1 - cfg.rms_decay) * g.square()
        x_new = x - s * g / (r.sqrt() + 1e-6)
        switch = torch.rand((B, K), generator=generator).to(dev) < cfg.switch_prob
        idx_new = torch.where(switch, draw((B, K)), idx)
        E_new, g_new = energy_and_grad(x_new, idx_new)
        ok = metropolis_accept(E, E_new, T, generator)
        accepted += int(ok.sum())
        x = torch.where(ok[:, None], x_new, x)
        idx = torch.where(ok[:, None], idx_new, idx)
        g = torch.where(ok[:, None], g_new, g)
        E = torch.where(ok, E_new, E)
    if trace is not None:
        trace.energy_end = E.tolist()
        trace.accept_rate = accepted / max(1, cfg.steps * B)
    return x[:, :3], x[:, 3:9], x[:, 9:], idx


def _final_energies(hand: "HandModel", geom: ObjectGeometry, pos, R, q, idx, cfg: BaselineConfig,
                    part: PartTarget | None) -> dict[str, torch.Tensor]:
    with torch.no_grad():
        st = hand.forward(pos, R, q, with_surface=True)
        total, terms = dexgraspnet_energy(st, hand, idx, geom.sdf, geom.points, cfg.weights)
        terms = dict(terms)
        if part is not None:
            cp = st.contact_points.gather(1, idx[..., None].expand(*idx.shape, 3))
            terms["part"] = part.excess(cp)
            total = total + cfg.weights.dis * terms["part"]
        terms["total"] = total
        terms["pen_depth"] = penetration_hand_into_object(st, geom.sdf, reduce="max")
        terms["pen_obj_depth"] = penetration_object_into_hand(st, hand, geom.points, reduce="max")
        terms["contact_dist"] = object_sdf(geom.sdf, st.contact_points.gather(
            1, idx[..., None].expand(*idx.shape, 3)))[0].abs().mean(-1)
    return {k: v.detach() for k, v in terms.items()}


def _pool_and_move(hand: "HandModel", init: InitialPoses, cfg: BaselineConfig, from_tax: bool):
    pool = move = None
    if (cfg.contact_pool == "init_regions" or (cfg.contact_pool == "auto" and from_tax)) and init.target_regions:
        idx, mask = region_point_index(hand, init.target_regions)
        pool = torch.unique(idx[mask])
    if cfg.move_joints == "active" or (cfg.move_joints == "auto" and from_tax):
        move = init.active_joints.bool()
    return pool, move


def run_ablation(hand: "HandModel", asset: "ObjectAsset", config: GraspConfiguration, spec: AblationSpec,
                 batch: int, rng: np.random.Generator, cfg: BaselineConfig | None = None,
                 init: InitialPoses | None = None, geom: ObjectGeometry | None = None,
                 sampler: dict[str, Any] | None = None, optim: dict[str, Any] | None = None,
                 trace: AnnealTrace | None = None) -> OptimResult:
    """One ablation cell for ``batch`` grasps of ``config`` (its part is the affordance target).

    init ``tax_dfc``: ``init`` if given, else the AC-Sampler (contacts ``affordance``: on ``config.part``;
    ``global``: on the whole object) and the Tax-DFCSampler are run with ``sampler`` = {"contacts": {...},
    "initial": {...}} keyword arguments. energy ``ours`` calls ``optimize.optimise`` with ``OptimConfig(**optim)``.
    Returns an ``OptimResult`` whose ``init`` is the initial poses used."""
    spec.check()
    cfg = cfg or BaselineConfig()
    sampler = sampler or {}
    dt, dev = hand.dtype, hand.device
    if init is None and spec.init == "tax_dfc":
        from dataclasses import replace

        from .contacts import sample_primary_contacts
        from .initial import sample_initial_poses

        sasset, cconf = (asset, config) if spec.contacts == "affordance" else whole_object_view(asset, config)
        contacts = sample_primary_contacts(sasset, cconf, batch, rng, **sampler.get("contacts", {}))
        init = sample_initial_poses(hand, sasset, cconf, contacts, rng, batch=batch, **sampler.get("initial", {}))
        if cconf is not config:
            init = replace(init, config=config)
    if spec.energy == "ours":
        from .optimize import OptimConfig, optimise

        return optimise(hand, asset, init, OptimConfig(**(optim or {})), geom)
    part_name = config.part if spec.contacts == "affordance" else None
    if init is None:
        init = dexgraspnet_init(hand, asset, batch, rng, cfg, part=part_name, config=config)
    geom = geom or object_geometry(asset, cfg.n_object_points, cfg.seed, cfg.sdf_resolution, dt, dev)
    part = (part_target(asset, part_name, cfg.n_part_points, cfg.seed, dt, dev) if part_name else None)
    gen = torch.Generator().manual_seed(int(rng.integers(2 ** 62)))
    pool, move = _pool_and_move(hand, init, cfg, spec.init == "tax_dfc")
    pos, r6, q, idx = anneal(hand, geom, init, cfg, gen, part, pool, move, trace)
    R = rot6d_to_matrix(r6)
    q = hand.clamp(q)
    energies = _final_energies(hand, geom, pos, R, q, idx, cfg, part)
    return OptimResult(pos.detach().clone(), R.detach().clone(), q.detach().clone(), energies, init,
                       contact_index=idx.detach().clone())


#: Name of the single part of :func:`whole_object_view`.
WHOLE_OBJECT = "__whole__"
_WHOLE: dict[str, "ObjectAsset"] = {}


def whole_object_view(asset: "ObjectAsset", config: GraspConfiguration
                      ) -> tuple["ObjectAsset", GraspConfiguration]:
    """The object relabelled as one part ``WHOLE_OBJECT`` and the configuration targeting it: the AC-Sampler and
    Tax-DFCSampler then sample contacts over the whole surface (global contacts, no affordance)."""
    from dataclasses import replace

    from ..objects.asset import PartInfo

    key = asset.content_hash
    if key not in _WHOLE:
        _WHOLE[key] = asset.replace(face_labels=np.zeros(len(asset.faces), dtype=np.int64),
                                    parts=(PartInfo(name=WHOLE_OBJECT),))
    return _WHOLE[key], replace(config, part=WHOLE_OBJECT, affordance="")


def run_baseline(hand: "HandModel", asset: "ObjectAsset", config: GraspConfiguration, method: str, batch: int,
                 rng: np.random.Generator, **overrides: Any) -> OptimResult:
    """The pipeline's entry point for the rows ``dexgraspnet``, ``dexgraspnet+tax_dfc``, ``dexgraspnet+ac``
    (and ``omnidex``) of :data:`METHOD_SPECS`; ``overrides`` are ``BaselineConfig`` fields, plus optional
    ``sampler`` / ``optim`` dicts passed to :func:`run_ablation`."""
    if method not in METHOD_SPECS:
        raise DataGenError(f"unknown baseline method {method!r}; valid: {', '.join(METHOD_SPECS)}")
    sampler = overrides.pop("sampler", None)
    optim = overrides.pop("optim", None)
    unknown = sorted(set(overrides) - set(BaselineConfig.model_fields))
    if unknown:
        raise DataGenError(f"unknown baseline setting(s) {unknown}; valid: {', '.join(BaselineConfig.model_fields)}"
                           ", sampler, optim")
    return run_ablation(hand, asset, config, METHOD_SPECS[method], batch, rng, BaselineConfig(**overrides),
                        sampler=sampler, optim=optim)
