"""``omnidex dataset ...``: inspect dataset directories."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from ._common import console, print_json

dataset_app = typer.Typer(help="Inspect grasp datasets.", no_args_is_help=True)


@dataset_app.command("info")
def info(path: Path = typer.Argument(..., help="Dataset directory."),
         json_: bool = typer.Option(False, "--json", help="Machine-readable output (lists every unit).")):
    """Counts, schema version, and which work units are complete."""
    from ..dataset import DatasetStore

    data = DatasetStore.open(path).info()
    if json_:
        print_json(data)
        return
    console.print(f"[bold]{data['path']}[/]  schema v{data['schema_version']}  seed {data['seed']}  "
                  f"created {data['created']}")
    table = Table()
    for col in ("table", "rows", "units complete", "planned", "status"):
        table.add_column(col)
    for name, t in data["tables"].items():
        if t["complete"] is None:
            status = ""
        elif t["complete"]:
            status = "[green]complete[/]"
        else:
            pending = t["units"]["pending"]
            status = f"[yellow]{len(pending)} pending[/]: " + ", ".join(pending[:3]) + (" ..." if len(pending) > 3 else "")
        table.add_row(name, str(t["rows"]), str(t["units_complete"]),
                      "" if t["units_planned"] is None else str(t["units_planned"]), status)
    console.print(table)
    if data["temp_files"]:
        console.print(f"[dim]{data['temp_files']} temporary file(s) from interrupted writes (ignored)[/]")


def attach(app: typer.Typer) -> None:
    app.add_typer(dataset_app, name="dataset")
