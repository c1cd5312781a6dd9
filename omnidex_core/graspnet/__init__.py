"""GraspNet (the paper's OmniDexGraspNet): grasps from a partial point cloud and a language instruction.

    encoders.py   PointCloudEncoder / TextEncoder interfaces (implementations: ``encoders`` plugins)
    pose.py       PoseCodec: the normalised pose vector of a hand (translation, 6-D rotation, scaled joints)
    model.py      GraspDiffusion: diffusion transformer, cross-attention to point and text tokens
    data.py       training rows from DataGen datasets + the Reasoner's descriptions + partial point clouds
    train.py      training with EMA, checkpoints and exact resume
    infer.py      sampling, realised semantics, validation
    refine.py     refinement: DataGen's optimiser and states from the samples
    critic.py     GraspCritic: which refined grasps hold, learned from DataGen's validated and failed grasps
    evaluate.py   GSR / ACC_FC / ACC_GT / ACC_FA / penetration / diversity and the baselines

Heavy modules (torch, diffusers, sentence-transformers) load on first use.
"""

from __future__ import annotations

__all__ = ["PointCloudEncoder", "TextEncoder", "TextEncoding", "PoseCodec", "GraspDiffusion", "ModelConfig",
           "default_checkpoint", "REFINE_STEPS", "LOSS_WEIGHTS", "CANDIDATES", "GUIDANCE", "SAMPLER_STEPS"]

#: DataGen optimiser steps from a sample (``--refine``): twice DataGen's own 300, as the samples start farther
#: from a grasp than its sampler's poses (on 240 held-out trials, a model trained with the uniform loss: GSR 0.45
#: at 300 steps, 0.55 at 600; docs/graspnet.md)
REFINE_STEPS = 600

#: Weights of the pose slices in the training loss (``ModelConfig.loss_weights``, 1 for the slices not named):
#: what refinement keeps of a sample is its wrist pose and joints, the squeeze and pregrasp it derives anew. On
#: 240 held-out trials these weights took GSR from 0.55 (uniform) to 0.71, ACC_FC from 0.79 to 0.87 (twice them:
#: 0.69 / 0.83; docs/graspnet.md)
LOSS_WEIGHTS = {"translation": 10.0, "rotation": 4.0, "joints": 2.0}

#: Candidates per returned grasp (``--candidates``): ``k * n`` samples are refined and the ``n`` the grasp critic
#: (``critic.py``) rates likeliest to hold are kept
CANDIDATES = 4

#: Denoising steps of the sampler (``--steps``; DDIM or DPM-Solver++)
SAMPLER_STEPS = 10

#: Classifier-free guidance w (``--guidance``): the prediction is ``out_u + (1 + w) (out_c - out_u)``. Stronger
#: guidance pushes the samples past the instruction's grasps: the shipped LEAP model's refined samples held 0.74 at
#: w = 1 against 0.68 at 2 on the 40 test rows the reported evaluation leaves out (``graspnet eval --rows 40
#: --skip-rows 60 --seed 1 --n 8 --candidates 1``, 320 trials; docs/graspnet.md)
GUIDANCE = 1.0

_LAZY = {"PointCloudEncoder": ".encoders", "TextEncoder": ".encoders", "TextEncoding": ".encoders",
         "PoseCodec": ".pose", "GraspDiffusion": ".model", "ModelConfig": ".model"}


def default_checkpoint(hand: str):
    """The checkpoint shipped in the package for ``hand`` (may not exist)."""
    from pathlib import Path

    return Path(__file__).parent / "checkpoints" / f"{hand}.pt"


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
