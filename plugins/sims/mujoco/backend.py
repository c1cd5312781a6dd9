"""MuJoCo implementation of :class:`omnidex_core.sim.SimBackend`.

World = the hand's generated MJCF attached under a body with a free joint, welded to a mocap body that carries
the wrist target (or attached under the mocap body itself when the protocol fixes the base), plus the object as a
free body whose geoms are its convex pieces. Joint PD control = the MJCF's position actuators (kp, kv).
"""

from __future__ import annotations

import mujoco
import numpy as np
import torch

from omnidex_core.sim.backend import SimBackend, SimScene
from omnidex_core.sim.types import Contact, HandPose, Penetration, Pose

_PREFIX = "hand/"
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION
_INTEGRATORS = {"implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST, "euler": mujoco.mjtIntegrator.mjINT_EULER,
                "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT, "rk4": mujoco.mjtIntegrator.mjINT_RK4}


class MujocoBackend(SimBackend):
    name = "mujoco"

    def __init__(self) -> None:
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None

    # -- building ------------------------------------------------------------------------------------------------
    def load(self, scene: SimScene) -> None:
        s = scene.settings
        hand = scene.hand
        self.scene = scene
        assets = hand.assets()
        child = mujoco.MjSpec.from_file(str(assets.mjcf))
        for key in list(child.keys):  # keyframes are the hand's alone; the world has other joints
            child.delete(key)
        child.nkey = 0
        kp, kd = scene.joint_gains()
        for act, jn, p, d in zip(child.actuators, hand.joint_names, kp, kd):
            act.set_to_position(kp=float(p), kv=float(d))
        for g in child.geoms:
            self._contact_params(g, s)
        if not s.hand_gravity:
            for b in child.bodies:
                b.gravcomp = 1.0

        spec = mujoco.MjSpec()
        spec.modelname = f"{hand.name}-{scene.object_name}"
        opt = spec.option
        opt.timestep = s.timestep
        opt.integrator = _INTEGRATORS[s.integrator]
        opt.gravity = list(s.gravity)
        opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if s.cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
        opt.noslip_iterations = s.noslip_iterations
        opt.impratio = s.impratio
        child.option.cone, child.option.impratio = opt.cone, opt.impratio

        target = spec.worldbody.add_body(name="wrist_target", mocap=True)
        if s.fixed_base:
            parent = target
        else:
            parent = spec.worldbody.add_body(name="hand_root")
            parent.add_freejoint(name="hand_free")
            parent.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.001, 0, 0], contype=0, conaffinity=0,
                            mass=1e-4, group=5)
            if not s.hand_gravity:
                parent.gravcomp = 1.0
            weld = [0.0] * int(getattr(mujoco, "mjNEQDATA", 11))
            weld[6], weld[10] = 1.0, 1.0  # anchor 0, relative pose identity, torquescale 1
            spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name1="wrist_target", name2="hand_root",
                              objtype=mujoco.mjtObj.mjOBJ_BODY, data=weld, solref=[0.02, 1.0])
        child.modelname = spec.modelname  # same name and options: nothing for attach to reconcile

        obj = spec.worldbody.add_body(name="object")
        obj.add_freejoint(name="object_free")
        pieces = scene.object_pieces
        volume = sum(abs(float(p.volume)) for p in pieces)
        density = scene.object_mass() / volume
        for i, piece in enumerate(pieces):
            mesh_name = f"object_piece_{i}"
            spec.add_mesh(name=mesh_name, uservert=np.asarray(piece.vertices, float).ravel().tolist(),
                          userface=np.asarray(piece.faces, int).ravel().tolist())
            g = obj.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh_name, density=density,
                             name=f"object_col{i}")
            self._contact_params(g, s)

        spec.attach(child, prefix=_PREFIX, frame=parent.add_frame())
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._obj_body = m.body("object").id
        self._obj_qadr = m.joint("object_free").qposadr[0]
        self._obj_vadr = m.joint("object_free").dofadr[0]
        self._free_qadr = None if s.fixed_base else m.joint("hand_free").qposadr[0]
        self._mocap = m.body("wrist_target").mocapid[0]
        self._act = np.array([m.actuator(_PREFIX + a).id for a in assets.actuator_names])
        full_names = hand.meta.full_joint_names if hasattr(hand, "meta") else hand.full_joint_names
        self._full_qadr = np.array([m.joint(_PREFIX + j).qposadr[0] for j in full_names])
        self._act_qadr = np.array([m.joint(_PREFIX + j).qposadr[0] for j in hand.joint_names])
        root_name = _PREFIX + assets.base_link
        root = m.body(root_name).id
        hand_bodies = {b for b in range(m.nbody) if self._is_under(b, root)}
        if not s.fixed_base:
            hand_bodies.add(m.body("hand_root").id)
        self._hand_bodies = hand_bodies
        self._geom_body = m.geom_bodyid.copy()
        self._hand_geoms = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in hand_bodies
                                     and m.geom_contype[g] | m.geom_conaffinity[g]])
        self._obj_geoms = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] == self._obj_body])

    def _is_under(self, body: int, root: int) -> bool:
        m = self.model
        while body != 0:
            if body == root:
                return True
            body = m.body_parentid[body]
        return False

    @staticmethod
    def _contact_params(g, s) -> None:
        g.condim = s.condim
        g.friction = [s.friction[0], s.friction[1], 0.0001]
        g.solimp = [*s.solimp, 0.5, 2.0]
        g.solref = list(s.solref)

    # -- primitives ----------------------------------------------------------------------------------------------
    def _expand(self, joints: np.ndarray) -> np.ndarray:
        q = torch.as_tensor(joints, dtype=self.scene.hand.dtype)[None]
        return self.scene.hand.expand(q)[0].detach().cpu().numpy().astype(float)

    def reset(self, hand: HandPose, object_pose: Pose | None = None) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        object_pose = object_pose or Pose.identity()
        d.qpos[self._obj_qadr:self._obj_qadr + 3] = object_pose.pos
        d.qpos[self._obj_qadr + 3:self._obj_qadr + 7] = object_pose.quat
        if self._free_qadr is not None:
            d.qpos[self._free_qadr:self._free_qadr + 3] = hand.wrist_pos
            d.qpos[self._free_qadr + 3:self._free_qadr + 7] = hand.wrist_quat
        d.qpos[self._full_qadr] = self._expand(hand.joints)
        d.xfrc_applied[:] = 0.0
        self.set_targets(hand)
        mujoco.mj_forward(m, d)

    def set_targets(self, hand: HandPose) -> None:
        d = self.data
        d.mocap_pos[self._mocap] = hand.wrist_pos
        d.mocap_quat[self._mocap] = hand.wrist_quat
        d.ctrl[self._act] = hand.joints

    def joint_positions(self) -> np.ndarray:
        """Current actuated joint angles (n_dof,), in the hand's joint order."""
        return self.data.qpos[self._act_qadr].copy()

    def step(self, n: int = 1) -> None:
        mujoco.mj_step(self.model, self.data, nstep=int(n))

    def save_state(self) -> np.ndarray:
        # the integration state (qpos, qvel, act, warm start, controls, mocap, applied forces, time) determines
        # the rest of the simulation exactly
        m, d = self.model, self.data
        state = np.empty(mujoco.mj_stateSize(m, _STATE))
        mujoco.mj_getState(m, d, state, _STATE)
        return state

    def restore_state(self, state: np.ndarray) -> None:
        mujoco.mj_setState(self.model, self.data, state, _STATE)
        mujoco.mj_forward(self.model, self.data)

    def set_object_force(self, force: np.ndarray) -> None:
        self.data.xfrc_applied[self._obj_body, :3] = np.asarray(force, float)

    def set_gravity(self, gravity: np.ndarray) -> None:
        self.model.opt.gravity[:] = np.asarray(gravity, float)

    def object_pose(self) -> Pose:
        # the free joint's qpos is the body frame now (xpos/xquat lag a step behind after mj_step)
        q = self.data.qpos[self._obj_qadr:self._obj_qadr + 7]
        return Pose(q[:3].copy(), q[3:] / np.linalg.norm(q[3:]))

    def _link_name(self, body: int) -> str:
        name = self.model.body(body).name
        return name[len(_PREFIX):] if name.startswith(_PREFIX) else name

    def penetration(self) -> Penetration:
        d = self.data
        ho = hh = 0.0
        for c in d.contact[: d.ncon]:
            if c.dist >= 0:
                continue
            b1, b2 = self._geom_body[c.geom1], self._geom_body[c.geom2]
            h1, h2 = b1 in self._hand_bodies, b2 in self._hand_bodies
            if h1 and h2:
                hh = max(hh, -c.dist)
            elif (h1 and b2 == self._obj_body) or (h2 and b1 == self._obj_body):
                ho = max(ho, -c.dist)
        return Penetration(float(ho), float(hh))

    def contacts(self, margin: float = 0.0) -> list[Contact]:
        m, d = self.model, self.data
        out: list[Contact] = []
        if margin <= 0.0:
            for c in d.contact[: d.ncon]:
                b1, b2 = self._geom_body[c.geom1], self._geom_body[c.geom2]
                if b1 not in self._hand_bodies:
                    b1, b2 = b2, b1
                if b1 not in self._hand_bodies:
                    continue
                other = "object" if b2 == self._obj_body else self._link_name(b2)
                out.append(Contact(self._link_name(b1), other, np.array(c.pos), float(c.dist)))
            return out
        fromto = np.zeros(6)
        best: dict[str, tuple[float, np.ndarray]] = {}  # per hand link, the nearest of its geoms (as the others)
        for g in self._hand_geoms:
            link = self._link_name(self._geom_body[g])
            for o in self._obj_geoms:
                dist = mujoco.mj_geomDistance(m, d, int(g), int(o), margin, fromto)
                if dist < margin and (link not in best or dist < best[link][0]):
                    best[link] = (dist, fromto[:3].copy())
        return [Contact(link, "object", pos, float(dist)) for link, (dist, pos) in best.items()]

    def close(self) -> None:
        self.model = self.data = None
