"""Object pieces shared by the simulator backends: cached OBJ files and exact mass properties."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

__all__ = ["piece_files", "mass_properties", "matrix_to_xyzw"]


def piece_files(pieces, name: str) -> list[Path]:
    """Write each convex piece once as an OBJ under the cache (content-addressed) and return the paths."""
    from omnidex_core.objects.paths import cache_root

    h = hashlib.sha1()
    for p in pieces:
        h.update(np.ascontiguousarray(p.vertices, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(p.faces, dtype=np.int64).tobytes())
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:40]
    out = cache_root() / "sim_pieces" / f"{safe}-{h.hexdigest()[:16]}"
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, p in enumerate(pieces):
        path = out / f"convex_piece_{i}.obj"
        if not path.is_file():
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(p.export(file_type="obj"))
            tmp.replace(path)
        paths.append(path)
    return paths


def mass_properties(pieces, mass: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre of mass (3,), principal inertia (3,) and principal axes (3, 3 columns) of the pieces at ``mass``."""
    vols = np.array([abs(float(p.volume)) for p in pieces])
    density = mass / float(vols.sum())
    masses = vols * density
    coms = np.array([p.center_mass for p in pieces], dtype=float)
    com = (masses[:, None] * coms).sum(0) / mass
    inertia = np.zeros((3, 3))
    for p, m, c in zip(pieces, masses, coms):
        d = c - com
        inertia += np.asarray(p.moment_inertia, float) * (m / max(abs(float(p.volume)), 1e-18)) \
            + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    evals, evecs = np.linalg.eigh(inertia)
    if np.linalg.det(evecs) < 0:
        evecs[:, 0] = -evecs[:, 0]
    return com, np.maximum(evals, 1e-12), evecs


def matrix_to_xyzw(R: np.ndarray) -> list[float]:
    from scipy.spatial.transform import Rotation

    return [float(v) for v in Rotation.from_matrix(R).as_quat()]
