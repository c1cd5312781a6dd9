"""Fixtures of the picture and report tests: the LEAP hand, a two-part cylinder lying along y, a palm-down grasp
state over it, and a small dataset of such grasps (two grasp types, one MuJoCo fc validation table)."""

from __future__ import annotations

import warnings

import numpy as np
import pyarrow as pa
import pytest
import trimesh

from render_scenes import grasp_qpos

from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, GraspRecord, grasp_schema
from omnidex_core.dataset.records import validation_table
from omnidex_core.objects import ObjectAsset, PartInfo
from omnidex_core.objects.store import save_object
from omnidex_core.plugins import registry

OBJECT = "two_part_cylinder"


@pytest.fixture(scope="session")
def leap():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return registry().create("hands", "leap")


@pytest.fixture(scope="session")
def cylinder_asset():
    mesh = trimesh.creation.cylinder(radius=0.04, height=0.16, sections=32)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))  # axis along y
    labels = (mesh.triangles_center[:, 1] > 0).astype(int)
    return ObjectAsset(name=OBJECT, category="cylinder", vertices=mesh.vertices, faces=mesh.faces,
                       face_labels=labels, parts=(PartInfo(name="body", affordance="WrapGrasp"),
                                                  PartInfo(name="handle", affordance="HandleGrasp")), mass=0.1)


@pytest.fixture(scope="session")
def grasp_dataset(tmp_path_factory, leap, cylinder_asset):
    """Units u0 (type 1 on the body, held) and u1 (type 2 on the handle, dropped; type 1, not validated)."""
    store = DatasetStore.create(tmp_path_factory.mktemp("ds") / "ds", seed=0, params={"types": [1, 2]})
    save_object(cylinder_asset, store.objects_dir / OBJECT)

    def rec(unit, i, feix, name, part, aff, dy, contacts):
        q = grasp_qpos(leap, dy=dy).tolist()
        return GraspRecord(grasp_id=f"{unit}/{i}", unit=unit, hand="leap", object=OBJECT, object_category="cylinder",
                           pregrasp_qpos=q, grasp_qpos=q, squeeze_qpos=q, feix_id=feix, feix_name=name,
                           coarse="power", opposition="palm", intended_fingers=["index", "thumb"],
                           intended_part=part, intended_affordance=aff, contact_links=contacts,
                           contact_fingers=["index", "thumb"], palm_contact=True,
                           part_contact_counts={part: 10}, affordance_vote=part, fingers_match=True,
                           affordance_match=True, method="omnidex").to_row()

    store.write_unit(GRASPS_TABLE, "u0", [rec("u0", 0, 1, "Large Diameter", "body", "WrapGrasp", -0.04,
                                              ["fingertip", "thumb_fingertip"])], schema=grasp_schema())
    store.write_unit(GRASPS_TABLE, "u1", [rec("u1", 0, 2, "Small Diameter", "handle", "HandleGrasp", 0.04,
                                              ["fingertip_2"]),
                                          rec("u1", 1, 1, "Large Diameter", "handle", "HandleGrasp", 0.03, [])],
                     schema=grasp_schema())
    from omnidex_core.sim.validate import validation_schema

    schema = validation_schema("fc")
    for unit, rows in (("u0", [("u0/0", True)]), ("u1", [("u1/0", False)])):
        table = pa.Table.from_pylist([{"grasp_id": g, "protocol": "fc", "sim": "mujoco", "success": ok}
                                      for g, ok in rows], schema=schema)
        store.write_unit(validation_table("mujoco", "fc"), unit, table)
    return store.root
