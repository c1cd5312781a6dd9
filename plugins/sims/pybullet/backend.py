"""PyBullet implementation of :class:`omnidex_core.sim.SimBackend`.

Each backend owns one DIRECT physics client. The hand is the authored URDF (``HandAssets.urdf``, inertias from the
file); its base is free and held at the wrist target by a fixed constraint (``JOINT_FIXED`` to the world, high
max force), or the base is fixed and teleported when ``settings.fixed_base``. The object is a single-link
multibody whose collision shape is a compound of one convex hull per decomposition piece, with the mass of
``scene.object_mass()`` and the exact inertia of the pieces (uniform density). Geometry is exact: Bullet's 1 mm
collision margin around convex hulls is set to zero, and URDF cylinders are loaded as implicit cylinders (by
default PyBullet turns them into margin-padded hulls).

Joint control is computed here, every physics step, as a torque, the way MuJoCo's ``implicitfast`` integrates
its position actuators: ``tau = kp (q* - q) - kd' qdot`` with the stiffness explicit and the damping implicit,
``kd' = kd / (1 + kd h / I)`` (``I = 1 / (M^-1)_ii``, the joint's effective inertia with the base locked).
``kd`` includes the hand's joint damping (``annotation.sim.damping``, as MuJoCo adds it); torques are clipped to
the URDF effort x ``effort_scale`` (MuJoCo's actuator forcerange); at rest the torque is exactly ``kp (q* - q)``.
PyBullet has no joint armature, and without it a 16 g phalanx (~1e-5 kg m^2) is far too light for an explicit
stiffness at 4 ms, so the hand's armature (``annotation.sim.armature``) is added to each moving link as the
inertia of a thin rotor disk on its joint axis. Should a protocol's gains still be too stiff (omega h > 1.8),
the backend substeps. Couplings (e.g. DLR-HIT II distal = middle) are gear constraints between the two joints;
only the driver is actuated, as in the MJCF.

Gravity: PyBullet has one gravity for all bodies. When the hand ignores gravity (every shipped protocol) the world
gravity is zero and the object's weight ``m g`` is applied as an external force at its centre of mass every step
(together with the protocol's disturbance force), so hand gravity compensation is exact.

Friction: Bullet multiplies the two bodies' coefficients, so every body gets ``sqrt(mu)`` (lateral) and
``sqrt(mu_torsion)`` (spinning) and each contact pair ends with the protocol's values. See docs/validation.md
for what cannot match MuJoCo (elliptic cone, noslip iterations, impratio, soft contacts).
"""

from __future__ import annotations

import numpy as np
import pybullet as pb
import torch

from omnidex_core.sim.backend import SimBackend, SimScene
from omnidex_core.sim.types import Contact, HandPose, Penetration, Pose

from .._pieces import mass_properties, matrix_to_xyzw, piece_files


def _xyzw(q_wxyz: np.ndarray) -> list[float]:
    return [float(q_wxyz[1]), float(q_wxyz[2]), float(q_wxyz[3]), float(q_wxyz[0])]


def _wxyz(q_xyzw) -> np.ndarray:
    return np.array([q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]], dtype=float)


class PybulletBackend(SimBackend):
    name = "pybullet"

    def __init__(self, substeps: int = 1, solver_iterations: int = 100, wrist_max_force: float = 2000.0) -> None:
        self.substeps = int(substeps)
        self.solver_iterations = int(solver_iterations)
        self.wrist_max_force = float(wrist_max_force)
        self._cid: int | None = None

    # -- building ------------------------------------------------------------------------------------------------
    def load(self, scene: SimScene) -> None:
        self.close()
        s = scene.settings
        hand = scene.hand
        ann = hand.annotation
        self.scene = scene
        assets = hand.assets()
        cid = self._cid = pb.connect(pb.DIRECT)
        self._n_sub = self.substeps
        self._h = s.timestep / self.substeps
        pb.setPhysicsEngineParameter(fixedTimeStep=self._h, numSubSteps=0, numSolverIterations=self.solver_iterations,
                                     enableConeFriction=1, deterministicOverlappingPairs=1, physicsClientId=cid)
        flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_IMPLICIT_CYLINDER
        if ann.sim.self_collision:
            flags |= pb.URDF_USE_SELF_COLLISION
        body = self._hand = pb.loadURDF(str(assets.urdf), useFixedBase=bool(s.fixed_base), flags=flags,
                                        physicsClientId=cid)
        joint_index: dict[str, int] = {}
        self._link_names = {-1: assets.base_link}
        link_index = {assets.base_link: -1}
        movable, efforts = [], {}
        for j in range(pb.getNumJoints(body, physicsClientId=cid)):
            info = pb.getJointInfo(body, j, physicsClientId=cid)
            jn, ln = info[1].decode(), info[12].decode()
            joint_index[jn] = j
            self._link_names[j], link_index[ln] = ln, j
            if info[2] != pb.JOINT_FIXED:
                movable.append(j)
                efforts[jn] = float(info[10])
        self._movable = movable
        self._act = [joint_index[j] for j in hand.joint_names]
        self._act_pos = np.array([movable.index(j) for j in self._act])
        self._full = [joint_index[j] for j in hand.meta.full_joint_names]
        # Joint control: disable the default velocity motors; torques are computed in step().
        pb.setJointMotorControlArray(body, movable, pb.VELOCITY_CONTROL, forces=[0.0] * len(movable),
                                     physicsClientId=cid)
        kp, kd = scene.joint_gains()
        self._kp, self._kd = kp, kd + float(ann.sim.damping)
        scale = float(ann.sim.effort_scale)
        self._effort = np.array([efforts[j] * scale if efforts[j] > 0 else np.inf for j in hand.joint_names])
        mu, mu_t = (float(np.sqrt(max(v, 0.0))) for v in s.friction)
        for link in [-1, *range(pb.getNumJoints(body, physicsClientId=cid))]:
            pb.changeDynamics(body, link, lateralFriction=mu, spinningFriction=mu_t, rollingFriction=0.0,
                              restitution=0.0, linearDamping=0.0, angularDamping=0.0, physicsClientId=cid)
            if link >= 0:
                pb.changeDynamics(body, link, jointDamping=0.0, physicsClientId=cid)
        self._add_armature(float(ann.sim.armature))
        lo, hi = hand.lower.numpy(), hand.upper.numpy()
        for j, a, b in zip(self._act, lo, hi):
            pb.changeDynamics(body, j, jointLowerLimit=float(a), jointUpperLimit=float(b), physicsClientId=cid)
        for a, b in ann.sim.exclude_pairs:
            pb.setCollisionFilterPair(body, body, link_index[a], link_index[b], 0, physicsClientId=cid)
        self._gears = []
        for jn, (drv, mult, off) in hand.meta.couplings.items():  # joint = mult * driver + off
            axis = pb.getJointInfo(body, joint_index[jn], physicsClientId=cid)[13]
            c = pb.createConstraint(body, joint_index[jn], body, joint_index[drv], pb.JOINT_GEAR, axis,
                                    [0, 0, 0], [0, 0, 0], physicsClientId=cid)
            pb.changeConstraint(c, gearRatio=-float(mult), relativePositionTarget=float(off), erp=0.2,
                                maxForce=100.0, physicsClientId=cid)
            self._gears.append(c)
        # Base: link frame <-> inertial frame (PyBullet poses a base by its centre of mass).
        info = pb.getDynamicsInfo(body, -1, physicsClientId=cid)
        self._hand_inertial = (list(info[3]), list(info[4]))
        self._wrist_cons = None
        if not s.fixed_base:
            inv_pos, inv_orn = pb.invertTransform(*self._hand_inertial)
            self._wrist_cons = pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], inv_pos, [0, 0, 0],
                                                   inv_orn, [0, 0, 0, 1], physicsClientId=cid)
            pb.changeConstraint(self._wrist_cons, maxForce=self.wrist_max_force, physicsClientId=cid)
        self._build_object(scene)
        self._gravity = np.asarray(s.gravity, float)
        self._force = np.zeros(3)
        self.set_gravity(self._gravity)
        self._target_q = np.zeros(len(self._act))
        self._I = np.ones(len(self._act))
        self._wrist = (np.full(3, 100.0), np.array([1.0, 0.0, 0.0, 0.0]))
        # A contact-free snapshot: every reset starts from it, so no contact manifold (or its warm-start impulses)
        # survives from the previous run and a result does not depend on what was simulated before.
        pb.resetBasePositionAndOrientation(self._hand, [100.0, 100.0, 100.0], [0, 0, 0, 1], physicsClientId=cid)
        pb.performCollisionDetection(physicsClientId=cid)
        self._clean_state = pb.saveState(physicsClientId=cid)

    def _add_armature(self, armature: float) -> None:
        """PyBullet has no joint armature (rotor inertia); give each moving link the inertia of a thin rotor disk
        on its joint axis instead (``armature`` about the axis, half of it across; isotropic when the axis is not a
        principal axis). Distal rotors then also load proximal joints, which MuJoCo's armature does not: dynamics
        differ slightly, statics not at all."""
        if armature <= 0:
            return
        cid, body = self._cid, self._hand
        for j in self._movable:
            axis = np.abs(np.asarray(pb.getJointInfo(body, j, physicsClientId=cid)[13], float))
            info = pb.getDynamicsInfo(body, j, physicsClientId=cid)
            R = np.asarray(pb.getMatrixFromQuaternion(info[4]), float).reshape(3, 3)  # inertial frame in link frame
            local = np.abs(R.T @ axis)
            diag = np.asarray(info[2], float)
            diag = diag + (armature * np.where(local > 0.99, 1.0, 0.5) if local.max() > 0.99 else armature)
            pb.changeDynamics(body, j, localInertiaDiagonal=diag.tolist(), physicsClientId=cid)

    def _build_object(self, scene: SimScene) -> None:
        cid, s = self._cid, scene.settings
        pieces = scene.object_pieces
        files = piece_files(pieces, scene.object_name)
        shape = pb.createCollisionShapeArray([pb.GEOM_MESH] * len(files), fileNames=[str(f) for f in files],
                                             meshScales=[[1.0, 1.0, 1.0]] * len(files), physicsClientId=cid)
        self._mass = scene.object_mass()
        com, diag, axes = mass_properties(pieces, self._mass)
        self._obj_inertial = ([float(v) for v in com], matrix_to_xyzw(axes))
        self._obj = pb.createMultiBody(baseMass=self._mass, baseCollisionShapeIndex=shape, baseVisualShapeIndex=-1,
                                       baseInertialFramePosition=self._obj_inertial[0],
                                       baseInertialFrameOrientation=self._obj_inertial[1], physicsClientId=cid)
        mu, mu_t = (float(np.sqrt(max(v, 0.0))) for v in s.friction)
        pb.changeDynamics(self._obj, -1, localInertiaDiagonal=[float(v) for v in diag], lateralFriction=mu,
                          spinningFriction=mu_t, rollingFriction=0.0, restitution=0.0, linearDamping=0.0,
                          angularDamping=0.0, physicsClientId=cid)
        # Bullet pads convex hulls by a collision margin (1 mm): without this the object is 1 mm too large.
        pb.changeDynamics(self._obj, -1, collisionMargin=0.0, physicsClientId=cid)

    # -- helpers -------------------------------------------------------------------------------------------------
    def _expand(self, joints: np.ndarray) -> np.ndarray:
        q = torch.as_tensor(np.asarray(joints, float), dtype=self.scene.hand.dtype)[None]
        return self.scene.hand.expand(q)[0].detach().cpu().numpy().astype(float)

    def _set_base(self, body: int, pos, quat_wxyz, inertial) -> None:
        com_pos, com_orn = pb.multiplyTransforms([float(v) for v in pos], _xyzw(quat_wxyz), *inertial)
        pb.resetBasePositionAndOrientation(body, com_pos, com_orn, physicsClientId=self._cid)
        pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self._cid)

    def _update_inertia(self) -> None:
        """Effective inertia of each actuated joint with the others free and the base locked: 1 / (M^-1)_ii."""
        cid = self._cid
        q = [s[0] for s in pb.getJointStates(self._hand, self._movable, physicsClientId=cid)]
        M = np.asarray(pb.calculateMassMatrix(self._hand, q, physicsClientId=cid))
        n = len(self._movable)
        Mj = M[-n:, -n:]
        self._I = 1.0 / np.diag(np.linalg.inv(Mj))[self._act_pos]

    def _choose_substeps(self) -> None:
        """The joint stiffness is integrated explicitly (as in MuJoCo's implicitfast): keep omega h <= 1.8 per joint
        (stability limit 2) by substepping when a protocol's gains are stiff for the hand's inertia."""
        omega = float(np.max(np.sqrt(self._kp / self._I)))
        n = max(self.substeps, int(np.ceil(omega * self.scene.settings.timestep / 1.8)))
        if n != self._n_sub:
            self._n_sub, self._h = n, self.scene.settings.timestep / n
            pb.setPhysicsEngineParameter(fixedTimeStep=self._h, physicsClientId=self._cid)

    # -- primitives ----------------------------------------------------------------------------------------------
    def reset(self, hand: HandPose, object_pose: Pose | None = None) -> None:
        cid = self._cid
        pb.restoreState(stateId=self._clean_state, physicsClientId=cid)
        object_pose = object_pose or Pose.identity()
        self._set_base(self._obj, object_pose.pos, object_pose.quat, self._obj_inertial)
        self._set_base(self._hand, hand.wrist_pos, hand.wrist_quat, self._hand_inertial)
        for j, q in zip(self._full, self._expand(hand.joints)):
            pb.resetJointState(self._hand, j, float(q), 0.0, physicsClientId=cid)
        self._force = np.zeros(3)
        self._wrist = (hand.wrist_pos.copy(), hand.wrist_quat.copy())
        self.set_targets(hand)
        self._update_inertia()
        self._choose_substeps()
        pb.performCollisionDetection(physicsClientId=cid)

    def set_targets(self, hand: HandPose) -> None:
        self._target_q = np.asarray(hand.joints, float).copy()
        if self._wrist_cons is not None:
            pb.changeConstraint(self._wrist_cons, jointChildPivot=[float(v) for v in hand.wrist_pos],
                                jointChildFrameOrientation=_xyzw(hand.wrist_quat), maxForce=self.wrist_max_force,
                                physicsClientId=self._cid)
        elif not (np.allclose(hand.wrist_pos, self._wrist[0]) and np.allclose(hand.wrist_quat, self._wrist[1])):
            # fixed base: the wrist target is the base pose (moved kinematically, as MuJoCo's mocap parent)
            com_pos, com_orn = pb.multiplyTransforms([float(v) for v in hand.wrist_pos], _xyzw(hand.wrist_quat),
                                                     *self._hand_inertial)
            pb.resetBasePositionAndOrientation(self._hand, com_pos, com_orn, physicsClientId=self._cid)
            self._wrist = (hand.wrist_pos.copy(), hand.wrist_quat.copy())

    def joint_positions(self) -> np.ndarray:
        """Current actuated joint angles (n_dof,), in the hand's joint order."""
        return np.array([s[0] for s in pb.getJointStates(self._hand, self._act, physicsClientId=self._cid)])

    def step(self, n: int = 1) -> None:
        cid, body, act, h = self._cid, self._hand, self._act, self._h
        self._update_inertia()
        kp, kd = self._kp, self._kd
        damp = kd / (1.0 + kd * h / self._I)  # damping integrated implicitly (as MuJoCo's implicitfast does)
        load = self._force + (0.0 if self._hand_gravity else self._mass * self._gravity)
        push = bool(np.any(load != 0.0))
        load = [float(v) for v in load]
        for _ in range(int(n) * self._n_sub):
            states = pb.getJointStates(body, act, physicsClientId=cid)
            q = np.fromiter((s[0] for s in states), float, len(act))
            qd = np.fromiter((s[1] for s in states), float, len(act))
            tau = np.clip(kp * (self._target_q - q) - damp * qd, -self._effort, self._effort)
            pb.setJointMotorControlArray(body, act, pb.TORQUE_CONTROL, forces=tau.tolist(), physicsClientId=cid)
            if push:
                com = pb.getBasePositionAndOrientation(self._obj, physicsClientId=cid)[0]
                pb.applyExternalForce(self._obj, -1, load, com, pb.WORLD_FRAME, physicsClientId=cid)
            pb.stepSimulation(physicsClientId=cid)

    def set_object_force(self, force: np.ndarray) -> None:
        self._force = np.asarray(force, float).copy()

    def set_gravity(self, gravity: np.ndarray) -> None:
        self._gravity = np.asarray(gravity, float).copy()
        self._hand_gravity = bool(self.scene.settings.hand_gravity)
        g = self._gravity if self._hand_gravity else np.zeros(3)
        pb.setGravity(*[float(v) for v in g], physicsClientId=self._cid)

    def object_pose(self) -> Pose:
        pos, orn = pb.getBasePositionAndOrientation(self._obj, physicsClientId=self._cid)
        inv = pb.invertTransform(*self._obj_inertial)
        p, q = pb.multiplyTransforms(pos, orn, *inv)
        return Pose(np.array(p, float), _wxyz(q))

    def _contact_points(self) -> tuple[list, list]:
        cid = self._cid
        pb.performCollisionDetection(physicsClientId=cid)
        ho = pb.getContactPoints(self._hand, self._obj, physicsClientId=cid)
        hh = pb.getContactPoints(self._hand, self._hand, physicsClientId=cid)
        return list(ho), list(hh)

    def penetration(self) -> Penetration:
        ho, hh = self._contact_points()
        return Penetration(float(max([0.0] + [-c[8] for c in ho])), float(max([0.0] + [-c[8] for c in hh])))

    def contacts(self, margin: float = 0.0) -> list[Contact]:
        out: list[Contact] = []
        names = self._link_names
        if margin <= 0.0:
            ho, hh = self._contact_points()
            tol = max(margin, 1e-5)
            for c in ho:
                if c[8] < tol:
                    out.append(Contact(names[c[3]], "object", np.array(c[5]), float(c[8])))
            seen = set()
            for c in hh:
                key = (min(c[3], c[4]), max(c[3], c[4]), tuple(np.round(c[5], 6)))
                if c[8] < tol and key not in seen:
                    seen.add(key)
                    out.append(Contact(names[c[3]], names[c[4]], np.array(c[5]), float(c[8])))
            return out
        best: dict[int, tuple[float, tuple]] = {}
        for c in pb.getClosestPoints(self._hand, self._obj, distance=float(margin), physicsClientId=self._cid):
            if c[8] < margin and (c[3] not in best or c[8] < best[c[3]][0]):
                best[c[3]] = (float(c[8]), c[5])
        for link, (dist, pos) in best.items():
            out.append(Contact(names[link], "object", np.array(pos), dist))
        return out

    def close(self) -> None:
        if self._cid is not None:
            try:
                pb.disconnect(physicsClientId=self._cid)
            except pb.error:
                pass
            self._cid = None
