"""graspnet data (rows, splits, clouds, a missing reasoning table) and training (log, EMA checkpoint, exact
resume after a kill)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.graspnet.data import load_data
from omnidex_core.graspnet.train import TrainConfig, load_checkpoint, log_path, state_path, train

from graspnet_scenes import OBJECTS, TINY_MODEL, write_dataset


def test_data_rows_splits_and_clouds(tiny_data):
    data = load_data(tiny_data)
    g = data.grasps
    # only validated grasps (the last of each object failed) with descriptions
    assert len(g) == 5 * len(OBJECTS)
    assert set(g.loc[g["object"] == "cup_000", "split"]) == {"test"}
    assert set(g.loc[g["object"] != "cup_000", "split"]) <= {"train", "val"}
    assert data.meta["objects"]["test"] == ["cup_000"] and "cup_000" not in data.meta["objects"]["train"]
    # split by instruction: the last description of every grasp is held out of training
    for ins, held in zip(g["instructions"], g["heldout_instructions"]):
        assert len(ins) == 2 and len(held) == 1 and held[0] not in ins
    # labels from the reasoning table
    mug = g[(g["object"] == "mug_000") & (g["feix_id"] == 9)].iloc[0]
    assert mug["part"] == "handle" and list(mug["contact_fingers"]) == ["thumb", "index"] and mug["n_fingers"] == 2
    for obj in OBJECTS:
        c = data.clouds[obj]
        assert c.shape == (2, 128, 3) and np.isfinite(c).all()
        assert not np.allclose(c[0], c[1])  # different random cameras
        assert np.abs(c).max() < 0.5  # object frame, metres


def test_data_opens_each_source_dataset_once(tmp_path, tiny_dataset, tiny_data, monkeypatch):
    from omnidex_core.dataset import DatasetStore
    from omnidex_core.graspnet.data import DataParams, build_data

    opened = []
    real = DatasetStore.open.__func__
    monkeypatch.setattr(DatasetStore, "open", classmethod(lambda cls, root: (opened.append(str(root)),
                                                                             real(cls, root))[1]))
    build_data([tiny_dataset], tmp_path / "d", DataParams(test_objects=("cup_000",), clouds=2, n_points=128,
                                                         val_fraction=0.2))
    assert opened == [str(tiny_dataset)]  # checked, read and its objects loaded through one store
    a, b = load_data(tmp_path / "d"), load_data(tiny_data)
    assert a.grasps.equals(b.grasps) and a.clouds.keys() == b.clouds.keys()
    assert all(np.array_equal(a.clouds[k], b.clouds[k]) for k in a.clouds)


def _batch_row_by_row(data, df, idx, codec, g, instructions, n_points):
    """What ``batch_tensors`` gives, read one row at a time (its draws in the order of ``idx``)."""
    pts, texts, poses = [], [], []
    for i in idx:
        row = df.iloc[int(i)]
        cl = data.clouds[row["object"]]
        c = cl[int(torch.randint(len(cl), (1,), generator=g))]
        if n_points is not None and n_points < len(c):
            c = c[torch.randperm(len(c), generator=g)[:n_points].numpy()]
        pts.append(c)
        ins = list(row[instructions]) or list(row["instructions"])
        texts.append(ins[int(torch.randint(len(ins), (1,), generator=g))])
        poses.append([np.asarray(row[k], np.float64) for k in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos")])
    points = torch.as_tensor(np.stack(pts), dtype=torch.float32)
    centre = points.mean(1)
    pre, gr, sq = (torch.as_tensor(np.stack([p[k] for p in poses])) for k in range(3))
    return codec.encode(pre, gr, sq, centre.double()).float(), points - centre[:, None], texts


@pytest.mark.parametrize("instructions, n_points", [("instructions", None), ("heldout_instructions", 64)])
def test_batch_tensors_are_the_rows_read_one_by_one(tiny_data, instructions, n_points):
    from omnidex_core.graspnet.pose import PoseCodec
    from omnidex_core.graspnet.train import batch_tensors
    from omnidex_core.plugins import registry

    data = load_data(tiny_data)
    df = data.split("train")
    codec = PoseCodec(registry().create("hands", "leap"))
    idx = np.random.default_rng(1).integers(0, len(df), 9)  # repeats included
    got = batch_tensors(data, df, idx, codec, torch.Generator().manual_seed(4), instructions, n_points)
    want = _batch_row_by_row(data, df, idx, codec, torch.Generator().manual_seed(4), instructions, n_points)
    assert torch.equal(got[0], want[0]) and torch.equal(got[1], want[1]) and got[2] == want[2]
    assert got[1].shape == (9, n_points or 128, 3)


def test_data_without_reasoning_says_so(tmp_path):
    ds = write_dataset(tmp_path / "ds", reasoning=False).root
    res = CliRunner().invoke(app, ["graspnet", "data", str(ds), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2
    assert f"run omnidex reason run {ds} first" in res.output and len(res.output.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "grasps.parquet").exists()


def test_data_unknown_test_object(tmp_path, tiny_dataset):
    res = CliRunner().invoke(app, ["graspnet", "data", str(tiny_dataset), "--out", str(tmp_path / "o"),
                                   "--test-objects", "teapot_009"])
    assert res.exit_code == 2 and "--test-objects" in res.output and "teapot_009" in res.output


def test_checkpoint_without_loss_weights_reads_as_uniform(tiny_checkpoint, tmp_path):
    """A checkpoint written before the loss weights existed was trained with the uniform loss and says so."""
    ck = torch.load(tiny_checkpoint, map_location="cpu", weights_only=False)
    assert ck["model_config"]["loss_weights"]  # new trainings weigh the slices (graspnet.LOSS_WEIGHTS)
    del ck["model_config"]["loss_weights"]
    torch.save(ck, tmp_path / "old.pt")
    model, _, _ = load_checkpoint(tmp_path / "old.pt", hand="leap")
    assert model.cfg.loss_weights == {} and model.cfg.weight_vector() is None


def test_training_log_and_checkpoint(tiny_checkpoint):
    model, codec, info = load_checkpoint(tiny_checkpoint, hand="leap")
    assert codec.dim == model.cfg.pose_dim == 60 and info["epochs"] == 2
    rows = [json.loads(line) for line in log_path(tiny_checkpoint).read_text().splitlines()]
    assert [r["epoch"] for r in rows] == [1, 2]
    for r in rows:
        for k in ("train_loss", "val_loss", "instruction_loss", "test_loss"):
            assert r[k] is not None and np.isfinite(r[k])
    assert tiny_checkpoint.stat().st_size < 30e6


def test_resume_after_kill_equals_uninterrupted(tmp_path, tiny_data):
    cfg = TrainConfig(epochs=3, batch=3, eval_batches=1, seed=3)
    a = tmp_path / "a.pt"
    train(tiny_data, "leap", a, cfg, TINY_MODEL)
    b = tmp_path / "b.pt"
    per_epoch = -(-len(load_data(tiny_data).split("train")) // cfg.batch)
    assert per_epoch >= 2
    with pytest.raises(KeyboardInterrupt):  # killed in the middle of the second epoch
        train(tiny_data, "leap", b, cfg, TINY_MODEL, stop_after_steps=per_epoch + 1)
    assert json.loads(log_path(b).read_text().splitlines()[-1])["epoch"] == 1
    train(tiny_data, "leap", b, cfg, TINY_MODEL)
    sa, sb = (torch.load(p, weights_only=False) for p in (a, b))
    assert sa["state_dict"].keys() == sb["state_dict"].keys()
    for k in sa["state_dict"]:
        assert torch.equal(sa["state_dict"][k], sb["state_dict"][k]), k
    assert sa["info"]["log"][-1]["train_loss"] == sb["info"]["log"][-1]["train_loss"]
    sta, stb = (torch.load(state_path(p), weights_only=False) for p in (a, b))
    for k in sta["model"]:
        assert torch.equal(sta["model"][k], stb["model"][k])
    # a different seed, all else equal, trains different weights
    c = tmp_path / "c.pt"
    train(tiny_data, "leap", c, cfg.model_copy(update={"seed": cfg.seed + 1}), TINY_MODEL)
    sc = torch.load(c, weights_only=False)["state_dict"]
    assert any(not torch.equal(sc[k], sa["state_dict"][k]) for k in sc if sc[k].is_floating_point())


def test_a_finished_run_extends_with_more_epochs(tmp_path, tiny_data):
    """The rebuild recipe of the shipped model: the same command with a larger --epochs continues from CKPT.state
    (the first epochs and their log kept, the new ones trained on from the saved weights)."""
    cfg = TrainConfig(epochs=1, batch=3, eval_batches=1, seed=3)
    out = tmp_path / "x.pt"
    first = train(tiny_data, "leap", out, cfg, TINY_MODEL)
    w1 = torch.load(out, weights_only=False)["state_dict"]
    longer = train(tiny_data, "leap", out, cfg.model_copy(update={"epochs": 2}), TINY_MODEL)
    assert longer["epochs"] == 2 and [e["epoch"] for e in longer["log"]] == [1, 2]
    assert longer["log"][0] == first["log"][0]
    w2 = torch.load(out, weights_only=False)["state_dict"]
    assert any(not torch.equal(w1[k], w2[k]) for k in w1 if w1[k].is_floating_point())
    assert [json.loads(line)["epoch"] for line in log_path(out).read_text().splitlines()] == [1, 2]
