"""``omnidex report DIR --out report.html``: one self-contained HTML page about a dataset."""

from __future__ import annotations

from pathlib import Path

import typer

from ._common import check_output_file, console, err_console


def attach(app: typer.Typer) -> None:
    @app.command("report")
    def report(path: Path = typer.Argument(..., help="Dataset directory."),
               out: Path = typer.Option(..., "--out", "-o", help="HTML file to write.", dir_okay=False),
               gallery: int = typer.Option(8, "--gallery", min=0, max=200, help="Grasps rendered in the gallery "
                                           "(one per grasp type in turn, held ones first)."),
               views: int = typer.Option(4, "--views", min=1, max=12, help="Views per gallery grasp.")):
        """The dataset's job, metrics, grasp-type / contact / affordance distributions, success by type, object
        and part, and a gallery of rendered grasps; plots inline SVG, pictures inline PNG (MUJOCO_GL=egl)."""
        from ..report import build_report

        check_output_file(out, "--out", (".html", ".htm"))
        with err_console.status("report") as status:
            written = build_report(path, out, gallery=gallery, views=views,
                                   progress=lambda text: status.update(f"report: {text}"))
        console.print(f"report -> {written} ({written.stat().st_size / 1e6:.1f} MB)", highlight=False)
