"""``omnidex export DIR --format mujoco-bench|dexgraspnet OUT``."""

from __future__ import annotations

from pathlib import Path

import typer

from ._common import console, print_json


def attach(app: typer.Typer) -> None:
    @app.command("export")
    def export(path: Path = typer.Argument(..., help="Dataset directory."),
               out: Path = typer.Argument(..., help="Output directory."),
               fmt: str = typer.Option("mujoco-bench", "--format", "-f", help="mujoco-bench | dexgraspnet"),
               json_: bool = typer.Option(False, "--json", help="Machine-readable summary.")):
        """Export grasps to the MuJoCo grasp benchmark's layout or DexGraspNet's, so others can re-check them."""
        from ..dataset.export import export_dataset

        info = export_dataset(path, fmt, out)
        if json_:
            print_json({"schema": 1, **info})
        else:
            console.print(f"exported {info['grasps']} grasps on {info['objects']} objects as {fmt} -> {out}")
