"""Signed distance + gradient for batches of points, in torch (CPU or CUDA), differentiable.

Sign convention: **negative inside, positive outside** (trimesh's ``signed_distance`` is the opposite).

A dense grid of exact signed distances covers the object's bounding box plus ``padding``; queries inside it are
trilinear interpolations (8 gathers, any batch shape, autograd-friendly). Queries outside the grid fall back to
exact closest-point queries on the CPU (``exact_outside=True``, the default) or to a cheap bound
(grid value at the clamped point + distance to the grid box). Grids are cached on disk keyed by the mesh hash.

Usage::

    sdf = asset.sdf()                         # SDFGrid, cached; .to("cuda") for GPU
    q = sdf(points)                           # points (..., 3) float tensor, metres, object frame
    q.distance                                # (...,)   signed distance, metres
    q.gradient                                # (..., 3) d distance / d point (~unit, outward)
    d = sdf.distance(points)                  # (...,)   same distance, differentiable w.r.t. points
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from .paths import atomic_write_bytes, cache_root

if TYPE_CHECKING:  # pragma: no cover
    import torch

    from .asset import ObjectAsset

__all__ = ["SDFQuery", "SDFGrid", "StackedSDF", "exact_signed_distance", "SDF_FORMAT_VERSION"]

SDF_FORMAT_VERSION = 1
MAX_NODES = 8_000_000  # at most 32 MB of float32 per grid


class SDFQuery(NamedTuple):
    distance: "torch.Tensor"  # (...,) signed distance, negative inside
    gradient: "torch.Tensor"  # (..., 3) spatial gradient of the distance


def exact_signed_distance(mesh: Any, points: np.ndarray) -> np.ndarray:
    """Reference signed distance (negative inside) with trimesh: ``-trimesh.proximity.signed_distance``. Slow."""
    import trimesh

    return -trimesh.proximity.signed_distance(mesh, np.asarray(points, float))


class SDFGrid:
    """A dense signed-distance grid with trilinear interpolation.

    ``values``: ``(nx, ny, nz)`` float32 signed distances at nodes ``origin + voxel * (i, j, k)``.
    """

    def __init__(self, values: "torch.Tensor", origin: "torch.Tensor", voxel: float, mesh: Any = None,
                 mesh_hash: str | None = None):
        import torch

        self.values = torch.as_tensor(values, dtype=torch.float32)
        self.origin = torch.as_tensor(origin, dtype=torch.float32, device=self.values.device)
        self.voxel = float(voxel)
        self.mesh = mesh  # trimesh.Trimesh for the exact fallback (None: bound only)
        self.mesh_hash = mesh_hash
        self._index = None
        shape = torch.tensor(self.values.shape, dtype=torch.float32, device=self.values.device)
        self._upper = shape - 1
        _, ny, nz = self.values.shape
        dev = self.values.device
        self._strides = torch.tensor([ny * nz, nz, 1], dtype=torch.long, device=dev)
        self._corners = torch.tensor([(dx * ny + dy) * nz + dz for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)],
                                     dtype=torch.long, device=dev)

    # -- construction ----------------------------------------------------------------------------------------
    @classmethod
    def build(cls, mesh: Any, resolution: int = 96, padding: float = 0.02, max_voxel: float = 0.002,
              mesh_hash: str | None = None) -> "SDFGrid":
        """Signed distances at the nodes of a grid with voxel ``min(largest extent / resolution, max_voxel)``
        (made coarser if the grid would exceed ``MAX_NODES`` nodes).

        Nodes near the surface get exact distances (closest point on the triangles) and signs from ray-parity
        inside tests (embree); nodes further out interpolate an exact grid 4x coarser.
        """
        from scipy.ndimage import map_coordinates

        from .distance import TriangleIndex

        lo, hi = np.asarray(mesh.bounds[0], float), np.asarray(mesh.bounds[1], float)
        voxel = min(float((hi - lo).max()) / resolution, max_voxel)
        origin = lo - padding
        n = np.ceil((hi + padding - origin) / voxel).astype(int) + 1
        while np.prod(n.astype(float)) > MAX_NODES:  # large objects: coarser voxels, bounded memory and time
            voxel *= 1.1
            n = np.ceil((hi + padding - origin) / voxel).astype(int) + 1
        nodes = _grid_nodes(origin, voxel, n)
        max_edge = 4 * voxel
        index = TriangleIndex.build(mesh.vertices, mesh.faces, max_edge=max_edge)
        # coarse exact grid (step 4) for the far field
        nc = (n - 1 + 3) // 4 + 1
        coarse_nodes = _grid_nodes(origin, 4 * voxel, nc)
        _, dc = index.closest(coarse_nodes, k=4)
        coarse = np.where(_contains(mesh, coarse_nodes), -dc, dc).reshape(tuple(nc))
        # The coarse field interpolated at a fine node is within the coarse cell diagonal (4 voxel sqrt 3) of the
        # true distance (distances are 1-Lipschitz). Nodes that could lie within 2 voxels of the surface get
        # exact distances and inside tests; the rest keep the interpolated value, whose sign is then certain.
        interp = map_coordinates(coarse, (np.indices(tuple(n)).reshape(3, -1) / 4.0), order=1, mode="nearest")
        exact = np.abs(interp) < (2.0 + 4.0 * np.sqrt(3.0)) * voxel
        values = interp.copy()
        _, d_exact = index.closest(nodes[exact], k=4)
        values[exact] = np.where(_contains(mesh, nodes[exact]), -d_exact, d_exact)
        values = values.astype(np.float32).reshape(tuple(n))
        import torch

        grid = cls(torch.from_numpy(values), torch.from_numpy(origin.astype(np.float32)), voxel, mesh, mesh_hash)
        grid._index = index
        return grid

    @classmethod
    def for_asset(cls, asset: "ObjectAsset", resolution: int = 96, padding: float = 0.02,
                  max_voxel: float = 0.002, cache: bool = True, geometry: str = "mesh") -> "SDFGrid":
        """Build (or load from ``<cache_root>/sdf/``) the grid of an object asset: of its mesh, or with
        ``geometry="collision"`` of the union of its convex pieces (``ObjectAsset.collision_mesh``, default
        decomposition settings)."""
        from .asset import check_sdf_geometry

        if check_sdf_geometry(geometry, asset.name) == "collision":
            from .convex import CoacdParams

            mesh, tag = asset.collision_mesh(), f"-collision-{CoacdParams().key()}"
        else:
            mesh, tag = asset.mesh, ""
        path = cache_root() / "sdf" / (f"{asset.mesh_hash[:32]}{tag}-r{resolution}-p{padding:g}-m{max_voxel:g}"
                                       f"-v{SDF_FORMAT_VERSION}.npz")
        if cache and path.is_file():
            try:
                return cls.load(path, mesh=mesh)
            except Exception:  # corrupt entry: rebuild
                pass
        grid = cls.build(mesh, resolution, padding, max_voxel, asset.mesh_hash + tag)
        if cache:
            grid.save(path)
        return grid

    def save(self, path: str | Path) -> None:
        buf = io.BytesIO()
        np.savez(buf, values=self.values.cpu().numpy(), origin=self.origin.cpu().numpy(),
                 voxel=np.float64(self.voxel), version=np.int64(SDF_FORMAT_VERSION))
        atomic_write_bytes(Path(path), buf.getvalue())

    @classmethod
    def load(cls, path: str | Path, mesh: Any = None) -> "SDFGrid":
        import torch

        with np.load(path) as z:
            if int(z["version"]) != SDF_FORMAT_VERSION:
                raise ValueError(f"{path}: SDF format v{int(z['version'])}, expected v{SDF_FORMAT_VERSION}")
            return cls(torch.from_numpy(z["values"]), torch.from_numpy(z["origin"]), float(z["voxel"]), mesh)

    def to(self, device: Any) -> "SDFGrid":
        import torch

        device = torch.device(device)
        if device == self.values.device:
            return self
        g = SDFGrid(self.values.to(device), self.origin.to(device), self.voxel, self.mesh, self.mesh_hash)
        g._index = self._index
        return g

    # -- info ------------------------------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(self.values.shape)  # type: ignore[return-value]

    @property
    def device(self):
        return self.values.device

    @property
    def bounds(self) -> np.ndarray:
        """``(2, 3)`` region covered by the grid nodes."""
        o = self.origin.cpu().numpy().astype(float)
        return np.stack([o, o + self.voxel * (np.array(self.shape) - 1)])

    # -- queries ---------------------------------------------------------------------------------------------
    def __call__(self, points: "torch.Tensor", exact_outside: bool = True, grad_differentiable: bool = False
                 ) -> SDFQuery:
        """Signed distance and its gradient at ``points`` ``(..., 3)`` (same device/dtype out).

        The distance is differentiable w.r.t. ``points``; the gradient (the outward normal direction) too with
        ``grad_differentiable=True`` (inside the grid: the trilinear field's second derivatives)."""
        return self._query(points, exact_outside, grad_differentiable, True)

    def distance(self, points: "torch.Tensor", exact_outside: bool = True) -> "torch.Tensor":
        """``(...,)`` signed distance; differentiable w.r.t. ``points``. The same values as ``self(points)``
        without computing the gradient field."""
        return self._query(points, exact_outside, False, False).distance

    def _query(self, points, exact_outside: bool, grad_differentiable: bool, gradient: bool) -> SDFQuery:
        import torch

        pts = torch.as_tensor(points)
        if pts.shape[-1] != 3:
            raise ValueError(f"points must have shape (..., 3), got {tuple(pts.shape)}")
        batch = pts.shape[:-1]
        flat = pts.reshape(-1, 3)
        d, g, out = self._trilinear(flat, grad_differentiable, gradient)
        if out.any():
            d, g = self._fill_outside(flat, out, d, g, exact_outside)
        return SDFQuery(d.reshape(batch).to(pts.dtype), None if g is None else g.reshape(*batch, 3).to(pts.dtype))

    def _trilinear(self, flat: "torch.Tensor", grad_differentiable: bool = False, gradient: bool = True
                   ) -> tuple["torch.Tensor", "torch.Tensor | None", "torch.Tensor"]:
        """Distance (N,), its gradient (N, 3) (None unless ``gradient``) and the (N,) mask of the points outside
        the grid box, from the 8 corners of each point's cell (points outside: their clamped cell)."""
        import torch

        p = flat.to(self.values.device, torch.float32)
        return _interpolate(self.values.reshape(-1), self.origin, self.voxel, self._upper, self._strides,
                            self._corners, p, grad_differentiable, gradient)

    def distance_where(self, points: "torch.Tensor", mask: "torch.Tensor", exact_outside: bool = True
                       ) -> "torch.Tensor":
        """``(M,)`` signed distance of ``points[mask]`` (``points`` (B, ..., 3), ``mask`` its leading shape), e.g.
        only the points inside the grid box; :class:`StackedSDF` answers each in its row's grid."""
        return self.distance(points[mask], exact_outside)

    def box_distance(self, points: "torch.Tensor") -> "torch.Tensor":
        """``(...,)`` distance from ``points`` ``(..., 3)`` to the box the grid covers (0 inside it)."""
        import torch

        b = torch.as_tensor(self.bounds, dtype=points.dtype, device=points.device)
        return (torch.relu(b[0] - points) + torch.relu(points - b[1])).norm(dim=-1)

    def _fill_outside(self, flat, out, d, g, exact: bool):
        import torch

        p = flat.to(self.values.device, torch.float32)
        po = p[out]
        if exact and self.mesh is not None:
            if self._index is None:
                from .distance import TriangleIndex

                self._index = TriangleIndex.build(self.mesh.vertices, self.mesh.faces, max_edge=4 * self.voxel)
            q, _ = self._index.closest(po.detach().cpu().numpy().astype(np.float64), k=4)
            q = torch.from_numpy(q.astype(np.float32)).to(p.device)
            delta = po - q
        else:  # bound: distance to the grid box plus the grid value at the clamped point
            lo = self.origin
            hi = self.origin + self._upper * self.voxel
            clamped = torch.minimum(torch.maximum(po.detach(), lo), hi)
            dc, gc, _ = self._trilinear(clamped, gradient=g is not None)
            return _box_bound(d, g, out, po, clamped, dc, gc)
        dist = delta.norm(dim=-1).clamp_min(1e-12)
        if g is None:
            return _scatter(d, out, dist), None
        g_out = (delta / dist[:, None]).detach()
        return _scatter(d, out, dist), _scatter(g, out, g_out)


class StackedSDF:
    """The grids of several objects, queried per batch row: row ``b`` of every query ``(B, ..., 3)`` is a point set
    in the frame of object ``rows[b]`` (``rows`` (B,) long indices into ``grids``). Same values as querying each
    row's own :class:`SDFGrid` (the same interpolation, with each point's grid looked up), so grasps on several
    objects can be optimised in one batch."""

    def __init__(self, grids: "list[SDFGrid]", rows: "torch.Tensor"):
        import torch

        if not grids:
            raise ValueError("StackedSDF needs at least one grid")
        dev = grids[0].device
        self.grids = [g.to(dev) for g in grids]
        self.rows = torch.as_tensor(rows, dtype=torch.long, device=dev)
        if len(self.rows) and (int(self.rows.min()) < 0 or int(self.rows.max()) >= len(grids)):
            raise ValueError(f"StackedSDF: rows must index the {len(grids)} grids")
        sizes = [g.values.numel() for g in self.grids]
        offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        self.values = torch.cat([g.values.reshape(-1) for g in self.grids])
        self._origin = torch.stack([g.origin for g in self.grids])  # (G, 3)
        self._voxel = torch.tensor([[g.voxel] for g in self.grids], dtype=torch.float32, device=dev)  # (G, 1)
        self._upper = torch.stack([g._upper for g in self.grids])  # (G, 3)
        self._strides = torch.stack([g._strides for g in self.grids])  # (G, 3)
        self._corners = torch.stack([g._corners + int(o) for g, o in zip(self.grids, offsets)])  # (G, 8)
        self._hi = self._origin + self._upper * self._voxel  # (G, 3) the last node (the clamp of a bound)
        self._bounds = np.stack([g.bounds for g in self.grids])  # (G, 2, 3) float64, as SDFGrid.bounds
        self._box: dict = {}  # dtype -> (G, 2, 3) tensor of _bounds

    @property
    def device(self):
        return self.values.device

    def _ids(self, shape: "torch.Size") -> "torch.Tensor":
        """Grid index of every point of a query of shape ``(B, ..., 3)``, flattened."""
        if len(shape) < 2 or shape[0] != len(self.rows):
            raise ValueError(f"StackedSDF query: points must be (B={len(self.rows)}, ..., 3), got {tuple(shape)}")
        lead = shape[:-1]
        return self.rows.view(-1, *([1] * (len(lead) - 1))).expand(lead).reshape(-1)

    def _interp(self, p: "torch.Tensor", ids: "torch.Tensor", grad_differentiable: bool, gradient: bool):
        return _interpolate(self.values, self._origin[ids], self._voxel[ids], self._upper[ids], self._strides[ids],
                            self._corners[ids], p, grad_differentiable, gradient)

    def __call__(self, points: "torch.Tensor", exact_outside: bool = True, grad_differentiable: bool = False
                 ) -> SDFQuery:
        """As :meth:`SDFGrid.__call__`, each row in its own grid."""
        return self._query(points, exact_outside, grad_differentiable, True)

    def distance(self, points: "torch.Tensor", exact_outside: bool = True) -> "torch.Tensor":
        """As :meth:`SDFGrid.distance`, each row in its own grid."""
        return self._query(points, exact_outside, False, False).distance

    def distance_at(self, points: "torch.Tensor", grids: "torch.Tensor", exact_outside: bool = True
                    ) -> "torch.Tensor":
        """``(N,)`` signed distance of points ``(N, 3)`` each in the grid ``grids`` (N,) names (a subset of a
        batch's points, e.g. those inside their grid's box); differentiable w.r.t. ``points``."""
        import torch

        ids = torch.as_tensor(grids, dtype=torch.long, device=self.values.device).reshape(-1)
        return self._eval(points, ids, exact_outside, False, False).distance

    def distance_where(self, points: "torch.Tensor", mask: "torch.Tensor", exact_outside: bool = True
                       ) -> "torch.Tensor":
        """As :meth:`SDFGrid.distance_where`, each point in its row's grid."""
        return self.distance_at(points[mask], self._ids(points.shape)[mask.reshape(-1)], exact_outside)

    def box_distance(self, points: "torch.Tensor") -> "torch.Tensor":
        """``(B, ...)`` distance from each row's points to the box its grid covers (0 inside)."""
        import torch

        ids = self._ids(points.shape)
        flat = points.reshape(-1, 3)
        if flat.dtype not in self._box:
            self._box[flat.dtype] = torch.as_tensor(self._bounds, dtype=flat.dtype, device=self.device)
        box = self._box[flat.dtype][ids]
        lo, hi = box[:, 0], box[:, 1]
        return (torch.relu(lo - flat) + torch.relu(flat - hi)).norm(dim=-1).view(points.shape[:-1])

    def _query(self, points, exact_outside: bool, grad_differentiable: bool, gradient: bool) -> SDFQuery:
        import torch

        pts = torch.as_tensor(points)
        if pts.shape[-1] != 3:
            raise ValueError(f"points must have shape (..., 3), got {tuple(pts.shape)}")
        return self._eval(pts, self._ids(pts.shape), exact_outside, grad_differentiable, gradient)

    def _eval(self, pts: "torch.Tensor", ids: "torch.Tensor", exact_outside: bool, grad_differentiable: bool,
              gradient: bool) -> SDFQuery:
        """Points (..., 3) whose flattened grid indices are ``ids``: interpolation, then the outside fill."""
        import torch

        pts = torch.as_tensor(pts)
        batch = pts.shape[:-1]
        p = pts.reshape(-1, 3).to(self.values.device, torch.float32)
        d, g, out = self._interp(p, ids, grad_differentiable, gradient)
        if out.any():
            d, g = self._fill_outside(p, ids, out, d, g, exact_outside)
        return SDFQuery(d.reshape(batch).to(pts.dtype), None if g is None else g.reshape(*batch, 3).to(pts.dtype))

    def _fill_outside(self, p, ids, out, d, g, exact: bool):
        import torch

        if exact and all(grid.mesh is not None for grid in self.grids):  # each grid's exact fallback, per grid
            for k, grid in enumerate(self.grids):
                sel = out & (ids == k)
                if sel.any():
                    dk, gk = grid._fill_outside(p, sel, d, g, True)
                    d, g = dk, gk
            return d, g
        po, io = p[out], ids[out]
        clamped = torch.minimum(torch.maximum(po.detach(), self._origin[io]), self._hi[io])
        dc, gc, _ = self._interp(clamped, io, False, g is not None)
        return _box_bound(d, g, out, po, clamped, dc, gc)


def _interpolate(values: "torch.Tensor", origin, voxel, upper, strides, corners, p: "torch.Tensor",
                 grad_differentiable: bool, gradient: bool):
    """Trilinear interpolation in a flattened grid ``values``: ``origin`` (3,), ``voxel``, ``upper`` (3,) (the
    last node index per axis), ``strides`` (3,) and ``corners`` (8,) (flat offsets of a cell's corners) describe
    one grid, or come per point ((N, 3), (N, 1), (N, 3), (N, 3), (N, 8), flat offsets included in ``corners``)
    for points in several. Returns distance (N,), gradient (N, 3) or None, and the (N,) outside-the-box mask."""
    import torch

    g = (p - origin) / voxel
    gd = g.detach()
    out = ((gd < 0) | (gd > upper)).any(-1)
    g = torch.minimum(torch.clamp(g, min=0.0), upper - 1e-4)
    i0 = torch.floor(g.detach()).long()
    f = g - i0
    base = (i0 * strides).sum(-1)
    # the 8 corners in one index_select (not v[idx]: the same values in about half the time on the CPU),
    # as (N, x, y, z) with 0 / 1 the lower / upper node along each axis
    c = values.index_select(0, (base[:, None] + corners).reshape(-1)).view(-1, 2, 2, 2)
    fx, fy, fz = f[:, 0, None, None], f[:, 1, None], f[:, 2]
    cx = torch.lerp(c[:, 0], c[:, 1], fx)  # (N, y, z): interpolated along x
    cy = torch.lerp(cx[:, 0], cx[:, 1], fy)  # (N, z)
    d = torch.lerp(cy[:, 0], cy[:, 1], fz)
    if not gradient:
        return d, None, out
    with contextlib.nullcontext() if grad_differentiable else torch.no_grad():  # the trilinear field's gradient
        dx = c[:, 1] - c[:, 0]
        dxy = torch.lerp(dx[:, 0], dx[:, 1], fy)
        gx = torch.lerp(dxy[:, 0], dxy[:, 1], fz)
        dy = cx[:, 1] - cx[:, 0]
        gy = torch.lerp(dy[:, 0], dy[:, 1], fz)
        gz = cy[:, 1] - cy[:, 0]
        grad = torch.stack([gx, gy, gz], -1) / voxel
    return d, grad, out


def _box_bound(d, g, out, po, clamped, dc, gc):
    """``d`` / ``g`` with the points ``out`` (at ``po``, outside the grid box) set to the cheap bound: the grid's
    value ``dc`` at the clamped point plus the distance to the box; gradient towards the box plus ``gc``."""
    import torch

    delta = po - clamped
    dist_box = delta.norm(dim=-1).clamp_min(1e-12)
    d_out = dc.detach() + dist_box
    if g is None:
        return _scatter(d, out, d_out), None
    g_out = torch.nn.functional.normalize(delta.detach() / dist_box[:, None] + gc, dim=-1)
    return _scatter(d, out, d_out), _scatter(g, out, g_out)


def _scatter(base: "torch.Tensor", mask: "torch.Tensor", values: "torch.Tensor") -> "torch.Tensor":
    """``base`` with ``base[mask] = values``, out of place (keeps autograd through both)."""
    out = base.clone()
    out[mask] = values.to(out.dtype)
    return out


def _grid_nodes(origin: np.ndarray, step: float, n: np.ndarray) -> np.ndarray:
    axes = [origin[i] + step * np.arange(n[i]) for i in range(3)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)


def _contains(mesh: Any, points: np.ndarray, chunk: int = 500_000) -> np.ndarray:
    out = np.empty(len(points), bool)
    for s in range(0, len(points), chunk):
        out[s:s + chunk] = mesh.contains(points[s:s + chunk])
    return out
