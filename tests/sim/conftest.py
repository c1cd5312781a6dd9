"""Fixtures of the simulation tests: the known-good grasp (built in sim_scenes.py) and a small dataset of it:
unit u0 = [the grasp, the same grasp with the hand open], unit u1 = [the grasp]."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scenes import cylinder, make_leap, make_power_grasp

from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, GraspRecord, grasp_schema
from omnidex_core.objects import ObjectAsset, PartInfo
from omnidex_core.objects.store import save_object
from omnidex_core.sim import GraspStates, HandPose


@pytest.fixture(scope="session")
def leap():
    return make_leap()


@pytest.fixture(scope="session")
def power_grasp(leap):
    pytest.importorskip("mujoco")
    return make_power_grasp(leap)


def _record(unit: str, i: int, states: GraspStates) -> dict:
    return GraspRecord(grasp_id=f"{unit}/{i}", unit=unit, hand="leap", object="test_cylinder",
                       pregrasp_qpos=states.pregrasp.as_qpos().tolist(), grasp_qpos=states.grasp.as_qpos().tolist(),
                       squeeze_qpos=states.squeeze.as_qpos().tolist()).to_row()


@pytest.fixture
def dataset(tmp_path, leap, power_grasp):
    store = DatasetStore.create(tmp_path / "ds", seed=0)
    mesh = cylinder()
    save_object(ObjectAsset(name="test_cylinder", category="cylinder", vertices=mesh.vertices, faces=mesh.faces,
                            face_labels=np.zeros(len(mesh.faces), int),
                            parts=(PartInfo(name="body", affordance="WrapGrasp"),), mass=0.1),
                store.objects_dir / "test_cylinder")
    open_q = leap.pose("open").numpy()
    opened = GraspStates(*(HandPose(s.wrist_pos, s.wrist_quat, open_q) for s in
                           (power_grasp.pregrasp, power_grasp.grasp, power_grasp.squeeze)))
    store.write_unit(GRASPS_TABLE, "u0", [_record("u0", 0, power_grasp), _record("u0", 1, opened)],
                     schema=grasp_schema())
    store.write_unit(GRASPS_TABLE, "u1", [_record("u1", 0, power_grasp)], schema=grasp_schema())
    return store
