"""``omnidex plugins``: every plugin of every kind, where it comes from, and whether it can run here."""

from __future__ import annotations

import typer
from rich.markup import escape
from rich.table import Table

from ._common import console, print_json, state


def attach(app: typer.Typer) -> None:
    @app.command("plugins")
    def plugins(ctx: typer.Context, json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
        """List plugins of every kind (hands, sims, llms, encoders, objects)."""
        from .main import load_plugin_commands

        reg = state(ctx).registry
        load_plugin_commands(ctx.find_root().command)  # a plugin whose register_commands fails is listed
        if json_:
            print_json(reg.to_json())
            return
        table = Table(title="OmniDex plugins")
        for col in ("kind", "name", "distribution", "status"):
            table.add_column(col)
        for kind in reg.kinds:
            entries = reg.entries(kind)
            if not entries:
                table.add_row(kind, "[dim](none)[/]", "", "")
            for e in entries:
                status = "[green]available[/]" if e.available else f"[yellow]unavailable[/]: {escape(e.reason)}"
                dist = f"{e.distribution} {e.version}" if e.distribution else "(in-process)"
                table.add_row(kind, e.name, dist, status)
        console.print(table)
        for f in reg.failures:
            console.print(f"[red]failed[/] {escape(f.plugin)} ({escape(f.distribution or '?')}): {escape(f.error)}")
