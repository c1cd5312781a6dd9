"""The semantic annotation of a hand: the YAML file that, with the hand's URDF, is its single source of truth.

The URDF holds kinematics and collision primitives; the annotation says what the parts *mean*: which joints are
actuated and in which order, couplings, fingers and their links, contact regions, palm frame, canonical poses,
self-collision spheres, surface sampling, PD gains and limit overrides. Every frame-dependent vector is in the
frame named next to it (a link frame, or the base frame for the palm).

Format (YAML; every key is checked, unknown keys are errors)::

    schema: 1
    name: leap                      # registry name
    description: LEAP Hand v1, right
    urdf: leap_right.urdf           # relative to this file
    base_link: palm_lower
    actuated_joints: [if_mcp, if_rot, if_pip, if_dip, ...]   # = actuator order = layout of q (B, n_dof)
    couplings:                      # mimic joints: joint = multiplier * driver + offset
      - {joint: ff_j3, driver: ff_j2, multiplier: 1.0, offset: 0.0}
    fingers:                        # ordered thumb-last or as you like; order = fingertip order
      index:
        links: [mcp_joint, pip, dip, fingertip]   # palm outward; last carries the fingertip point
        tip_point: [0.0, -0.048, 0.015]           # in the last link's frame
    palm:
      link: palm_lower              # must be the base link or fixed to it
      center: [x, y, z]             # base frame
      normal: [x, y, z]             # base frame, out of the palm (unit after normalising)
      approach: [x, y, z]           # base frame, hand long axis: wrist -> fingertips (extended hand)
    contact_regions:                # per link (and the palm); kind in pad | tip | side | palm
      - link: fingertip
        kind: pad
        patch: {center: [...], normal: [...], u: [...], half_extents: [a, b], grid: [nu, nv]}
      - link: fingertip
        kind: tip
        sphere_cap: {center: [...], radius: r, axis: [...], max_angle_deg: 60, rings: 2, per_ring: 6}
      - link: palm_lower
        kind: palm
        points: [[...], ...]        # or explicit points + normals (link frame)
        normals: [[...], ...]
    poses:                          # canonical poses: joint name -> value (missing joints = 0), or a list
      open: {}                      # in actuated_joints order; open/pad_pregrasp/side_pregrasp/power_pregrasp
      pad_pregrasp: {if_mcp: 0.6}   # are required
    self_collision:                 # spheres per link (link frame); links not listed get spheres derived
      fingertip: [{center: [...], radius: 0.01}]   # from their collision primitives
    surface_samples: {default: 64, links: {palm_lower: 256}}
    pd_gains: {default: {kp: 3.0, kd: 0.1}, joints: {if_mcp: {kp: 4.0, kd: 0.1}}}
    limits: {th_axl: [-0.349, 2.094]}   # optional override of URDF limits (radians)
    sim: {friction: [1.0, 0.005, 0.0001], armature: 0.001, damping: 0.0, exclude_pairs: [[palm, if_px]]}
    datagen: {weights: {finger: 1000},  # optional: DataGen energy weights for this hand (EnergyWeights fields)
              weights_by_opposition: {pad: {normal: 30}},  # and for the grasps of one opposition (pad/side/palm)
              states: {squeeze_force_by_opposition: {pad: 4}}}  # pregrasp / squeeze settings (StatesConfig)
    defs: {pad: &pad {...}}         # ignored: a place for YAML anchors (``patch: *pad`` elsewhere)

Parametric regions produce points exactly on the described surface with exact outward normals:
``patch`` is a rectangle ``center + s*half_extents[0]*u + t*half_extents[1]*v`` (``v = normal x u``, s, t on a
``grid`` in [-1, 1]); ``sphere_cap`` is the cap of a sphere around ``axis`` up to ``max_angle_deg`` (the pole plus
``rings`` rings of ``per_ring`` points); ``cylinder_patch`` is part of a cylinder's side.

Use :func:`load_annotation` to read a file (errors name the file and the field path); the checks against the
URDF (every named link/joint exists) happen when the ``HandModel`` is built.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..taxonomy.vocab import HAND_REGION_KINDS, HandRegionKind, Opposition
from .errors import AnnotationError

__all__ = [
    "HandAnnotation",
    "Coupling",
    "Finger",
    "Palm",
    "ContactRegionSpec",
    "Patch",
    "SphereCap",
    "CylinderPatch",
    "SphereSpec",
    "SurfaceSamples",
    "Gains",
    "PDGains",
    "SimParams",
    "HAND_REGION_KINDS",
    "REQUIRED_POSES",
    "load_annotation",
    "dump_annotation",
]

#: Canonical poses every hand must name.
REQUIRED_POSES: tuple[str, ...] = ("open", "pad_pregrasp", "side_pregrasp", "power_pregrasp")

Vec3 = tuple[float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _unit(v: Vec3, what: str) -> Vec3:
    n = math.sqrt(sum(x * x for x in v))
    if not n > 1e-9:
        raise ValueError(f"{what} must be a non-zero vector")
    return tuple(x / n for x in v)  # type: ignore[return-value]


class Coupling(_Strict):
    """A mimic joint: ``joint = multiplier * driver + offset`` (driver is an actuated joint)."""

    joint: str
    driver: str
    multiplier: float = 1.0
    offset: float = 0.0


class Finger(_Strict):
    """A finger: its links from the palm outward, and the fingertip point in the last link's frame."""

    links: list[str] = Field(min_length=1)
    tip_point: Vec3


class Palm(_Strict):
    """Palm frame in the base frame: a centre point on the palm surface, the outward palm normal (out of the
    palm, towards a grasped object), and the approach axis: the hand's long axis, from the wrist towards the
    fingertips of the extended hand. ``normal``, ``approach`` and ``normal x approach`` fix the palm frame."""

    link: str
    center: Vec3 = (0.0, 0.0, 0.0)
    normal: Vec3
    approach: Vec3

    @field_validator("normal", "approach")
    @classmethod
    def _nonzero(cls, v: Vec3, info: Any) -> Vec3:
        return _unit(v, info.field_name)


class Patch(_Strict):
    """A planar rectangle of points: ``center + s*a*u + t*b*v`` with ``v = normal x u``; s, t in [-1, 1]."""

    center: Vec3
    normal: Vec3
    u: Vec3
    half_extents: tuple[float, float] = Field(description="(a, b) in metres")
    grid: tuple[int, int] = (3, 3)

    @model_validator(mode="after")
    def _check(self) -> "Patch":
        n = np.array(_unit(self.normal, "normal"))
        u = np.array(_unit(self.u, "u"))
        if abs(float(n @ u)) > 1e-6:
            raise ValueError("u must be perpendicular to normal")
        if min(self.grid) < 1:
            raise ValueError("grid entries must be >= 1")
        if min(self.half_extents) < 0:
            raise ValueError("half_extents must be >= 0")
        return self

    def sample(self) -> tuple[np.ndarray, np.ndarray]:
        n = np.array(_unit(self.normal, "normal"))
        u = np.array(_unit(self.u, "u"))
        v = np.cross(n, u)
        s = np.linspace(-1, 1, self.grid[0]) if self.grid[0] > 1 else np.zeros(1)
        t = np.linspace(-1, 1, self.grid[1]) if self.grid[1] > 1 else np.zeros(1)
        ss, tt = np.meshgrid(s, t, indexing="ij")
        pts = (np.array(self.center)[None] + (ss.reshape(-1, 1) * self.half_extents[0]) * u
               + (tt.reshape(-1, 1) * self.half_extents[1]) * v)
        return pts, np.repeat(n[None], len(pts), axis=0)


class SphereCap(_Strict):
    """Points on a spherical cap around ``axis``: the pole plus ``rings`` rings of ``per_ring`` points, up to
    ``max_angle_deg`` from the axis. Normals are radial (outward)."""

    center: Vec3
    radius: float = Field(gt=0)
    axis: Vec3
    max_angle_deg: float = Field(60.0, gt=0, le=180)
    rings: int = Field(2, ge=0)
    per_ring: int = Field(6, ge=1)

    def sample(self) -> tuple[np.ndarray, np.ndarray]:
        a = np.array(_unit(self.axis, "axis"))
        ref = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
        e1 = np.cross(a, ref)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        dirs = [a]
        for i in range(1, self.rings + 1):
            th = math.radians(self.max_angle_deg) * i / self.rings
            for k in range(self.per_ring):
                ph = 2 * math.pi * k / self.per_ring
                dirs.append(math.cos(th) * a + math.sin(th) * (math.cos(ph) * e1 + math.sin(ph) * e2))
        n = np.array(dirs)
        return np.array(self.center)[None] + self.radius * n, n


class CylinderPatch(_Strict):
    """Points on part of a cylinder's side: axis through ``center`` along ``axis``, ``half_length`` each way;
    angles measured from ``zero_dir`` (perpendicular to axis) over ``[-half_angle_deg, half_angle_deg]``."""

    center: Vec3
    axis: Vec3
    zero_dir: Vec3
    radius: float = Field(gt=0)
    half_length: float = Field(ge=0)
    half_angle_deg: float = Field(60.0, ge=0, le=180)
    grid: tuple[int, int] = (3, 3)  # (along axis, around)

    def sample(self) -> tuple[np.ndarray, np.ndarray]:
        a = np.array(_unit(self.axis, "axis"))
        z = np.array(_unit(self.zero_dir, "zero_dir"))
        z = z - (z @ a) * a
        z /= np.linalg.norm(z)
        w = np.cross(a, z)
        ls = np.linspace(-1, 1, self.grid[0]) if self.grid[0] > 1 else np.zeros(1)
        hs = np.linspace(-1, 1, self.grid[1]) if self.grid[1] > 1 else np.zeros(1)
        pts, nrm = [], []
        for li in ls:
            for hi in hs:
                ph = math.radians(self.half_angle_deg) * hi
                n = math.cos(ph) * z + math.sin(ph) * w
                pts.append(np.array(self.center) + li * self.half_length * a + self.radius * n)
                nrm.append(n)
        return np.array(pts), np.array(nrm)


class ContactRegionSpec(_Strict):
    """One contact region on one link: explicit ``points``+``normals`` (link frame) or one parametric shape."""

    link: str
    kind: HandRegionKind
    name: str | None = None
    points: list[Vec3] | None = None
    normals: list[Vec3] | None = None
    patch: Patch | None = None
    sphere_cap: SphereCap | None = None
    cylinder_patch: CylinderPatch | None = None

    @model_validator(mode="after")
    def _one_source(self) -> "ContactRegionSpec":
        given = [k for k in ("points", "patch", "sphere_cap", "cylinder_patch") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of points(+normals), patch, sphere_cap, cylinder_patch; got "
                             + (", ".join(given) or "none"))
        if self.points is not None:
            if self.normals is None or len(self.normals) != len(self.points):
                raise ValueError("points needs normals of the same length")
            if not self.points:
                raise ValueError("points must not be empty")
            for i, nrm in enumerate(self.normals):
                _unit(nrm, f"normals[{i}]")
        elif self.normals is not None:
            raise ValueError("normals are only allowed together with points")
        return self

    def sample(self) -> tuple[np.ndarray, np.ndarray]:
        """Points (N, 3) and unit outward normals (N, 3) in the link frame."""
        if self.points is not None:
            n = np.asarray(self.normals, dtype=float)
            return np.asarray(self.points, dtype=float), n / np.linalg.norm(n, axis=1, keepdims=True)
        shape = self.patch or self.sphere_cap or self.cylinder_patch
        return shape.sample()  # type: ignore[union-attr]


class SphereSpec(_Strict):
    """A self-collision sphere in a link frame."""

    center: Vec3
    radius: float = Field(gt=0)


class SurfaceSamples(_Strict):
    """How many surface points to sample on each link's collision geometry (deterministic, seeded)."""

    default: int = Field(64, ge=0)
    links: dict[str, int] = Field(default_factory=dict)
    seed: int = 0
    edge_spacing: float = Field(0.0, ge=0, description="m: also samples along every edge and at every corner of the "
                                "collision geometry (box edges, cylinder rims, hull edges and vertices), at most this "
                                "far apart (0 = off). A link's corner pressing into the object lies between the "
                                "area-spread samples, so the hand-into-object penetration term does not see it")


class Gains(_Strict):
    kp: float = Field(gt=0)
    kd: float = Field(ge=0)


class PDGains(_Strict):
    """Position-actuator gains: a default and per-joint overrides (actuated joint names)."""

    default: Gains = Gains(kp=3.0, kd=0.1)
    joints: dict[str, Gains] = Field(default_factory=dict)


class SimParams(_Strict):
    """Simulator parameters written into the generated MJCF (and used by other backends where they apply)."""

    friction: tuple[float, float, float] = (1.0, 0.005, 0.0001)
    armature: float = Field(0.001, ge=0)
    damping: float = Field(0.0, ge=0)
    frictionloss: float = Field(0.0, ge=0)
    effort_scale: float = Field(1.0, gt=0, description="multiplies URDF effort limits to give actuator forcerange")
    self_collision: bool = Field(True, description="collide hand links with each other (parent-child never)")
    exclude_pairs: list[tuple[str, str]] = Field(default_factory=list, description="link pairs never colliding")


class DataGenHints(_Strict):
    """How DataGen's optimiser should treat this hand where it differs from the defaults."""

    weights: dict[str, float | bool] = Field(default_factory=dict, description="energy weights "
                                             "(omnidex_core.datagen.settings.EnergyWeights fields) used for this "
                                             "hand unless the job sets them")
    weights_by_opposition: dict[Opposition, dict[str, float | bool]] = Field(
        default_factory=dict, description="weights for the grasps of one opposition over ``weights`` (a weight the "
        "job sets overrides these too)")
    states: dict[str, Any] = Field(default_factory=dict, description="pregrasp / squeeze settings "
                                   "(omnidex_core.datagen.settings.StatesConfig fields, e.g. "
                                   "{squeeze_force_by_opposition: {pad: 4}}) used for this hand unless the job sets "
                                   "them")


PoseSpec = Union[dict[str, float], list[float]]


class HandAnnotation(_Strict):
    """The semantic annotation of one hand (see the module docstring for the YAML format)."""

    schema_: Literal[1] = Field(1, alias="schema")
    name: str = Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
    description: str = ""
    urdf: str
    base_link: str
    actuated_joints: list[str] = Field(min_length=1)
    couplings: list[Coupling] = Field(default_factory=list)
    fingers: dict[str, Finger] = Field(min_length=1)
    palm: Palm
    contact_regions: list[ContactRegionSpec] = Field(default_factory=list)
    poses: dict[str, PoseSpec]
    self_collision: dict[str, list[SphereSpec]] = Field(default_factory=dict)
    surface_samples: SurfaceSamples = SurfaceSamples()
    pd_gains: PDGains = PDGains()
    limits: dict[str, tuple[float, float]] = Field(default_factory=dict)
    sim: SimParams = SimParams()
    datagen: DataGenHints = DataGenHints()
    defs: Any = Field(None, description="free-form and ignored: a place for YAML anchors shared by other fields")

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @model_validator(mode="after")
    def _internal_consistency(self) -> "HandAnnotation":
        if len(set(self.actuated_joints)) != len(self.actuated_joints):
            raise ValueError("actuated_joints has duplicates")
        coupled = [c.joint for c in self.couplings]
        if len(set(coupled)) != len(coupled):
            raise ValueError("couplings: a joint is coupled twice")
        for i, c in enumerate(self.couplings):
            if c.joint in self.actuated_joints:
                raise ValueError(f"couplings[{i}].joint {c.joint!r} is also in actuated_joints")
            if c.driver not in self.actuated_joints:
                raise ValueError(f"couplings[{i}].driver {c.driver!r} is not in actuated_joints: "
                                 + ", ".join(self.actuated_joints))
        missing = [p for p in REQUIRED_POSES if p not in self.poses]
        if missing:
            raise ValueError("poses: missing required pose(s) " + ", ".join(missing)
                             + f" (required: {', '.join(REQUIRED_POSES)})")
        for pname, pose in self.poses.items():
            if isinstance(pose, list) and len(pose) != len(self.actuated_joints):
                raise ValueError(f"poses.{pname}: a list pose needs {len(self.actuated_joints)} values "
                                 f"(actuated_joints order), got {len(pose)}")
            if isinstance(pose, dict):
                bad = [j for j in pose if j not in self.actuated_joints]
                if bad:
                    raise ValueError(f"poses.{pname}: unknown joint(s) {', '.join(bad)}; actuated joints: "
                                     + ", ".join(self.actuated_joints))
        for j, (lo, hi) in self.limits.items():
            if not lo < hi:
                raise ValueError(f"limits.{j}: lower {lo} must be < upper {hi}")
        return self

    # -- derived ---------------------------------------------------------------------------------------------
    def pose_vector(self, name: str) -> list[float]:
        """A canonical pose as a list in ``actuated_joints`` order (missing joints are 0)."""
        pose = self.poses[name]
        if isinstance(pose, list):
            return [float(x) for x in pose]
        return [float(pose.get(j, 0.0)) for j in self.actuated_joints]

    def gains_for(self, joint: str) -> Gains:
        return self.pd_gains.joints.get(joint, self.pd_gains.default)

    def link_names(self) -> list[tuple[str, str]]:
        """Every (field path, link name) the annotation mentions, for checking against the URDF."""
        out = [("base_link", self.base_link), ("palm.link", self.palm.link)]
        for fname, f in self.fingers.items():
            out += [(f"fingers.{fname}.links[{i}]", ln) for i, ln in enumerate(f.links)]
        out += [(f"contact_regions[{i}].link", r.link) for i, r in enumerate(self.contact_regions)]
        out += [(f"self_collision.{ln}", ln) for ln in self.self_collision]
        out += [(f"surface_samples.links.{ln}", ln) for ln in self.surface_samples.links]
        for i, (a, b) in enumerate(self.sim.exclude_pairs):
            out += [(f"sim.exclude_pairs[{i}][0]", a), (f"sim.exclude_pairs[{i}][1]", b)]
        return out

    def joint_names(self) -> list[tuple[str, str]]:
        """Every (field path, joint name) the annotation mentions, for checking against the URDF."""
        out = [(f"actuated_joints[{i}]", j) for i, j in enumerate(self.actuated_joints)]
        for i, c in enumerate(self.couplings):
            out += [(f"couplings[{i}].joint", c.joint), (f"couplings[{i}].driver", c.driver)]
        out += [(f"limits.{j}", j) for j in self.limits]
        out += [(f"pd_gains.joints.{j}", j) for j in self.pd_gains.joints]
        return out


def _format_errors(err: ValidationError, source: str) -> str:
    lines = []
    for e in err.errors():
        key = ".".join(str(p) for p in e["loc"]) or "(top level)"
        if e["type"] == "extra_forbidden":
            lines.append(f"{source}: unknown field {key!r}")
        else:
            got = e.get("input")
            shown = repr(got) if not isinstance(got, (dict, list)) or len(repr(got)) < 80 else type(got).__name__
            lines.append(f"{source}: {key}: {e['msg']} (got {shown})")
    return "; ".join(lines)


def load_annotation(path: str | Path) -> HandAnnotation:
    """Read and validate an annotation YAML. Raises ``AnnotationError`` naming the file and field path."""
    import yaml

    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise AnnotationError(f"{path}: cannot read hand annotation: {exc.strerror or exc}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        raise AnnotationError(f"{path}: not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise AnnotationError(f"{path}: a hand annotation must be a mapping, got {type(data).__name__}")
    return parse_annotation(data, source=str(path))


def parse_annotation(data: dict[str, Any], source: str = "<annotation>") -> HandAnnotation:
    """Validate an annotation given as a dict (``source`` names it in errors)."""
    try:
        return HandAnnotation.model_validate(data)
    except ValidationError as exc:
        raise AnnotationError(_format_errors(exc, source)) from None


def dump_annotation(ann: HandAnnotation) -> dict[str, Any]:
    """The annotation as plain data (round-trips through :func:`parse_annotation`)."""
    return ann.model_dump(mode="json", by_alias=True, exclude_none=True)
