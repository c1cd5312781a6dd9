"""``omnidex validate`` on a small dataset: results land in the dataset, re-runs resume, summaries compare sims."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.dataset import DatasetStore, validation_table
from omnidex_core.sim.validate import cohen_kappa

pytest.importorskip("mujoco")
runner = CliRunner()


def test_validate_writes_results_and_resumes(dataset):
    result = runner.invoke(app, ["validate", str(dataset.root), "--sim", "mujoco", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["validated_grasps"] == 3
    fc = data["protocols"]["fc"]["sims"]["mujoco"]
    assert (fc["validated"], fc["success"]) == (3, 2)
    table = dataset.read(validation_table("mujoco", "fc")).to_pydict()
    verdict = dict(zip(table["grasp_id"], table["success"]))
    assert verdict == {"u0/0": True, "u0/1": False, "u1/0": True}
    again = json.loads(runner.invoke(app, ["validate", str(dataset.root), "--json"]).stdout)
    assert again["validated_grasps"] == 0 and again["skipped_units"] == 2
    info = dataset.info()["tables"][validation_table("mujoco", "fc")]
    assert info["complete"] is True and info["rows"] == 3


def test_validate_in_worker_processes(dataset):
    result = runner.invoke(app, ["validate", str(dataset.root), "--workers", "2", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["validated_grasps"] == 3


def test_validate_errors_are_one_line(tmp_path, dataset):
    bad = runner.invoke(app, ["validate", str(dataset.root), "--protocol", "wobble"])
    assert bad.exit_code == 2 and "unknown validation protocol 'wobble'; available: fc, gravity6" in bad.stderr
    nosim = runner.invoke(app, ["validate", str(dataset.root), "--sim", "gazebo"])
    assert nosim.exit_code == 2 and "unknown simulator 'gazebo'" in nosim.stderr
    empty = DatasetStore.create(tmp_path / "empty")
    assert "no grasps to validate" in runner.invoke(app, ["validate", str(empty.root)]).stderr


def test_cohen_kappa_known_values():
    a = np.array([1, 1, 0, 0, 1, 0], bool)
    assert cohen_kappa(a, a) == 1.0
    assert cohen_kappa(a, ~a) == -1.0
    b = np.array([1, 0, 0, 0, 1, 0], bool)  # po = 5/6, pe = 0.5*(1/3)+0.5*(2/3) = 0.5 -> kappa = 2/3
    assert abs(cohen_kappa(a, b) - 2 / 3) < 1e-12


def test_summary_splits_disagreements_by_which_simulator_holds(tmp_path):
    from omnidex_core.sim.validate import validation_summary

    store = DatasetStore.create(tmp_path / "agree")
    a = [True, True, True, False, False, True]
    b = [True, False, False, True, False, True]
    for sim, verdicts in (("mujoco", a), ("sapien", b)):
        store.write_unit(validation_table(sim, "fc"), "u0",
                         [{"grasp_id": f"g{i}", "success": v} for i, v in enumerate(verdicts)])
    (pair,) = validation_summary(store.root)["fc"]["agreement"]
    assert (pair["a"], pair["b"], pair["n"]) == ("mujoco", "sapien", 6)
    assert pair["agreement"] == 0.5 and pair["n_disagreements"] == 3
    assert (pair["only_a_holds"], pair["only_b_holds"]) == (2, 1)
    assert pair["disagreements"] == ["g1", "g2", "g3"]
