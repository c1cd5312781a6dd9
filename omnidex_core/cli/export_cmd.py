"""``omnidex export DIR --format mujoco-bench|dexgraspnet OUT``."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ._common import check_output_dir, console, print_json


def attach(app: typer.Typer) -> None:
    @app.command("export")
    def export(path: Path = typer.Argument(..., help="Dataset directory."),
               out: Path = typer.Argument(..., help="Output directory."),
               fmt: str = typer.Option("mujoco-bench", "--format", "-f", help="mujoco-bench | dexgraspnet"),
               object_root: Optional[Path] = typer.Option(
                   None, "--object-root",
                   help="mujoco-bench: the absolute folder where the benchmark will find OUT/objects (each grasp's "
                        "obj_path is OBJECT_ROOT/<object>); default: OUT/objects as an absolute path."),
               json_: bool = typer.Option(False, "--json", help="Machine-readable summary.")):
        """Export grasps to the MuJoCo grasp benchmark's layout (DexGraspBench) or DexGraspNet's, so others can
        re-check them.

        mujoco-bench writes the wrist pose of the hand's Menagerie model-file frame (LEAP: leap_hand/right_hand.xml,
        whose root body palm is our palm_lower at (0, 0, 0.1) m turned 180 deg about x); a hand without a Menagerie
        model (DLR-HIT II) gets the pose of our base link. Mesh files are written at the stored size (scale 1);
        obj_scale takes them to the grasp's object."""
        from ..dataset import DatasetStore
        from ..dataset.export import export_dataset

        DatasetStore.open(path)
        check_output_dir(out, "OUT")
        info = export_dataset(path, fmt, out, object_root=object_root)
        if json_:
            print_json({"schema": 1, **info})
        else:
            console.print(f"exported {info['grasps']} grasps on {info['objects']} objects as {fmt} -> {out}")
