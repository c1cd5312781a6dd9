"""``omnidex grasps render DIR``: a picture of one grasp of a dataset on its object."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import OmniDexError
from ._common import UsageError, check_output_file, console

grasps_app = typer.Typer(help="Look at a dataset's grasps.", no_args_is_help=True)


@grasps_app.command("render")
def render(path: Path = typer.Argument(..., help="Dataset directory."),
           grasp: Optional[str] = typer.Option(None, "--grasp", help="Grasp id (e.g. 'mug_000|t01|b000/0')."),
           obj: Optional[str] = typer.Option(None, "--object", help="The first grasp of this object (with --type: "
                                             "of this object and type)."),
           type_: Optional[str] = typer.Option(None, "--type", help="The first grasp of this Feix type (id or "
                                               "name)."),
           held: bool = typer.Option(False, "--held", help="Only grasps a simulator held (with --object / "
                                     "--type)."),
           index: int = typer.Option(0, "--index", min=0, help="Which of the grasps --object / --type / --held "
                                     "match (0 = the first in grasp id order)."),
           out: Path = typer.Option(..., "--out", "-o", help="PNG file to write.", dir_okay=False),
           views: int = typer.Option(4, "--views", min=1, max=12, help="Cameras around the grasp."),
           width: int = typer.Option(320, "--width", min=16, max=2048, help="Width of one view (pixels)."),
           height: int = typer.Option(240, "--height", min=16, max=2048, help="Height of one view (pixels).")):
    """The hand at a grasp's grasp state on its object from several views, contact links highlighted, fingers
    and object parts coloured, the grasp's semantics in the caption (MuJoCo offscreen; MUJOCO_GL=egl)."""
    from ..objects.render import save_png
    from ..render.dataset import DatasetGrasps

    if grasp is not None and (obj is not None or type_ is not None or held):
        raise UsageError("--grasp names one grasp; give it alone, or pick by --object / --type / --held")
    check_output_file(out, "--out", (".png",))
    grasps = DatasetGrasps.open(path)
    if grasp is not None:
        rec = grasps.get(grasp)
    else:
        feix = None
        if type_ is not None:
            from ..taxonomy import load_taxonomy

            try:
                feix = load_taxonomy().get(type_).id
            except OmniDexError as exc:
                raise UsageError(f"--type {type_!r}: {exc}") from None
        matches = grasps.select(obj, feix, held)
        if index >= len(matches):
            raise UsageError(f"--index {index}: only {len(matches)} grasp(s) match")
        rec = matches[index]
    picture = grasps.picture(rec, n_views=views, width=width, height=height)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_png(picture, out)
    console.print(f"{rec.grasp_id} -> {out}", highlight=False)


def attach(app: typer.Typer) -> None:
    app.add_typer(grasps_app, name="grasps")
