"""``omnidex objects ...``: list, inspect, import, render and sample objects with affordance-labelled parts."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from ._common import UsageError, check_output_file, console, err_console, finite, print_json, state

objects_app = typer.Typer(help="Objects with functional-affordance parts (built-in library and imported meshes).",
                          no_args_is_help=True)


def _find(ctx: typer.Context, name: str, source: Optional[str]):
    from ..objects import find_object

    st = state(ctx)
    return find_object(name, source=source, registry=st.registry, preferred=st.config().objects)


def _sources(ctx: typer.Context, source: Optional[str]):
    reg = state(ctx).registry
    names = [source] if source else [e.name for e in reg.entries("objects") if e.available]
    return [(n, reg.create("objects", n)) for n in names]


@objects_app.command("list")
def list_(ctx: typer.Context,
          source: Optional[str] = typer.Option(None, "--source", help="Only this object source (plugin name)."),
          json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Every object of every object source: name, category, parts, size, watertight."""
    rows = []
    for src_name, src in _sources(ctx, source):
        for name in src.names():
            a = src.load(name)
            rows.append({"name": a.name, "source": src_name, "category": a.category,
                         "parts": [{"name": p.name, "affordance": p.affordance.value} for p in a.parts],
                         "size_m": [round(float(x), 5) for x in a.extents], "watertight": a.is_watertight})
    if json_:
        print_json({"schema": 1, "objects": rows})
        return
    table = Table(title=f"{len(rows)} objects")
    for col in ("name", "source", "category", "parts (affordance)", "size cm", "watertight"):
        table.add_column(col)
    for r in rows:
        parts = ", ".join(f"{p['name']} ({p['affordance']})" for p in r["parts"])
        size = " x ".join(f"{x * 100:.1f}" for x in r["size_m"])
        table.add_row(r["name"], r["source"], r["category"], parts, size,
                      "[green]yes[/]" if r["watertight"] else "[red]no[/]")
    console.print(table)


@objects_app.command("show")
def show(ctx: typer.Context, name: str = typer.Argument(..., help="Object name, e.g. mug_000."),
         source: Optional[str] = typer.Option(None, "--source", help="Object source (default: search all)."),
         convex: bool = typer.Option(True, "--convex/--no-convex",
                                     help="Count convex pieces (runs a cached coacd decomposition)."),
         json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Parts with affordance and area, bounding box, mass, and the convex decomposition's piece count."""
    a = _find(ctx, name, source)
    data = a.summary()
    data["convex_pieces"] = None
    if convex:
        from ..objects.convex import decompose_convex

        if not json_:
            err_console.print("[dim]convex decomposition (computed once, then cached) ...[/]")
        dec = decompose_convex(a)
        data["convex_pieces"] = len(dec.pieces)
        data["convex_cached"] = dec.from_cache
        data["convex_seconds"] = round(dec.seconds, 3)
    if json_:
        print_json({"schema": 1, **data})
        return
    console.print(f"[bold]{a.name}[/]  category {a.category}  source {a.source}")
    lo, hi = a.bounds
    console.print(f"size {' x '.join(f'{x * 100:.1f}' for x in a.extents)} cm  bounds "
                  f"[{', '.join(f'{x:.3f}' for x in lo)}] .. [{', '.join(f'{x:.3f}' for x in hi)}] m")
    console.print(f"mass {a.mass:.3f} kg  density {a.density:.0f} kg/m^3  volume {a.volume * 1e6:.1f} cm^3  "
                  f"watertight {a.is_watertight}  faces {len(a.faces)}")
    if data["convex_pieces"] is not None:
        console.print(f"convex pieces {data['convex_pieces']}"
                      f" ({'cached' if data['convex_cached'] else f'computed in {dec.seconds:.1f} s'})")
    table = Table()
    for col in ("part", "affordance", "area cm^2"):
        table.add_column(col)
    for p in data["parts"]:
        table.add_row(p["name"], p["affordance"], f"{p['area_m2'] * 1e4:.1f}")
    console.print(table)


def _parse_affordances(items: list[str]) -> dict[str, str]:
    from ..objects.errors import ObjectImportError

    out = {}
    for it in items:
        if "=" not in it:
            raise ObjectImportError(f"--affordance {it!r} must look like PART=AFFORDANCE (e.g. handle=HandleGrasp)")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out


@objects_app.command("import")
def import_(ctx: typer.Context,
            path: Optional[Path] = typer.Argument(None, help="Mesh file (OBJ/STL/PLY/GLB), or a folder of part meshes."),
            name: str = typer.Option(..., "--name", help="Name to store the object under."),
            labels: Optional[Path] = typer.Option(None, "--labels", help="Per-face labels (.json/.npy/.txt)."),
            parts: Optional[Path] = typer.Option(None, "--parts", help="Folder with one mesh file per part."),
            scale: float = typer.Option(
                1.0, "--scale", help="Unit conversion: multiply the file's coordinates by this factor to get metres "
                "(0.001 for millimetres, 0.01 for centimetres). The object is stored at that size and its scale is "
                "1: generation, validation and export use the stored mesh as it is, never scaled again."),
            center: bool = typer.Option(False, "--center",
                                        help="Move the origin to the centre of the mesh's bounding box (for meshes "
                                             "whose origin is far off the object)."),
            category: Optional[str] = typer.Option(None, "--category", help="Category (default: from the name)."),
            affordance: list[str] = typer.Option([], "--affordance", "-a",
                                                  help="PART=AFFORDANCE, repeatable (e.g. handle=HandleGrasp)."),
            mass: Optional[float] = typer.Option(None, "--mass", help="Mass in kg.", callback=finite("--mass")),
            density: Optional[float] = typer.Option(None, "--density", help="Density in kg/m^3 (default 500).",
                                                    callback=finite("--density")),
            repair: bool = typer.Option(False, "--repair", help="Drop degenerate faces instead of failing."),
            overwrite: bool = typer.Option(False, "--overwrite", help="Replace an object of the same name."),
            json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Check, label and store a user mesh in the mesh_dir object source.

    A mesh of several closed shells (a convex-hull set) is merged into one solid by a boolean union. Warns when the
    origin is far off the mesh (see --center) or when no hand can close around any part (likely wrong units)."""
    from pydantic import ValidationError

    from ..errors import validation_message
    from ..objects.errors import ObjectError, ObjectImportError
    from ..objects.importer import import_mesh

    for flag, value in (("--mass", mass), ("--density", density), ("--scale", scale)):
        if value is not None and not value > 0:
            raise UsageError(f"{flag} {value:g}: must be a positive number")
    reg = state(ctx).registry
    for e in reg.entries("objects"):
        if e.name != "mesh_dir" and e.available and e.create().has(name):
            raise ObjectError(f"object name {name!r} is taken by the {e.name!r} object source; choose another --name")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            asset = import_mesh(path, name, labels=labels, parts_dir=parts, scale=scale, category=category,
                                affordances=_parse_affordances(affordance), mass=mass, density=density,
                                repair=repair, center=center)
        except ValidationError as e:
            raise ObjectImportError(validation_message(e, str(path or parts))) from None
        src = reg.create("objects", "mesh_dir")
        folder = src.add(asset, overwrite=overwrite)
    msgs = [str(w.message) for w in caught]
    if json_:
        print_json({"schema": 1, "path": str(folder), "warnings": msgs, **asset.summary()})
        return
    for m in msgs:
        err_console.print(f"[yellow]warning:[/] {m}", highlight=False)
    console.print(f"imported [bold]{asset.name}[/] ({len(asset.faces)} faces, parts "
                  f"{', '.join(f'{p.name} ({p.affordance.value})' for p in asset.parts)}) into {folder}")


@objects_app.command("render")
def render(ctx: typer.Context, name: str = typer.Argument(..., help="Object name."),
           out: Path = typer.Option(..., "--out", help="PNG file to write."),
           source: Optional[str] = typer.Option(None, "--source", help="Object source (default: search all)."),
           size: int = typer.Option(480, "--size", min=16, max=4096, help="Image width and height in pixels."),
           azimuth: float = typer.Option(-50.0, "--azimuth", help="Camera azimuth, degrees.",
                                         callback=finite("--azimuth")),
           elevation: float = typer.Option(30.0, "--elevation", min=-90.0, max=90.0, help="Camera elevation, "
                                           "degrees.", callback=finite("--elevation"))):
    """An offscreen image with each part in its own colour (ray cast, no display needed)."""
    from ..objects.render import render_parts, save_png

    check_output_file(out, "--out", (".png",))
    a = _find(ctx, name, source)
    save_png(render_parts(a, size, size, azimuth, elevation), out)
    console.print(f"wrote {out}")


@objects_app.command("pointcloud")
def pointcloud(ctx: typer.Context, name: str = typer.Argument(..., help="Object name."),
               out: Path = typer.Option(..., "--out", help="PLY file to write."),
               views: int = typer.Option(1, "--views", min=1, max=64, help="Number of depth cameras."),
               points: int = typer.Option(2048, "--points", min=1, max=10_000_000, help="Number of points."),
               noise: float = typer.Option(0.0, "--noise", min=0.0, help="Depth noise std-dev, metres.",
                                           callback=finite("--noise")),
               seed: int = typer.Option(0, "--seed", min=0, max=2**63 - 1,
                                        help="Random seed (cameras, sampling, noise)."),
               source: Optional[str] = typer.Option(None, "--source", help="Object source (default: search all)."),
               json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """A partial point cloud as depth cameras see it, with part label and view id per point (binary PLY)."""
    import numpy as np

    from ..objects.pointcloud import partial_point_cloud, write_ply

    check_output_file(out, "--out", (".ply",))
    a = _find(ctx, name, source)
    pc = partial_point_cloud(a, n_points=points, n_views=views, noise_std=noise, seed=seed)
    write_ply(pc, out)
    counts = np.bincount(pc.labels, minlength=len(a.parts))
    data = {"schema": 1, "path": str(out), "name": a.name, "points": len(pc), "views": views,
            "camera_positions": pc.camera_positions.round(5).tolist(),
            "points_per_part": {p.name: int(c) for p, c in zip(a.parts, counts)}}
    if json_:
        print_json(data)
        return
    console.print(f"wrote {out}: {len(pc)} points from {views} view(s); per part: "
                  + ", ".join(f"{k} {v}" for k, v in data["points_per_part"].items()))


def attach(app: typer.Typer) -> None:
    app.add_typer(objects_app, name="objects")
