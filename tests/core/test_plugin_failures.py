"""A plugin's failure is named on one line: a factory that raises (which plugin, where it comes from, the error),
and an ``OMNIDEX_PLUGINS`` allow-list whose names match no installed plugin."""

from __future__ import annotations

import types

import pytest

from omnidex_core.errors import PluginBuildError, PluginUnavailableError, UnknownNameError
from omnidex_core.hookspecs import hookimpl
from omnidex_core.plugins import ALLOWLIST_ENV, discover


def _raises(exc: BaseException):
    def factory():
        raise exc

    return factory


def test_a_factory_that_raises_is_named_with_its_plugin(make_registry):
    plugin = types.SimpleNamespace(register_hands=hookimpl(lambda register: (
        register("badhand", _raises(ValueError("joint 'j1'\nhas no limits"))),
        register("importy", _raises(ImportError("No module named 'fancy'"))))))
    reg = make_registry(plugin)
    with pytest.raises(PluginBuildError) as info:
        reg.create("hands", "badhand")
    msg = str(info.value)
    assert msg.startswith("hand plugin 'badhand' (in-process plugin ") and "\n" not in msg
    assert msg.endswith("failed to build: ValueError: joint 'j1' has no limits")
    with pytest.raises(PluginUnavailableError, match="failed to import: No module named 'fancy'"):
        reg.create("hands", "importy")


def test_an_allowlist_that_matches_nothing_is_reported(monkeypatch):
    monkeypatch.setenv(ALLOWLIST_ENV, "nosuch,leap")
    reg = discover()
    assert "leap" in reg.names("hands") and "dlr_hit2" not in reg.names("hands")
    (failure,) = [f for f in reg.failures if f.plugin == "nosuch"]
    assert "OMNIDEX_PLUGINS names 'nosuch', which no installed plugin has; installed: " in failure.error
    assert "leap" in failure.error
    with pytest.raises(UnknownNameError, match=r"unknown hand 'dlr_hit2'; available: leap.* \(\$OMNIDEX_PLUGINS="):
        reg.get("hands", "dlr_hit2")
