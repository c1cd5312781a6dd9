"""A tiny DataGen-like dataset (grasps, fc validation, the Reasoner's table) and a tiny checkpoint trained on it.

The grasp states are written here (wrist around the object, LEAP's canonical poses), not optimised: the tests that
use them check GraspNet's plumbing (rows, splits, training, resume, the CLI), not grasp quality."""

from __future__ import annotations

import json

import numpy as np

from omnidex_core.dataset import DatasetStore
from omnidex_core.dataset.records import grasp_schema

OBJECTS = ("mug_000", "bottle_000", "cup_000")
TINY_MODEL = {"d_model": 32, "layers": 1, "heads": 2, "pose_tokens": 2,
              "point_encoder_config": {"dim": 16, "hidden": 16, "n_tokens": 2}}
DESCRIPTIONS = [
    ["pinch the {o}'s {p} with thumb and index finger", "hold the {o} {p} between thumb and index",
     "a precision pinch on the {p} of the {o}"],
    ["wrap the whole hand around the {o}'s {p}", "grasp the {o} {p} with all fingers and the palm",
     "a power grasp around the {p}"],
]


def write_dataset(root, *, reasoning: bool = True, per_object: int = 6, hand_name: str = "leap", seed: int = 0,
                  held=None, energies=None):
    """``held(i)``: whether grasp ``i`` of an object holds (default: all but the last); ``energies(i, held)``: its
    final energy terms (default: none recorded)."""
    from omnidex_core.plugins import registry
    from omnidex_core.sim.validate import validation_schema

    hand = registry().create("hands", hand_name)
    rng = np.random.default_rng(seed)
    store = DatasetStore.create(root, seed=seed, params={"test": True})
    for obj in OBJECTS:
        grasps, val, rsn = [], [], []
        for i in range(per_object):
            kind = i % 2
            pose = hand.pose("pad_pregrasp" if kind == 0 else "power_pregrasp").double().numpy()
            d = rng.normal(size=3)
            d /= np.linalg.norm(d)
            pos = 0.09 * d + np.array([0, 0, 0.05])
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)
            q = np.clip(pose + rng.normal(scale=0.05, size=pose.shape), hand.lower.numpy(), hand.upper.numpy())
            grasp = [*pos, *quat, *q]
            pre = [*(pos + 0.02 * d), *quat, *np.clip(q - 0.2, hand.lower.numpy(), hand.upper.numpy())]
            sq = [*pos, *quat, *np.clip(q + 0.1, hand.lower.numpy(), hand.upper.numpy())]
            part = "handle" if (obj.startswith("mug") and kind == 0) else "body"
            fingers = ["thumb", "index"] if kind == 0 else ["thumb", "index", "middle", "ring"]
            gid = f"{obj}|t{kind}|b000/{i}"
            ok = bool(held(i)) if held else i != per_object - 1
            grasps.append({"grasp_id": gid, "unit": f"{obj}|u", "hand": hand_name, "object": obj,
                           "object_category": obj.split("_")[0], "object_scale": 1.0, "pregrasp_qpos": pre,
                           "grasp_qpos": grasp, "squeeze_qpos": sq, "feix_id": 9 if kind == 0 else 1,
                           "feix_name": "palmar pinch" if kind == 0 else "large diameter", "coarse": "",
                           "opposition": "pad" if kind == 0 else "palm", "intended_fingers": fingers,
                           "intended_links": [], "intended_part": part, "intended_affordance": "",
                           "contact_links": [], "contact_fingers": fingers, "palm_contact": kind == 1,
                           "part_contact_counts": "{}", "affordance_vote": part, "fingers_match": True,
                           "affordance_match": True,
                           "energies": json.dumps(energies(i, ok)) if energies else "{}", "max_penetration_m": 0.001,
                           "method": "test", "seed": 0})
            val.append({"grasp_id": gid, "protocol": "fc", "sim": "mujoco", "success": ok,
                        "prefilter_passed": True})
            o = obj.split("_")[0]
            rsn.append({"grasp_id": gid, "backend": "test", "model": "", "agents": "", "coarse": "precision"
                        if kind == 0 else "power", "feix_id": 9 if kind == 0 else 1,
                        "feix_name": "palmar pinch" if kind == 0 else "large diameter",
                        "contact_fingers": fingers, "contact_links": [], "palm_contact": kind == 1, "flexion": [],
                        "affordance": "HandleGrasp" if part == "handle" else "WrapGrasp", "part": part,
                        "human_like": True, "descriptions": [t.format(o=o, p=part) for t in DESCRIPTIONS[kind]],
                        "latency_s": 0.0, "error": None})
        unit = f"{obj}|u"
        store.write_unit("grasps", unit, grasps, schema=grasp_schema())
        vs = validation_schema("fc")
        store.write_unit("validation.mujoco.fc", unit, [{k: r.get(k) for k in vs.names} for r in val], schema=vs)
        if reasoning:
            store.write_unit("reasoning", unit, rsn)
    return store


def run_cli(*args):
    """``omnidex ARGS`` in-process (typer's runner); arguments stringified."""
    from typer.testing import CliRunner

    from omnidex_core.cli.main import app

    return CliRunner().invoke(app, [str(a) for a in args])


def one_line_error(res, *needles):
    """The run failed with exit status 2 and one line ``error: ...`` that contains every needle."""
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), res.output
    for n in needles:
        assert n in lines[0], (n, lines[0])
