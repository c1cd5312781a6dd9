"""``omnidex --help`` and the commands' help: flags are listed without a value type (they take none); options
that take a value keep theirs."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app

runner = CliRunner()


@pytest.mark.parametrize("args", [[], ["generate"], ["metrics"], ["grasps", "render"], ["report"], ["dataset"]])
def test_help_has_no_bool_metavar(args):
    r = runner.invoke(app, [*args, "--help"], terminal_width=200)
    assert r.exit_code == 0, r.output
    assert "<bool>" not in r.output
    assert "--help" in r.output


def test_value_options_keep_their_type():
    r = runner.invoke(app, ["generate", "--help"], terminal_width=200)
    assert "<int" in r.output and "--json" in r.output and "--balance-parts" in r.output


_RUN = r"""
import json, sys
from omnidex_core import plugins
from omnidex_core.cli.main import main

sys.argv = ["omnidex", *json.loads(sys.argv[1])]
try:
    main()
except SystemExit as exc:
    code = exc.code
print(json.dumps({"code": code, "registry": plugins._registry is not None,
                  "loaded": sorted({m.split(".")[0] for m in sys.modules} & {"torch", "omnidex_plugins", "mujoco"})}))
"""


def _run(args, cwd, plugin: str = "") -> dict:
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", plugin + _RUN, json.dumps(args)], cwd=cwd, capture_output=True,
                         text=True, timeout=120)
    *shown, last = out.stdout.strip().splitlines()
    return {**json.loads(last), "output": "\n".join(shown), "stderr": out.stderr}


@pytest.mark.parametrize("command", ["generate", "validate", "ablate"])
def test_a_commands_help_loads_no_plugin(tmp_path, command):
    (tmp_path / "omnidex.toml").write_text("[generate]\nper_type = 3\n")
    r = _run([command, "--help"], tmp_path)
    assert r["code"] == 0 and "--help" in r["output"], r["stderr"]
    assert not r["registry"] and r["loaded"] == []
    if command == "generate":  # the config file's job table still gives the defaults it shows
        assert "[default: 3]" in r["output"]


_HELLO_PLUGIN = r"""
import types
from omnidex_core import plugins
from omnidex_core.hookspecs import hookimpl

def _commands(cli):
    @cli.command("hello")
    def hello():
        print("hello from a plugin")

plugins.reset_registry(plugins.discover([types.SimpleNamespace(register_commands=hookimpl(_commands))],
                                        load_entrypoints=False))
"""


def test_a_plugins_command_runs_and_is_listed(tmp_path):
    ran = _run(["hello"], tmp_path, _HELLO_PLUGIN)
    assert ran["code"] in (0, None) and "hello from a plugin" in ran["output"], ran["stderr"]
    listed = _run(["--help"], tmp_path, _HELLO_PLUGIN)
    assert listed["code"] == 0 and "hello" in listed["output"] and "generate" in listed["output"]
    core = _run(["taxonomy", "show", "1"], tmp_path, _HELLO_PLUGIN)  # a core command: no plugin command needed
    assert core["code"] in (0, None) and "hello" not in core["output"], core["stderr"]
