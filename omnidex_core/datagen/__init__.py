"""DataGen: taxonomy-, contact- and affordance-aware grasp synthesis (the paper's DataGen stage).

The public API, importable from here (``from omnidex_core.datagen import GenerateConfig, run_generate``):

* settings (:mod:`.settings`, light: pydantic only) -- :class:`GenerateConfig` and the stages' settings models;
* a job (:mod:`.pipeline`) -- :func:`run_generate`, :func:`plan_units`, :func:`generate_unit`, :class:`WorkUnit`;
* the stages -- :func:`f_config` (configuration), :func:`sample_starts` (AC-Sampler + Tax-DFCSampler),
  :func:`optimise` / :func:`optimise_many` (the semantic optimiser), :func:`derive_states` (pregrasp / squeeze),
  :func:`realised_semantics` / :func:`contact_map` (what a grasp touches);
* their data (:mod:`.types`) -- :class:`GraspConfiguration`, :class:`InitialPoses`, :class:`OptimResult`, ...;
* metrics (:mod:`.metrics`) -- :func:`dataset_metrics`, :func:`metrics_for_dataset`, :func:`load_dataset_tables`.

Names resolve on first use (PEP 562), so importing the package or its settings loads neither torch nor the
meshes; the submodules stay importable as before.
"""

from __future__ import annotations

import importlib
from typing import Any

#: public name -> the submodule that defines it
_EXPORTS: dict[str, str] = {
    **{n: "settings" for n in ("GenerateConfig", "METHODS", "Method", "PART_PLANS", "PartPlan", "EnergyWeights",
                               "OptimConfig", "StatesConfig", "ContactSamplerConfig", "InitialSamplerConfig",
                               "DexGraspNetWeights", "BaselineConfig", "MetricsConfig")},
    **{n: "pipeline" for n in ("run_generate", "plan_units", "generate_unit", "generate_units", "unit_seed",
                               "unit_key", "WorkUnit", "UnitResult", "GenerateRun", "FAILURES_TABLE",
                               "optim_config", "states_config")},
    **{n: "types" for n in ("GraspConfiguration", "PrimaryContacts", "InitialPoses", "OptimResult", "GraspBatch",
                            "RealisedSemantics")},
    **{n: "configuration" for n in ("DataGenError", "NoSuitablePartError", "f_config", "feasible_parts")},
    "sample_primary_contacts": "contacts", "NoContactsError": "contacts",
    "sample_starts": "initial", "sample_initial_poses": "initial", "NoInitialPosesError": "initial",
    "optimise": "optimize", "optimise_many": "optimize", "object_geometry": "optimize",
    "derive_states": "states",
    "realised_semantics": "semantics", "contact_map": "semantics", "intent_realised": "semantics",
    "run_baseline": "baseline",
    **{n: "metrics" for n in ("DatasetMetrics", "dataset_metrics", "metrics_for_dataset", "load_dataset_tables",
                              "DatasetTables", "format_table", "DATASET_COLUMNS")},
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value  # resolved once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
