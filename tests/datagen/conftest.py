"""Fixtures shared by the DataGen tests: the LEAP hand and a labelled test box (see optim_scenes.py)."""

from __future__ import annotations

import pytest
from optim_scenes import box_asset, make_leap


@pytest.fixture(scope="session")
def leap():
    return make_leap()


@pytest.fixture(scope="session")
def box():
    return box_asset()
