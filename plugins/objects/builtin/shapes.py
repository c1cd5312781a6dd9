"""Solid primitives (manifold3d) in metres for the procedural library.

All helpers return ``manifold3d.Manifold``. Axes: z up; ``axis`` arguments are 3-vectors.
"""

from __future__ import annotations

from collections.abc import Sequence

import manifold3d as m3
import numpy as np

SEG = 48  # circular segments for bodies
SEG_SMALL = 24  # for thin tubes and small parts


def _rot_z_to(d: Sequence[float]) -> np.ndarray:
    """3x3 rotation taking +z onto the unit vector along ``d``."""
    d = np.asarray(d, float)
    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, d)
    c = float(np.dot(z, d))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx * (1.0 / (1.0 + c))


def place(solid: m3.Manifold, rot: np.ndarray, at: Sequence[float]) -> m3.Manifold:
    t = np.zeros((3, 4))
    t[:, :3] = rot
    t[:, 3] = at
    return solid.transform(t)


def cylinder_between(p0: Sequence[float], p1: Sequence[float], r0: float, r1: float | None = None,
                     seg: int = SEG_SMALL) -> m3.Manifold:
    """Cylinder (or cone, radius r0 at p0 to r1 at p1) from point p0 to point p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    length = float(np.linalg.norm(p1 - p0))
    c = m3.Manifold.cylinder(length, r0, r0 if r1 is None else r1, seg)
    return place(c, _rot_z_to(p1 - p0), p0)


def box(size: Sequence[float], center: Sequence[float] = (0, 0, 0)) -> m3.Manifold:
    return m3.Manifold.cube(tuple(float(s) for s in size), True).translate(tuple(float(c) for c in center))


def rounded_box(size: Sequence[float], radius: float, center: Sequence[float] = (0, 0, 0),
                seg: int = 16) -> m3.Manifold:
    """Box with rounded edges and corners (hull of 8 corner spheres)."""
    h = np.asarray(size, float) / 2 - radius
    if (h <= 0).any():
        raise ValueError(f"rounding radius {radius} too large for box {size}")
    sph = m3.Manifold.sphere(radius, seg)
    corners = [sph.translate((sx * h[0], sy * h[1], sz * h[2]))
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    return m3.Manifold.batch_hull(corners).translate(tuple(float(c) for c in center))


def capsule(p0: Sequence[float], p1: Sequence[float], r: float, seg: int = SEG_SMALL) -> m3.Manifold:
    s = m3.Manifold.sphere(r, seg)
    return m3.Manifold.batch_hull([s.translate(tuple(map(float, p0))), s.translate(tuple(map(float, p1)))])


def lathe(profile_rz: Sequence[Sequence[float]], seg: int = SEG) -> m3.Manifold:
    """Solid of revolution about z from a closed (r, z) polygon (counter-clockwise, r >= 0)."""
    pts = np.asarray(profile_rz, float)
    cs = m3.CrossSection([pts])
    if cs.area() < 0:
        cs = m3.CrossSection([pts[::-1]])
    return m3.Manifold.revolve(cs, seg)


def radial_profile(rz: Sequence[Sequence[float]]) -> list[tuple[float, float]]:
    """Close an outer (r, z) polyline from bottom to top into a polygon through the axis."""
    rz = [tuple(map(float, p)) for p in rz]
    return [(0.0, rz[0][1])] + rz + [(0.0, rz[-1][1])]


def vessel(outer_rz: Sequence[Sequence[float]], wall: float, bottom: float, seg: int = SEG
           ) -> tuple[m3.Manifold, m3.Manifold]:
    """(outer solid, cavity) of an open-top vessel whose outer wall follows ``outer_rz`` (bottom to top).

    The cavity is the outer profile moved inwards by ``wall`` from z = ``bottom`` and extended above the top;
    subtract it from the outer solid (labelled as the body).
    """
    outer = lathe(radial_profile(outer_rz), seg)
    pts = np.asarray(outer_rz, float)
    top = pts[-1, 1]
    inner = [(max(r - wall, 1e-4), max(z, bottom)) for r, z in pts if z >= bottom - 1e-9]
    if inner[0][1] > bottom + 1e-9:  # start the cavity floor at the interpolated radius
        r_at = float(np.interp(bottom, pts[:, 1], pts[:, 0])) - wall
        inner.insert(0, (r_at, bottom))
    inner.append((inner[-1][0], top + 0.05))
    cavity = lathe(radial_profile(inner), seg)
    return outer, cavity


def handle_loop(center: Sequence[float], radius: float, tube: float, stretch: float = 1.0,
                extra_deg: float = 15.0, seg: int = SEG_SMALL) -> m3.Manifold:
    """A D-shaped loop handle in the xz-plane bulging towards +x from ``center`` (ends point to -x).

    ``radius``: major radius; ``tube``: tube radius; ``stretch``: vertical stretch factor of the loop.
    The arc spans 180 + 2*extra_deg degrees so both ends sink into the body they attach to.
    """
    deg = 180.0 + 2 * extra_deg
    ring = m3.Manifold.revolve(m3.CrossSection.circle(tube, seg).translate((radius, 0.0)), 2 * seg, deg)
    ring = ring.rotate((0.0, 0.0, -90.0 - extra_deg))  # arc spans the +x side, symmetric about the x axis
    ring = ring.rotate((90.0, 0.0, 0.0))  # into the xz-plane
    return ring.scale((1.0, 1.0, stretch)).translate(tuple(float(c) for c in center))


def plate(polygon_xy: Sequence[Sequence[float]], thickness: float, z0: float = 0.0) -> m3.Manifold:
    """A flat plate: polygon in the xy-plane extruded upwards by ``thickness`` from z = z0."""
    pts = np.asarray(polygon_xy, float)
    cs = m3.CrossSection([pts])
    if cs.area() < 0:
        cs = m3.CrossSection([pts[::-1]])
    return m3.Manifold.extrude(cs, thickness).translate((0.0, 0.0, z0))


def rounded_rect(w: float, h: float, r: float, n: int = 6) -> list[tuple[float, float]]:
    """Counter-clockwise polygon of a w x h rectangle (centred) with corner radius r."""
    pts = []
    for cx, cy, a0 in ((w / 2 - r, h / 2 - r, 0), (-w / 2 + r, h / 2 - r, 90), (-w / 2 + r, -h / 2 + r, 180),
                       (w / 2 - r, -h / 2 + r, 270)):
        for k in range(n + 1):
            a = np.radians(a0 + 90 * k / n)
            pts.append((cx + r * np.cos(a), cy + r * np.sin(a)))
    return pts
