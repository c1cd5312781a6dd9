"""The CLI in-process: version, plugins --json, config show, one-line errors."""

from __future__ import annotations

import json
import types

import pytest
from typer.testing import CliRunner

from omnidex_core import __version__
from omnidex_core.cli.main import app
from omnidex_core.config import CONFIG_ENV
from omnidex_core.dataset import DatasetStore
from omnidex_core.hookspecs import hookimpl

runner = CliRunner()


@pytest.fixture
def reg(make_registry, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(CONFIG_ENV, raising=False)
    ns = types.SimpleNamespace()
    ns.register_hands = hookimpl(lambda register: (register("leap", object), register("dlr_hit2", object)))
    ns.register_sims = hookimpl(lambda register: register(
        "pybullet_x", object, requires=["omnidex_missing_mod"], extra="sims"))
    return make_registry(ns)


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"omnidex {__version__}"


def test_plugins_json_lists_every_kind_and_availability(reg):
    result = runner.invoke(app, ["plugins", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data["kinds"]) == {"hands", "sims", "llms", "encoders", "objects"}
    assert [e["name"] for e in data["kinds"]["hands"]] == ["dlr_hit2", "leap"]
    sim = data["kinds"]["sims"][0]
    assert sim["available"] is False and sim["reason"].endswith("pip install omnidex[sims]")
    table = runner.invoke(app, ["plugins"])
    assert "unavailable" in table.output and "leap" in table.output


def test_config_show_json(reg, tmp_path):
    (tmp_path / "omnidex.toml").write_text('hand = "dlr_hit2"\n')
    result = runner.invoke(app, ["--set", "seed=9", "config", "show", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["source"] == "omnidex.toml"
    assert data["config"]["hand"] == "dlr_hit2" and data["config"]["seed"] == 9
    assert data["plugins"]["hand"]["available"] is True
    assert data["plugins"]["reasoner"]["registered"] is False  # default not installed here: shown, not fatal


def test_bad_config_is_one_line_error_with_nonzero_exit(reg, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('hand = "allegro2"\n')
    result = runner.invoke(app, ["--config", str(bad), "config", "show"])
    assert result.exit_code == 2
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1
    assert "hand = 'allegro2' is not a known hand; available: dlr_hit2, leap" in lines[0]
    assert "Traceback" not in result.output


def test_dataset_info(reg, tmp_path):
    store = DatasetStore.create(tmp_path / "ds", seed=1)
    store.set_plan("grasps", ["a", "b"])
    store.write_unit("grasps", "a", [{"x": 1}])
    result = runner.invoke(app, ["dataset", "info", str(tmp_path / "ds"), "--json"])
    assert result.exit_code == 0, result.output
    g = json.loads(result.stdout)["tables"]["grasps"]
    assert g["units"] == {"complete": ["a"], "pending": ["b"]}
    text = runner.invoke(app, ["dataset", "info", str(tmp_path / "ds")])
    assert "1 pending" in text.output
    missing = runner.invoke(app, ["dataset", "info", str(tmp_path / "nope")])
    assert missing.exit_code == 2 and "is not an OmniDex dataset" in missing.stderr


def test_install_hints_survive_rich_markup(reg):
    """'pip install omnidex[sims]' must not be eaten as a rich markup tag in the table."""
    result = runner.invoke(app, ["plugins"])
    assert "omnidex[sims]" in result.output


def test_grasps_render_bad_arguments_are_usage_errors(tmp_path):
    from omnidex_core.cli._common import UsageError
    from omnidex_core.cli.grasps_cmd import render

    with pytest.raises(UsageError, match="--grasp names one grasp"):  # the CLI's one class for bad arguments
        render(tmp_path, grasp="mug_000|t01|b000/0", obj="mug_000", type_=None, held=False, index=0,
               out=tmp_path / "g.png", views=1, width=16, height=16)
    r = runner.invoke(app, ["grasps", "render", str(tmp_path), "--grasp", "g", "--held", "--out",
                            str(tmp_path / "g.png")])
    assert r.exit_code == 2 and r.output.strip().startswith("error: --grasp names one grasp")
    assert not (tmp_path / "g.png").exists()
