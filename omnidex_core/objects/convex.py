"""Convex decomposition for simulators (coacd), computed once per mesh and cached on disk.

Cache file: ``<cache_root>/convex/<mesh_hash[:32]>-<params_key>.npz`` (written atomically), so every process and
every simulator (MuJoCo, PyBullet, SAPIEN) reuses one decomposition of the same geometry.
"""

from __future__ import annotations

import hashlib
import io
import json
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ObjectError
from .paths import atomic_write_bytes, cache_root

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

    from .asset import ObjectAsset

__all__ = ["CoacdParams", "ConvexDecomposition", "decompose_convex", "write_obj_pieces", "convex_cache_path"]


@dataclass(frozen=True)
class CoacdParams:
    """coacd settings. Defaults were chosen with benchmarks/bench_objects.py (see docs/objects.md): concavity
    threshold 0.03, no remeshing of the (already watertight) input, modest search effort; seconds per object."""

    threshold: float = 0.03
    max_convex_hull: int = 32
    preprocess_resolution: int = 40
    resolution: int = 1000
    mcts_iterations: int = 60
    mcts_max_depth: int = 2
    max_ch_vertex: int = 64
    preprocess_mode: str = "off"  # our meshes are checked watertight; non-watertight input is remeshed ("on")
    seed: int = 0

    def key(self) -> str:
        return hashlib.sha256(json.dumps(asdict(self), sort_keys=True).encode()).hexdigest()[:12]


@dataclass
class ConvexDecomposition:
    pieces: list["trimesh.Trimesh"]
    from_cache: bool
    seconds: float  # time spent now (decomposing, or loading the cache)
    params: CoacdParams = field(default_factory=CoacdParams)
    path: Path | None = None


def convex_cache_path(mesh_hash: str, params: CoacdParams) -> Path:
    return cache_root() / "convex" / f"{mesh_hash[:32]}-{params.key()}.npz"


def _load(path: Path) -> list["trimesh.Trimesh"]:
    import trimesh

    with np.load(path) as z:
        v, f, vo, fo = z["vertices"], z["faces"], z["vert_offsets"], z["face_offsets"]
    return [trimesh.Trimesh(v[vo[i]:vo[i + 1]], f[fo[i]:fo[i + 1]], process=False) for i in range(len(vo) - 1)]


def _save(path: Path, pieces: list["trimesh.Trimesh"]) -> None:
    vo = np.cumsum([0] + [len(p.vertices) for p in pieces])
    fo = np.cumsum([0] + [len(p.faces) for p in pieces])
    buf = io.BytesIO()
    np.savez(buf, vertices=np.concatenate([p.vertices for p in pieces]).astype(np.float64),
             faces=np.concatenate([p.faces for p in pieces]).astype(np.int64), vert_offsets=vo, face_offsets=fo)
    atomic_write_bytes(path, buf.getvalue())


def decompose_convex(asset_or_mesh: "ObjectAsset | trimesh.Trimesh", params: CoacdParams | None = None,
                     cache: bool = True) -> ConvexDecomposition:
    """Convex pieces (each a watertight convex ``trimesh.Trimesh`` in the object frame) of a watertight mesh."""
    from .asset import ObjectAsset

    params = params or CoacdParams()
    if isinstance(asset_or_mesh, ObjectAsset):
        mesh, mesh_hash = asset_or_mesh.mesh, asset_or_mesh.mesh_hash
    else:
        mesh = asset_or_mesh
        h = hashlib.sha256(np.ascontiguousarray(mesh.vertices, dtype="<f8").tobytes())
        h.update(np.ascontiguousarray(mesh.faces, dtype="<i8").tobytes())
        mesh_hash = h.hexdigest()
    path = convex_cache_path(mesh_hash, params)
    t0 = time.perf_counter()
    if cache and path.is_file():
        try:
            return ConvexDecomposition(_load(path), True, time.perf_counter() - t0, params, path)
        except Exception:  # a corrupt cache entry is recomputed
            pass
    pieces = _run_coacd(mesh, params)
    if cache:
        _save(path, pieces)
    return ConvexDecomposition(pieces, False, time.perf_counter() - t0, params, path if cache else None)


def _run_coacd(mesh: Any, params: CoacdParams, timeout: float = 1800.0) -> list["trimesh.Trimesh"]:
    """coacd in a child process; if it crashes without remeshing, retry once with remeshing ("on")."""
    import trimesh

    modes = [params.preprocess_mode if mesh.is_watertight else "on"]
    if modes[0] != "on":
        modes.append("on")
    errors = []
    for mode in modes:
        kwargs = dict(threshold=params.threshold, max_convex_hull=params.max_convex_hull, preprocess_mode=mode,
                      preprocess_resolution=params.preprocess_resolution, resolution=params.resolution,
                      mcts_iterations=params.mcts_iterations, mcts_max_depth=params.mcts_max_depth,
                      max_ch_vertex=params.max_ch_vertex, seed=params.seed)
        with tempfile.TemporaryDirectory(prefix="omnidex-coacd-") as tmp:
            src, dst = Path(tmp) / "in.npz", Path(tmp) / "out.npz"
            np.savez(src, vertices=np.asarray(mesh.vertices, np.float64), faces=np.asarray(mesh.faces, np.int64),
                     params=json.dumps(kwargs))
            try:
                proc = subprocess.run([sys.executable, "-m", "omnidex_core.objects._coacd_worker", str(src),
                                       str(dst)], capture_output=True, text=True, timeout=timeout)
            except subprocess.TimeoutExpired:
                errors.append(f"preprocess {mode}: timed out after {timeout:.0f} s")
                continue
            if proc.returncode != 0 or not dst.is_file():
                tail = (proc.stderr or "").strip().splitlines()[-1:] or [f"exit status {proc.returncode}"]
                errors.append(f"preprocess {mode}: {tail[0]}")
                continue
            with np.load(dst) as z:
                v, f, vo, fo = z["vertices"], z["faces"], z["vert_offsets"], z["face_offsets"]
        pieces = []
        for i in range(len(vo) - 1):
            p = trimesh.Trimesh(v[vo[i]:vo[i + 1]], f[fo[i]:fo[i + 1]], process=True)
            if len(p.faces) >= 4:
                pieces.append(p.convex_hull)
        if pieces:
            return pieces
        errors.append(f"preprocess {mode}: no convex pieces")
    raise ObjectError(f"convex decomposition (coacd) failed: {'; '.join(errors)}")


def write_obj_pieces(pieces: list["trimesh.Trimesh"], out_dir: str | Path, stem: str) -> list[Path]:
    """Write each piece as ``<out_dir>/<stem>_<i>.obj`` (atomically); returns the paths in order."""
    out = Path(out_dir)
    paths = []
    for i, p in enumerate(pieces):
        path = out / f"{stem}_{i:03d}.obj"
        atomic_write_bytes(path, p.export(file_type="obj").encode())
        paths.append(path)
    return paths
