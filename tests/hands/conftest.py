"""Hand tests generate simulator assets into a per-session temporary cache, never the user's cache."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def _hand_asset_cache(tmp_path_factory):
    old = os.environ.get("OMNIDEX_CACHE")
    os.environ["OMNIDEX_CACHE"] = str(tmp_path_factory.mktemp("omnidex-cache"))
    yield
    if old is None:
        os.environ.pop("OMNIDEX_CACHE", None)
    else:
        os.environ["OMNIDEX_CACHE"] = old
