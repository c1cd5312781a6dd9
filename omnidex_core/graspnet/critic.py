"""GraspCritic: how likely a refined grasp is to hold, from what DataGen's optimiser and semantics say of it.

    omnidex graspnet critic DATASET... --hand leap --out CRITIC [--epochs 60] [--seed 0]

A network sample refined by DataGen's optimiser (``refine.optimise_from``) ends with the same energy terms a
DataGen grasp ends with (alignment to its targets, touch, normals, DFC, the wrench residual, penetration both ways,
self-penetration, limits, the part vote) and the same realised semantics (contact links and fingers, palm contact,
depth). Every grasp DataGen planned, held or not, is a labelled example of those features against the simulator's
verdict (``validation.<sim>.fc``), so a small classifier learns from the datasets the project already has which
refined grasps hold. Sampling more candidates than asked for and keeping the critic's best
(``infer.refine_ranked``) then trades refinement time for success rate; the simulator is never consulted.

Features (``FEATURES``): ``log(1e-4 + e)`` of each energy term in ``TERMS`` (a term switched off reads 0), the
configuration's active-finger count, the counts of contact links and fingers, palm contact, the deepest
penetration (mm) and the squeeze's joint offset from the grasp (rad). The model: standardised features, a
two-layer MLP, one logit. Training reports, by a 5-fold split by object, the AUC over all grasps and the mean AUC
within a unit (one object and grasp type: the ranking the critic is used for).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from ..errors import CheckpointError, GraspNetError
from ..stats import auc

__all__ = ["TERMS", "FEATURES", "CRITIC_FORMAT", "GraspCritic", "features", "dataset_examples", "train_critic",
           "save_critic", "load_critic", "default_critic"]

CRITIC_FORMAT = "omnidex-graspnet-critic"

#: DataGen's final energy terms the critic reads (``datagen.optimize.optimise``'s ``energies``; the terms a hand's
#: settings switch off, or a type leaves out, are absent and read 0)
TERMS = ("align", "dfc", "joints", "normal", "pen", "pen_depth", "pen_obj", "pen_obj_depth", "spen", "touch", "vote",
         "wrench")
FEATURES = (*(f"log_{t}" for t in TERMS), "active_fingers", "contact_links", "contact_fingers", "palm_contact",
            "penetration_mm", "squeeze_rad")


def features(energies: Mapping[str, Any], active_fingers: Sequence[int], contact_links: Sequence[Sequence[str]],
             contact_fingers: Sequence[Sequence[str]], palm_contact: Sequence[bool], penetration_m: Sequence[float],
             grasp_q: np.ndarray, squeeze_q: np.ndarray) -> np.ndarray:
    """The (B, len(FEATURES)) feature matrix of B grasps: ``energies`` term -> (B,) values (missing or NaN
    read 0), the per-grasp semantics, and the grasp's and squeeze's joint angles (B, n_dof)."""
    B = len(active_fingers)
    cols = []
    for t in TERMS:
        e = np.asarray(energies[t], np.float64) if t in energies else np.zeros(B)
        e = np.nan_to_num(e, nan=0.0, posinf=1e6).clip(0, None)
        cols.append(np.log(1e-4 + e))
    pen = np.nan_to_num(np.asarray(penetration_m, np.float64), nan=0.0)
    cols += [np.asarray(active_fingers, np.float64), np.array([len(x) for x in contact_links], np.float64),
             np.array([len(x) for x in contact_fingers], np.float64), np.asarray(palm_contact, np.float64),
             1000 * pen, np.linalg.norm(np.asarray(squeeze_q) - np.asarray(grasp_q), axis=1)]
    return np.stack(cols, 1)


class GraspCritic(nn.Module):
    """Standardised features -> MLP -> the logit of "holds" (``prob`` for the probability)."""

    def __init__(self, n_features: int = len(FEATURES), hidden: int = 64):
        super().__init__()
        self.hidden = hidden
        self.register_buffer("mean", torch.zeros(n_features, dtype=torch.float64))
        self.register_buffer("std", torch.ones(n_features, dtype=torch.float64))
        self.net = nn.Sequential(nn.Linear(n_features, hidden), nn.SiLU(), nn.Linear(hidden, hidden), nn.SiLU(),
                                 nn.Linear(hidden, 1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(((x.double() - self.mean) / self.std).float())[:, 0]

    @torch.no_grad()
    def prob(self, x: np.ndarray) -> np.ndarray:
        return torch.sigmoid(self(torch.as_tensor(np.asarray(x, np.float64)))).numpy()


def dataset_examples(datasets: Sequence[str | os.PathLike[str]], hand: str, sim: str = "mujoco"
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Features, labels (held in ``validation.<sim>.fc``), objects and units of every validated grasp of
    ``datasets`` (DataGen datasets of ``hand``); ``GraspNetError`` naming the dataset when one is unusable."""
    from ..dataset import DatasetStore
    from ..errors import DatasetError

    xs, ys, objs, units = [], [], [], []
    vt = f"validation.{sim}.fc"
    for path in datasets:
        try:
            store = DatasetStore.open(path)
        except DatasetError as exc:
            raise GraspNetError(str(exc)) from None
        if "grasps" not in store.tables() or vt not in store.tables():
            raise GraspNetError(f"{path}: no {'grasps' if 'grasps' not in store.tables() else vt} table "
                                f"(generate and validate it first: omnidex generate / omnidex validate)")
        g = store.read("grasps").to_pandas()
        v = store.read(vt, columns=["grasp_id", "success"]).to_pandas()
        other = sorted(set(g["hand"]) - {hand})
        if other:
            raise GraspNetError(f"{path}: grasps of hand {', '.join(other)}, not {hand!r}")
        g = g.merge(v, on="grasp_id")
        if not len(g):
            continue
        energies: dict[str, list[float]] = {t: [] for t in TERMS}
        for text in g["energies"]:
            e = json.loads(text) if isinstance(text, str) and text else {}
            for t in TERMS:
                energies[t].append(float(e.get(t, 0.0)))
        q = lambda col: np.stack([np.asarray(x, np.float64)[7:] for x in g[col]])  # noqa: E731
        xs.append(features(energies, [len(f) for f in g["intended_fingers"]], list(g["contact_links"]),
                           list(g["contact_fingers"]), g["palm_contact"].astype(bool).to_numpy(),
                           g["max_penetration_m"].astype(float).to_numpy(), q("grasp_qpos"), q("squeeze_qpos")))
        ys.append(g["success"].fillna(False).astype(bool).to_numpy())
        objs.append(g["object"].to_numpy(str))
        units.append((str(path) + "|" + g["unit"].astype(str)).to_numpy(str))
    if not xs or not sum(len(y) for y in ys):
        raise GraspNetError(f"{', '.join(map(str, datasets))}: no validated grasps to learn from")
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(objs), np.concatenate(units)


def _fit(x: np.ndarray, y: np.ndarray, *, epochs: int, seed: int, hidden: int = 64, batch: int = 256,
         lr: float = 1e-3, weight_decay: float = 1e-3) -> GraspCritic:
    g = torch.Generator().manual_seed(seed)
    with torch.random.fork_rng(devices=[]):  # seeded initial weights, the caller's global RNG left as it was
        torch.manual_seed(seed)
        critic = GraspCritic(x.shape[1], hidden)
    critic.mean.copy_(torch.as_tensor(x.mean(0)))
    sd = x.std(0)
    critic.std.copy_(torch.as_tensor(np.where(sd > 1e-6, sd, 1.0)))  # a constant feature: not scaled up
    xt, yt = torch.as_tensor(x), torch.as_tensor(y, dtype=torch.float32)
    opt = torch.optim.AdamW(critic.net.parameters(), lr=lr, weight_decay=weight_decay)
    for _ in range(epochs):
        perm = torch.randperm(len(xt), generator=g)
        for i in range(0, len(xt), batch):
            j = perm[i:i + batch]
            loss = nn.functional.binary_cross_entropy_with_logits(critic(xt[j]), yt[j])
            opt.zero_grad()
            loss.backward()
            opt.step()
    return critic.eval()


def _within_auc(score: np.ndarray, y: np.ndarray, groups: np.ndarray) -> float | None:
    vals = [auc(score[groups == u], y[groups == u]) for u in np.unique(groups)]
    vals = [v for v in vals if v is not None]
    return float(np.mean(vals)) if vals else None


def train_critic(datasets: Sequence[str | os.PathLike[str]], hand: str, *, epochs: int = 60, seed: int = 0,
                 sim: str = "mujoco", folds: int = 5,
                 progress: Callable[[int, int], None] | None = None) -> tuple[GraspCritic, dict[str, Any]]:
    """A critic trained on every validated grasp of ``datasets`` and its info: example counts, the held rate,
    and the ``folds``-fold split-by-object AUC (over all grasps, and the mean within a unit); folds need as
    many objects (fewer: no cross-validation)."""
    x, y, objs, units = dataset_examples(datasets, hand, sim)
    names = np.unique(objs)
    folds = min(folds, len(names))
    info: dict[str, Any] = {"hand": hand, "sim": sim, "datasets": [str(p) for p in datasets], "examples": int(len(y)),
                            "held": float(y.mean()), "objects": names.tolist(), "epochs": epochs, "seed": seed,
                            "cv_folds": folds if folds >= 2 else 0, "cv_auc": None, "cv_within_unit_auc": None}
    steps = (folds if folds >= 2 else 0) + 1
    if folds >= 2:
        order = np.random.default_rng(seed).permutation(names)
        fold_of = {o: i % folds for i, o in enumerate(order)}
        f = np.array([fold_of[o] for o in objs])
        score = np.zeros(len(y))
        for k in range(folds):
            critic = _fit(x[f != k], y[f != k], epochs=epochs, seed=seed)
            score[f == k] = critic.prob(x[f == k])
            if progress:
                progress(k + 1, steps)
        info["cv_auc"] = auc(score, y)
        info["cv_within_unit_auc"] = _within_auc(score, y, units)
    critic = _fit(x, y, epochs=epochs, seed=seed)
    if progress:
        progress(steps, steps)
    return critic, info


def save_critic(path: str | os.PathLike[str], critic: GraspCritic, info: Mapping[str, Any]) -> None:
    """``critic`` and its ``info`` (``train_critic``'s) to ``path``, atomically."""
    from .train import save_model_file

    weights = {k: v.detach().cpu() for k, v in critic.state_dict().items()}
    save_model_file({"format": CRITIC_FORMAT, "version": 1, "hand": info["hand"], "features": list(FEATURES),
                     "hidden": critic.hidden, "state_dict": weights, "info": dict(info)}, Path(path))


def load_critic(path: str | os.PathLike[str], hand: str | None = None) -> tuple[GraspCritic, dict[str, Any]]:
    """A critic file's model and info; ``CheckpointError`` if it is not one, was made for other features or
    for a hand other than ``hand``."""
    from .train import read_model_file

    ck = read_model_file(path, CRITIC_FORMAT, "critic", "an OmniDex grasp critic (omnidex graspnet critic)", hand)
    if tuple(ck["features"]) != FEATURES:
        raise CheckpointError(f"{path}: a critic of other features ({', '.join(ck['features'])})")
    critic = GraspCritic(len(FEATURES), int(ck["hidden"]))
    critic.load_state_dict(ck["state_dict"])
    return critic.eval(), dict(ck.get("info", {}))


def default_critic(hand: str) -> Path:
    """The critic shipped in the package for ``hand`` (may not exist)."""
    return Path(__file__).parent / "checkpoints" / f"{hand}_critic.pt"

