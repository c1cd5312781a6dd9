"""Root of the command tree.

Core command groups live one per module in this package and are attached here; plugins add theirs through the
``register_commands(cli)`` hook. Every listing command takes ``--json`` with a documented shape
(docs/cli-json.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer
import typer.main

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

if TYPE_CHECKING:  # pragma: no cover - typer carries its own click: no click import at run time
    from typer.core import TyperCommand, TyperGroup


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


class RootGroup(ErrorReportingGroup):
    """The ``omnidex`` group. Plugins' commands (``register_commands``) are added when a command name is not a core
    one or the list of commands is shown (``omnidex --help``), so a core command, and its ``--help``, loads no
    plugin; the arguments after the command name are kept for the root callback (``ctx.meta[SUB_ARGS]``)."""

    def resolve_command(self, ctx, args):
        name, cmd, rest = super().resolve_command(ctx, args)
        ctx.meta[SUB_ARGS] = list(rest)
        return name, cmd, rest

    def get_command(self, ctx, cmd_name):
        cmd = super().get_command(ctx, cmd_name)
        if cmd is None:
            load_plugin_commands(self)
            cmd = super().get_command(ctx, cmd_name)
        return cmd

    def list_commands(self, ctx):
        load_plugin_commands(self)
        return super().list_commands(ctx)


#: ``ctx.meta`` key of the root context: the arguments given after the command's name.
SUB_ARGS = "omnidex.sub_args"


app = typer.Typer(
    name="omnidex",
    cls=RootGroup,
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
        # its values are the command's defaults, which its --help shows too; help loads no plugin
        asks_help = any(a in ctx.help_option_names for a in ctx.meta.get(SUB_ARGS, ()))
        table, source = ctx.obj.job_table(ctx.invoked_subcommand, check_plugins=not asks_help)
        ctx.default_map = {ctx.invoked_subcommand: job_default_map(ctx, table, ctx.invoked_subcommand, source)}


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

_plugin_commands: dict[str, TyperCommand | TyperGroup] | None = None


def load_plugin_commands(group: TyperGroup) -> None:
    """Let plugins add commands (``register_commands`` hook, run once per process on ``app``) and put them on
    ``group``, a root group built from ``app``; a failing plugin is reported (``omnidex plugins``), not fatal."""
    global _plugin_commands
    if _plugin_commands is None:
        from ..plugins import LoadFailure, registry

        core = set(group.commands)
        reg = registry()
        for impl in reg.pm.hook.register_commands.get_hookimpls():
            try:
                impl.function(**{arg: app for arg in impl.argnames})
            except Exception as exc:
                reg.failures.append(LoadFailure(impl.plugin_name, None, f"register_commands raised {exc!r}"))
        _plugin_commands = {name: cmd for name, cmd in typer.main.get_group(app).commands.items()
                            if name not in core}
    for name, cmd in _plugin_commands.items():
        if name not in group.commands:
            group.add_command(cmd, name)


def main() -> None:
    app()
