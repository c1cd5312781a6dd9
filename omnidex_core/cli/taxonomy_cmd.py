"""``omnidex taxonomy ...``: inspect the grasp-taxonomy knowledge base (the 33 Feix types)."""

from __future__ import annotations

from typing import Optional

import typer
from rich.table import Table

from ._common import console, print_json

taxonomy_app = typer.Typer(help="Inspect the grasp-taxonomy knowledge base (33 Feix types).", no_args_is_help=True)


@taxonomy_app.command("list")
def list_types(
    hand: Optional[str] = typer.Option(None, "--hand", help="Also say which types this hand can do (e.g. leap)."),
    json_: bool = typer.Option(False, "--json", help="Machine-readable output."),
):
    """Every grasp type: id, name, coarse class, opposition, thumb, VF2 (and feasibility for --hand)."""
    from ..taxonomy import assess_types, format_digits, hand_finger_names, load_taxonomy

    kb = load_taxonomy()
    verdicts = {}
    hand_info = None
    if hand is not None:
        hf = hand_finger_names(hand, kb)
        verdicts = {v.type.id: v for v in assess_types(hf.fingers, hand, kb=kb)}
        hand_info = {"name": hf.name, "fingers": list(hf.fingers), "fingers_source": hf.source}
    rows = []
    for t in kb:
        v = verdicts.get(t.id)
        rows.append({
            "id": t.id, "name": t.name, "coarse": t.coarse, "opposition": t.opposition, "thumb": t.thumb,
            "vf1": list(t.vf1), "vf2": list(t.vf2), "vf3": list(t.vf3),
            "feasible": None if v is None else v.feasible,
            "mapping": None if v is None or v.mapping is None else v.mapping.to_json(),
            "reason": None if v is None else v.reason,
        })
    if json_:
        print_json({"schema": 1, "source": str(kb.path), "hand": hand_info, "types": rows})
        return
    title = "Feix grasp types" + (f" on {hand} ({', '.join(hand_info['fingers'])}; from {hand_info['fingers_source']})"
                                  if hand_info else "")
    table = Table(title=title)
    cols = ["id", "name", "coarse", "opposition", "thumb", "VF2"] + (["feasible", "VF2 on hand"] if hand else [])
    for col in cols:
        table.add_column(col, overflow="fold")
    for t, r in zip(kb, rows):
        cells = [str(t.id), t.name, t.coarse, t.opposition, t.thumb, format_digits(t.vf2)]
        if hand:
            if r["feasible"]:
                cells += ["[green]yes[/]", "+".join(r["mapping"]["vf2"])]
            else:
                cells += ["[red]no[/]", "(see below)"]
        table.add_row(*cells)
    console.print(table)
    if hand:
        n = sum(1 for r in rows if r["feasible"])
        console.print(f"{n} of {len(rows)} types feasible on {hand}")
        for r in rows:
            if not r["feasible"]:
                console.print(f"[red]not feasible[/] {r['id']} {r['name']}: {r['reason']}", highlight=False)


@taxonomy_app.command("show")
def show(
    key: str = typer.Argument(..., help="Feix id (1-33) or name, e.g. 7 or 'prismatic 3 finger'."),
    json_: bool = typer.Option(False, "--json", help="Machine-readable output."),
):
    """One grasp type in full: attributes, contacts, pose hints, look-alike rules, examples."""
    from ..taxonomy import load_taxonomy

    kb = load_taxonomy()
    t = kb.get(key)
    if json_:
        print_json({"schema": 1, "type": kb.to_json(t.id), "card": kb.card(t.id)})
        return
    console.print(kb.card(t.id), highlight=False, markup=False)
    if t.decision is not None:
        d = t.decision
        console.print(f"\nDecision on {d.field}: reference {d.reference}; chosen {d.chosen}. {d.reason}",
                      highlight=False, markup=False)


def attach(app: typer.Typer) -> None:
    app.add_typer(taxonomy_app, name="taxonomy")
