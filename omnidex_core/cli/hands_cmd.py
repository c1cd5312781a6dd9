"""``omnidex hands ...``: list the registered hands, show one (joints, limits, couplings, fingers, fingertip
positions at a joint vector), render one offscreen. Hands come from the plugin registry only."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from ._common import check_output_file, console, print_json, state

hands_app = typer.Typer(help="Inspect and render the registered hands.", no_args_is_help=True)


def _create(ctx: typer.Context, name: str):
    return state(ctx).registry.create("hands", name)


@hands_app.command("list")
def list_(ctx: typer.Context, json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Every registered hand, where it comes from, and whether it can be built here."""
    reg = state(ctx).registry
    entries = reg.entries("hands")
    if json_:
        print_json({"schema": 1, "hands": [e.to_json() for e in entries]})
        return
    table = Table(title="Hands")
    for col in ("name", "description", "distribution", "status"):
        table.add_column(col)
    for e in entries:
        status = "[green]available[/]" if e.available else f"[yellow]unavailable[/]: {e.reason}"
        table.add_row(e.name, e.description, f"{e.distribution} {e.version}" if e.distribution else "(in-process)",
                      status)
    if not entries:
        table.add_row("[dim](none)[/]", "", "", "")
    console.print(table)


@hands_app.command("show")
def show(ctx: typer.Context, name: str = typer.Argument(..., help="Hand name (see `omnidex hands list`)."),
         q: Optional[str] = typer.Option(None, "--q", help="Actuated joint vector v1,v2,... (radians); default 0."),
         json_: bool = typer.Option(False, "--json", help="Machine-readable output.")):
    """Joints and limits, couplings, fingers with their links, and each fingertip's position (metres, base
    frame) at the given joint vector."""
    hand = _create(ctx, name)
    qv = hand.parse_q(q) if q is not None else None
    info = hand.info(qv)
    if json_:
        print_json({"schema": 1, **info})
        return
    console.print(f"[bold]{info['name']}[/]  {info['description']}")
    console.print(f"base link: {info['base_link']}   actuated joints: {info['n_dof']}   "
                  f"poses: {', '.join(info['poses'])}")
    jt = Table(title="Joints (actuator order)")
    for col in ("#", "joint", "lower", "upper", "value"):
        jt.add_column(col, justify="right" if col != "joint" else "left")
    for i, j in enumerate(info["joints"]):
        jt.add_row(str(i), j["name"], f"{j['lower']:.4f}", f"{j['upper']:.4f}", f"{j['value']:.4f}")
    console.print(jt)
    if info["couplings"]:
        ct = Table(title="Couplings (joint = multiplier * driver + offset)")
        for col in ("joint", "driver", "multiplier", "offset"):
            ct.add_column(col)
        for c in info["couplings"]:
            ct.add_row(c["joint"], c["driver"], f"{c['multiplier']:g}", f"{c['offset']:g}")
        console.print(ct)
    else:
        console.print("couplings: none")
    ft = Table(title="Fingers (fingertip in the base frame, metres)")
    for col in ("finger", "links", "x", "y", "z"):
        ft.add_column(col)
    for f in info["fingers"]:
        x, y, z = f["tip_position"]
        ft.add_row(f["name"], " > ".join(f["links"]), f"{x:.4f}", f"{y:.4f}", f"{z:.4f}")
    console.print(ft)


@hands_app.command("render")
def render(ctx: typer.Context, name: str = typer.Argument(..., help="Hand name."),
           out: Path = typer.Option(..., "--out", "-o", help="PNG file to write.", dir_okay=False),
           pose: str = typer.Option("open", "--pose", help="Canonical pose (open, pad_pregrasp, ...)."),
           q: Optional[str] = typer.Option(None, "--q", help="Joint vector instead of a named pose."),
           width: int = typer.Option(640, min=64, max=4096), height: int = typer.Option(480, min=64, max=4096)):
    """Offscreen MuJoCo picture of the hand (generated MJCF; MUJOCO_GL=egl on a machine without a display)."""
    from ..hands.render import render_hand

    check_output_file(out, "--out", (".png",))
    hand = _create(ctx, name)
    qv = hand.parse_q(q)[0] if q is not None else hand.pose(pose)
    path = render_hand(hand, qv, out, width=width, height=height)
    console.print(f"wrote {path}")


def attach(app: typer.Typer) -> None:
    app.add_typer(hands_app, name="hands")
