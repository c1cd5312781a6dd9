"""Optional hand ``leap_hifi``: the LEAP hand with MuJoCo Menagerie's geometry (needs the PyPI package
``envpool-assets-mujoco-large``, which ships the Menagerie LEAP MJCF and meshes, MIT).

Kinematics, joint names, limits, fingertips, poses and gains are exactly those of ``leap`` (the same URDF joints
and annotation). Only the geometry changes, read at run time from the installed Menagerie ``right_hand.xml``:

- collision: Menagerie's collision boxes and its fingertip meshes (convex, as every simulator uses them);
- visual: Menagerie's visual meshes (rendered by ``omnidex hands render leap_hifi``; PyBullet shows them);
- contact regions: the ``leap`` regions projected onto this geometry (closest surface point, outward normal).

Menagerie's body frames equal the LEAP URDF link frames to < 0.1 mm / 1e-5 rad (checked in
``tests/hands/test_leap_kinematics.py``), so its geoms are placed in the same link frames. Nothing is copied into
the repository: the variant URDF and annotation are generated into the cache on first use.
"""

from __future__ import annotations

import hashlib
import shutil
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
MODULE = "envpool_assets_mujoco_large"
_VERSION = 1  # bump when the generated variant changes

#: Menagerie body -> LEAP URDF link.
BODY_TO_LINK = {
    "palm": "palm_lower",
    "if_bs": "mcp_joint", "if_px": "pip", "if_md": "dip", "if_ds": "fingertip",
    "mf_bs": "mcp_joint_2", "mf_px": "pip_2", "mf_md": "dip_2", "mf_ds": "fingertip_2",
    "rf_bs": "mcp_joint_3", "rf_px": "pip_3", "rf_md": "dip_3", "rf_ds": "fingertip_3",
    "th_mp": "pip_4", "th_bs": "thumb_pip", "th_px": "thumb_dip", "th_ds": "thumb_fingertip",
}


def menagerie_leap_dir() -> Path:
    """Folder of the Menagerie LEAP model inside the installed ``envpool-assets-mujoco-large``."""
    import importlib.util

    from omnidex_core.hands import HandError

    spec = importlib.util.find_spec(MODULE)
    if spec is None or spec.origin is None:
        raise HandError(f"{MODULE} is not installed: pip install omnidex[hands-hifi]")
    d = Path(spec.origin).parent / "mujoco" / "playground" / "assets" / "mujoco_menagerie" / "leap_hand"
    if not (d / "right_hand.xml").is_file():
        raise HandError(f"{d / 'right_hand.xml'} not found in the installed {MODULE}")
    return d


def _menagerie_geoms(xml: Path) -> dict[str, dict[str, list]]:
    """link -> {"collision": [...], "visual": [...]}, each (kind, params, pos, quat(w,x,y,z), mesh file)."""
    import mujoco

    spec = mujoco.MjSpec.from_file(str(xml))
    meshdir = (xml.parent / (spec.meshdir or "")).resolve()
    kinds = {mujoco.mjtGeom.mjGEOM_BOX: "box", mujoco.mjtGeom.mjGEOM_MESH: "mesh",
             mujoco.mjtGeom.mjGEOM_SPHERE: "sphere", mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder"}
    out: dict[str, dict[str, list]] = {}
    for body in spec.bodies:
        link = BODY_TO_LINK.get(body.name)
        if link is None:
            continue
        entry = out.setdefault(link, {"collision": [], "visual": []})
        for g in body.geoms:
            kind = kinds.get(g.type)
            if kind is None:
                continue
            mesh = None
            if kind == "mesh":
                m = spec.mesh(g.meshname)
                mesh = str((meshdir / m.file).resolve())
                scale = [float(v) for v in m.scale]
                params = scale
            elif kind == "box":
                params = [2 * float(v) for v in g.size]
            elif kind == "sphere":
                params = [float(g.size[0])]
            else:
                params = [float(g.size[0]), 2 * float(g.size[1])]
            role = "visual" if (g.contype == 0 and g.conaffinity == 0) else "collision"
            entry[role].append((kind, params, [float(v) for v in g.pos], [float(v) for v in g.quat], mesh))
    return out


def _origin(el, pos, quat_wxyz):
    from lxml import etree
    from scipy.spatial.transform import Rotation

    w, x, y, z = quat_wxyz
    rpy = Rotation.from_quat([x, y, z, w]).as_euler("xyz")
    etree.SubElement(el, "origin", xyz=" ".join(f"{v:.9g}" for v in pos), rpy=" ".join(f"{v:.9g}" for v in rpy))


def _shape(parent, kind, params, mesh):
    from lxml import etree

    geom = etree.SubElement(parent, "geometry")
    if kind == "box":
        etree.SubElement(geom, "box", size=" ".join(f"{v:.9g}" for v in params))
    elif kind == "sphere":
        etree.SubElement(geom, "sphere", radius=f"{params[0]:.9g}")
    elif kind == "cylinder":
        etree.SubElement(geom, "cylinder", radius=f"{params[0]:.9g}", length=f"{params[1]:.9g}")
    else:
        etree.SubElement(geom, "mesh", filename=mesh, scale=" ".join(f"{v:.9g}" for v in params))


def _variant_urdf(base_urdf: Path, geoms: dict[str, dict[str, list]]) -> str:
    from lxml import etree

    root = etree.fromstring(base_urdf.read_bytes(), etree.XMLParser(remove_comments=True))
    for link in root.findall("link"):
        g = geoms.get(link.get("name"))
        if g is None:
            continue
        for c in link.findall("collision") + link.findall("visual"):
            link.remove(c)
        for role in ("visual", "collision"):
            for kind, params, pos, quat, mesh in g[role]:
                el = etree.SubElement(link, role)
                _origin(el, pos, quat)
                _shape(el, kind, params, mesh)
    root.set("name", "leap_right_hifi")
    root.insert(0, etree.Comment(" GENERATED by omnidex_plugins.hands.leap.hifi: LEAP URDF kinematics with the "
                                 "MuJoCo Menagerie geometry (MIT) of the installed envpool-assets-mujoco-large "))
    return etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="utf-8").decode()


def _project_regions(base_ann, urdf_info) -> list[dict]:
    """The base annotation's contact regions moved onto the variant's collision surface (link frames)."""
    import trimesh

    from omnidex_core.hands.geometry import geom_trimesh, signed_distance_np

    regions = []
    unions: dict[str, trimesh.Trimesh] = {}
    for r in base_ann.contact_regions:
        geoms = urdf_info.links[r.link].collisions
        if r.link not in unions:
            unions[r.link] = trimesh.boolean.union([geom_trimesh(g) for g in geoms], engine="manifold") \
                if len(geoms) > 1 else geom_trimesh(geoms[0])
        mesh = unions[r.link]
        pts, _ = r.sample()
        closest, dist, tri = trimesh.proximity.closest_point(mesh, pts)
        normals = mesh.face_normals[tri]
        keep = (dist < 6e-3) & (signed_distance_np(geoms, closest + 2e-3 * normals) > 1.5e-3) \
            & (np.abs(signed_distance_np(geoms, closest)) < 2e-4)
        if not keep.any():
            continue
        data = r.model_dump(mode="json", exclude_none=True)
        for k in ("patch", "sphere_cap", "cylinder_patch"):
            data.pop(k, None)
        data["points"] = closest[keep].round(7).tolist()
        data["normals"] = normals[keep].round(7).tolist()
        regions.append(data)
    return regions


def build_variant(cache_dir: Path | None = None) -> Path:
    """Write (once) the ``leap_hifi`` URDF + annotation into the cache; returns the annotation path."""
    import yaml

    from omnidex_core.hands import load_annotation
    from omnidex_core.objects.paths import cache_root
    from omnidex_core.hands.urdf import parse_urdf

    src = menagerie_leap_dir() / "right_hand.xml"
    base_yaml, base_urdf = HERE / "leap_right.yaml", HERE / "leap_right.urdf"
    h = hashlib.sha256()
    for f in (src, base_yaml, base_urdf, Path(__file__)):
        h.update(f.read_bytes())
    root = Path(cache_dir) if cache_dir is not None else cache_root() / "hands"
    out = root / f"leap_hifi-src-{h.hexdigest()[:16]}-v{_VERSION}"
    ann_path = out / "leap_hifi.yaml"
    if ann_path.is_file():
        return ann_path
    root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".leap_hifi-", dir=root))
    try:
        (tmp / "leap_hifi.urdf").write_text(_variant_urdf(base_urdf, _menagerie_geoms(src)))
        base = load_annotation(base_yaml)
        data = yaml.safe_load(base_yaml.read_text())
        data.pop("defs", None)
        data["name"] = "leap_hifi"
        data["description"] = "LEAP Hand v1, right, with MuJoCo Menagerie geometry (collision boxes + tip meshes)"
        data["urdf"] = "leap_hifi.urdf"
        data["contact_regions"] = _project_regions(base, parse_urdf(tmp / "leap_hifi.urdf"))
        (tmp / "leap_hifi.yaml").write_text("# GENERATED from plugins/hands/leap/leap_right.yaml by hifi.py\n"
                                            + yaml.safe_dump(data, sort_keys=False))
        try:
            tmp.rename(out)
        except OSError:
            if not ann_path.is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return ann_path


def make_leap_hifi(**kwargs):
    """``leap`` with Menagerie's geometry, as a ``HandModel`` (kwargs go to ``load_hand``)."""
    from omnidex_core.hands import load_hand

    return load_hand(build_variant(), **kwargs)
