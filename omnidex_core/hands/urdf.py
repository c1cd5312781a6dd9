"""Read and check a hand URDF: links, joints, collision primitives. Errors name the file, element and line.

Only what OmniDex needs is kept: joint tree (type, parent, child, origin, axis, limits, mimic) and per-link
collision geometry (box / cylinder / sphere / mesh with its origin) plus the mass. Parsing uses lxml so every
error can give the line of the offending element.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import HandDescriptionError

__all__ = ["Geom", "LinkInfo", "JointInfo", "URDFInfo", "parse_urdf", "rpy_to_matrix", "make_transform"]

_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")


def rpy_to_matrix(rpy) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r)) as a 3x3 matrix."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def make_transform(xyz=(0, 0, 0), rpy=(0, 0, 0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_to_matrix(rpy)
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


@dataclass(frozen=True)
class Geom:
    """One collision (or visual) shape in its link's frame. ``params``: box (sx, sy, sz) full sizes; cylinder
    (radius, length) along local z; sphere (radius,); mesh (sx, sy, sz) scale with ``mesh`` the absolute file
    path. A collision mesh stands for its convex hull (as in MuJoCo, PyBullet and SAPIEN)."""

    kind: str  # box | cylinder | sphere | mesh
    params: tuple[float, ...]
    T_link_geom: np.ndarray = field(repr=False)
    mesh: str | None = None


@dataclass(frozen=True)
class LinkInfo:
    name: str
    collisions: tuple[Geom, ...]
    mass: float
    line: int | None = None
    visuals: tuple[Geom, ...] = ()


@dataclass(frozen=True)
class JointInfo:
    name: str
    type: str
    parent: str
    child: str
    T_parent_joint: np.ndarray = field(repr=False)
    axis: tuple[float, float, float]
    lower: float
    upper: float
    effort: float
    velocity: float
    mimic: tuple[str, float, float] | None  # (driver, multiplier, offset)
    line: int | None = None

    @property
    def movable(self) -> bool:
        return self.type != "fixed"


@dataclass(frozen=True)
class URDFInfo:
    path: Path
    robot_name: str
    links: dict[str, LinkInfo]
    joints: dict[str, JointInfo]
    root: str

    def movable_joints(self) -> list[str]:
        return [n for n, j in self.joints.items() if j.movable]

    def child_joint(self, link: str) -> JointInfo | None:
        for j in self.joints.values():
            if j.child == link:
                return j
        return None

    def chain_to(self, link: str) -> list[JointInfo]:
        """Joints from the root to ``link`` (root first)."""
        out = []
        cur = link
        while cur != self.root:
            j = self.child_joint(cur)
            if j is None:
                break
            out.append(j)
            cur = j.parent
        return out[::-1]


def _err(path: Path, el, msg: str) -> HandDescriptionError:
    line = getattr(el, "sourceline", None)
    where = f"{path}:{line}" if line else f"{path}"
    tag = el.tag if el is not None and isinstance(el.tag, str) else "?"
    name = el.get("name") if el is not None and isinstance(el.tag, str) else None
    ident = f"<{tag} name={name!r}>" if name else f"<{tag}>"
    return HandDescriptionError(f"{where}: {ident}: {msg}")


def _floats(path: Path, el, attr: str, n: int, default: str | None = None) -> tuple[float, ...]:
    raw = el.get(attr, default)
    if raw is None:
        raise _err(path, el, f"missing attribute {attr!r}")
    try:
        vals = tuple(float(v) for v in raw.split())
    except ValueError:
        raise _err(path, el, f"attribute {attr}={raw!r} is not {n} number(s)") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise _err(path, el, f"attribute {attr}={raw!r} must be {n} finite number(s)")
    return vals


def _origin(path: Path, el) -> np.ndarray:
    o = el.find("origin")
    if o is None:
        return np.eye(4)
    return make_transform(_floats(path, o, "xyz", 3, "0 0 0"), _floats(path, o, "rpy", 3, "0 0 0"))


def _geom(path: Path, col) -> Geom:
    g = col.find("geometry")
    if g is None or len(g) == 0:
        raise _err(path, col, "needs a <geometry> with one shape (box, cylinder, sphere or mesh)")
    shape = [c for c in g if isinstance(c.tag, str)][0]
    T = _origin(path, col)
    if shape.tag == "box":
        size = _floats(path, shape, "size", 3)
        if min(size) <= 0:
            raise _err(path, shape, "box sizes must be > 0")
        return Geom("box", size, T)
    if shape.tag == "cylinder":
        r, length = _floats(path, shape, "radius", 1)[0], _floats(path, shape, "length", 1)[0]
        if r <= 0 or length <= 0:
            raise _err(path, shape, "cylinder radius and length must be > 0")
        return Geom("cylinder", (r, length), T)
    if shape.tag == "sphere":
        r = _floats(path, shape, "radius", 1)[0]
        if r <= 0:
            raise _err(path, shape, "sphere radius must be > 0")
        return Geom("sphere", (r,), T)
    if shape.tag == "mesh":
        fn = shape.get("filename")
        if not fn:
            raise _err(path, shape, "mesh needs a filename")
        fn = fn.removeprefix("file://")
        mesh_path = (path.parent / fn).resolve() if not fn.startswith("package://") else None
        if mesh_path is None or not mesh_path.is_file():
            raise _err(path, shape, f"mesh file {fn!r} not found (relative to {path.parent})")
        scale = _floats(path, shape, "scale", 3, "1 1 1")
        return Geom("mesh", scale, T, str(mesh_path))
    raise _err(path, shape, "unsupported geometry; use box, cylinder, sphere or mesh")


def _visual(path: Path, el) -> Geom | None:
    """A visual shape, or None when it cannot be used here (e.g. a ``package://`` mesh); visuals never fail."""
    try:
        return _geom(path, el)
    except HandDescriptionError:
        return None


def parse_urdf(path: str | Path) -> URDFInfo:
    """Parse and check a URDF. Raises ``HandDescriptionError`` naming file, element and line."""
    from lxml import etree

    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise HandDescriptionError(f"{path}: cannot read URDF: {exc.strerror or exc}") from None
    try:
        root = etree.fromstring(data, etree.XMLParser(remove_comments=True))
    except etree.XMLSyntaxError as exc:
        line = exc.lineno or (exc.position[0] if exc.position else None)
        raise HandDescriptionError(f"{path}:{line}: malformed XML: {exc.msg}") from None
    if root.tag != "robot":
        raise _err(path, root, "the root element of a URDF must be <robot>")

    links: dict[str, LinkInfo] = {}
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise _err(path, el, "a <link> needs a name")
        if name in links:
            raise _err(path, el, f"duplicate link name {name!r}")
        cols = tuple(_geom(path, c) for c in el.findall("collision"))
        vis = tuple(g for g in (_visual(path, c) for c in el.findall("visual")) if g is not None)
        mass = 0.0
        inertial = el.find("inertial")
        if inertial is not None and inertial.find("mass") is not None:
            mass = _floats(path, inertial.find("mass"), "value", 1)[0]
        links[name] = LinkInfo(name, cols, mass, el.sourceline, vis)
    if not links:
        raise _err(path, root, "no <link> elements")

    joints: dict[str, JointInfo] = {}
    children: dict[str, str] = {}
    for el in root.findall("joint"):
        name = el.get("name")
        if not name:
            raise _err(path, el, "a <joint> needs a name")
        if name in joints:
            raise _err(path, el, f"duplicate joint name {name!r}")
        jtype = el.get("type")
        if jtype not in _JOINT_TYPES:
            raise _err(path, el, f"type={jtype!r} is not supported; use one of {', '.join(_JOINT_TYPES)}")
        pc = {}
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                raise _err(path, el, f"needs <{tag} link=...>")
            if sub.get("link") not in links:
                raise HandDescriptionError(
                    f"{path}:{sub.sourceline}: <joint name={name!r}> <{tag} link={sub.get('link')!r}>: link "
                    f"{sub.get('link')!r} does not exist; links: {', '.join(links)}")
            pc[tag] = sub.get("link")
        if pc["child"] in children:
            raise _err(path, el, f"link {pc['child']!r} already has parent joint {children[pc['child']]!r}")
        children[pc["child"]] = name
        axis = (1.0, 0.0, 0.0)
        if el.find("axis") is not None:
            axis = _floats(path, el.find("axis"), "xyz", 3)
            n = math.sqrt(sum(a * a for a in axis))
            if n < 1e-9:
                raise _err(path, el.find("axis"), "axis must be non-zero")
            axis = tuple(a / n for a in axis)
        lower = upper = 0.0
        effort = velocity = 0.0
        lim = el.find("limit")
        if jtype in ("revolute", "prismatic"):
            if lim is None:
                raise _err(path, el, f"a {jtype} joint needs <limit lower=... upper=... effort=... velocity=...>")
            lower, upper = _floats(path, lim, "lower", 1)[0], _floats(path, lim, "upper", 1)[0]
            if not lower < upper:
                raise _err(path, lim, f"lower {lower} must be < upper {upper}")
        elif jtype == "continuous":
            lower, upper = -math.pi, math.pi
        if lim is not None:
            effort = _floats(path, lim, "effort", 1, "0")[0]
            velocity = _floats(path, lim, "velocity", 1, "0")[0]
        mimic = None
        m = el.find("mimic")
        if m is not None:
            if not m.get("joint"):
                raise _err(path, m, "<mimic> needs joint=...")
            mimic = (m.get("joint"), _floats(path, m, "multiplier", 1, "1")[0], _floats(path, m, "offset", 1, "0")[0])
        joints[name] = JointInfo(name, jtype, pc["parent"], pc["child"], _origin(path, el), axis, lower, upper,
                                 effort, velocity, mimic, el.sourceline)

    roots = [ln for ln in links if ln not in children]
    if len(roots) != 1:
        raise _err(path, root, f"the links must form one tree; roots found: {', '.join(roots) or 'none (cycle)'}")
    # Cycle check: walking up from every link must reach the root.
    parent_of = {j.child: j.parent for j in joints.values()}
    for ln in links:
        seen, cur = set(), ln
        while cur in parent_of:
            if cur in seen:
                raise _err(path, root, f"joint cycle through link {cur!r}")
            seen.add(cur)
            cur = parent_of[cur]
    for j in joints.values():
        if j.mimic is not None and j.mimic[0] not in joints:
            raise HandDescriptionError(f"{path}:{j.line}: <joint name={j.name!r}>: mimic joint {j.mimic[0]!r} "
                                       f"does not exist")
    return URDFInfo(path, root.get("name", ""), links, joints, roots[0])
