"""Simulator assets generated from a hand description, cached by content hash.

From the authored URDF + annotation this writes, into ``<cache>/hands/<name>-<hash>/``:

- ``hand.xml``: MJCF for MuJoCo: the URDF compiled by MuJoCo (fixed-joint bodies kept), then edited with
  ``mujoco.MjSpec``: joint ranges (annotation overrides), damping/armature/frictionloss, one position actuator
  per actuated joint in annotation order (``kp``/``kv`` from the annotation, ``forcerange`` from URDF effort),
  joint equality constraints for couplings, the URDF's visuals as non-colliding group-1 geoms, a site per
  fingertip (``<finger>_tip``), geom friction, contact excludes, and a keyframe per canonical pose. The base link is welded to the world; add a free joint or a
  mocap weld in the simulation stage.
- ``hand_collision.urdf``: the URDF without ``<visual>`` (SAPIEN), mesh paths made absolute.
- ``manifest.json``: what was generated from what.

PyBullet loads the authored URDF directly (``HandAssets.urdf``). The cache root is ``$OMNIDEX_CACHE`` (else
``~/.cache/omnidex``); files are written to a temporary folder and renamed, so concurrent calls are safe.
"""

from __future__ import annotations

import json
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from ..objects.paths import cache_root
from .description import HandDescription, load_description

__all__ = ["HandAssets", "generate_assets"]

_FORMAT = 3  # bump when the generated files change


@dataclass(frozen=True)
class HandAssets:
    name: str
    directory: Path
    mjcf: Path  # MuJoCo
    urdf: Path  # authored URDF (PyBullet)
    collision_urdf: Path  # no <visual> (SAPIEN)
    base_link: str
    joint_names: tuple[str, ...]  # actuated, = actuator order
    actuator_names: tuple[str, ...]
    tip_sites: tuple[str, ...]  # MJCF site per finger, in finger order
    tip_links: tuple[str, ...]  # link carrying each fingertip point
    tip_points: tuple[tuple[float, float, float], ...]  # fingertip points in those links' frames


def _set(obj, attr: str, value: float) -> None:
    """Set a scalar spec attribute that some MuJoCo versions store as a vector (e.g. joint damping)."""
    cur = getattr(obj, attr)
    if hasattr(cur, "__len__"):
        vec = [0.0] * len(cur)
        vec[0] = value
        setattr(obj, attr, vec)
    else:
        setattr(obj, attr, value)


def _collision_urdf(desc: HandDescription) -> str:
    from lxml import etree

    root = etree.fromstring(desc.urdf_path.read_bytes(), etree.XMLParser(remove_comments=True))
    for tag in ("visual", "mujoco", "gazebo", "transmission"):
        for el in root.iter(tag):
            el.getparent().remove(el)
    for mesh in root.iter("mesh"):
        fn = mesh.get("filename", "")
        if fn and not fn.startswith("package://"):
            mesh.set("filename", str((desc.urdf_path.parent / fn.removeprefix("file://")).resolve()))
    return etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="utf-8").decode()


def _add_visuals(spec, desc: HandDescription) -> None:
    """The URDF's <visual> shapes as non-colliding, massless geoms in group 1 (MuJoCo's URDF import discards
    them here so that they cannot collide)."""
    import mujoco
    import numpy as np

    types = {"box": mujoco.mjtGeom.mjGEOM_BOX, "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
             "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER, "mesh": mujoco.mjtGeom.mjGEOM_MESH}
    for link in desc.urdf.links.values():
        for i, g in enumerate(link.visuals):
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, np.ascontiguousarray(g.T_link_geom[:3, :3]).reshape(-1))
            geom = spec.body(link.name).add_geom(
                name=f"{link.name}_vis{i}", type=types[g.kind], pos=g.T_link_geom[:3, 3].tolist(), quat=quat.tolist(),
                contype=0, conaffinity=0, group=1, density=0)
            if g.kind == "mesh":
                mesh = spec.add_mesh(name=f"{link.name}_vis{i}", file=g.mesh, scale=list(g.params))
                geom.meshname = mesh.name
            elif g.kind == "box":
                geom.size = [v / 2 for v in g.params]
            elif g.kind == "sphere":
                geom.size = [g.params[0], 0, 0]
            else:
                geom.size = [g.params[0], g.params[1] / 2, 0]


def _mjcf(desc: HandDescription, collision_urdf: str) -> str:
    from lxml import etree

    try:
        import mujoco
    except ImportError:
        from .errors import HandError

        raise HandError("generating the MJCF of a hand needs MuJoCo: pip install omnidex[sims]") from None

    ann = desc.annotation
    root = etree.fromstring(collision_urdf.encode())
    mj = etree.SubElement(root, "mujoco")
    etree.SubElement(mj, "compiler", discardvisual="true", fusestatic="false", balanceinertia="true",
                     strippath="false", angle="radian")
    spec = mujoco.MjSpec.from_string(etree.tostring(root).decode())
    spec.modelname = ann.name
    spec.compiler.balanceinertia = True  # kept in the written MJCF (the URDF's <mujoco> block is not)
    spec.compiler.discardvisual = False  # URDF visuals were skipped at import; keep the ones added below
    for eq in list(spec.equalities):  # MuJoCo turns URDF <mimic> into equalities; the annotation's couplings rule
        spec.delete(eq)
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0

    limits = desc.joint_limits()
    for j in spec.joints:
        if j.name in limits:
            j.range = list(limits[j.name])
            j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        _set(j, "damping", ann.sim.damping)
        j.armature = ann.sim.armature
        j.frictionloss = ann.sim.frictionloss
    for body in spec.bodies:
        for i, g in enumerate(body.geoms):
            g.name = f"{body.name}_col{i}"
    for g in spec.geoms:
        g.friction = list(ann.sim.friction)
        g.condim = 4
        if not ann.sim.self_collision:
            g.contype, g.conaffinity = 2, 1  # hand-hand never, hand-object (1/1) always
    for a, b in ann.sim.exclude_pairs:
        spec.add_exclude(bodyname1=a, bodyname2=b)
    efforts = {n: j.effort for n, j in desc.urdf.joints.items()}
    for jn in ann.actuated_joints:
        g = ann.gains_for(jn)
        act = spec.add_actuator(name=f"{jn}_act", target=jn, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=g.kp, kv=g.kd)
        act.ctrlrange = list(limits[jn])
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        if efforts.get(jn, 0) > 0:
            f = efforts[jn] * ann.sim.effort_scale
            act.forcerange = [-f, f]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    for c in ann.couplings:
        data = [0.0] * int(getattr(mujoco, "mjNEQDATA", 11))  # polynomial: joint = d0 + d1 * driver
        data[0], data[1] = c.offset, c.multiplier
        spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=c.joint, name2=c.driver, data=data)
    _add_visuals(spec, desc)
    for fname, f in ann.fingers.items():
        spec.body(f.links[-1]).add_site(name=f"{fname}_tip", pos=list(f.tip_point), size=[0.003, 0, 0])
    model = spec.compile()
    # Keyframes for the canonical poses (qpos in MuJoCo's joint order, couplings applied).
    dof_index = {n: i for i, n in enumerate(ann.actuated_joints)}
    cpl = desc.couplings()
    for pname in ann.poses:
        vec = ann.pose_vector(pname)
        qpos = []
        for jid in range(model.njnt):
            jn = model.joint(jid).name
            if jn in dof_index:
                qpos.append(vec[dof_index[jn]])
            else:
                drv, mult, off = cpl[jn]
                qpos.append(mult * vec[dof_index[drv]] + off)
        spec.add_key(name=pname, qpos=qpos, ctrl=list(vec))
    spec.compile()
    xml = etree.fromstring(spec.to_xml().encode())
    comp = xml.find("compiler")
    if comp is None:
        comp = etree.Element("compiler")
        xml.insert(0, comp)
    comp.set("balanceinertia", "true")  # printed inertias are rounded; keep them valid when re-loaded
    return etree.tostring(xml, pretty_print=True).decode()


def generate_assets(desc: HandDescription | str | Path, cache_dir: str | Path | None = None) -> HandAssets:
    """Generate (or reuse from the cache) the MJCF and collision-only URDF of a hand."""
    if not isinstance(desc, HandDescription):
        desc = load_description(desc)
    ann = desc.annotation
    base = Path(cache_dir) if cache_dir is not None else cache_root() / "hands"
    out = base / f"{ann.name}-{desc.content_hash()}-v{_FORMAT}"
    assets = HandAssets(
        name=ann.name, directory=out, mjcf=out / "hand.xml", urdf=desc.urdf_path,
        collision_urdf=out / "hand_collision.urdf", base_link=ann.base_link,
        joint_names=tuple(ann.actuated_joints), actuator_names=tuple(f"{j}_act" for j in ann.actuated_joints),
        tip_sites=tuple(f"{f}_tip" for f in ann.fingers), tip_links=tuple(f.links[-1] for f in ann.fingers.values()),
        tip_points=tuple(tuple(f.tip_point) for f in ann.fingers.values()))
    if (out / "manifest.json").is_file():
        return assets
    base.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{ann.name}-", dir=base))
    try:
        col = _collision_urdf(desc)
        (tmp / "hand_collision.urdf").write_text(col)
        (tmp / "hand.xml").write_text(_mjcf(desc, col))
        (tmp / "manifest.json").write_text(json.dumps({
            "format": _FORMAT, "hand": ann.name, "hash": desc.content_hash(),
            "annotation": str(desc.annotation_path), "urdf": str(desc.urdf_path),
            "actuators": list(assets.actuator_names), "tip_sites": list(assets.tip_sites)}, indent=2))
        try:
            tmp.rename(out)
        except OSError:  # another process won the race; use its files
            if not (out / "manifest.json").is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return assets
