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
