"""Session fixtures: a tiny dataset, its GraspNet data and a tiny checkpoint (graspnet_scenes.py)."""

from __future__ import annotations

import pytest
import torch

from graspnet_scenes import TINY_MODEL, write_dataset


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory):
    return write_dataset(tmp_path_factory.mktemp("gn") / "ds").root


@pytest.fixture(scope="session")
def tiny_data(tmp_path_factory, tiny_dataset):
    from omnidex_core.graspnet.data import DataParams, build_data

    out = tmp_path_factory.mktemp("gn") / "data"
    build_data([tiny_dataset], out, DataParams(test_objects=("cup_000",), clouds=2, n_points=128, val_fraction=0.2))
    return out


@pytest.fixture(scope="session")
def tiny_checkpoint(tmp_path_factory, tiny_data):
    from omnidex_core.graspnet.train import TrainConfig, train

    torch.set_num_threads(1)
    ck = tmp_path_factory.mktemp("gn") / "tiny.pt"
    train(tiny_data, "leap", ck, TrainConfig(epochs=2, batch=4, eval_batches=1), TINY_MODEL)
    return ck
