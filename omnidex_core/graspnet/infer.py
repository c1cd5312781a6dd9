"""Grasps from a trained GraspNet: sample, optionally refine with DataGen's optimiser, measure what they touch,
optionally validate in simulation.

    model, codec, info = load_checkpoint(ckpt, hand="leap")
    out = generate(model, codec, cloud, "pinch the mug's handle with thumb and index", n=16)
    out = refine(hand, out, cloud=cloud, asset=asset, text="pinch the mug's handle ...")
    # or: 4 x 16 samples, refined, the 16 a grasp critic rates likeliest to hold (graspnet.critic)
    out, p_hold = refine_ranked(hand, generate(model, codec, cloud, text, n=64), asset=asset,
                                critic=load_critic(default_critic("leap"))[0], keep=16, text=text)
    sem = realised(hand, out.grasp, asset=asset, cloud=cloud)

Frames: ``cloud`` (N, 3) is in the object frame (metres); the model sees it centred on its mean and the decoded
poses are moved back, so grasps come out in the cloud's frame.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from ..errors import GraspNetError
from . import GUIDANCE, SAMPLER_STEPS
from .encoders import check_points
from .pose import DecodedGrasps, PoseCodec

if TYPE_CHECKING:  # pragma: no cover
    from ..hands import HandModel
    from ..objects.asset import ObjectAsset
    from .critic import GraspCritic
    from .model import GraspDiffusion

__all__ = ["check_text", "read_ply_points", "object_cloud", "generate", "refine", "refine_ranked", "critic_scores",
           "realised", "validate", "instructed_fingers"]


def check_text(text: str | None, where: str = "--text") -> str:
    if text is None or not str(text).strip():
        raise GraspNetError(f"{where}: the instruction is empty; say what to grasp and how, e.g. "
                            "\"pinch the mug's handle with thumb and index finger\"")
    return str(text).strip()


def read_ply_points(path: str | Path) -> np.ndarray:
    """The vertices (N, 3) of a PLY point cloud (metres, object frame); ``GraspNetError`` naming the file."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise GraspNetError(f"--points {path}: no such file")
    try:
        obj = trimesh.load(path, force=None, process=False)
    except Exception as exc:
        raise GraspNetError(f"--points {path}: not a readable PLY ({type(exc).__name__}: {exc})") from None
    pts = np.asarray(getattr(obj, "vertices", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    check_points(torch.as_tensor(pts), f"--points {path}")
    return pts


def object_cloud(asset: "ObjectAsset", n_points: int = 1024, seed: int = 0, noise_std: float = 0.002) -> np.ndarray:
    """A partial point cloud (N, 3) of ``asset`` from one seeded random camera (the Objects stage's)."""
    from ..objects.pointcloud import partial_point_cloud

    return partial_point_cloud(asset, n_points=n_points, n_views=1, seed=seed, noise_std=noise_std).points


@torch.no_grad()
def generate(model: "GraspDiffusion", codec: PoseCodec, cloud: np.ndarray | torch.Tensor, text: str | None,
             n: int = 16, *, steps: int = SAMPLER_STEPS, guidance: float = GUIDANCE, sampler: str = "ddim",
             seed: int = 0, n_points: int = 1024) -> DecodedGrasps:
    """``n`` grasps for one cloud and one instruction (None = no language: the null text, no guidance)."""
    pts = check_points(torch.as_tensor(np.asarray(cloud), dtype=torch.float32), "point cloud")[0]
    g = torch.Generator().manual_seed(seed)
    if len(pts) > n_points:
        pts = pts[torch.randperm(len(pts), generator=g)[:n_points]]
    centre = pts.mean(0)
    tokens = model.encode_points((pts - centre)[None])
    cond = model.condition(None, [text], point_tokens=tokens).repeat(n)
    x = model.sample(cond, steps=steps, guidance=guidance if text is not None else 0.0, sampler=sampler,
                     n_point_tokens=tokens.shape[1], generator=g)
    return codec.decode(x.double().cpu(), centre.double().expand(n, 3))


def instructed_fingers(text: str, fingers: Sequence[str]) -> tuple[str, ...]:
    """The hand's fingers an instruction names ("thumb and index finger" -> thumb, index); () when none."""
    words = set(re.findall(r"[a-z]+", text.lower()))
    named = tuple(f for f in fingers if f.lower() in words)
    if named:
        return named
    counts = {"all": len(fingers), "every": len(fingers), "whole": len(fingers), "five": len(fingers),
              "four": 4, "three": 3, "two": 2}
    if words & {"finger", "fingers", "fingertips", "hand"}:
        for word, k in counts.items():
            if word in words and k >= len(fingers):  # "four fingers" on a four-finger hand: every finger
                return tuple(fingers)
    return ()


def refine(hand: "HandModel", grasps: DecodedGrasps, *, cloud: np.ndarray, asset: "ObjectAsset | None" = None,
           text: str | None = None, fingers: Sequence[str] | None = None, steps: int | None = None,
           seed: int = 0) -> DecodedGrasps:
    """Refined samples. With the object's surface (``asset``): DataGen's optimiser from the samples and DataGen's
    pregrasp and squeeze (:func:`omnidex_core.graspnet.refine.optimise_from`), under the grasp type and part
    ``text`` names (each sample's own where it names none, or without text). With only a point cloud: a few
    energy steps on the points (:func:`omnidex_core.graspnet.refine.refine_on_points`, touch term on
    ``fingers``), the squeeze and pregrasp kept from the samples. ``steps``: default
    ``graspnet.REFINE_STEPS``."""
    from . import REFINE_STEPS
    from .refine import refine_on_points

    steps = REFINE_STEPS if steps is None else steps
    if steps <= 0:
        return grasps
    if asset is None:
        return refine_on_points(hand, grasps, cloud=cloud, fingers=fingers, steps=steps)
    return _optimise_instructed(hand, asset, grasps, text, steps, seed)[0]


def _optimise_instructed(hand: "HandModel", asset: "ObjectAsset", grasps: DecodedGrasps, text: str | None,
                         steps: int, seed: int):
    """DataGen's optimiser from the samples under the type and part ``text`` names (each sample's own where it
    names none): ``refine.optimise_with_energies``'s grasps, energies and active-finger counts."""
    from .refine import instructed_part, instructed_type, optimise_with_energies

    t = instructed_type(text) if text else None
    p = instructed_part(text, asset) if text else None
    return optimise_with_energies(hand, asset, grasps, grasp_type=t, part=p, steps=steps, seed=seed)


def critic_scores(hand: "HandModel", asset: "ObjectAsset", grasps: DecodedGrasps, energies: dict[str, np.ndarray],
                  active_fingers: np.ndarray, critic: "GraspCritic") -> np.ndarray:
    """The critic's probability that each refined grasp holds (``graspnet.critic``), from the optimiser's final
    energies and active-finger counts (``refine.optimise_with_energies``) and the grasp's realised semantics."""
    from .critic import features

    sem = realised(hand, grasps.grasp, asset=asset)
    x = features(energies, active_fingers, [r["contact_links"] for r in sem], [r["contact_fingers"] for r in sem],
                 [r["palm_contact"] for r in sem], [r["penetration_m"] for r in sem],
                 grasps.grasp[:, 7:].numpy(), grasps.squeeze[:, 7:].numpy())
    return critic.prob(x)


def refine_ranked(hand: "HandModel", grasps: DecodedGrasps, *, asset: "ObjectAsset", critic: "GraspCritic",
                  keep: int, text: str | None = None, steps: int | None = None, seed: int = 0
                  ) -> tuple[DecodedGrasps, np.ndarray]:
    """Every sample refined as :func:`refine` does with the object's surface, then the ``keep`` the critic
    rates likeliest to hold, best first, with the critic's probabilities. Sampling ``k * keep`` candidates and
    keeping ``keep`` is the ``--candidates k`` of ``omnidex grasp`` and ``graspnet eval``."""
    from . import REFINE_STEPS

    steps = REFINE_STEPS if steps is None else steps
    if steps <= 0:
        raise GraspNetError("ranking by the critic needs refinement (--refine > 0): it reads the optimiser's "
                            "final energies")
    out, energies, active = _optimise_instructed(hand, asset, grasps, text, steps, seed)
    score = critic_scores(hand, asset, out, energies, active, critic)
    order = torch.as_tensor(np.argsort(-score, kind="stable")[:keep].copy())
    return DecodedGrasps(*(x[order] for x in out)), score[order.numpy()]


def realised(hand: "HandModel", qpos: torch.Tensor, *, asset: "ObjectAsset | None" = None,
             cloud: np.ndarray | None = None) -> list[dict[str, Any]]:
    """What each grasp (qpos (B, 7 + n_dof)) touches: contact links and fingers, palm contact, the part (the
    affordance vote; with an asset), and the deepest interpenetration (m). Without an asset the contacts are
    measured on the cloud's points and part / penetration are unknown."""
    from ..datagen.semantics import DEFAULT_DELTA, realised_semantics, state_from_qpos

    if asset is not None:
        sem = realised_semantics(hand, asset, qpos.to(hand.dtype))
        return [{"contact_links": sem.contact_links[i], "contact_fingers": sem.contact_fingers[i],
                 "palm_contact": bool(sem.palm_contact[i]), "part": sem.affordance_vote[i],
                 "affordance": (asset.part(sem.affordance_vote[i]).affordance.value
                                if sem.affordance_vote[i] else ""),
                 "penetration_m": float(sem.max_penetration[i])} for i in range(len(qpos))]
    pts = torch.as_tensor(np.asarray(cloud), dtype=hand.dtype)
    with torch.no_grad():
        st = state_from_qpos(hand, qpos.to(hand.dtype), with_surface=False)
        d = hand.link_signed_distance(st, pts[None].expand(len(qpos), -1, -1)).amin(1)  # (B, L)
    out = []
    for b in range(len(qpos)):
        links = [ln for i, ln in enumerate(hand.link_names) if float(d[b, i]) < DEFAULT_DELTA]
        fingers = [f for f in hand.fingers if set(hand.meta.finger_links[f]) & set(links)]
        out.append({"contact_links": links, "contact_fingers": fingers,
                    "palm_contact": hand.meta.palm_link in links, "part": None, "affordance": None,
                    "penetration_m": None})
    return out


def validate(hand_name: str, asset: "ObjectAsset", grasps: DecodedGrasps, sim: str = "mujoco",
             protocol: str = "fc") -> list[dict[str, Any]]:
    """The simulator's verdict on each grasp (``sim.validate.validate_records``): success and the rows' fields."""
    from ..dataset.records import GraspRecord
    from ..sim.validate import validate_records

    recs = [GraspRecord(grasp_id=f"g/{i}", unit="g", hand=hand_name, object=asset.name,
                        pregrasp_qpos=grasps.pregrasp[i].tolist(), grasp_qpos=grasps.grasp[i].tolist(),
                        squeeze_qpos=grasps.squeeze[i].tolist()) for i in range(len(grasps.grasp))]
    return validate_records(recs, sim, protocol, lambda name: asset)
