"""``HandModel``: batched, differentiable forward kinematics and grasp semantics of one hand (torch).

Frames: the *base* frame is the URDF root link (the wrist/palm frame); a wrist pose maps base to world.
Shapes: ``B`` configurations, ``n_dof`` actuated joints (annotation order), ``n_joints`` movable URDF joints
(pytorch-kinematics order), ``L`` links, ``P`` surface points, ``R`` contact-region points, ``F`` fingers,
``S`` self-collision spheres, ``G`` collision primitives.

    hand = load_hand("plugins/hands/leap/leap_right.yaml")
    q = hand.pose("pad_pregrasp")[None]                    # (1, n_dof)
    st = hand.forward(torch.zeros(1, 3), torch.eye(3)[None], q)
    st.fingertips                                          # (1, F, 3) world frame
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import torch

from .annotation import HAND_REGION_KINDS, HandAnnotation
from .description import HandDescription, load_description
from .errors import HandShapeError
from .geometry import (_primitive_distance, covering_spheres, edge_samples, hull_distance_torch, hull_table,
                       primitive_table, sample_surface, signed_distance_torch)
from .rotation import as_rotation_matrix

__all__ = ["HandModel", "HandState", "HandMeta", "ContactRegion", "load_hand"]


@dataclass(frozen=True)
class ContactRegion:
    """One contact region; its points are ``contact_points[:, start:stop]``."""

    index: int
    name: str
    finger: str | None  # None for the palm (or a link that belongs to no finger)
    link: str
    kind: str  # pad | tip | side | palm
    start: int
    stop: int


@dataclass(frozen=True)
class HandMeta:
    """Static facts about a hand (names, structure), independent of device."""

    name: str
    description: str
    joint_names: tuple[str, ...]  # actuated, = layout of q (n_dof)
    full_joint_names: tuple[str, ...]  # movable URDF joints, pytorch-kinematics order (n_joints)
    link_names: tuple[str, ...]  # (L) index space of link_transforms / *_link arrays
    base_link: str
    palm_link: str
    fingers: tuple[str, ...]  # (F) order of fingertips
    finger_links: dict[str, tuple[str, ...]]
    couplings: dict[str, tuple[str, float, float]]  # joint -> (driver, multiplier, offset)
    regions: tuple[ContactRegion, ...]
    pose_names: tuple[str, ...]


@dataclass
class HandState:
    """Result of :meth:`HandModel.forward`. World frame unless named otherwise."""

    q: torch.Tensor  # (B, n_dof) actuated joints
    q_full: torch.Tensor  # (B, n_joints) all movable joints (couplings applied)
    T_world_base: torch.Tensor  # (B, 4, 4)
    link_transforms: torch.Tensor  # (B, L, 4, 4) T_world_link
    fingertips: torch.Tensor  # (B, F, 3)
    contact_points: torch.Tensor  # (B, R, 3)
    contact_normals: torch.Tensor  # (B, R, 3) unit, outward
    contact_region: torch.Tensor  # (R,) long: index into HandMeta.regions
    contact_finger: torch.Tensor  # (R,) long: finger index, -1 for palm
    contact_link: torch.Tensor  # (R,) long: link index
    contact_kind: torch.Tensor  # (R,) long: index into HAND_REGION_KINDS
    sphere_centers: torch.Tensor  # (B, S, 3) self-collision spheres
    sphere_radii: torch.Tensor  # (S,)
    sphere_link: torch.Tensor  # (S,) long
    surface_points: torch.Tensor | None = None  # (B, P, 3), None if with_surface=False
    surface_normals: torch.Tensor | None = None  # (B, P, 3)
    surface_link: torch.Tensor | None = None  # (P,) long
    _link_index: dict[str, int] = field(default_factory=dict, repr=False)

    @property
    def batch_size(self) -> int:
        return self.q.shape[0]

    def detached(self) -> "HandState":
        """The same state with every tensor detached from the autograd graph (for no-grad rankings that share a
        differentiable forward pass)."""
        return HandState(**{f: (v.detach() if isinstance(v, torch.Tensor) else v)
                            for f, v in ((f.name, getattr(self, f.name)) for f in fields(self))})

    def link(self, name: str) -> torch.Tensor:
        """T_world_link (B, 4, 4) of one link by name."""
        from .errors import HandError

        if name not in self._link_index:
            raise HandError(f"unknown link {name!r}; links: {', '.join(self._link_index)}")
        return self.link_transforms[:, self._link_index[name]]


def _block_points(link_idx: np.ndarray, pts: np.ndarray, homogeneous: float, n_links: int) -> np.ndarray:
    """Link-frame points (K, 3) of links ``link_idx`` (K,) as a (4L, K) block matrix M, so that for
    A = T[:, :, :3, :] arranged as (B*3, 4L) the product A @ M gives every point in the world frame in one GEMM
    (``homogeneous`` 1 for points, 0 for directions)."""
    M = np.zeros((4 * n_links, len(pts)))
    cols = np.arange(len(pts))
    for k in range(3):
        M[4 * link_idx + k, cols] = pts[:, k]
    M[4 * link_idx + 3, cols] = homogeneous
    return M


def _rigid_inverse(T: torch.Tensor) -> torch.Tensor:
    """Inverse of rigid transforms (..., 4, 4)."""
    Rinv = T[..., :3, :3].transpose(-1, -2)
    out = torch.zeros_like(T)
    out[..., :3, :3] = Rinv
    out[..., :3, 3] = -(Rinv @ T[..., :3, 3:])[..., 0]
    out[..., 3, 3] = 1
    return out


def _apply_blocks(T: torch.Tensor, M: torch.Tensor) -> torch.Tensor:
    """T (B, L, 4, 4), M (4L, K) from ``_block_points`` -> (B, K, 3)."""
    B, L = T.shape[:2]
    A = T[:, :, :3, :].permute(0, 2, 1, 3).reshape(B * 3, 4 * L)
    return (A @ M).view(B, 3, -1).transpose(1, 2)


class HandModel:
    """A hand built from a :class:`HandDescription` (URDF + annotation). Use :func:`load_hand` to make one."""

    def __init__(self, desc: HandDescription, *, device: str | torch.device = "cpu",
                 dtype: torch.dtype = torch.float32):
        import pytorch_kinematics as pk

        self.description = desc
        ann = desc.annotation
        self.annotation: HandAnnotation = ann
        self.name = ann.name
        self.dtype = dtype
        self.device = torch.device(device)
        urdf = desc.urdf

        self._chain = pk.build_chain_from_urdf(desc.urdf_path.read_bytes())
        full = tuple(self._chain.get_joint_parameter_names())
        movable = set(urdf.movable_joints())
        if set(full) != movable:  # pragma: no cover - both read the same file
            raise RuntimeError(f"pytorch-kinematics joints {full} differ from the URDF's {sorted(movable)}")
        dof = tuple(ann.actuated_joints)
        couplings = desc.couplings()
        A = np.zeros((len(full), len(dof)))
        b = np.zeros(len(full))
        for i, jn in enumerate(full):
            if jn in dof:
                A[i, dof.index(jn)] = 1.0
            else:
                drv, mult, off = couplings[jn]
                A[i, dof.index(drv)] = mult
                b[i] = off
        limits = desc.joint_limits()
        lo = np.array([limits[j][0] for j in dof])
        hi = np.array([limits[j][1] for j in dof])
        # A coupled joint's own limits narrow its driver's range.
        for jn, (drv, mult, off) in couplings.items():
            if mult == 0:
                continue
            jlo, jhi = limits[jn]
            k = dof.index(drv)
            a, c = sorted(((jlo - off) / mult, (jhi - off) / mult))
            lo[k], hi[k] = max(lo[k], a), min(hi[k], c)

        # Links: URDF order. Frame indices into pytorch-kinematics' output.
        link_names = tuple(urdf.links)
        self._link_index = {n: i for i, n in enumerate(link_names)}
        self._frame_idx = torch.as_tensor(self._chain.get_frame_indices(*link_names), dtype=torch.long)

        # Surface samples per link (link frame), deterministic.
        ss = ann.surface_samples
        s_pts, s_nrm, s_link = [], [], []
        for li, ln in enumerate(link_names):
            n = ss.links.get(ln, ss.default)
            p, nr = sample_surface(urdf.links[ln].collisions, n, seed=ss.seed + li)
            if ss.edge_spacing > 0 and n > 0:
                pe, ne = edge_samples(urdf.links[ln].collisions, ss.edge_spacing)
                p, nr = np.concatenate([p, pe]), np.concatenate([nr, ne])
            if len(p):
                s_pts.append(p)
                s_nrm.append(nr)
                s_link.append(np.full(len(p), li))

        # Contact regions (link frame).
        fingers = tuple(ann.fingers)
        finger_of_link = {ln: f for f, spec in ann.fingers.items() for ln in spec.links}
        regions, c_pts, c_nrm, c_meta = [], [], [], []
        start = 0
        for i, r in enumerate(ann.contact_regions):
            p, nr = r.sample()
            fin = finger_of_link.get(r.link)
            name = r.name or f"{fin or 'palm'}.{r.link}.{r.kind}"
            if any(x.name == name for x in regions):
                name = f"{name}#{i}"
            regions.append(ContactRegion(i, name, fin, r.link, r.kind, start, start + len(p)))
            start += len(p)
            c_pts.append(p)
            c_nrm.append(nr)
            c_meta.append(np.stack([np.full(len(p), i), np.full(len(p), fingers.index(fin) if fin else -1),
                                    np.full(len(p), self._link_index[r.link]),
                                    np.full(len(p), HAND_REGION_KINDS.index(r.kind))], 1))

        # Self-collision spheres.
        sph_c, sph_r, sph_l = [], [], []
        for li, ln in enumerate(link_names):
            spheres = ([(np.array(s.center), s.radius) for s in ann.self_collision[ln]] if ln in ann.self_collision
                       else covering_spheres(urdf.links[ln].collisions))
            for c, rad in spheres:
                sph_c.append(c)
                sph_r.append(rad)
                sph_l.append(li)

        # Links that may collide: different links, not parent-child, not excluded in the annotation; the sphere
        # pairs are the pairs of spheres on such links.
        parent = {j.child: j.parent for j in urdf.joints.values()}
        excluded = {frozenset(p) for p in ann.sim.exclude_pairs}
        link_pairs = np.array([[la != lb and parent.get(la) != lb and parent.get(lb) != la
                                and frozenset((la, lb)) not in excluded for lb in link_names] for la in link_names],
                              dtype=np.int64).reshape(len(link_names), len(link_names))
        pairs = [(i, j) for i in range(len(sph_l)) for j in range(i + 1, len(sph_l)) if link_pairs[sph_l[i], sph_l[j]]]

        # Collision primitives for the signed distance.
        per_link = [urdf.links[ln].collisions for ln in link_names]
        prim_link, prim_Tinv, prim_kind, prim_params = primitive_table(per_link)
        hull_link, hull_Tinv, hull_planes = hull_table(per_link)

        self.meta = HandMeta(
            name=ann.name, description=ann.description, joint_names=dof, full_joint_names=full,
            link_names=link_names, base_link=ann.base_link, palm_link=ann.palm.link, fingers=fingers,
            finger_links={f: tuple(s.links) for f, s in ann.fingers.items()}, couplings=couplings,
            regions=tuple(regions), pose_names=tuple(ann.poses))
        tip_links = [self._link_index[ann.fingers[f].links[-1]] for f in fingers]

        cat = (lambda xs, w: np.concatenate(xs) if xs else np.zeros((0, w)))
        self._np = dict(
            coupling_matrix=A, coupling_offset=b, lower=lo, upper=hi,
            surface_points_link=cat(s_pts, 3), surface_normals_link=cat(s_nrm, 3),
            contact_points_link=cat(c_pts, 3), contact_normals_link=cat(c_nrm, 3),
            sphere_centers_link=np.asarray(sph_c, dtype=float).reshape(-1, 3), sphere_radii=np.asarray(sph_r),
            tip_points=np.array([ann.fingers[f].tip_point for f in fingers]),
            palm_center=np.array(ann.palm.center), palm_normal=np.array(ann.palm.normal),
            palm_approach=np.array(ann.palm.approach),
            prim_Tinv=prim_Tinv, prim_params=prim_params, hull_Tinv=hull_Tinv, hull_planes=hull_planes,
        )
        self._np_long = dict(
            surface_link=np.concatenate(s_link) if s_link else np.zeros(0, dtype=np.int64),
            contact_meta=np.concatenate(c_meta).astype(np.int64) if c_meta else np.zeros((0, 4), dtype=np.int64),
            sphere_link=np.asarray(sph_l, dtype=np.int64), tip_links=np.asarray(tip_links, dtype=np.int64),
            sphere_pairs=np.asarray(pairs, dtype=np.int64).reshape(-1, 2).T, link_pairs=link_pairs,
            prim_link=prim_link, prim_kind=prim_kind, hull_link=hull_link,
        )
        self.to(self.device, dtype)

    def with_annotation(self, **sections: Any) -> "HandModel":
        """A new hand from the same URDF with annotation sections changed (same device and dtype), e.g.
        ``hand.with_annotation(surface_samples={"edge_spacing": 0.004})``: a dict updates those fields of a section
        (validated: an unknown or ill-typed field raises), any other value replaces the section. The result is
        checked against the URDF as a loaded annotation is (a link or joint it does not have raises)."""
        from dataclasses import replace

        from pydantic import BaseModel

        from .description import _check

        ann = self.annotation
        update = {}
        for name, value in sections.items():
            if name not in type(ann).model_fields:
                raise ValueError(f"hand annotation has no section {name!r}; sections: "
                                 f"{', '.join(type(ann).model_fields)}")
            current = getattr(ann, name)
            if isinstance(value, dict) and isinstance(current, BaseModel):
                value = type(current).model_validate({**current.model_dump(), **value})
            update[name] = value
        new = ann.model_copy(update=update)
        _check(new, self.description.urdf, self.description.annotation_path)
        return type(self)(replace(self.description, annotation=new), device=self.device, dtype=self.dtype)

    # -- device --------------------------------------------------------------------------------------------
    def to(self, device: str | torch.device | None = None, dtype: torch.dtype | None = None) -> "HandModel":
        """Move every tensor (and the kinematic chain) to ``device``/``dtype``; returns self."""
        self.device = torch.device(device) if device is not None else self.device
        self.dtype = dtype or self.dtype
        self._chain = self._chain.to(dtype=self.dtype, device=self.device)
        for k, v in self._np.items():
            setattr(self, "_t_" + k, torch.as_tensor(v, dtype=self.dtype, device=self.device))
        for k, v in self._np_long.items():
            setattr(self, "_t_" + k, torch.as_tensor(v, dtype=torch.long, device=self.device))
        L = len(self.meta.link_names)
        n, lg = self._np, self._np_long
        cm = lg["contact_meta"][:, 2]
        self._blocks = {
            "surface": torch.as_tensor(np.concatenate([
                _block_points(lg["surface_link"], n["surface_points_link"], 1.0, L),
                _block_points(lg["surface_link"], n["surface_normals_link"], 0.0, L)], 1), dtype=self.dtype,
                device=self.device),
            "contact": torch.as_tensor(np.concatenate([
                _block_points(cm, n["contact_points_link"], 1.0, L),
                _block_points(cm, n["contact_normals_link"], 0.0, L),
                _block_points(lg["sphere_link"], n["sphere_centers_link"], 1.0, L)], 1), dtype=self.dtype,
                device=self.device),
        }
        self._n_surface = len(lg["surface_link"])
        self._n_contact = len(cm)
        self._subset_cache: dict = {}  # per link subset: its primitives' / hulls' rows (device tensors)
        self._link_pairs = self._t_link_pairs.bool()
        # (P, S): 0 where a surface sample's link may touch a sphere's link, inf where not (self_contact_candidates)
        self._self_contact_offset = torch.zeros(len(lg["surface_link"]), len(lg["sphere_link"]), dtype=self.dtype,
                                                device=self.device).masked_fill(
            ~self._link_pairs[self._t_surface_link][:, self._t_sphere_link], float("inf"))
        self._frame_idx = self._frame_idx.to(self.device)
        return self

    # -- joints --------------------------------------------------------------------------------------------
    @property
    def n_dof(self) -> int:
        return len(self.meta.joint_names)

    @property
    def n_joints(self) -> int:
        return len(self.meta.full_joint_names)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.meta.joint_names

    @property
    def link_names(self) -> tuple[str, ...]:
        return self.meta.link_names

    @property
    def fingers(self) -> tuple[str, ...]:
        return self.meta.fingers

    @property
    def n_surface_samples(self) -> int:
        """Surface samples on the links' collision geometry (``HandState.surface_points``' second dimension)."""
        return self._n_surface

    @property
    def lower(self) -> torch.Tensor:
        """(n_dof,) lower joint limits (annotation overrides and coupled joints' limits applied)."""
        return self._t_lower

    @property
    def upper(self) -> torch.Tensor:
        """(n_dof,) upper joint limits."""
        return self._t_upper

    @property
    def coupling_matrix(self) -> torch.Tensor:
        """(n_joints, n_dof): ``q_full = q @ A.T + b``."""
        return self._t_coupling_matrix

    @property
    def coupling_offset(self) -> torch.Tensor:
        """(n_joints,) ``b`` of ``q_full = q @ A.T + b``."""
        return self._t_coupling_offset

    @property
    def sphere_pairs(self) -> torch.Tensor:
        """(2, M) long: indices of self-collision sphere pairs that may touch (different links, not parent and
        child, not in the annotation's ``sim.exclude_pairs``)."""
        return self._t_sphere_pairs

    @property
    def link_pairs(self) -> torch.Tensor:
        """(L, L) bool: which links may touch each other (the filter of :attr:`sphere_pairs`, per link)."""
        return self._link_pairs

    @torch.no_grad()
    def self_contact_candidates(self, state: HandState, k: int = 128) -> torch.Tensor:
        """(B, k) indices of the surface samples nearest the self-collision spheres of a link they may touch
        (:attr:`link_pairs`): the candidates :meth:`surface_self_penetration` measures exactly."""
        pts = state.surface_points
        if pts is None:
            raise ValueError("self_contact_candidates needs hand.forward(..., with_surface=True)")
        proxy = (torch.cdist(pts.detach(), state.sphere_centers.detach()) - state.sphere_radii
                 + self._self_contact_offset).amin(-1)
        return proxy.topk(min(k, pts.shape[1]), dim=-1, largest=False).indices

    def surface_self_penetration(self, state: HandState, k: int | None = 128, margin: float = 0.0,
                                 index: torch.Tensor | None = None, reduce: str = "sum") -> torch.Tensor:
        """(B,) sum (``reduce="max"``: the deepest) of the depths of the hand's surface samples inside the collision
        geometry of the links they may touch (:attr:`link_pairs`), counted from ``margin`` outside it (metres).
        Exact for boxes, cylinders and spheres, where the spheres of :meth:`self_penetration` miss the corners of
        side-by-side finger links. Only the candidates ``index`` (B, k) are measured (default:
        :meth:`self_contact_candidates` with ``k``; ``k=None``: every sample). Needs ``forward(...,
        with_surface=True)``."""
        if reduce not in ("sum", "max"):
            raise ValueError(f"reduce must be 'sum' or 'max', not {reduce!r}")
        if state.surface_points is None:
            raise ValueError("surface_self_penetration needs hand.forward(..., with_surface=True)")
        pts, plink = state.surface_points, state.surface_link
        B, P = pts.shape[:2]
        if not P:
            return pts.new_zeros(B)
        if index is None and k is not None and k < P:
            index = self.self_contact_candidates(state, k)
        if index is not None:
            pts = pts.gather(1, index[..., None].expand(-1, -1, 3))
            plink = plink[index]  # (B, k)
        else:
            plink = plink[None].expand(B, -1)
        allowed = self._link_pairs
        inf = pts.new_tensor(float("inf"))
        best = pts.new_full(pts.shape[:2], float("inf"))
        for d, link in self._geom_distances(state, pts):  # (B, k, G), (G,)
            best = torch.minimum(best, torch.where(allowed[plink][..., link], d, inf).amin(-1))
        depth = torch.relu(margin - best)
        return depth.sum(-1) if reduce == "sum" else depth.amax(-1)

    def self_penetration(self, state: HandState) -> torch.Tensor:
        """(B,) sum over :attr:`sphere_pairs` of the sphere overlap depth (metres); 0 when no spheres overlap."""
        i, j = self.sphere_pairs
        c = state.sphere_centers
        d = (c[:, i] - c[:, j]).square().sum(-1).add(1e-12).sqrt()
        return torch.relu(state.sphere_radii[i] + state.sphere_radii[j] - d).sum(-1)

    def clamp(self, q: torch.Tensor) -> torch.Tensor:
        """Clamp (B, n_dof) into the joint limits."""
        return torch.maximum(torch.minimum(q, self.upper), self.lower)

    def expand(self, q: torch.Tensor) -> torch.Tensor:
        """Actuated (B, n_dof) -> all movable joints (B, n_joints), couplings applied (differentiable)."""
        self._check_q(q)
        return q @ self.coupling_matrix.T + self.coupling_offset

    def pose(self, name: str) -> torch.Tensor:
        """A canonical pose (n_dof,) by name (open, pad_pregrasp, side_pregrasp, power_pregrasp, ...)."""
        from .errors import HandError

        if name not in self.annotation.poses:
            raise HandError(f"hand {self.name!r} has no pose {name!r}; poses: {', '.join(self.meta.pose_names)}")
        return torch.tensor(self.annotation.pose_vector(name), dtype=self.dtype, device=self.device)

    def random_q(self, batch: int, generator: torch.Generator | None = None) -> torch.Tensor:
        """(batch, n_dof) uniform within the joint limits."""
        u = torch.rand(batch, self.n_dof, generator=generator, dtype=self.dtype).to(self.device)
        return self.lower + u * (self.upper - self.lower)

    def parse_q(self, values: list[float] | str) -> torch.Tensor:
        """A joint vector from a list or 'v1,v2,...' -> (1, n_dof); wrong length -> ``HandShapeError``."""
        if isinstance(values, str):
            try:
                values = [float(v) for v in values.replace(" ", "").split(",") if v != ""]
            except ValueError:
                raise HandShapeError(f"joint vector {values!r} must be comma-separated numbers") from None
        if len(values) != self.n_dof:
            raise HandShapeError(f"hand {self.name!r} has {self.n_dof} actuated joints "
                                 f"({', '.join(self.joint_names)}); got {len(values)} value(s)")
        return torch.tensor([values], dtype=self.dtype, device=self.device)

    def _check_q(self, q: torch.Tensor) -> None:
        if q.dim() != 2 or q.shape[1] != self.n_dof:
            raise HandShapeError(f"q must be (B, {self.n_dof}) for hand {self.name!r}, got {tuple(q.shape)}")

    # -- kinematics ----------------------------------------------------------------------------------------
    def link_transforms_base(self, q: torch.Tensor) -> torch.Tensor:
        """T_base_link (B, L, 4, 4) for actuated joints q (B, n_dof)."""
        return self._fk_full(self.expand(q))

    def _fk_full(self, q_full: torch.Tensor) -> torch.Tensor:
        all_T = self._chain.forward_kinematics_tensor(q_full)  # (frames, B, 4, 4)
        return all_T[self._frame_idx].transpose(0, 1)

    def wrist_transform(self, wrist_pos: torch.Tensor | None, wrist_rot: torch.Tensor | None,
                        batch: int) -> torch.Tensor:
        """T_world_base (B, 4, 4) from translation (B, 3) and rotation (B, 6) 6-D or (B, 3, 3); None = identity."""
        T = torch.eye(4, dtype=self.dtype, device=self.device).repeat(batch, 1, 1)
        if wrist_rot is not None:
            R = as_rotation_matrix(wrist_rot)
            if R.shape[0] != batch:
                raise HandShapeError(f"wrist rotation batch {R.shape[0]} != q batch {batch}")
            T = torch.cat([torch.cat([R, T[:, :3, 3:]], 2), T[:, 3:]], 1)
        if wrist_pos is not None:
            if wrist_pos.shape != (batch, 3):
                raise HandShapeError(f"wrist translation must be ({batch}, 3), got {tuple(wrist_pos.shape)}")
            T = torch.cat([torch.cat([T[:, :3, :3], wrist_pos[:, :, None]], 2), T[:, 3:]], 1)
        return T

    def forward(self, wrist_pos: torch.Tensor | None, wrist_rot: torch.Tensor | None, q: torch.Tensor, *,
                with_surface: bool = True) -> HandState:
        """Batched FK in the world frame.

        wrist_pos (B, 3), wrist_rot (B, 6) [6-D: first two columns of R] or (B, 3, 3), q (B, n_dof).
        Either wrist argument may be None (identity). Differentiable w.r.t. all three.
        """
        self._check_q(q)
        B = q.shape[0]
        T_wb = self.wrist_transform(wrist_pos, wrist_rot, B)
        q_full = self.expand(q)
        T = T_wb[:, None] @ self._fk_full(q_full)  # (B, L, 4, 4)

        tips = torch.einsum("bfij,fj->bfi", T[:, self._t_tip_links, :3, :3], self._t_tip_points) \
            + T[:, self._t_tip_links, :3, 3]

        R = self._n_contact
        c = _apply_blocks(T, self._blocks["contact"])
        cp, cn, sc = c[:, :R], c[:, R:2 * R], c[:, 2 * R:]
        meta = self._t_contact_meta
        st = HandState(
            q=q, q_full=q_full, T_world_base=T_wb, link_transforms=T, fingertips=tips,
            contact_points=cp, contact_normals=cn, contact_region=meta[:, 0], contact_finger=meta[:, 1],
            contact_link=meta[:, 2], contact_kind=meta[:, 3], sphere_centers=sc, sphere_radii=self._t_sphere_radii,
            sphere_link=self._t_sphere_link, _link_index=self._link_index)
        if with_surface:
            sfc = _apply_blocks(T, self._blocks["surface"])
            st.surface_points, st.surface_normals = sfc[:, :self._n_surface], sfc[:, self._n_surface:]
            st.surface_link = self._t_surface_link
        return st

    __call__ = forward

    def fingertips_base(self, q: torch.Tensor) -> torch.Tensor:
        """Fingertip positions (B, F, 3) in the base frame."""
        return self.forward(None, None, q, with_surface=False).fingertips

    def palm_frame(self, state: HandState) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """World palm centre (B, 3), palm normal (B, 3) and approach axis (B, 3)."""
        T = state.T_world_base
        R, t = T[:, :3, :3], T[:, :3, 3]
        return (R @ self._t_palm_center + t, R @ self._t_palm_normal, R @ self._t_palm_approach)

    def _subset(self, links: tuple[int, ...] | None) -> tuple[Any, Any]:
        """Indices into the primitive and hull tables of the shapes of ``links`` (all shapes: two slices)."""
        if links is None:
            return slice(None), slice(None)
        if links not in self._subset_cache:
            want = torch.tensor(links, dtype=torch.long, device=self.device)
            self._subset_cache[links] = (torch.isin(self._t_prim_link, want).nonzero()[:, 0],
                                         torch.isin(self._t_hull_link, want).nonzero()[:, 0])
        return self._subset_cache[links]

    def _geom_distances(self, state: HandState, points: torch.Tensor, links: tuple[int, ...] | None = None,
                        link_transforms: torch.Tensor | None = None) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """[(distance (B, N, G), link index (G,))] for the primitives and for the convex hulls (of ``links``
        only, when given: link indices into ``meta.link_names``); ``link_transforms``: instead of the state's."""
        out = []
        prim, hull = self._subset(links)
        T_links = state.link_transforms if link_transforms is None else link_transforms
        if len(self._t_prim_kind[prim]):
            Tinv = self._t_prim_Tinv[prim][None] @ _rigid_inverse(T_links[:, self._t_prim_link[prim]])
            out.append((signed_distance_torch(points, Tinv, self._t_prim_kind[prim], self._t_prim_params[prim]),
                        self._t_prim_link[prim]))
        if len(self._t_hull_link[hull]):
            Tinv = self._t_hull_Tinv[hull][None] @ _rigid_inverse(T_links[:, self._t_hull_link[hull]])
            out.append((hull_distance_torch(points, Tinv, self._t_hull_planes[hull]), self._t_hull_link[hull]))
        return out

    def signed_distance(self, state: HandState, points: torch.Tensor, links: Sequence[str] | None = None
                        ) -> torch.Tensor:
        """Signed distance (B, N) of world points (B, N, 3) to the hand's collision geometry, negative inside
        (``links``: to the named links' geometry only, evaluating just their shapes; inf where they have none).

        Boxes, cylinders and spheres are exact; a collision mesh is its convex hull (exact inside, a lower bound
        of the distance outside, near the hull's edges). Under autograd the nearest shape of each point is found
        without it and only that shape's distance is differentiated (the same value; the gradient of the
        minimum)."""
        idx = None if links is None else tuple(sorted({self.meta.link_names.index(n) for n in links}))
        if torch.is_grad_enabled() and (points.requires_grad or state.link_transforms.requires_grad):
            return self._nearest_shape_distance(state, points, idx)
        best = points.new_full(points.shape[:2], float("inf"))
        for d, _ in self._geom_distances(state, points, idx):
            best = torch.minimum(best, d.amin(-1))
        return best

    def _nearest_shape_distance(self, state: HandState, points: torch.Tensor, links: tuple[int, ...] | None
                                ) -> torch.Tensor:
        """:meth:`signed_distance` with autograd through the nearest shape of each point only."""
        key = ("shapes", links)
        if key not in self._subset_cache:  # the shapes' table indices and primitive kinds, once per link subset
            prim, hull = self._subset(links)
            p_idx = torch.arange(len(self._t_prim_kind), device=self.device)[prim]
            self._subset_cache[key] = (p_idx, torch.arange(len(self._t_hull_link), device=self.device)[hull],
                                       tuple(self._t_prim_kind[p_idx].unique().tolist()))
        p_idx, h_idx, kinds = self._subset_cache[key]
        B, N = points.shape[:2]
        if not len(p_idx) and not len(h_idx):
            return points.new_full((B, N), float("inf"))
        with torch.no_grad():  # which shape is nearest (columns: the primitives, then the hulls)
            d = torch.cat([g for g, _ in self._geom_distances(state, points.detach(), links,
                                                               state.link_transforms.detach())], -1)
            j = d.argmin(-1)  # (B, N)
        n_p = len(p_idx)
        out = None
        if n_p:
            g = p_idx[j.clamp(max=n_p - 1)]  # (B, N) primitive of each point (any, for a point nearest a hull)
            q = self._in_shape_frame(state, points, self._t_prim_link[g], self._t_prim_Tinv[g])
            kind, params = self._t_prim_kind[g], self._t_prim_params[g]
            for k in kinds:
                dk = _primitive_distance(k, q, params)
                out = dk if out is None else torch.where(kind == k, dk, out)
        if len(h_idx):
            h = h_idx[(j - n_p).clamp(min=0, max=len(h_idx) - 1)]
            q = self._in_shape_frame(state, points, self._t_hull_link[h], self._t_hull_Tinv[h])
            planes = self._t_hull_planes[h]  # (B, N, F, 4)
            dh = ((planes[..., :3] * q[..., None, :]).sum(-1) - planes[..., 3]).amax(-1)
            out = dh if out is None else torch.where(j >= n_p, dh, out)
        return out

    @staticmethod
    def _in_shape_frame(state: HandState, points: torch.Tensor, link: torch.Tensor, T_geom_inv: torch.Tensor
                        ) -> torch.Tensor:
        """World points (B, N, 3) in the frame of one shape each: ``link`` (B, N) its link, ``T_geom_inv``
        (B, N, 4, 4) link frame -> shape frame."""
        B, N = link.shape
        T = state.link_transforms.gather(1, link.reshape(B, N, 1, 1).expand(B, N, 4, 4))  # (B, N, 4, 4)
        p_link = ((points - T[..., :3, 3]).unsqueeze(-2) @ T[..., :3, :3]).squeeze(-2)  # R^T (p - t)
        return (T_geom_inv[..., :3, :3] @ p_link.unsqueeze(-1)).squeeze(-1) + T_geom_inv[..., :3, 3]

    def group_signed_distance(self, state: HandState, points: torch.Tensor, groups: Sequence[Sequence[str]]
                              ) -> torch.Tensor:
        """Signed distance (B, N, G) of world points (B, N, 3) to each group of links' collision geometry (inf for
        a group without any), evaluating only those links' shapes, once for all groups."""
        idx = [tuple(sorted(self.meta.link_names.index(n) for n in g)) for g in groups]
        union = tuple(sorted({i for g in idx for i in g}))
        key = ("groups", tuple(idx))
        best = points.new_full((*points.shape[:2], len(idx)), float("inf"))
        inf = points.new_tensor(float("inf"))
        for i, (d, link) in enumerate(self._geom_distances(state, points, union)):  # (B, N, P), (P,)
            if (key, i) not in self._subset_cache:  # (G, P): which of these shapes belong to each group
                self._subset_cache[(key, i)] = torch.stack([torch.isin(link, torch.tensor(g, device=link.device))
                                                            for g in idx])
            member = self._subset_cache[(key, i)]
            best = torch.minimum(best, torch.where(member, d[:, :, None], inf).amin(-1))
        return best

    def link_signed_distance(self, state: HandState, points: torch.Tensor) -> torch.Tensor:
        """Signed distance (B, N, L) of world points (B, N, 3) to each link's collision geometry (inf for a link
        without any); its minimum over links is :meth:`signed_distance`."""
        B, N = points.shape[:2]
        out = points.new_full((B, N, len(self.meta.link_names)), float("inf"))
        for d, link in self._geom_distances(state, points):
            out = out.scatter_reduce(2, link.expand(B, N, -1), d, "amin")
        return out

    # -- assets & info -------------------------------------------------------------------------------------
    def assets(self, cache_dir: str | Path | None = None):
        """Generated simulator assets (MJCF, URDF, collision-only URDF) for this hand: a ``HandAssets``."""
        from .assets import generate_assets

        return generate_assets(self.description, cache_dir)

    def info(self, q: torch.Tensor | None = None) -> dict[str, Any]:
        """Joint names, limits, couplings, fingers, fingertip positions (base frame, metres) at q (1, n_dof)."""
        q = torch.zeros(1, self.n_dof, dtype=self.dtype, device=self.device) if q is None else q
        tips = self.fingertips_base(q)[0].detach().cpu().tolist()
        return {
            "name": self.name,
            "description": self.meta.description,
            "base_link": self.meta.base_link,
            "n_dof": self.n_dof,
            "joints": [{"name": j, "lower": float(lo), "upper": float(hi), "value": float(v)}
                       for j, lo, hi, v in zip(self.joint_names, self.lower.tolist(), self.upper.tolist(),
                                               q[0].tolist())],
            "couplings": [{"joint": j, "driver": d, "multiplier": m, "offset": o}
                          for j, (d, m, o) in self.meta.couplings.items()],
            "fingers": [{"name": f, "links": list(self.meta.finger_links[f]),
                         "tip_position": [round(x, 6) for x in tips[i]]} for i, f in enumerate(self.fingers)],
            "poses": list(self.meta.pose_names),
        }


def load_hand(annotation_path: str | Path, *, urdf: str | Path | None = None, device: str | torch.device = "cpu",
              dtype: torch.dtype = torch.float32) -> HandModel:
    """Build a ``HandModel`` from an annotation YAML. The URDF is the annotation's ``urdf`` field (relative to
    the YAML) unless ``urdf`` is given (absolute or relative to the YAML), e.g. a URDF from another package."""
    return HandModel(load_description(annotation_path, urdf), device=device, dtype=dtype)
