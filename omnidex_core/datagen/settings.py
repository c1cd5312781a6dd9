"""DataGen's settings: every pydantic model that configures a stage, in one light module.

Importing it costs pydantic and the vocabularies (no torch, no meshes, no simulators), so the CLI, a job's
manifest check and the stages that build on DataGen (Reasoner, GraspNet) can read and validate settings without
loading the optimiser. The modules that use them import them from here (``optimize.OptimConfig`` is this
module's :class:`OptimConfig`).

* :class:`GenerateConfig` -- a generation job (``pipeline.run_generate``; stored in the dataset manifest).
* :class:`EnergyWeights`, :class:`OptimConfig` -- the OmniDex energy and its optimiser (``optimize.optimise``).
* :class:`StatesConfig` -- pregrasp / squeeze derivation (``states.derive_states``).
* :class:`ContactSamplerConfig` -- the AC-Sampler (``contacts.sample_primary_contacts``).
* :class:`InitialSamplerConfig` -- the Tax-DFCSampler (``initial.sample_initial_poses``).
* :class:`DexGraspNetWeights`, :class:`BaselineConfig` -- the DexGraspNet-style baselines (``baseline``).
* :class:`MetricsConfig` -- the dataset metrics (``metrics.dataset_metrics``).
"""

from __future__ import annotations

from typing import Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..objects.asset import SdfGeometry
from ..taxonomy.vocab import Opposition

__all__ = ["GenerateConfig", "METHODS", "Method", "PART_PLANS", "PartPlan", "EnergyWeights", "OptimConfig",
           "StatesConfig", "ContactSamplerConfig", "InitialSamplerConfig", "DexGraspNetWeights", "BaselineConfig",
           "MetricsConfig", "TypeSource", "DEFAULT_DELTA", "SEMANTIC_POINTS"]

#: m: an object point within this distance of a hand link is in contact with it (the realised semantics, the contact
#: maps and the optimiser's vote term).
DEFAULT_DELTA = 0.003
#: Object surface samples per object that the realised semantics (the affordance vote) and the contact maps count.
SEMANTIC_POINTS = 2048

#: The four rows of the paper's dataset table: the DexGraspNet-style baseline, + Tax-DFCSampler, + AC-Sampler,
#: and ours (both samplers with the semantic optimiser).
Method = Literal["dexgraspnet", "dexgraspnet+tax_dfc", "dexgraspnet+ac", "omnidex"]
METHODS: tuple[str, ...] = get_args(Method)
#: How :func:`.units.balance_parts` plans with the sampler's predicted votes (``GenerateConfig.part_plan``).
PartPlan = Literal["count", "match", "votes"]
PART_PLANS: tuple[str, ...] = get_args(PartPlan)


# -- the optimiser -----------------------------------------------------------------------------------------------
class EnergyWeights(BaseModel):
    """Weights of the OmniDex grasp energy; 0 switches a term off (it is then not computed)."""

    model_config = ConfigDict(extra="forbid")

    align: float = Field(100.0, ge=0, description="sum_k |c_k - t_k| (m)")
    touch: float = Field(300.0, ge=0, description="sum_k |sdf(c_k)| (m)")
    normal: float = Field(0.5, ge=0, description="sum_k (1 + n_hand . n_obj) / 2")
    dfc: float = Field(1.0, ge=0, description="||G c||^2 of the region contacts")
    wrench: float = Field(30.0, ge=0, description="relative net wrench of the region contacts' best equilibrium "
                          "forces inside friction cones (wrench.py), in [0, 1]")
    wrench_mu: float = Field(0.5, ge=0, description="friction coefficient of the wrench term's cones")
    resist: float = Field(0.0, ge=0, description="mean over the fc protocol's six 1 N pushes at the centre of "
                          "mass of how much of each the region contacts cannot cancel inside their friction "
                          "cones (wrench.disturbance_forces), in [0, 1] (0 / 10 / 30 / 100: fc success 58.5 / "
                          "62 / 66 / 57.5 %, affordance match 75 / 72.5 / 69.5 / 63.5 %, fingers match 90 / "
                          "89.5 / 85 / 80 % on 200 grasps of the optimiser benchmark set; off by default: on the "
                          "README's 15-object run weight 10 gave +3 points of fc for -3 of fingers and -4 of "
                          "affordance match and 24 % less throughput; docs/experiments.md)")
    edge: float = Field(300.0, ge=0, description="pad and side types only: sum over the designated links touching the "
                        "object (within 2 mm) of relu(edge_radius - distance from the link's point nearest the "
                        "object to the object's convex creases) (m), so precision contacts stay off sharp edges, "
                        "where the contact normal is undefined (energies.edge_contact; a wrap holds a box by its "
                        "edges, so palm types are left out). With the AC-Sampler's edge_clear_m, on the 15-object "
                        "LEAP run: side types' fc 21.2 -> 24.7 %, pad 34.8 -> 36.0 %; on palm "
                        "types it cost 4 points in a 5-object run (docs/experiments.md)")
    edge_radius: float = Field(0.004, gt=0, description="m, the edge term's clearance from a crease")
    pen: float = Field(300.0, ge=0, description="sum of depths of hand surface points inside the object (m)")
    pen_obj: float = Field(300.0, ge=0, description="sum of depths of object surface points inside the hand (m)")
    spen: float = Field(300.0, ge=0, description="hand self-penetration, sphere overlap sum (m)")
    spen_surface: float = Field(0.0, ge=0, description="hand self-penetration measured exactly: sum of the depths "
                                "of the hand's surface samples inside the links they may touch "
                                "(HandModel.surface_self_penetration over OptimConfig.spen_surface_k candidates "
                                "per grasp, from OptimConfig.spen_surface_start on) (m); off by default: it "
                                "removes most self-intersection but cost time and side types' fingers "
                                "(docs/experiments.md)")
    joints: float = Field(100.0, ge=0, description="joint-limit violation sum (rad)")
    off_part: float = Field(0.0, ge=0, description="sum over object samples NOT on the target part of "
                            "relu(off_part_delta - distance to the hand's undesignated links) (m): keeps the "
                            "links without a target off the other parts, so the realised affordance vote "
                            "matches the intended part (with resist 30, 200 grasps: weight 0 / 100 / 300 -> "
                            "affordance match 69.5 / 71.5 / 73.5 %, fc 66 / 66.5 / 59.5 %)")
    off_part_delta: float = Field(0.004, gt=0, description="m, the contact distance of off_part")
    vote: float = Field(1.0, ge=0, description="hinge on the realised affordance vote: relu(soft count of "
                        "in-contact object samples on the most-touched other part - soft count on the target "
                        "part + vote_margin), counts in samples of the vote's density (SEMANTIC_POINTS per object); "
                        "energies.vote_margin. With OptimConfig.vote_start 0.67 (the default) it acts in the last "
                        "third of the steps; 0 = off (docs/experiments.md)")
    vote_delta: float = Field(DEFAULT_DELTA, gt=0, description="m, the contact distance of the vote (DEFAULT_DELTA)")
    vote_tau: float = Field(0.001, gt=0, description="m, width of the soft contact indicator")
    vote_margin: float = Field(20.0, ge=0, description="samples the target part must lead by in the soft count "
                               "(the soft count and the realised vote's hard one differ by a few samples where a "
                               "fingertip lies along a part's border; docs/experiments.md)")
    vote_hold_designated: bool = Field(True, description="the vote term does not push the designated links off "
                                       "the other parts (energies.vote_margin)")
    vote_hold_palm: bool = Field(True, description="with vote_hold_designated: the palm link, where designated, "
                                 "is held too (False: the vote may push the palm off the other parts while the "
                                 "designated finger links stay held; palm types on mug / teapot / drill / bowl, "
                                 "228 grasps: affordance match 53.1 -> 58.8 %, fc 47.4 -> 45.2 %; "
                                 "docs/experiments.md)")
    palm: float = Field(1000.0, ge=0, description="palm types only: relu(distance from the palm link's collision "
                        "geometry to the nearest object sample - margin) (m), so the palm touches the object "
                        "somewhere even where the palm region cannot reach its target (energies.palm_touch; "
                        "palm types realising palm contact DLR-HIT II 59 -> 94 %, LEAP 79 -> 96 %, "
                        "DLR-HIT II KL(type) 0.061 -> 0.034 (weight 300: 70 %, 0.041), fc unchanged; "
                        "docs/experiments.md)")
    finger: float = Field(0.0, ge=0, description="palm types only (finger_all_types: every type): sum over the "
                          "designated fingers of relu(distance from the finger's links to the nearest object sample "
                          "- margin) (m), so every finger the type wraps touches the object somewhere "
                          "(energies.finger_touch). Off by default; DLR-HIT II's annotation sets 1000 (its palm "
                          "types' realised fingers 65 -> 88 %, KL(type) 0.054 -> 0.010; on LEAP it cost fc and "
                          "time: docs/experiments.md)")
    finger_all_types: bool = Field(False, description="the finger term for pad and side types too (their fingers "
                                   "are then pulled onto any part: affordance match -3 to -9 points on LEAP)")
    margin: float = Field(0.001, ge=0, description="m: contacts settle this far outside the surface (touch = "
                          "|sdf - margin|) and penetration counts from this distance on, so the grasp state "
                          "touches without overlap and the squeeze closes the gap")


class OptimConfig(BaseModel):
    """Optimiser settings (defaults tuned on LEAP + the built-in library)."""

    model_config = ConfigDict(extra="forbid")

    steps: int = Field(300, ge=0, description="Adam steps (150 -> 300: fc success 45 % -> 54 % on the "
                       "optimiser benchmark set, twice the time)")
    lr_pos: float = Field(0.002, gt=0, description="Adam step size of the wrist translation (m)")
    lr_rot: float = Field(0.01, gt=0, description="Adam step size of the 6-D rotation entries")
    lr_joint: float = Field(0.03, gt=0, description="Adam step size of the active joints (rad)")
    lr_final: float = Field(0.1, gt=0, le=1, description="final learning rate as a fraction of the initial")
    pen_ramp: float = Field(0.3, ge=0, le=1, description="fraction of the steps over which penetration ramps up")
    pen_ramp_start: float = Field(0.1, ge=0, le=1)
    weights: EnergyWeights = Field(default_factory=EnergyWeights)
    weights_by_opposition: dict[Opposition, dict[str, float | bool]] = Field(
        default_factory=dict, description="weights that replace ``weights``' for the grasps of one opposition, e.g. "
        "{pad: {normal: 20}} (a strong normal term turns pinch pads to the object but costs palm and side grasps "
        "their fingers; docs/experiments.md)")
    n_object_points: int = Field(8192, ge=0, description="object surface samples for object-into-hand penetration "
                                 "(dense: 1024 on a 10 cm box leaves edges that MuJoCo sees 2-5 mm deep in the "
                                 "hand between samples)")
    pen_obj_local: int | None = Field(1024, ge=1, description="per grasp, the object samples nearest its hand "
                                      "(re-chosen every pen_obj_local_refresh steps by the self-collision spheres) "
                                      "among which pen_obj_k are ranked exactly; None = all samples")
    pen_obj_local_refresh: int = Field(25, ge=1)
    pen_k: int | None = Field(256, ge=1, description="hand samples per grasp that carry the penetration gradient "
                              "(the deepest; None = all)")
    pen_obj_k: int | None = Field(64, ge=1, description="object samples per grasp that carry the object-into-hand "
                                  "gradient: the nearest to the hand's collision geometry, ranked exactly every "
                                  "pen_obj_rank_every steps; None = all local samples")
    pen_obj_rank_every: int = Field(4, ge=1, description="steps between exact rankings of the local samples (the "
                                    "hand moves well under a millimetre per step)")
    vote_points: int = Field(SEMANTIC_POINTS, ge=1, description="object samples of the vote term (the realised "
                             "vote's density, SEMANTIC_POINTS)")
    vote_local: int = Field(256, ge=1, description="per grasp, the vote samples nearest the hand (re-chosen with "
                            "the penetration subset) that the vote term measures every step")
    vote_start: float = Field(0.67, ge=0, le=1, description="fraction of the steps after which the vote term "
                              "switches on (0: from the start; the steps before it cost nothing extra). 0.67 keeps "
                              "most of the term's affordance gain for a fraction of its fc and time cost")
    spen_surface_start: float = Field(0.5, ge=0, le=1, description="fraction of the steps after which the exact "
                                      "self-penetration term (EnergyWeights.spen_surface) switches on")
    spen_surface_k: int = Field(64, ge=1, description="hand surface samples per grasp that the exact "
                                "self-penetration term measures (the nearest another link's spheres, re-chosen "
                                "every pen_obj_rank_every steps)")
    sdf_resolution: int = Field(96, ge=8)
    seed: int = 0

    @field_validator("weights_by_opposition")
    @classmethod
    def _known_weights(cls, v: dict) -> dict:
        for opp, w in v.items():
            EnergyWeights(**w)  # an unknown name or a negative value is an error here, not at the first grasp
        return v

    def for_opposition(self, opposition: str) -> "OptimConfig":
        """These settings with ``weights_by_opposition[opposition]`` over ``weights``."""
        over = self.weights_by_opposition.get(opposition)  # type: ignore[call-overload]
        if not over:
            return self
        return self.model_copy(update={"weights": self.weights.model_copy(update=dict(over))})


# -- grasp states ------------------------------------------------------------------------------------------------
class StatesConfig(BaseModel):
    """How far pregrasp and squeeze move from the grasp."""

    model_config = ConfigDict(extra="forbid")

    squeeze_mode: Literal["cone", "force", "depth"] = "cone"
    squeeze_force: float = Field(8.0, ge=0, description="mean contact force of the squeeze (N), cone and force modes")
    squeeze_mu: float = Field(0.5, ge=0, description="cone mode: friction coefficient the equilibrium forces may "
                              "use (below the simulators' 0.6, a margin)")
    squeeze_depth: float = Field(0.015, ge=0, description="contacts pushed this far into the object (m), depth mode")
    pregrasp_open: float = Field(0.015, ge=0, description="contacts moved this far out of the object (m)")
    backoff: float = Field(0.005, ge=0, description="wrist back-off along the palm normal (m), also the increment")
    max_backoff: float = Field(0.05, ge=0)
    open_blends: tuple[float, ...] = Field((0.0, 0.25, 0.5, 1.0), description="pregrasp search: fractions of the "
                                           "way from the DLS-opened joints to the open pose, tried in order")
    damping: float = Field(1e-4, gt=0, description="DLS damping lambda (m^2)")
    path_checks: tuple[float, ...] = Field((0.2, 0.4, 0.6, 0.8, 0.9), description="pregrasp search: points of the "
                                           "pregrasp -> grasp path (fractions) that must not penetrate deeper than "
                                           "the grasp (a finger swinging in along its joint path can sweep through "
                                           "the object near the end of the approach)")
    path_tolerance: float = Field(5e-4, ge=0, description="m, allowed extra penetration along that path")
    sdf_resolution: int = Field(96, ge=8)
    object_points: int = Field(8192, ge=0, description="pregrasp search: object surface samples checked against "
                               "the hand's collision geometry (object-into-hand penetration, which the hand's "
                               "surface samples miss where a thin part enters a link between them); 0 = off")
    object_points_local: int = Field(2048, ge=1, description="of those, per grasp the ones nearest the hand at the "
                                     "grasp state (by its self-collision spheres) that the search looks at")
    object_points_k: int = Field(256, ge=1, description="of those, the ones nearest the hand's self-collision "
                                 "spheres measured exactly at each candidate")
    self_points_k: int = Field(128, ge=0, description="pregrasp search: per candidate, the hand's surface samples "
                               "nearest another link's self-collision spheres whose depth inside the links they may "
                               "touch is measured exactly (HandModel.surface_self_penetration); a candidate may not "
                               "self-penetrate deeper than the grasp. 0 = the covering spheres' overlap, which "
                               "misses the corners of side-by-side finger links")
    self_tolerance: float = Field(5e-4, ge=0, description="m, allowed extra self-penetration depth at the pregrasp "
                                  "(with self_points_k 0: 0.1 mm of the spheres' overlap sum)")
    keep_joints_fallback: bool = Field(True, description="pregrasp search: after the open blends, try the grasp's "
                                       "own joints with the wrist backed off")
    touch_distance: float | None = Field(None, ge=0, description="cone / force mode: contacts farther than this (m) "
                                         "from the surface after optimisation get no squeeze force and are left "
                                         "out of the force balance (None = every designated contact presses)")
    squeeze_force_by_opposition: dict[Opposition, float] = Field(
        default_factory=dict, description="squeeze_force for the grasps of one opposition, e.g. {pad: 4} (LEAP at "
        "{pad: 4, side: 4}: +7 of 200 on the optimiser benchmark set, but fc 53.4 -> 49.2 % on the README's "
        "5-object run; docs/experiments.md)")

    @field_validator("squeeze_force_by_opposition")
    @classmethod
    def _non_negative(cls, v: dict) -> dict:
        for opp, f in v.items():
            if f < 0:
                raise ValueError(f"squeeze_force_by_opposition.{opp}: {f} is negative")
        return v

    def for_opposition(self, opposition: str) -> "StatesConfig":
        """These settings with ``squeeze_force_by_opposition[opposition]`` as the squeeze force."""
        f = self.squeeze_force_by_opposition.get(opposition)  # type: ignore[call-overload]
        return self if f is None else self.model_copy(update={"squeeze_force": f})


# -- samplers ----------------------------------------------------------------------------------------------------
class ContactSamplerConfig(BaseModel):
    """Knobs of the AC-Sampler (all optional keyword arguments of :func:`sample_primary_contacts`)."""

    model_config = ConfigDict(extra="forbid")
    oversample: int = Field(8, ge=1)
    dfc_threshold: float = Field(0.1, gt=0)
    max_rounds: int = Field(4, ge=1)
    cone_deg: float = Field(15.0, ge=0, le=80)
    com_aim: float = Field(0.5, ge=0, le=1)
    com_cone_deg: float = Field(35.0, ge=0, le=89)
    com_keep: float = Field(0.25, gt=0, le=1)
    min_rays: int = Field(256, ge=1)
    exposure_m: float = Field(0.025, ge=0)
    clear_keep: float = Field(0.5, gt=0, le=1, description="pad and side opposition: fraction of the valid pairs, "
                              "farthest from the object's other parts, kept for the centre-of-mass ranking (1: no "
                              "preference)")
    clear_keep_palm: float = Field(1.0, gt=0, le=1, description="the same for palm opposition")
    edge_clear_m: float = Field(0.004, ge=0, description="pad and side opposition: valid pairs whose contacts both "
                                "lie at least this far from the object's sharp convex edges "
                                "(ObjectAsset.crease_points) are kept, the others dropped while at least n remain "
                                "(0: no preference; palm types keep every pair, a wrap holds a box by its edges)")


class InitialSamplerConfig(BaseModel):
    """Knobs of the Tax-DFCSampler (keyword arguments of :func:`sample_initial_poses`)."""

    model_config = ConfigDict(extra="forbid")
    batch: int = Field(64, ge=1)
    noise: float = Field(0.004, ge=0)  # grasp-centre noise (m, per axis)
    collision_threshold: int = Field(1, ge=1)  # tau: keep count < tau (1 = no colliding link)
    oversample: float = Field(2.0, ge=1)
    min_candidates: int = Field(16, ge=1, description="candidates per round at least: at batch 2 a round would "
                                "be 4 candidates, and two rounds without a pass give up (a pinch on a bottle cap "
                                "then failed for 2 of 5 seeds; 2 of 10 with 16)")
    rolls: int = Field(8, ge=1)
    blends: int = Field(3, ge=1)  # finger openings tried per candidate: aperture-fitting .. fully open
    max_rounds: int = Field(5, ge=1)
    clearance: float = Field(0.008, ge=0)  # m between each primary region and its contact
    collision_margin: float = Field(0.002, ge=0)  # m a hand point must be inside the object to count
    collision_points: int = Field(256, ge=16)  # hand surface samples for choosing blend/roll (kept: all)
    joint_noise: float = Field(0.03, ge=0)  # rad, active fingers
    idle_open: tuple[float, float] = (0.0, 1.0)  # fraction of the way to "open" for idle fingers
    blend_steps: int = Field(11, ge=2)  # grid of openings between the pregrasp (0) and open (1)
    close: float = Field(0.5, ge=0, le=1)  # the grid also closes this far beyond the pregrasp (small objects)
    swap: bool = True
    snap_to_part: bool = True
    fill: bool = False  # too few kept: top up with the least-colliding rejected candidates
    spread: float = Field(1.0, ge=1, description="draw rounds until spread x batch candidates pass (within "
                          "max_rounds) and keep a farthest-point subset of batch of them over wrist rotation and "
                          "position (farthest_points on [R, wrist / SPREAD_SCALE]); 1: the first batch that pass")


# -- the DexGraspNet-style baselines ------------------------------------------------------------------------------
class DexGraspNetWeights(BaseModel):
    """DexGraspNet's energy weights: E = E_fc + 100 E_dis + 100 E_pen + 10 E_spen + 1 E_joints."""

    model_config = ConfigDict(extra="forbid")

    fc: float = Field(1.0, ge=0)
    dis: float = Field(100.0, ge=0)
    pen: float = Field(100.0, ge=0)
    spen: float = Field(10.0, ge=0)
    joints: float = Field(1.0, ge=0)


class BaselineConfig(BaseModel):
    """DexGraspNet-style synthesis settings (defaults = the published constants where they exist)."""

    model_config = ConfigDict(extra="forbid")

    steps: int = Field(6000, ge=0)
    n_contacts: int = Field(4, ge=1)
    switch_prob: float = Field(0.5, ge=0, le=1)
    step_size: float = Field(0.005, gt=0)
    step_decay: float = Field(0.95, gt=0, le=1)
    step_period: int = Field(50, ge=1)
    temperature: float = Field(18.0, ge=0)
    temperature_decay: float = Field(0.95, gt=0, le=1)
    temperature_period: int = Field(30, ge=1)
    rms_decay: float = Field(0.02, ge=0, lt=1, description="weight of the old mean square gradient")
    weights: DexGraspNetWeights = Field(default_factory=DexGraspNetWeights)
    # initialisation
    hull_inflate: float = Field(0.03, ge=0, description="m the convex hull is inflated by")
    hull_oversample: int = Field(50, ge=1)
    back_off: tuple[float, float] = Field((0.0, 0.02), description="m, palm centre behind the hull point")
    deviate_deg: float = Field(30.0, ge=0, le=90)
    init_pose: str = "open"
    joint_jitter: float = Field(0.1, ge=0, description="sigma as a fraction of each joint's range")
    # geometry
    n_object_points: int = Field(256, ge=1, description="object surface samples for E_pen")
    n_part_points: int = Field(512, ge=1, description="part surface samples for affordance contacts")
    sdf_resolution: int = Field(96, ge=8)
    # what moves / which contact candidates ("auto": designated regions + active joints from a tax_dfc init)
    contact_pool: Literal["auto", "all", "init_regions"] = "auto"
    move_joints: Literal["auto", "all", "active"] = "auto"
    seed: int = Field(0, description="seed of the object / part surface samples (poses come from the rng)")


# -- dataset metrics ---------------------------------------------------------------------------------------------
TypeSource = Literal["auto", "intended", "realised"]


class MetricsConfig(BaseModel):
    """Knobs of :func:`dataset_metrics` (defaults are what the README numbers use)."""

    model_config = ConfigDict(extra="forbid")

    type_source: TypeSource = "realised"
    subset: Literal["all", "kept"] = Field("all", description="diversity metrics over all grasps, or only those "
                                           "whose validation succeeded (needs a validation table)")
    state: Literal["pregrasp", "grasp", "squeeze"] = "grasp"
    ahd_max_grasps: int = Field(64, ge=2, description="grasps per object drawn for the AHD")
    ahd_max_points: int = Field(128, ge=1, description="points per contact map drawn for the AHD")
    pca_components: int = Field(5, ge=1)
    seed: int = 0


# -- a generation job ---------------------------------------------------------------------------------------------
class GenerateConfig(BaseModel):
    """Everything that defines a generation job (stored in the dataset manifest; a resume must match it)."""

    model_config = ConfigDict(extra="forbid")

    hand: str = "leap"
    objects: list[str]
    types: list[int] = Field(description="Feix ids")
    per_type: int = Field(8, ge=1, description="grasps per (object, grasp type)")
    batch: int = Field(8, ge=1, description="grasps per work unit")
    seed: int = Field(0, ge=0)
    method: Method = "omnidex"
    sim: str | None = Field("mujoco", description="validate every grasp in this simulator (None = do not)")
    protocol: str = "fc"
    sampler: dict[str, Any] = Field(default_factory=dict, description="Tax-DFCSampler / AC-Sampler settings")
    settle: bool = Field(False, description="run each grasp's closing once in the validation simulator and store "
                         "it as the closing left it, relative to where the object came to rest, where that still "
                         "touches the object with the intended fingers and part (datagen.settle; needs sim)")
    balance_parts: bool = Field(True, description="omnidex: plan each unit's target part so that every object's "
                                "feasible parts get grasps as evenly as its types allow (the intended parts' KL "
                                "from uniform 0.138 -> 0.040 on the 15-object LEAP run; docs/experiments.md); "
                                "False: each unit draws its part at random (f_config)")
    part_plan: PartPlan = Field(
        "match", description="omnidex with balance_parts: 'match' balances the planned grasps per part and gives "
        "each part the types the sampler's initial poses predict to realise it; 'votes' balances the predicted "
        "votes instead; 'count' balances the planned grasps only (datagen.planning, units.balance_parts; "
        "docs/experiments.md, \"Planning by the predicted vote\")")
    object_sdf: SdfGeometry = Field(
        "mesh", description="what the samplers, the optimiser and the pregrasp search measure the object by: its mesh, "
        "or the union of its convex pieces, which the simulators collide with ('collision'; on hollow objects the "
        "pieces bridge part of the cavity). The semantics and the stored penetration are measured on the mesh "
        "either way (docs/experiments.md)")
    optim: dict[str, Any] = Field(default_factory=dict, description="optimiser settings")
    states: dict[str, Any] = Field(default_factory=dict, description="pregrasp / squeeze settings over the "
                                   "defaults (datagen.settings.StatesConfig fields, e.g. {squeeze_force_by_opposition: "
                                   "{pad: 4}})")

    @field_validator("states")
    @classmethod
    def _known_states(cls, v: dict[str, Any]) -> dict[str, Any]:
        StatesConfig(**v)  # an unknown field or a bad value is an error here, not in a worker
        return v

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """The fields' defaults (the required fields have none): what a dataset written before a field existed ran
        with, so a resume of it compares against these (``DatasetStore.create(param_defaults=...)``, which compares
        through JSON)."""
        return {name: f.get_default(call_default_factory=True) for name, f in cls.model_fields.items()
                if not f.is_required()}

    @model_validator(mode="after")
    def _settle_needs_a_simulator(self) -> "GenerateConfig":
        if self.settle and not self.sim:
            raise ValueError("settle=True needs a simulator (sim) to settle the grasps in")
        return self
