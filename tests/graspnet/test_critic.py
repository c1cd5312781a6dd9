"""The grasp critic (graspnet.critic): features, learning from a dataset's held and failed grasps, its file,
ranking refined samples (infer.refine_ranked), and its CLI with bad input as one line and exit status 2."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from omnidex_core.errors import CheckpointError, GraspNetError
from omnidex_core.graspnet.critic import (FEATURES, TERMS, default_critic, features, load_critic, save_critic,
                                          train_critic)

from graspnet_scenes import one_line_error, run_cli, write_dataset


def _energies(i: int, held: bool) -> dict:
    # the held grasps end aligned to their targets with a small wrench residual, the failed ones do not
    rng = np.random.default_rng(i)
    return {"align": float(rng.uniform(1e-4, 2e-3) if held else rng.uniform(0.02, 0.08)),
            "wrench": float(rng.uniform(0.0, 0.05) if held else rng.uniform(0.3, 0.9)),
            "pen": float(rng.uniform(0, 1e-3)), "touch": 0.01}


@pytest.fixture(scope="module")
def learnable(tmp_path_factory):
    return write_dataset(tmp_path_factory.mktemp("critic") / "ds", reasoning=False, per_object=16,
                         held=lambda i: (i // 2) % 2 == 0, energies=_energies).root  # both kinds hold and fail


def _feats(align: float, wrench: float) -> np.ndarray:
    # the other features as the learnable set's pinches have them
    return features({"align": [align], "wrench": [wrench], "pen": [5e-4], "touch": [0.01]}, [2], [[]],
                    [["thumb", "index"]], [False], [0.001], np.zeros((1, 16)), np.full((1, 16), 0.1))


def test_features_read_missing_and_nan_terms_as_zero():
    x = features({"align": [0.01, np.nan]}, [2, 4], [["a"], []], [["thumb"], []], [True, False], [0.002, np.nan],
                 np.zeros((2, 16)), np.ones((2, 16)))
    assert x.shape == (2, len(FEATURES)) and np.isfinite(x).all()
    col = dict(zip(FEATURES, x.T))
    assert col["log_align"][1] == col["log_wrench"][0] == pytest.approx(np.log(1e-4))  # NaN and absent: 0
    assert col["active_fingers"].tolist() == [2, 4] and col["contact_links"].tolist() == [1, 0]
    assert col["palm_contact"].tolist() == [1, 0] and col["penetration_mm"].tolist() == pytest.approx([2, 0])
    assert col["squeeze_rad"].tolist() == pytest.approx([4, 4])
    assert len(TERMS) + 6 == len(FEATURES)


def test_the_critic_learns_which_grasps_hold(learnable, tmp_path):
    critic, info = train_critic([learnable], "leap", epochs=200)
    assert info["examples"] == 48 and info["held"] == pytest.approx(0.5)
    assert info["cv_folds"] == 3 and info["cv_auc"] > 0.9  # on objects it was not trained on
    assert info["cv_within_unit_auc"] > 0.9
    good, bad = critic.prob(_feats(1e-3, 0.02))[0], critic.prob(_feats(0.05, 0.6))[0]
    assert good > 0.7 > 0.3 > bad
    path = tmp_path / "c.pt"
    save_critic(path, critic, info)
    again, info2 = load_critic(path, hand="leap")
    assert info2["examples"] == 48
    x = np.concatenate([_feats(1e-3, 0.02), _feats(0.05, 0.6)])
    assert np.allclose(again.prob(x), critic.prob(x))


def test_critic_files_are_checked(tmp_path, learnable):
    critic, info = train_critic([learnable], "leap", epochs=1, folds=1)
    assert info["cv_auc"] is None and info["cv_folds"] == 0
    path = tmp_path / "c.pt"
    save_critic(path, critic, info)
    with pytest.raises(CheckpointError, match="'leap', not 'dlr_hit2'"):
        load_critic(path, hand="dlr_hit2")
    bad = tmp_path / "x.pt"
    torch.save({"format": "something"}, bad)
    with pytest.raises(CheckpointError, match="not an OmniDex grasp critic"):
        load_critic(bad)
    with pytest.raises(CheckpointError, match="no such critic"):
        load_critic(tmp_path / "missing.pt")


def test_training_needs_validated_grasps_of_the_hand(learnable, tmp_path):
    with pytest.raises(GraspNetError, match="not 'dlr_hit2'"):
        train_critic([learnable], "dlr_hit2", epochs=1)
    from omnidex_core.dataset import DatasetStore

    empty = DatasetStore.create(tmp_path / "empty", seed=0, params={}).root
    with pytest.raises(GraspNetError, match="no grasps table"):
        train_critic([empty], "leap", epochs=1)


def test_the_shipped_critic_loads_for_leap():
    critic, info = load_critic(default_critic("leap"), hand="leap")
    assert info["examples"] >= 10000 and len(info["objects"]) >= 20
    assert info["cv_within_unit_auc"] > 0.6  # ranks a unit's grasps better than chance on unseen objects


def test_refine_ranked_keeps_the_critics_best(learnable):
    from omnidex_core.graspnet.infer import critic_scores, refine_ranked
    from omnidex_core.graspnet.pose import DecodedGrasps
    from omnidex_core.graspnet.refine import optimise_with_energies
    from omnidex_core.datagen.initial import sample_starts
    from omnidex_core.hands.rotation import rotmat_to_quat_wxyz
    from omnidex_core.plugins import registry

    torch.set_num_threads(1)
    hand = registry().create("hands", "leap")
    asset = registry().create("objects", "builtin").load("cup_000")
    _, _, init = sample_starts(hand, asset, 1, 4, np.random.default_rng(1), part="body")
    q = torch.cat([init.wrist_pos, rotmat_to_quat_wxyz(init.wrist_rot), init.q], 1).double()
    raw = DecodedGrasps(q.clone(), q.clone(), q.clone())
    critic, _ = load_critic(default_critic("leap"))
    text = "wrap the cup's body in a power Large Diameter grasp"
    kept, p = refine_ranked(hand, raw, asset=asset, critic=critic, keep=2, text=text, steps=20, seed=3)
    assert kept.grasp.shape == (2, 7 + 16) and p.shape == (2,) and p[0] >= p[1]
    everything, energies, active = optimise_with_energies(hand, asset, raw, grasp_type="large diameter",
                                                          part="body", steps=20, seed=3)
    assert set(energies) >= {"align", "wrench"} and (active > 0).all()
    all_p = critic_scores(hand, asset, everything, energies, active, critic)
    best = np.argsort(-all_p)[:2]
    assert np.allclose(p, all_p[best]) and torch.allclose(kept.grasp, everything.grasp[best])
    with pytest.raises(GraspNetError, match="--refine"):
        refine_ranked(hand, raw, asset=asset, critic=critic, keep=2, text=text, steps=0)



def test_critic_cli(learnable, tmp_path):
    out = tmp_path / "c.pt"
    res = run_cli("graspnet", "critic", learnable, "--hand", "leap", "--out", out, "--epochs", 5, "--json")
    assert res.exit_code == 0, res.output
    assert load_critic(out, hand="leap")[1]["examples"] == 48
    one_line_error(run_cli("graspnet", "critic", tmp_path / "nope", "--hand", "leap", "--out", tmp_path / "d.pt"),
                   "nope")
    one_line_error(run_cli("graspnet", "critic", learnable, "--hand", "robotiq_9000", "--out", tmp_path / "d.pt"),
                   "robotiq_9000")
    one_line_error(run_cli("graspnet", "critic", learnable, "--hand", "leap", "--out", tmp_path / "d.txt"), "--out")
    assert not (tmp_path / "d.pt").exists()


def test_candidates_need_a_surface_and_refinement(tmp_path, tiny_checkpoint):
    p = tmp_path / "c.ply"
    pts = np.random.default_rng(0).normal(scale=0.03, size=(50, 3))
    p.write_text("ply\nformat ascii 1.0\nelement vertex 50\nproperty float x\nproperty float y\nproperty float z\n"
                 "end_header\n" + "".join(f"{x} {y} {z}\n" for x, y, z in pts))
    text = "pinch the mug's handle with thumb and index finger"
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", p, "--text", text,
                           "--candidates", 2), "--candidates")
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--object", "mug_000", "--text", text,
                           "--candidates", 2, "--refine", 0), "--candidates")
