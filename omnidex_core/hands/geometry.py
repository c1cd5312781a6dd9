"""Collision primitives of a link: exact surface sampling, signed distance (numpy and torch), covering spheres.

Boxes, cylinders and spheres are sampled analytically (points exactly on the surface, exact outward normals).
A collision mesh stands for its **convex hull**, as in the simulators (MuJoCo, PyBullet and SAPIEN all collide
with the hull of a mesh): it is sampled on the hull and its signed distance is the hull's. Sampling is
deterministic for a given seed. Signed distance is negative inside.
"""

from __future__ import annotations

import math

import numpy as np

from functools import lru_cache

from .urdf import Geom

__all__ = ["sample_surface", "edge_samples", "signed_distance_np", "covering_spheres", "geom_trimesh",
           "primitive_table", "hull_table", "signed_distance_torch", "hull_distance_torch"]


@lru_cache(maxsize=256)
def _hull(mesh_path: str, scale: tuple[float, ...]):
    """Convex hull of a mesh file (scaled), in the mesh's own frame."""
    import trimesh

    m = trimesh.load(mesh_path, force="mesh")
    m.apply_scale(scale)
    return m.convex_hull


def _hull_planes(g: Geom) -> np.ndarray:
    """(F, 4) outward unit normals n and offsets d of the hull faces, in the mesh frame: inside iff n.x - d <= 0."""
    h = _hull(g.mesh, tuple(g.params))
    n = np.asarray(h.face_normals, dtype=float)
    d = np.einsum("fi,fi->f", n, np.asarray(h.vertices)[h.faces[:, 0]])
    return np.concatenate([n, d[:, None]], 1)


def geom_trimesh(g: Geom):
    """The geometry as a trimesh in the link frame (a mesh as its convex hull)."""
    import trimesh

    if g.kind == "box":
        m = trimesh.creation.box(extents=g.params)
    elif g.kind == "cylinder":
        m = trimesh.creation.cylinder(radius=g.params[0], height=g.params[1], sections=32)
    elif g.kind == "sphere":
        m = trimesh.creation.icosphere(subdivisions=3, radius=g.params[0])
    else:
        m = _hull(g.mesh, tuple(g.params)).copy()
    m.apply_transform(g.T_link_geom)
    return m


def _area(g: Geom) -> float:
    if g.kind == "box":
        x, y, z = g.params
        return 2 * (x * y + y * z + x * z)
    if g.kind == "cylinder":
        r, h = g.params
        return 2 * math.pi * r * h + 2 * math.pi * r * r
    if g.kind == "sphere":
        return 4 * math.pi * g.params[0] ** 2
    return float(_hull(g.mesh, tuple(g.params)).area)


def _sample_one(g: Geom, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """n points and outward normals on one primitive, in the link frame."""
    if g.kind == "box":
        h = np.asarray(g.params) / 2
        areas = np.array([h[1] * h[2], h[1] * h[2], h[0] * h[2], h[0] * h[2], h[0] * h[1], h[0] * h[1]])
        face = rng.choice(6, size=n, p=areas / areas.sum())
        p = rng.uniform(-1, 1, size=(n, 3)) * h
        nrm = np.zeros((n, 3))
        ax = face // 2
        sign = np.where(face % 2 == 0, 1.0, -1.0)
        p[np.arange(n), ax] = sign * h[ax]
        nrm[np.arange(n), ax] = sign
    elif g.kind == "sphere":
        v = rng.normal(size=(n, 3))
        nrm = v / np.linalg.norm(v, axis=1, keepdims=True)
        p = nrm * g.params[0]
    elif g.kind == "cylinder":
        r, hl = g.params[0], g.params[1] / 2
        side = 2 * math.pi * r * 2 * hl
        cap = math.pi * r * r
        which = rng.choice(3, size=n, p=np.array([side, cap, cap]) / (side + 2 * cap))
        th = rng.uniform(0, 2 * math.pi, n)
        rr = r * np.sqrt(rng.uniform(0, 1, n))
        z = rng.uniform(-hl, hl, n)
        p = np.stack([r * np.cos(th), r * np.sin(th), z], 1)
        nrm = np.stack([np.cos(th), np.sin(th), np.zeros(n)], 1)
        for k, s in ((1, 1.0), (2, -1.0)):
            m = which == k
            p[m] = np.stack([rr[m] * np.cos(th[m]), rr[m] * np.sin(th[m]), np.full(m.sum(), s * hl)], 1)
            nrm[m] = np.array([0, 0, s])
    else:
        import trimesh

        hull = _hull(g.mesh, tuple(g.params))
        p, fi = trimesh.sample.sample_surface(hull, n, seed=int(rng.integers(2**31)))
        nrm = hull.face_normals[fi]
    R, t = g.T_link_geom[:3, :3], g.T_link_geom[:3, 3]
    return p @ R.T + t, nrm @ R.T


def signed_distance_np(geoms: tuple[Geom, ...] | list[Geom], points: np.ndarray) -> np.ndarray:
    """Signed distance (N,) from link-frame points (N, 3) to the union of the geoms; negative inside."""
    points = np.asarray(points, dtype=float)
    best = np.full(len(points), np.inf)
    for g in geoms:
        Tinv = np.linalg.inv(g.T_link_geom)
        q = points @ Tinv[:3, :3].T + Tinv[:3, 3]
        if g.kind == "box":
            d = np.abs(q) - np.asarray(g.params) / 2
            outside = np.linalg.norm(np.maximum(d, 0), axis=1)
            inside = np.minimum(d.max(axis=1), 0)
            s = outside + inside
        elif g.kind == "sphere":
            s = np.linalg.norm(q, axis=1) - g.params[0]
        elif g.kind == "cylinder":
            d = np.stack([np.linalg.norm(q[:, :2], axis=1) - g.params[0], np.abs(q[:, 2]) - g.params[1] / 2], 1)
            s = np.linalg.norm(np.maximum(d, 0), axis=1) + np.minimum(d.max(axis=1), 0)
        else:
            planes = _hull_planes(g)
            inside = (q @ planes[:, :3].T - planes[:, 3]).max(axis=1)  # exact when <= 0
            s = inside.copy()
            out = inside > 0
            if out.any():
                import trimesh

                _, dist, _ = trimesh.proximity.closest_point(_hull(g.mesh, tuple(g.params)), q[out])
                s[out] = dist
        best = np.minimum(best, s)
    return best


def sample_surface(geoms: tuple[Geom, ...] | list[Geom], n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """n points (n, 3) and outward normals on the outer surface of the union of ``geoms`` (link frame).

    Points are spread by area; points that fall inside another primitive of the same link are dropped and
    replaced, so every point is on the union's boundary. Deterministic for a given seed.
    """
    if n == 0 or not geoms:
        return np.zeros((0, 3)), np.zeros((0, 3))
    rng = np.random.default_rng(seed)
    areas = np.array([_area(g) for g in geoms])
    pts, nrms = [], []
    have = 0
    for _ in range(8):
        m = max(2 * (n - have), 16)
        counts = rng.multinomial(m, areas / areas.sum())
        for g, c in zip(geoms, counts):
            if c == 0:
                continue
            p, nr = _sample_one(g, int(c), rng)
            others = [o for o in geoms if o is not g]
            if others:
                keep = signed_distance_np(others, p + 1e-5 * nr) > 0
                p, nr = p[keep], nr[keep]
            pts.append(p)
            nrms.append(nr)
            have += len(p)
        if have >= n:
            break
    p, nr = np.concatenate(pts), np.concatenate(nrms)
    idx = np.sort(rng.permutation(len(p))[:n])
    return p[idx], nr[idx]


def _edge_points(a: np.ndarray, b: np.ndarray, spacing: float) -> np.ndarray:
    """Points along the segments a -> b (E, 3), both ends included, at most ``spacing`` apart: (E, k, 3)."""
    k = max(2, int(math.ceil(float(np.linalg.norm(b - a, axis=-1).max(initial=0.0)) / spacing)) + 1)
    t = np.linspace(0.0, 1.0, k)[None, :, None]
    return a[:, None] + t * (b - a)[:, None]


def _edges_one(g: Geom, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points along the edges of one primitive (box edges and corners, cylinder rims, hull edges and vertices) and
    the mean of the adjacent faces' normals, in the link frame; a sphere has none."""
    if g.kind == "box":
        h = np.asarray(g.params, dtype=float) / 2
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
        pairs = [(i, j) for i in range(8) for j in range(i + 1, 8) if np.abs(corners[i] - corners[j]).sum() == 2]
        seg = _edge_points(corners[[i for i, _ in pairs]] * h, corners[[j for _, j in pairs]] * h, spacing)
        p = seg.reshape(-1, 3)
        # on an edge two coordinates sit at the box's faces: the normal is the mean of those faces' normals
        at_face = np.isclose(np.abs(p), h, rtol=0, atol=1e-12)
        nrm = np.where(at_face, np.sign(p), 0.0)
    elif g.kind == "cylinder":
        r, hl = g.params[0], g.params[1] / 2
        k = max(8, int(math.ceil(2 * math.pi * r / spacing)))
        th = np.linspace(0, 2 * math.pi, k, endpoint=False)
        ring = np.stack([r * np.cos(th), r * np.sin(th)], 1)
        p = np.concatenate([np.concatenate([ring, np.full((k, 1), s * hl)], 1) for s in (1.0, -1.0)])
        nrm = np.concatenate([np.concatenate([ring / r, np.full((k, 1), s)], 1) for s in (1.0, -1.0)])
    elif g.kind == "sphere":
        return np.zeros((0, 3)), np.zeros((0, 3))
    else:
        hull = _hull(g.mesh, tuple(g.params))
        v, fn = np.asarray(hull.vertices, dtype=float), np.asarray(hull.face_normals, dtype=float)
        # sharp edges only: a hull of a rounded mesh has many nearly flat ones
        adj = np.asarray(hull.face_adjacency)
        sharp = np.einsum("ei,ei->e", fn[adj[:, 0]], fn[adj[:, 1]]) < math.cos(math.radians(20))
        ev = np.asarray(hull.face_adjacency_edges)[sharp]
        seg = _edge_points(v[ev[:, 0]], v[ev[:, 1]], spacing)
        p = np.concatenate([seg.reshape(-1, 3), v])
        en = fn[adj[sharp, 0]] + fn[adj[sharp, 1]]
        nrm = np.concatenate([np.repeat(en, seg.shape[1], 0), np.asarray(hull.vertex_normals, dtype=float)])
    nrm = nrm / np.linalg.norm(nrm, axis=1, keepdims=True).clip(1e-12)
    R, t = g.T_link_geom[:3, :3], g.T_link_geom[:3, 3]
    return p @ R.T + t, nrm @ R.T


def edge_samples(geoms: tuple[Geom, ...] | list[Geom], spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 3) and outward normals along the edges and at the corners of the union of ``geoms`` (link frame),
    at most ``spacing`` apart along each edge: where a hand link's box corner or rim presses into a flat or convex
    object, the deepest point of the link is one of these, and area-spread samples (:func:`sample_surface`)
    leave it between them. Points inside another primitive of the link are dropped; duplicates (shared corners)
    merged. Deterministic."""
    if spacing <= 0 or not geoms:
        return np.zeros((0, 3)), np.zeros((0, 3))
    pts, nrms = [], []
    for g in geoms:
        p, nr = _edges_one(g, spacing)
        others = [o for o in geoms if o is not g]
        if len(p) and others:
            keep = signed_distance_np(others, p + 1e-5 * nr) > 0
            p, nr = p[keep], nr[keep]
        pts.append(p)
        nrms.append(nr)
    p, nr = np.concatenate(pts), np.concatenate(nrms)
    _, first = np.unique(np.round(p / 1e-7).astype(np.int64), axis=0, return_index=True)
    first = np.sort(first)
    return p[first], nr[first]


def covering_spheres(geoms: tuple[Geom, ...] | list[Geom]) -> list[tuple[np.ndarray, float]]:
    """A few spheres (centre in the link frame, radius) along each primitive, for self-collision checks."""
    out: list[tuple[np.ndarray, float]] = []
    for g in geoms:
        R, t = g.T_link_geom[:3, :3], g.T_link_geom[:3, 3]
        if g.kind == "sphere":
            out.append((t.copy(), float(g.params[0])))
            continue
        if g.kind == "cylinder":
            half = np.array([g.params[0], g.params[0], g.params[1] / 2])
        elif g.kind == "box":
            half = np.asarray(g.params) / 2
        else:
            b = geom_trimesh(g).bounds
            half = (b[1] - b[0]) / 2
            t = (b[0] + b[1]) / 2
            R = np.eye(3)
        order = np.argsort(half)
        long_ax = order[2]
        r = float(half[order[1]])
        length = 2 * half[long_ax]
        k = max(1, int(math.ceil(length / (2 * r))))
        for i in range(k):
            c = np.zeros(3)
            c[long_ax] = -half[long_ax] + (i + 0.5) * length / k if k > 1 else 0.0
            out.append((R @ c + t, r))
    return out


def hull_table(geoms_per_link: list[tuple[Geom, ...]]):
    """Pack mesh hulls for the torch SDF: (link index (H,), T_link_geom inverse (H,4,4), planes (H,Fmax,4)).
    Short plane lists are padded with planes that never win the max (n = 0, d = 1e3)."""
    li, Tinv, planes = [], [], []
    for i, gs in enumerate(geoms_per_link):
        for g in gs:
            if g.kind == "mesh":
                li.append(i)
                Tinv.append(np.linalg.inv(g.T_link_geom))
                planes.append(_hull_planes(g))
    fmax = max((len(p) for p in planes), default=1)
    padded = np.zeros((len(planes), fmax, 4))
    padded[..., 3] = 1e3
    for k, p in enumerate(planes):
        padded[k, :len(p)] = p
    return np.asarray(li, dtype=np.int64), np.asarray(Tinv).reshape(-1, 4, 4), padded


def primitive_table(geoms_per_link: list[tuple[Geom, ...]]):
    """Pack primitives for the torch SDF: (link index (G,), T_link_geom inverse (G,4,4), kind (G,), params (G,3))."""
    li, Tinv, kind, params = [], [], [], []
    codes = {"box": 0, "sphere": 1, "cylinder": 2}
    for i, gs in enumerate(geoms_per_link):
        for g in gs:
            if g.kind not in codes:
                continue
            li.append(i)
            Tinv.append(np.linalg.inv(g.T_link_geom))
            kind.append(codes[g.kind])
            p = list(g.params) + [0.0] * (3 - len(g.params))
            if g.kind == "box":
                p = [v / 2 for v in g.params]
            elif g.kind == "cylinder":
                p = [g.params[0], g.params[1] / 2, 0.0]
            params.append(p)
    return (np.asarray(li, dtype=np.int64), np.asarray(Tinv).reshape(-1, 4, 4), np.asarray(kind, dtype=np.int64),
            np.asarray(params, dtype=float).reshape(-1, 3))


def _sum3(x):
    """``x.sum(-1)`` over a last dimension of 3; without autograd as two adds (the same values, a third of the
    time of the reduction kernel over such a short dimension)."""
    return x.sum(-1) if x.requires_grad else x[..., 0] + x[..., 1] + x[..., 2]


def _max_last(x):
    """``x.amax(-1)`` over a last dimension of 2 or 3; without autograd as element-wise maxima."""
    import torch

    if x.requires_grad:
        return x.amax(-1)
    out = torch.maximum(x[..., 0], x[..., 1])
    return out if x.shape[-1] == 2 else torch.maximum(out, x[..., 2])


def _primitive_distance(kind: int, q, params):
    """Signed distance (B, N, G) of points q (B, N, G, 3) in each primitive's frame, all of one ``kind``
    (``params`` (G, 3)); or (B, N) of points (B, N, 3), each in its own primitive's frame (``params`` (B, N, 3))."""
    import torch

    eps = 1e-12
    if kind == 0:  # box
        d = q.abs() - params
        return _sum3(d.clamp(min=0).square()).add(eps).sqrt() + _max_last(d).clamp(max=0)
    if kind == 1:  # sphere
        return _sum3(q.square()).add(eps).sqrt() - params[..., 0]
    # cylinder along z
    dc = torch.stack([q[..., :2].square().sum(-1).add(eps).sqrt() - params[..., 0], q[..., 2].abs() - params[..., 1]],
                     -1)
    return dc.clamp(min=0).square().sum(-1).add(eps).sqrt() + _max_last(dc).clamp(max=0)


def signed_distance_torch(points, T_world_geom_inv, kind, params):
    """Signed distance of world points (B, N, 3) to each primitive; returns (B, N, G). Negative inside.

    ``T_world_geom_inv`` (B, G, 4, 4) maps world to primitive frame; ``kind`` (G,) 0 box, 1 sphere, 2 cylinder;
    ``params`` (G, 3) box half extents / sphere radius / cylinder (radius, half length). The frame change is one
    batched matmul (translation included); the most common kind's formula runs on every column at once and the
    other kinds' columns are replaced with theirs (a dozen kernels per call whatever the order of the primitives:
    this is the hot path of the optimiser's object-into-hand penetration, and its cost is mostly per kernel).
    """
    import torch

    B, G = T_world_geom_inv.shape[:2]
    if not G:
        return points.new_zeros((B, points.shape[1], 0))
    A = T_world_geom_inv[..., :3, :3].permute(0, 3, 1, 2).reshape(B, 3, G * 3)  # p @ A = (R_g p) for every g
    t = T_world_geom_inv[:, :, :3, 3].reshape(B, 1, G * 3)
    q = torch.baddbmm(t, points, A).view(B, points.shape[1], G, 3)
    kinds = kind.tolist()
    dense = max(set(kinds), key=kinds.count)
    out = _primitive_distance(dense, q, params)
    for k in sorted(set(kinds) - {dense}):
        sel = (kind == k).nonzero()[:, 0]
        out = out.index_copy(-1, sel, _primitive_distance(k, q.index_select(2, sel), params[sel]))
    return out


def hull_distance_torch(points, T_world_hull_inv, planes):
    """Distance-like value of world points (B, N, 3) to convex hulls: (B, N, H) = max over faces of n.x - d in
    each hull's frame. Exact (negative) inside; outside it is a lower bound of the distance (exact off the faces,
    smaller near edges and corners)."""
    import torch

    q = torch.einsum("bhij,bnj->bnhi", T_world_hull_inv[..., :3, :3], points) + T_world_hull_inv[:, None, :, :3, 3]
    return (torch.einsum("bnhi,hfi->bnhf", q, planes[..., :3]) - planes[None, None, ..., 3]).amax(-1)
