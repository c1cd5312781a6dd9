"""One meaning for scale: an object imported with ``--scale`` is validated at the size it was imported at, not
scaled a second time. The known-good LEAP grasp on the cylinder gets the same verdict whether the cylinder's mesh
was written 1/0.07 times too big and imported with ``--scale 0.07``, or written at its size and imported at 1 (and
on an object stored by an earlier version, which recorded the import's factor as the asset's scale)."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scenes import cylinder
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.dataset import GraspRecord
from omnidex_core.sim.validate import validate_records

pytest.importorskip("mujoco")
runner = CliRunner()
FACTOR = 0.07


def _import(path, name, scale):
    result = runner.invoke(app, ["objects", "import", str(path), "--name", name, "--scale", str(scale), "--mass",
                                 "0.1", "--affordance", "body=WrapGrasp"])
    assert result.exit_code == 0, result.output


def _record(name, asset, states) -> GraspRecord:
    # as DataGen writes it: the object's scale is the record's object_scale
    return GraspRecord(grasp_id=f"u/{name}", unit="u", hand="leap", object=name, object_category=asset.category,
                       object_scale=float(asset.scale), pregrasp_qpos=states.pregrasp.as_qpos().tolist(),
                       grasp_qpos=states.grasp.as_qpos().tolist(), squeeze_qpos=states.squeeze.as_qpos().tolist())


def test_scaled_import_validates_like_the_prescaled_mesh(tmp_path, monkeypatch, power_grasp):
    monkeypatch.setenv("OMNIDEX_OBJECTS", str(tmp_path / "objects"))
    from omnidex_plugins.objects.mesh_dir.source import MeshDirSource

    big = cylinder()
    big.apply_scale(1 / FACTOR)
    big.export(tmp_path / "cylinder_big.obj")
    cylinder().export(tmp_path / "cylinder.obj")
    _import(tmp_path / "cylinder_big.obj", "cyl_scaled", FACTOR)
    _import(tmp_path / "cylinder.obj", "cyl_plain", 1.0)
    src = MeshDirSource(tmp_path / "objects")
    scaled, plain = src.load("cyl_scaled"), src.load("cyl_plain")
    assert np.allclose(scaled.extents, plain.extents, atol=1e-9) and scaled.scale == plain.scale == 1.0
    # an object stored by an earlier version: the same mesh (already at its size) with the factor as its scale
    objects = {"cyl_scaled": scaled, "cyl_plain": plain, "cyl_old": scaled.replace(name="cyl_old", scale=FACTOR)}
    records = [_record(n, a, power_grasp) for n, a in objects.items()]
    rows = validate_records(records, "mujoco", "fc", objects.__getitem__)
    verdicts = {r["grasp_id"]: r["success"] for r in rows}
    assert verdicts["u/cyl_plain"], rows[1]  # the known-good grasp holds on the cylinder at its size
    assert verdicts == {"u/cyl_scaled": True, "u/cyl_plain": True, "u/cyl_old": True}, rows


def test_import_help_says_what_scale_means():
    result = runner.invoke(app, ["objects", "import", "--help"], terminal_width=200)
    text = " ".join(result.output.replace("│", " ").split())
    assert result.exit_code == 0 and "get metres" in text and "never scaled again" in text and "--center" in text
