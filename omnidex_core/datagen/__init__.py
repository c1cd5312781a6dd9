"""DataGen: taxonomy-, contact- and affordance-aware grasp synthesis (the paper's DataGen stage).

The public API, importable from here (``from omnidex_core.datagen import GenerateConfig, run_generate``):

* settings (:mod:`.settings`, light: pydantic only) -- :class:`GenerateConfig` and the stages' settings models;
* a job -- :func:`run_generate` (:mod:`.pipeline`, the driver), its work units (:mod:`.units`: :class:`WorkUnit`,
  :func:`plan_units`, :func:`unit_seed`), a worker's share (:mod:`.worker`: :func:`generate_units`) and the job's
  settings for one hand (:mod:`.hand_settings`: :func:`optim_config`, :func:`states_config`);
* the stages -- :func:`f_config` (configuration), :func:`sample_starts` (AC-Sampler + Tax-DFCSampler),
  :func:`optimise` / :func:`optimise_many` (the semantic optimiser), :func:`derive_states` (pregrasp / squeeze),
  :func:`realised_semantics` / :func:`contact_map` (what a grasp touches);
* their data (:mod:`.types`) -- :class:`GraspConfiguration`, :class:`InitialPoses`, :class:`OptimResult`, ...;
* metrics -- the dataset table (:mod:`.metrics`: :func:`dataset_metrics`, :func:`metrics_for_dataset`), built from
  the distribution metrics (:mod:`.diversity`: KL, pose STD, AHD, PCA) and the success tables (:mod:`.success`:
  :func:`quality_rates`, :func:`breakdown`), formatted by :mod:`.report`.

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
    **{n: "units" for n in ("WorkUnit", "unit_key", "unit_seed", "plan_units", "balance_parts")},
    **{n: "worker" for n in ("UnitResult", "generate_unit", "generate_units")},
    **{n: "pipeline" for n in ("run_generate", "GenerateRun", "FAILURES_TABLE")},
    "optim_config": "hand_settings", "states_config": "hand_settings",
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
                              "DatasetTables", "contact_maps_from_grasps")},
    **{n: "diversity" for n in ("kl_from_uniform", "type_distribution", "pose_std", "average_hausdorff", "ahd_score",
                                "affordance_kl", "pca_diversity", "qpos_features")},
    **{n: "success" for n in ("quality_rates", "breakdown", "GroupMetrics", "BREAKDOWNS")},
    **{n: "report" for n in ("format_table", "format_breakdown", "markdown_table", "METRIC_COLUMNS",
                             "DATASET_COLUMNS")},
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
