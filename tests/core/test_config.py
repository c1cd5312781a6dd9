"""Stack config: defaults, TOML file, overrides, and errors that name the key and the valid values."""

from __future__ import annotations

import types

import pytest

from omnidex_core.config import CONFIG_ENV, load_config, parse_override
from omnidex_core.errors import ConfigError
from omnidex_core.hookspecs import hookimpl


@pytest.fixture
def reg(make_registry):
    ns = types.SimpleNamespace()
    ns.register_hands = hookimpl(lambda register: (register("leap", object), register("dlr_hit2", object)))
    ns.register_sims = hookimpl(lambda register: register("mujoco", object))
    return make_registry(ns)


def test_defaults_run_offline_on_cpu(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(CONFIG_ENV, raising=False)
    cfg, source = load_config()
    assert source is None
    assert (cfg.hand, cfg.sim, cfg.reasoner) == ("leap", "mujoco", "offline")
    assert (cfg.encoders.pointcloud, cfg.encoders.text) == ("pointnet", "minilm")


def test_file_then_overrides_take_precedence(tmp_path, reg):
    f = tmp_path / "omnidex.toml"
    f.write_text('hand = "dlr_hit2"\nseed = 7\n')
    cfg, source = load_config(f, ["seed=11", "device=cpu"], registry=reg)
    assert source == f
    assert (cfg.hand, cfg.seed, cfg.device) == ("dlr_hit2", 11, "cpu")
    assert cfg.explicitly_set("hand") and not cfg.explicitly_set("sim")


def test_env_var_and_local_file_are_found(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "omnidex.toml").write_text("seed = 3\n")
    monkeypatch.delenv(CONFIG_ENV, raising=False)
    assert load_config()[0].seed == 3
    other = tmp_path / "other.toml"
    other.write_text("seed = 5\n")
    monkeypatch.setenv(CONFIG_ENV, str(other))
    assert load_config()[0].seed == 5


def test_unknown_plugin_name_names_key_and_available(tmp_path, reg):
    f = tmp_path / "bad.toml"
    f.write_text('hand = "shadow"\n')
    with pytest.raises(ConfigError) as info:
        load_config(f, registry=reg)
    assert str(info.value) == f"{f}: hand = 'shadow' is not a known hand; available: dlr_hit2, leap"


def test_unknown_name_from_override_is_attributed_to_set(reg):
    with pytest.raises(ConfigError, match=r"^--set: sim = 'gazebo' is not a known simulator; available: mujoco$"):
        load_config(None, ["sim=gazebo"], registry=reg)


def test_unknown_key_lists_allowed_keys(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('[encoders]\npointclod = "x"\n')
    with pytest.raises(ConfigError, match=r"unknown key 'encoders.pointclod'; allowed keys: pointcloud, text"):
        load_config(f)


def test_bad_value_lists_allowed_values(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(CONFIG_ENV, raising=False)
    with pytest.raises(ConfigError, match=r"device: expected 'auto', 'cpu' or 'cuda' \(got 'tpu'\)"):
        load_config(None, ["device=tpu"])


def test_bad_toml_and_missing_file_name_the_file(tmp_path):
    f = tmp_path / "broken.toml"
    f.write_text("hand = \n")
    with pytest.raises(ConfigError, match="broken.toml: not valid TOML"):
        load_config(f)
    with pytest.raises(ConfigError, match="nope.toml does not exist"):
        load_config(tmp_path / "nope.toml")


def test_override_parsing():
    assert parse_override("seed=4") == ("seed", 4)
    assert parse_override("hand=leap") == ("hand", "leap")
    assert parse_override('hand="leap"') == ("hand", "leap")
    with pytest.raises(ConfigError, match="key=value"):
        parse_override("hand")


def test_device_resolves_to_what_this_machine_has(monkeypatch):
    import torch

    from omnidex_core.config import StackConfig, resolve_device

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto") == "cpu" and resolve_device("cpu") == "cpu"
    assert StackConfig().torch_device() == "cpu"  # the default, auto
    with pytest.raises(ConfigError, match=r"device = 'cuda' \(stack config key 'device'\) but torch sees no CUDA"):
        resolve_device("cuda")
    with pytest.raises(ConfigError, match="expected one of auto, cpu, cuda"):
        resolve_device("tpu")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert resolve_device("auto") == "cuda" and resolve_device("cuda") == "cuda" and resolve_device("cpu") == "cpu"
