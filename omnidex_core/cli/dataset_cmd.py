"""``omnidex dataset ...``: inspect dataset directories."""

from __future__ import annotations

import os
from pathlib import Path

import typer
from rich.markup import escape
from rich.table import Table

from ._common import MAX_WORKERS, check_dataset_writable, console, err_console, print_json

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
    if data.get("corrupt_set_aside"):
        console.print(f"[dim]{data['corrupt_set_aside']} corrupt part(s) set aside (.corrupt-*, ignored; safe to "
                      "delete)[/]")


def _missing(store) -> dict[str, list[str]]:
    """Per table, the planned units that have no part."""
    out = {}
    for t in store.tables():
        done = store.completed_units(t)
        pending = [k for k in store.planned_units(t) if k not in done]
        if pending:
            out[t] = pending
    return out


@dataset_app.command("check")
def check(path: Path = typer.Argument(..., help="Dataset directory."),
          dry_run: bool = typer.Option(False, "--dry-run", help="Only report; exit status 1 if a part is corrupt or "
                                       "missing."),
          workers: int = typer.Option(os.cpu_count() or 1, "--workers", "-w", min=1, max=MAX_WORKERS,
                                      help="Worker processes for the regeneration."),
          json_: bool = typer.Option(False, "--json", help="Machine-readable report.")):
    """Find corrupt parts (size or sha256 unlike when written, unreadable Parquet) and planned units with no part;
    set the corrupt ones aside and regenerate them and the missing ones (the job's own grasps and validation by
    resuming the job, other validation tables by validating again)."""
    from ..dataset import DatasetStore

    store = DatasetStore.open(path)
    bad = store.check()
    missing = _missing(store)
    report = {"schema": 1, "dataset": str(path),
              "corrupt": [{"table": b.table, "unit": b.key, "path": str(b.path), "reason": b.reason} for b in bad],
              "missing": missing, "set_aside": [], "regenerated": None}
    if not json_:
        for b in bad:
            console.print(f"[red]corrupt[/] {escape(str(b.path))}: {escape(b.reason)}", highlight=False)
        for t, keys in missing.items():
            console.print(f"[yellow]missing[/] {t}: {len(keys)} unit(s): {escape(', '.join(keys[:3]))}"
                          + (" ..." if len(keys) > 3 else ""), highlight=False)
    if dry_run or not (bad or missing):
        if json_:
            print_json(report)
        elif not (bad or missing):
            console.print(f"{path}: every part is as written; nothing missing")
        raise typer.Exit(1 if bad or missing else 0)
    check_dataset_writable(path, "DIR")
    report["set_aside"] = [str(p) for p in store.repair(bad)]
    report["regenerated"] = _regenerate(store, workers, quiet=json_)
    after = {"corrupt": len(store.check()), "missing": _missing(store)}
    report["after"] = after
    if json_:
        print_json(report)
    else:
        console.print(f"set aside {len(report['set_aside'])} corrupt part(s); regenerated "
                      f"{report['regenerated']['units']} unit(s)" + ("" if after["corrupt"] or after["missing"]
                                                                     else "; every part is now as written"))
    if after["corrupt"] or after["missing"]:
        raise typer.Exit(1)


def _regenerate(store, workers: int, quiet: bool) -> dict:
    """Resume the dataset's job (its missing grasps and its own validation), then validate again every other
    validation table's missing units."""
    from ..datagen.pipeline import run_generate
    from ..datagen.settings import GenerateConfig
    from ..dataset.records import validation_table
    from ..sim.validate import validate_dataset
    from .datagen_cmd import _progress_bar

    params = store.manifest.params
    units = 0
    if "objects" in params and "types" in params:  # a generation job's dataset
        cfg = GenerateConfig(**params)
        with _progress_bar("regenerating", quiet) as bar:
            task = bar.add_task("regenerating", total=None)
            run = run_generate(store.root, cfg, workers=workers, stack=store.manifest.stack,
                               progress=lambda d, t: bar.update(task, completed=d, total=t))
        units += run.units_done
        own = validation_table(cfg.sim, cfg.protocol) if cfg.sim else None
    else:
        own = None
    for t in store.tables():
        parts = t.split(".")
        if len(parts) == 3 and parts[0] == "validation" and t != own and _missing(store).get(t):
            if not quiet:
                err_console.print(f"validating {t} again ...")
            units += validate_dataset(store.root, [parts[1]], [parts[2]], workers=workers).validated_units
    return {"units": units}


def attach(app: typer.Typer) -> None:
    app.add_typer(dataset_app, name="dataset")
