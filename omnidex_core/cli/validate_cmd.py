"""``omnidex validate DIR``: physics validation of a dataset's grasps in one or more simulators."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

from ._common import (MAX_WORKERS, check_dataset_writable, check_intact, check_output_dir, console, err_console,
                      print_json)


def _print_summary(summary: dict) -> None:
    for proto, data in summary.items():
        table = Table(title=f"protocol {proto}")
        for col in ("simulator", "validated", "success", "rate"):
            table.add_column(col)
        for sim, s in data["sims"].items():
            rate = "" if s["rate"] is None else f"{100 * s['rate']:.1f} %"
            table.add_row(sim, str(s["validated"]), str(s["success"]), rate)
        console.print(table)
        for p in data["agreement"]:
            if p["n"] == 0:
                continue
            console.print(f"  {p['a']} vs {p['b']}: agreement {100 * p['agreement']:.1f} % "
                          f"(kappa {p['kappa']:.2f}, n={p['n']}); {p['n_disagreements']} disagree "
                          f"(only {p['a']} holds {p['only_a_holds']}, only {p['b']} holds {p['only_b_holds']})"
                          + (f": {', '.join(p['disagreements'])}" if p["disagreements"] else ""))


def _pending(path: Path, sims: list[str], protocols: list[str]) -> bool:
    """Whether some grasps of the dataset lack a verdict of one of ``sims`` x ``protocols`` (or its plan)."""
    from ..dataset import DatasetStore
    from ..dataset.records import GRASPS_TABLE, validation_table

    store = DatasetStore.open(path)
    units = store.completed_units(GRASPS_TABLE)
    for s in sims:
        for p in protocols:
            t = validation_table(s, p)
            if not units <= store.completed_units(t) or not units <= set(store.planned_units(t)):
                return True
    return False


def attach(app: typer.Typer) -> None:
    @app.command("validate")
    def validate(
        path: Path = typer.Argument(..., help="Dataset directory."),
        sim: list[str] = typer.Option(["mujoco"], "--sim", help="Simulator plugin (repeat for several)."),
        protocol: list[str] = typer.Option(["fc"], "--protocol", help="fc | gravity6 (repeatable)."),
        workers: int = typer.Option(1, "--workers", "-w", min=1, max=MAX_WORKERS, help="Worker processes."),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary."),
    ):
        """Validate every grasp not yet validated; write results into the dataset; compare simulators."""
        from ..objects.paths import CACHE_ENV, cache_root
        from ..plugins import registry
        from ..sim.protocols import get_protocol
        from ..sim.validate import validate_dataset, validation_summary

        for p in protocol:
            get_protocol(p)
        for name in sim:
            registry().get("sims", name)
        if _pending(path, sim, protocol):  # a complete dataset is summarised, also on a read-only file system
            check_dataset_writable(path, "DIR")
            check_output_dir(cache_root(), f"${CACHE_ENV} (the cache directory)")
        check_intact(path)

        with Progress(TextColumn("validating"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                      TimeRemainingColumn(), console=err_console, disable=json_, transient=False) as bar:
            task = bar.add_task("validate", total=None)

            def progress(done: int, total: int) -> None:
                bar.update(task, completed=done, total=total)

            run = validate_dataset(path, sim, protocol, workers=workers, progress=progress)
        summary = validation_summary(path, sims=sim, protocols=protocol)
        if json_:
            print_json({"schema": 1, "dataset": str(path), "validated_grasps": run.validated_grasps,
                        "skipped_units": run.skipped_units, "elapsed_s": run.elapsed_s, "protocols": summary})
            return
        console.print(f"validated {run.validated_grasps} grasps in {run.elapsed_s:.1f} s "
                      f"({run.skipped_units} unit(s) already done)")
        _print_summary(summary)
