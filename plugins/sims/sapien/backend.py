"""SAPIEN 3 implementation of :class:`omnidex_core.sim.SimBackend` (physics only, PhysX on the CPU).

World: ``sapien.Scene([PhysxCpuSystem()])`` with zero scene gravity and TGS. The hand is the collision-only URDF
(``HandAssets.collision_urdf``) loaded as an articulation. Free base: the root link is pulled to the wrist target
by a stiff 6-D ``PhysxDriveComponent`` from the world (implicit spring-damper, like MuJoCo's weld to a mocap
body): x/y/z linear drives and a SLERP angular drive. (Not PhysX's twist + swing drives: they act on a
twist/swing decomposition of the rotation error that is only well conditioned near the drive frame; for wrist
targets rotated far from the identity, as generated grasps are, the wrist's rotation error grew ~1.7x per step
and the spinning hand threw the object. The SLERP drive acts on the whole error quaternion, at any orientation.)
Fixed base: the root is fixed and teleported to the target. Joints: PhysX joint drives in force mode,
``tau = kp (q* - q) - kd qdot`` integrated implicitly by PhysX (stable at any step), with the hand's gains,
``kd`` plus the hand's joint damping, the hand's armature, and the URDF effort x ``effort_scale`` as force limit.
Couplings: the coupled joint is driven too, its target following the driver (``hand.expand`` of the targets).

Gravity acts through forces: the object's weight ``m g`` (and the protocol's disturbance) is applied at its centre
of mass every step; when ``settings.hand_gravity`` each hand link gets its own weight the same way.

Object: one rigid dynamic actor, one convex collision shape per decomposition piece (cached OBJ files), mass
``scene.object_mass()``, exact inertia of the pieces. Friction: one PhysX material (static = dynamic = mu) on all
shapes (PhysX averages the pair, so every pair gets mu); torsional friction through a minimum torsional patch
radius ``mu_torsion / mu`` on every shape.

Contacts: PhysX reports contacts after a step, for shape pairs closer than the sum of contact offsets
(``contact_offset``, default 5 mm per shape, so ``contacts(margin)`` sees pairs up to 1 cm apart). To describe the
*current* state (after a reset, or at any call) the backend saves the system state, steps once by 1e-6 s, reads
the contacts and restores the state.

SAPIEN's scene, body and shape configurations are process-wide defaults read when a system or body is created;
``load`` sets them (gravity 0, TGS, iterations, sleep threshold 0, contact offset) just before building its world.
"""

from __future__ import annotations

import numpy as np
import sapien
import torch

from omnidex_core.sim.backend import SimBackend, SimScene
from omnidex_core.sim.types import Contact, HandPose, Penetration, Pose

from .._pieces import mass_properties, piece_files

_PROBE_DT = 1e-6


def _pose(pos, quat_wxyz) -> sapien.Pose:
    return sapien.Pose(np.asarray(pos, np.float32), np.asarray(quat_wxyz, np.float32))


class SapienBackend(SimBackend):
    name = "sapien"

    def __init__(self, position_iterations: int = 50, velocity_iterations: int = 4, contact_offset: float = 0.005,
                 wrist_stiffness: float = 1e5, wrist_rot_stiffness: float = 1e3) -> None:
        self.position_iterations = int(position_iterations)
        self.velocity_iterations = int(velocity_iterations)
        self.contact_offset = float(contact_offset)
        self.wrist_stiffness = float(wrist_stiffness)
        self.wrist_rot_stiffness = float(wrist_rot_stiffness)
        self._scene = None

    # -- building ------------------------------------------------------------------------------------------------
    def load(self, scene: SimScene) -> None:
        px = sapien.physx
        self.close()
        s = scene.settings
        hand = scene.hand
        ann = hand.annotation
        self.scene = scene
        assets = hand.assets()
        px.set_scene_config(gravity=np.zeros(3, np.float32), enable_pcm=True, enable_tgs=True,
                            enable_friction_every_iteration=True, bounce_threshold=2.0)
        px.set_body_config(solver_position_iterations=self.position_iterations,
                           solver_velocity_iterations=self.velocity_iterations, sleep_threshold=0.0)
        px.set_shape_config(contact_offset=self.contact_offset, rest_offset=0.0)
        self._system = px.PhysxCpuSystem()
        sc = self._scene = sapien.Scene([self._system])
        sc.set_timestep(s.timestep)
        mu, mu_t = float(s.friction[0]), float(s.friction[1])
        self._material = px.PhysxMaterial(mu, mu, 0.0)
        patch = mu_t / mu if mu > 0 else 0.0

        loader = sc.create_urdf_loader()
        loader.fix_root_link = bool(s.fixed_base)
        loader.set_material(mu, mu, 0.0)
        art = self._art = loader.load(str(assets.collision_urdf))
        art.set_solver_position_iterations(self.position_iterations)
        art.set_solver_velocity_iterations(self.velocity_iterations)
        art.set_sleep_threshold(0.0)
        self._links = {link.name: link for link in art.get_links()}
        self._link_names = {id(link): link.name for link in art.get_links()}
        self._root = art.get_root()
        for link in art.get_links():
            link.set_linear_damping(0.0)
            link.set_angular_damping(0.0)
            link.disable_gravity = True
            for shape in link.collision_shapes:
                shape.set_physical_material(self._material)
                shape.set_min_patch_radius(patch)
                shape.set_patch_radius(patch)
        self._exclude(ann)

        joints = {j.name: j for j in art.get_active_joints()}
        self._joint_order = [j.name for j in art.get_active_joints()]
        full = list(hand.meta.full_joint_names)
        self._qidx = np.array([self._joint_order.index(j) for j in full])  # full-joint index -> qpos index
        self._act_qidx = np.array([self._joint_order.index(j) for j in hand.joint_names])
        kp, kd = scene.joint_gains()
        gains = dict(zip(hand.joint_names, zip(kp, kd)))
        for jn, (drv, _m, _o) in hand.meta.couplings.items():
            gains[jn] = gains[drv]
        efforts = self._efforts(assets.collision_urdf, float(ann.sim.effort_scale))
        lo, hi = hand.lower.numpy(), hand.upper.numpy()
        limits = dict(zip(hand.joint_names, zip(lo, hi)))
        self._drive_joints = []
        for jn in full:
            j = joints[jn]
            p, d = gains[jn]
            j.set_drive_property(float(p), float(d) + float(ann.sim.damping), float(efforts.get(jn, 3.4e38)), "force")
            j.set_armature(np.array([float(ann.sim.armature)], np.float32))
            j.set_friction(0.0)
            if jn in limits:
                j.set_limits(np.array([[limits[jn][0], limits[jn][1]]], np.float32))
            self._drive_joints.append(j)

        self._wrist_drive = None
        if not s.fixed_base:
            drive = self._wrist_drive = sc.create_drive(None, sapien.Pose(), self._root, sapien.Pose())
            k, kr = self.wrist_stiffness, self.wrist_rot_stiffness
            m = float(sum(link.mass for link in art.get_links()))
            d, dr = 2.0 * np.sqrt(k * m), 2.0 * np.sqrt(kr * 1e-3)
            for axis in "xyz":
                getattr(drive, f"set_drive_property_{axis}")(k, d, 1e4, "force")
            # SLERP, not twist + swing: those are unstable for targets far from the drive frame (module docstring)
            drive.set_drive_property_slerp(kr, dr, 1e3, "force")

        self._build_object(scene, patch)
        self._force = np.zeros(3)
        self._gravity = np.asarray(s.gravity, float)
        self._fresh = False
        self._cached: list | None = None

    def _exclude(self, ann) -> None:
        """Hand-hand collision filtering with the 'ignore' group bits (g2): one bit per excluded link pair, or one
        shared bit for all links when the hand has no self-collision."""
        links = self._links
        bits: dict[str, int] = {name: 0 for name in links}
        if not ann.sim.self_collision:
            bits = {name: 1 << 31 for name in links}
        else:
            pairs = [(a, b) for a, b in ann.sim.exclude_pairs if a in links and b in links]
            if len(pairs) > 31:
                raise ValueError(f"SAPIEN backend: {len(pairs)} sim.exclude_pairs, at most 31 supported")
            for i, (a, b) in enumerate(pairs):
                bits[a] |= 1 << i
                bits[b] |= 1 << i
        for name, link in links.items():
            for shape in link.collision_shapes:
                g = list(shape.get_collision_groups())
                g[2] = int(g[2]) | bits[name]
                shape.set_collision_groups(g)

    @staticmethod
    def _efforts(urdf_path, scale: float) -> dict[str, float]:
        from lxml import etree

        out = {}
        for j in etree.parse(str(urdf_path)).getroot().iter("joint"):
            lim = j.find("limit")
            if lim is not None and float(lim.get("effort", 0) or 0) > 0:
                out[j.get("name")] = float(lim.get("effort")) * scale
        return out

    def _build_object(self, scene: SimScene, patch: float) -> None:
        pieces = scene.object_pieces
        files = piece_files(pieces, scene.object_name)
        self._mass = scene.object_mass()
        com, diag, axes = mass_properties(pieces, self._mass)
        from scipy.spatial.transform import Rotation

        q = Rotation.from_matrix(axes).as_quat()  # xyzw
        builder = self._scene.create_actor_builder()
        for f in files:
            builder.add_convex_collision_from_file(str(f), material=self._material, patch_radius=patch,
                                                   min_patch_radius=patch)
        builder.set_mass_and_inertia(self._mass, sapien.Pose(com.astype(np.float32),
                                                             np.array([q[3], q[0], q[1], q[2]], np.float32)),
                                     diag.astype(np.float32))
        entity = builder.build(name="object")
        self._obj_entity = entity
        self._obj = entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
        self._obj.set_linear_damping(0.0)
        self._obj.set_angular_damping(0.0)
        self._obj_com_local = com.astype(float)

    # -- helpers -------------------------------------------------------------------------------------------------
    def _expand(self, joints: np.ndarray) -> np.ndarray:
        q = torch.as_tensor(np.asarray(joints, float), dtype=self.scene.hand.dtype)[None]
        return self.scene.hand.expand(q)[0].detach().cpu().numpy().astype(float)

    def _probe(self) -> list:
        """Contacts of the current state: save, step 1 us, read, restore."""
        if self._fresh and self._cached is not None:
            return self._cached
        state = self._system.pack()
        dt = self._scene.get_timestep()
        self._scene.set_timestep(_PROBE_DT)
        self._system.step()
        contacts = self._system.get_contacts()
        self._scene.set_timestep(dt)
        self._system.unpack(state)
        self._cached, self._fresh = self._read(contacts), True
        return self._cached

    def _read(self, contacts) -> list:
        """(hand link, other ('object' or a hand link), position (3,), separation) for every contact point."""
        out = []
        obj = self._obj
        names = self._link_names
        for c in contacts:
            b0, b1 = c.bodies
            n0, n1 = names.get(id(b0)), names.get(id(b1))
            if n0 is None and n1 is None:
                continue
            if n0 is None:
                n0, n1, b0, b1 = n1, n0, b1, b0
            if n1 is None and b1 is not obj:
                continue
            other = "object" if n1 is None else n1
            for p in c.points:
                out.append((n0, other, np.array(p.position, float), float(p.separation)))
        return out

    # -- primitives ----------------------------------------------------------------------------------------------
    def reset(self, hand: HandPose, object_pose: Pose | None = None) -> None:
        object_pose = object_pose or Pose.identity()
        self._obj_entity.set_pose(_pose(object_pose.pos, object_pose.quat))
        self._obj.set_linear_velocity(np.zeros(3, np.float32))
        self._obj.set_angular_velocity(np.zeros(3, np.float32))
        art = self._art
        art.set_root_pose(_pose(hand.wrist_pos, hand.wrist_quat))
        qpos = np.zeros(len(self._joint_order), np.float32)
        qpos[self._qidx] = self._expand(hand.joints)
        art.set_qpos(qpos)
        art.set_qvel(np.zeros_like(qpos))
        art.set_root_linear_velocity(np.zeros(3, np.float32))
        art.set_root_angular_velocity(np.zeros(3, np.float32))
        self._force = np.zeros(3)
        self.set_targets(hand)
        self._fresh = False

    def set_targets(self, hand: HandPose) -> None:
        for j, t in zip(self._drive_joints, self._expand(hand.joints)):
            j.set_drive_target(float(t))
        pose = _pose(hand.wrist_pos, hand.wrist_quat)
        if self._wrist_drive is not None:
            self._wrist_drive.set_drive_target(pose)
        else:
            self._art.set_root_pose(pose)  # fixed base: moved kinematically (MuJoCo: the mocap parent)
            self._fresh = False

    def joint_positions(self) -> np.ndarray:
        """Current actuated joint angles (n_dof,), in the hand's joint order."""
        return np.asarray(self._art.get_qpos(), float)[self._act_qidx]

    def step(self, n: int = 1) -> None:
        obj, sysm = self._obj, self._system
        hand_g = bool(self.scene.settings.hand_gravity)
        load = self._force + self._mass * self._gravity
        push = bool(np.any(load != 0.0))
        load32 = load.astype(np.float32)
        com_local = self._obj_com_local
        links = list(self._links.values()) if hand_g and np.any(self._gravity != 0) else []
        for _ in range(int(n)):
            if push:
                pose = self._obj_entity.get_pose()
                com = pose.to_transformation_matrix()[:3, :3] @ com_local + pose.p
                obj.add_force_at_point(load32, com.astype(np.float32))
            for link in links:
                cm = link.get_pose() * link.cmass_local_pose
                link.add_force_at_point((link.mass * self._gravity).astype(np.float32), cm.p)
            sysm.step()
        self._fresh = False

    def set_object_force(self, force: np.ndarray) -> None:
        self._force = np.asarray(force, float).copy()

    def set_gravity(self, gravity: np.ndarray) -> None:
        self._gravity = np.asarray(gravity, float).copy()

    def object_pose(self) -> Pose:
        pose = self._obj_entity.get_pose()
        return Pose(np.asarray(pose.p, float), np.asarray(pose.q, float))

    def penetration(self) -> Penetration:
        ho = hh = 0.0
        for _a, other, _p, sep in self._probe():
            if sep >= 0:
                continue
            if other == "object":
                ho = max(ho, -sep)
            else:
                hh = max(hh, -sep)
        return Penetration(float(ho), float(hh))

    def contacts(self, margin: float = 0.0) -> list[Contact]:
        tol = margin if margin > 0 else 1e-5
        out, best = [], {}
        for link, other, pos, sep in self._probe():
            if sep >= tol:
                continue
            if margin <= 0:
                out.append(Contact(link, other, pos, sep))
            elif other == "object" and (link not in best or sep < best[link][0]):
                best[link] = (sep, pos)
        out += [Contact(link, "object", pos, sep) for link, (sep, pos) in best.items()]
        return out

    def close(self) -> None:
        self._scene = None
        self._system = None
