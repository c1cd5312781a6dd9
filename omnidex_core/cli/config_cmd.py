"""``omnidex config show``: the resolved stack config and the plugin chosen for each role."""

from __future__ import annotations

import typer
from rich.markup import escape

from ..config import PLUGIN_KEYS
from ..errors import UnknownNameError
from ._common import console, print_json, state

config_app = typer.Typer(help="Inspect the stack config.", no_args_is_help=True)


def _resolve(st) -> dict:
    cfg = st.config()
    reg = st.registry
    roles = {}
    for key, kind in PLUGIN_KEYS.items():
        name = cfg.plugin_choice(key)
        try:
            entry = reg.get(kind, name)
            roles[key] = {"kind": kind, "name": entry.name, "registered": True, "available": entry.available,
                          "reason": entry.reason, "distribution": entry.distribution}
        except UnknownNameError as exc:
            roles[key] = {"kind": kind, "name": name, "registered": False, "available": False,
                          "reason": str(exc), "distribution": None}
    return {"schema": 1, "source": str(st.config_file) if st.config_file else None,
            "config": cfg.model_dump(mode="json"), "plugins": roles}


@config_app.command("show")
def show(ctx: typer.Context, json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Print the resolved config (defaults < file < --set overrides)."""
    data = _resolve(state(ctx))
    if json_:
        print_json(data)
        return
    console.print(f"[bold]config source:[/] {data['source'] or '(built-in defaults)'}")
    for key, value in data["config"].items():
        console.print(f"  {key} = {escape(repr(value))}")
    console.print("[bold]plugins:[/]")
    for key, role in data["plugins"].items():
        status = "available" if role["available"] else f"unavailable: {role['reason']}"
        console.print(f"  {key:<20} {role['name']:<12} {escape(status)}")


def attach(app: typer.Typer) -> None:
    app.add_typer(config_app, name="config")
