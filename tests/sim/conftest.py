"""Fixtures of the simulation tests (the scenes themselves are in sim_scenes.py)."""

from __future__ import annotations

import pytest
from sim_scenes import make_leap, make_power_grasp


@pytest.fixture(scope="session")
def leap():
    return make_leap()


@pytest.fixture(scope="session")
def power_grasp(leap):
    pytest.importorskip("mujoco")
    return make_power_grasp(leap)
