"""Root of the command tree.

Core command groups live one per module in this package and are attached here; plugins add theirs through the
``register_commands(cli)`` hook. Every listing command takes ``--json`` with a documented shape
(docs/cli-json.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .. import __version__
from ._common import ErrorReportingGroup, State
from . import config_cmd, dataset_cmd, plugins_cmd
from . import objects_cmd
from . import taxonomy_cmd
from . import hands_cmd
from . import validate_cmd
from . import datagen_cmd
from . import export_cmd
from . import grasps_cmd
from . import report_cmd
from . import graspnet_cmd, grasp_cmd
from . import reason_cmd
from .job_settings import JOB_COMMANDS, job_default_map


def _hide_flag_types() -> None:
    """Typer's rich help writes a value type after every option, flags included (``--json <bool>``); a flag takes
    no value, so its type cell stays empty (options that take a value keep theirs)."""
    from typer.core import TyperOption

    shown = TyperOption.display_type_rich
    if getattr(shown, "flags_hidden", False):
        return

    def display_type_rich(self, ctx):
        return None if self.is_flag and self.metavar is None else shown(self, ctx)

    display_type_rich.flags_hidden = True
    TyperOption.display_type_rich = display_type_rich


_hide_flag_types()


app = typer.Typer(
    name="omnidex",
    cls=ErrorReportingGroup,
    help="OmniDex: semantic dexterous grasp synthesis (taxonomy-, contact- and affordance-aware).",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"omnidex {__version__}")
        raise typer.Exit()


@app.callback()
def root(
    ctx: typer.Context,
    config: Optional[Path] = typer.Option(
        None, "--config", "-c", help="Stack config TOML (default: $OMNIDEX_CONFIG, else ./omnidex.toml).",
        dir_okay=False),
    set_: list[str] = typer.Option([], "--set", "-s", help="Override a config key, e.g. --set hand=dlr_hit2."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    ctx.obj = State(config_path=config, overrides=list(set_))
    if ctx.invoked_subcommand in JOB_COMMANDS:  # the config file's [generate] / [validate] / [ablate] table
        st = ctx.obj
        ctx.default_map = {ctx.invoked_subcommand: job_default_map(
            ctx, st.config().job_table(ctx.invoked_subcommand), ctx.invoked_subcommand,
            str(st.config_file or "--set"))}


plugins_cmd.attach(app)
config_cmd.attach(app)
dataset_cmd.attach(app)
objects_cmd.attach(app)
taxonomy_cmd.attach(app)
hands_cmd.attach(app)
validate_cmd.attach(app)
datagen_cmd.attach(app)
export_cmd.attach(app)
grasps_cmd.attach(app)
report_cmd.attach(app)
graspnet_cmd.attach(app)
grasp_cmd.attach(app)
reason_cmd.attach(app)

_plugin_commands_added = False


def _add_plugin_commands() -> None:
    """Let plugins add commands (``register_commands`` hook); a failing plugin is reported, not fatal."""
    global _plugin_commands_added
    if _plugin_commands_added:
        return
    _plugin_commands_added = True
    from ..plugins import LoadFailure, registry

    reg = registry()
    for impl in reg.pm.hook.register_commands.get_hookimpls():
        try:
            impl.function(**{arg: app for arg in impl.argnames})
        except Exception as exc:
            reg.failures.append(LoadFailure(impl.plugin_name, None, f"register_commands raised {exc!r}"))


def main() -> None:
    _add_plugin_commands()
    app()
