"""Plugin discovery: registration through hooks, availability, unknown names, broken plugins, allow-list."""

from __future__ import annotations

import importlib.metadata as md
import types

import pytest

from omnidex_core import plugins as P
from omnidex_core.errors import PluginUnavailableError, UnknownNameError
from omnidex_core.hookspecs import hookimpl


def _plugin(**hooks):
    """A plugin object (namespace) carrying the given hook implementations."""
    ns = types.SimpleNamespace()
    for name, fn in hooks.items():
        setattr(ns, name, hookimpl(fn))
    return ns


class Gripper:
    def __init__(self, fingers: int = 2):
        self.fingers = fingers


def test_registered_entries_are_listed_per_kind_and_create_lazily(make_registry):
    calls = []

    def factory(**kw):
        calls.append(kw)
        return Gripper(**kw)

    reg = make_registry(_plugin(register_hands=lambda register: register("gripper", factory, description="2F")))
    assert reg.names("hands") == ["gripper"]
    assert calls == []  # nothing instantiated by discovery
    hand = reg.create("hands", "gripper", fingers=3)
    assert isinstance(hand, Gripper) and hand.fingers == 3
    for kind in ("hands", "sims", "llms", "encoders", "objects"):
        assert kind in reg.to_json()["kinds"]


def test_missing_optional_dependency_is_reported_not_raised(make_registry):
    reg = make_registry(_plugin(register_sims=lambda register: register(
        "ghostsim", lambda: None, requires=["omnidex_no_such_module_xyz"], extra="sims")))
    entry = reg.get("sims", "ghostsim")
    assert not entry.available
    assert entry.reason == "omnidex_no_such_module_xyz is not installed: pip install omnidex[sims]"
    row = reg.to_json()["kinds"]["sims"][0]
    assert row["available"] is False and "pip install omnidex[sims]" in row["reason"]
    with pytest.raises(PluginUnavailableError, match="ghostsim.*pip install omnidex\\[sims\\]"):
        reg.create("sims", "ghostsim")


def test_unknown_name_lists_available_names(make_registry):
    reg = make_registry(_plugin(register_hands=lambda register: (register("b_hand", Gripper),
                                                                 register("a_hand", Gripper))))
    with pytest.raises(UnknownNameError) as info:
        reg.get("hands", "nope")
    assert str(info.value) == "unknown hand 'nope'; available: a_hand, b_hand"
    with pytest.raises(UnknownNameError, match="available: \\(none installed\\)"):
        reg.get("llms", "gpt")


def test_aliases_resolve_and_duplicates_are_reported(make_registry):
    first = _plugin(register_hands=lambda register: register("leapish", Gripper, aliases=["lh"]))
    second = _plugin(register_hands=lambda register: register("leapish", lambda: "other"))
    reg = make_registry(first, second)
    assert isinstance(reg.create("hands", "lh"), Gripper)  # first registration wins
    assert any("already registered" in f.error for f in reg.failures)


def test_a_hook_that_raises_is_a_failure_not_a_crash(make_registry):
    def broken(register):
        raise RuntimeError("boom")

    reg = make_registry(_plugin(register_encoders=broken),
                        _plugin(register_encoders=lambda register: register("ok", Gripper)))
    assert reg.names("encoders") == ["ok"]
    assert any("boom" in f.error for f in reg.failures)


def test_factory_import_error_becomes_unavailable_error(make_registry):
    def factory():
        import omnidex_not_there_either  # noqa: F401

    reg = make_registry(_plugin(register_llms=lambda register: register("flaky", factory)))
    with pytest.raises(PluginUnavailableError, match="flaky.*failed to import"):
        reg.create("llms", "flaky")


class _FakeEP:
    def __init__(self, name, target, dist="thirdparty-dist"):
        self.name = name
        self._target = target
        self.dist = types.SimpleNamespace(name=dist, version="9.9")

    def load(self):
        if isinstance(self._target, Exception):
            raise self._target
        return self._target


def test_entry_point_discovery_records_distribution_and_import_failures(monkeypatch):
    good = _plugin(register_hands=lambda register: register("ep_hand", Gripper))
    eps = [_FakeEP("good", good), _FakeEP("bad", ImportError("No module named 'torchz'"))]
    monkeypatch.setattr(md, "entry_points", lambda group: eps if group == "omnidex" else [])
    monkeypatch.delenv(P.ALLOWLIST_ENV, raising=False)
    reg = P.discover()
    entry = reg.get("hands", "ep_hand")
    assert (entry.distribution, entry.version, entry.plugin) == ("thirdparty-dist", "9.9", "good")
    assert [(f.plugin, f.distribution) for f in reg.failures] == [("bad", "thirdparty-dist")]
    assert "torchz" in reg.failures[0].error


def test_allowlist_env_limits_loaded_entry_points(monkeypatch):
    good = _plugin(register_hands=lambda register: register("ep_hand", Gripper))
    eps = [_FakeEP("good", good), _FakeEP("bad", ImportError("broken"))]
    monkeypatch.setattr(md, "entry_points", lambda group: eps)
    monkeypatch.setenv(P.ALLOWLIST_ENV, "good")
    reg = P.discover()
    assert reg.names("hands") == ["ep_hand"] and reg.failures == []
    monkeypatch.setenv(P.ALLOWLIST_ENV, "")
    assert P.discover().names("hands") == []


def test_builtin_plugins_come_through_the_same_entry_points():
    """Every built-in plugin module is declared in the omnidex distribution's entry points (group omnidex)."""
    eps = [ep for ep in md.entry_points(group="omnidex") if ep.dist and ep.dist.name == "omnidex"]
    assert {ep.name for ep in eps} >= {"leap", "dlr_hit2", "builtin_objects", "mesh_dir"}
    assert all(ep.value.startswith("omnidex_plugins.") for ep in eps)


def test_shared_instances_are_created_once_per_name(make_registry):
    reg = make_registry(_plugin(register_hands=lambda register: register("g", Gripper, aliases=["gg"])))
    assert reg.shared("hands", "g") is reg.shared("hands", "gg")
    assert reg.shared("hands", "g") is not reg.create("hands", "g")
