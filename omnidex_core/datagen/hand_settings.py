"""A job's settings for one hand: the job's values over the hand annotation's ``datagen`` hints over the defaults.

Each hand may tune DataGen in its annotation (``datagen: {weights, weights_by_opposition, states}``,
``hands.annotation.DataGenHints``); :func:`optim_config` and :func:`states_config` resolve what a unit of that hand
runs with, and a hint the settings models reject is an error naming the hand and the field.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from .configuration import DataGenError
from .settings import EnergyWeights, OptimConfig, StatesConfig

__all__ = ["optim_config", "states_config"]


def _check_hint(hand, where: str, model: type, values: dict[str, Any]) -> None:
    """A hand annotation's ``datagen.<where>`` values checked by ``model``; what it rejects is an error naming the
    hand and the field."""
    try:
        model(**values)
    except ValidationError as e:
        why = "; ".join(f"{'.'.join(map(str, err['loc']))}: {err['msg']}" for err in e.errors())
        raise DataGenError(f"hand {hand.name!r}: annotation datagen.{where}: {why}") from None


def optim_config(settings: dict[str, Any], hand) -> OptimConfig:
    """The optimiser's settings for ``hand``: the job's ``settings`` (GenerateConfig.optim) over the hand
    annotation's ``datagen`` hints over the defaults. Per opposition the order is defaults < hand ``weights`` < hand
    ``weights_by_opposition`` < job ``weights`` < job ``weights_by_opposition``: a weight the job names replaces the
    hand's in every opposition. Weights that EnergyWeights rejects (an unknown name, a negative value) are an error
    naming the hand."""
    hints = hand.annotation.datagen
    hinted = dict(hints.weights)
    for where, w in [("weights", hinted)] + [(f"weights_by_opposition.{o}", dict(v))
                                             for o, v in hints.weights_by_opposition.items()]:
        _check_hint(hand, where, EnergyWeights, w)
    if not hinted and not hints.weights_by_opposition:
        return OptimConfig(**settings)
    job = settings.get("weights") or {}
    job = job.model_dump(exclude_unset=True) if isinstance(job, EnergyWeights) else dict(job)
    job_opp = dict(settings.get("weights_by_opposition") or {})
    by_opp = {o: {k: x for k, x in v.items() if k not in job} for o, v in hints.weights_by_opposition.items()}
    for o, v in job_opp.items():
        by_opp[o] = {**by_opp.get(o, {}), **dict(v)}
    return OptimConfig(**{**settings, "weights": {**hinted, **job},
                          "weights_by_opposition": {o: v for o, v in by_opp.items() if v}})


def states_config(settings: dict[str, Any], hand) -> StatesConfig:
    """The pregrasp / squeeze settings for ``hand``: the job's ``settings`` (GenerateConfig.states) over the hand
    annotation's ``datagen.states`` over the defaults. ``squeeze_force_by_opposition`` entries merge per
    opposition, and a ``squeeze_force`` the job sets replaces the hand's per-opposition ones (as for the energy
    weights, ``optim_config``). Settings that StatesConfig rejects are an error naming the hand."""
    hinted = dict(hand.annotation.datagen.states)
    _check_hint(hand, "states", StatesConfig, hinted)
    key = "squeeze_force_by_opposition"
    by_opp = {} if "squeeze_force" in settings else dict(hinted.get(key) or {})
    by_opp.update(settings.get(key) or {})
    return StatesConfig(**{**hinted, **settings, key: by_opp})
