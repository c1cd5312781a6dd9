"""``omnidex reason``: grasp-semantics reasoning into a dataset's ``reasoning`` table, one grasp's chain, and the
benchmark table.

    omnidex reason DIR [--backend NAME] [--model M] [--api-base URL] [--agents multi|single] [--no-vision]
                       [--no-fingers] [--no-contact] [--no-affordance] [--cot/--no-cot] [--rag/--no-rag]
                       [--workers K] [--limit N] [--table NAME] [--json]
    omnidex reason show DIR --grasp ID [--out DIR]
    omnidex reason bench [--backend NAME] [--ablate] [--split dev|test|all] [--errors FIELD] [--json]
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from typer.core import TyperGroup

from ..errors import ReasonerError
from ._common import console, print_json, state

__all__ = ["attach"]


class _DefaultRun(TyperGroup):
    """``omnidex reason DIR ...`` runs ``reason run DIR ...``; ``show`` and ``bench`` are subcommands."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


reason_app = typer.Typer(cls=_DefaultRun, no_args_is_help=True,
                         help="Reason grasp semantics (type, contacts, affordance, descriptions) with an LMM backend.")


def _options(agents: str, vision: bool, fingers: bool, contact: bool, affordance: bool, cot: bool, rag: bool):
    from ..reasoner import ReasonOptions

    if agents not in ("multi", "single"):
        raise ReasonerError(f"--agents {agents!r}: expected multi or single")
    return ReasonOptions(agents=agents, vision=vision, fingers=fingers, contact=contact, affordance=affordance,
                         cot=cot, rag=rag)


def _views_for(backend, options):
    """Views for a vision backend (rendered and cached per grasp), None otherwise."""
    if not (backend.vision and options.vision):
        return None
    from ..reasoner.views import dataset_views

    return dataset_views()


def _make_backend(ctx: typer.Context, backend: Optional[str], model: Optional[str], api_base: Optional[str]):
    """The reasoning backend: the flags, else the stack config's ``reasoner`` / ``reasoner_model`` /
    ``reasoner_api_base`` (a bad config file is an error, never a silent default)."""
    from ..reasoner import make_backend

    cfg = state(ctx).config()
    return make_backend(backend or cfg.reasoner, model=model or cfg.reasoner_model,
                        api_base=api_base or cfg.reasoner_api_base)


@reason_app.command("run")
def run(ctx: typer.Context,
        path: Path = typer.Argument(..., help="Dataset directory."),
        backend: Optional[str] = typer.Option(None, "--backend", help="llms plugin (default: the config's reasoner)."),
        model: Optional[str] = typer.Option(None, "--model", help="Model name for the backend."),
        api_base: Optional[str] = typer.Option(None, "--api-base", help="Base URL of an OpenAI-compatible server."),
        agents: str = typer.Option("multi", "--agents", help="multi | single"),
        vision: bool = typer.Option(True, "--vision/--no-vision", help="Show the views to vision models."),
        fingers: bool = typer.Option(True, "--fingers/--no-fingers", help="Show H (joints, flexion, aperture)."),
        contact: bool = typer.Option(True, "--contact/--no-contact", help="Show C (the contact map)."),
        affordance: bool = typer.Option(True, "--affordance/--no-affordance", help="Show part labels and a*."),
        cot: bool = typer.Option(True, "--cot/--no-cot", help="Step-by-step taxonomy reasoning."),
        rag: bool = typer.Option(True, "--rag/--no-rag", help="Retrieve knowledge-base documents."),
        workers: int = typer.Option(1, "--workers", min=1, help="Concurrent requests (network backends)."),
        limit: Optional[int] = typer.Option(None, "--limit", min=1, help="Stop after about N grasps (whole units)."),
        table: str = typer.Option("reasoning", "--table", help="Table to write."),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary.")):
    """Reason every grasp of a dataset into its `reasoning` table (resumable: finished units are skipped)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ..reasoner import reason_dataset
    from ._common import err_console

    opts = _options(agents, vision, fingers, contact, affordance, cot, rag)
    be = _make_backend(ctx, backend, model, api_base)
    bar = Progress(TextColumn("reasoning"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                   console=err_console, disable=json_)
    task = None

    def progress(done: int, total: int) -> None:  # the bar starts with the first finished unit (bad input
        nonlocal task                              # fails before anything is drawn)
        if task is None:
            bar.start()
            task = bar.add_task("reasoning", total=total)
        bar.update(task, completed=done, total=total)

    try:
        result = reason_dataset(path, be, options=opts, table=table, workers=workers, limit=limit,
                                views=_views_for(be, opts), progress=progress)
    finally:
        bar.stop()
    if json_:
        print_json({"schema": 1, "dataset": str(path), "table": table, **result.to_json()})
        return
    console.print(f"{result.grasps} grasps reasoned in {result.units_done} units ({result.units_skipped} already "
                  f"done), {result.failed} failed, in {result.elapsed_s:.1f} s -> {path}/{table}")


@reason_app.command("show")
def show(ctx: typer.Context,
         path: Path = typer.Argument(..., help="Dataset directory."),
         grasp: str = typer.Option(..., "--grasp", help="grasp_id of the grasp."),
         backend: Optional[str] = typer.Option(None, "--backend"),
         model: Optional[str] = typer.Option(None, "--model"),
         api_base: Optional[str] = typer.Option(None, "--api-base"),
         out: Optional[Path] = typer.Option(None, "--out", help="Folder for the views (PNG)."),
         json_: bool = typer.Option(False, "--json")):
    """One grasp's chain: inputs, retrieved entries, reasoning and answers; writes its views."""
    import numpy as np

    from ..dataset import DatasetStore
    from ..dataset.records import GRASPS_TABLE
    from ..plugins import registry
    from ..reasoner import Reasoner, compute_inputs
    from ..sim.validate import dataset_object

    store = DatasetStore.open(path)
    df = store.to_pandas(GRASPS_TABLE)
    if df.empty or grasp not in set(df["grasp_id"]):
        raise ReasonerError(f"--grasp {grasp!r}: no such grasp in {path} (e.g. {df['grasp_id'].iloc[0] if len(df) else 'none'})")
    r = df[df["grasp_id"] == grasp].iloc[0]
    hand = registry().create("hands", r["hand"])
    asset = dataset_object(store, r["object"])
    qpos = np.asarray(r["grasp_qpos"], float)
    inputs = compute_inputs(hand, asset, qpos[None], grasp_ids=[grasp])[0]
    be = _make_backend(ctx, backend, model, api_base)
    views_written = []
    if out is not None:
        from ..reasoner.views import grasp_views

        out.mkdir(parents=True, exist_ok=True)
        for i, png in enumerate(grasp_views(hand, asset, qpos)):
            p = out / f"{grasp.replace('/', '_').replace('|', '_')}-view{i}.png"
            p.write_bytes(png)
            views_written.append(str(p))
    row = Reasoner(be).reason(inputs)
    doc = {"grasp_id": grasp, "inputs": inputs.model_dump(mode="json"), "chain": row.chain,
           "answer": row.model_dump(mode="json"), "views": views_written}
    if json_:
        print_json(doc)
        return
    c = inputs.contact
    console.print(f"[bold]{grasp}[/] {r['hand']} on {r['object']}")
    console.print(f"inputs: fingers touching {', '.join(c.fingers) or 'none'}; palm {c.palm_contact}; "
                  f"a* = {c.vote_part or '-'} ({c.vote_affordance}); flexion "
                  + ", ".join(f"{k} {v:.2f}" for k, v in inputs.hand.flexion.items()))
    got = row.chain.get("retrieved", [])
    if got:
        console.print("retrieved: " + ", ".join(f"{d['doc_id']} ({d['score']:.2f})" for d in got), highlight=False)
    tax = row.chain.get("taxonomy", {})
    if tax.get("reasoning"):
        console.print(f"reasoning: {tax['reasoning']}", highlight=False)
    console.print(f"answer: {row.coarse} / {row.feix_id} {row.feix_name}; affordance {row.affordance} on "
                  f"{row.part}; human-like {row.human_like}" + (f"; error: {row.error}" if row.error else ""))
    for s in row.descriptions:
        console.print(f"  - {s}", highlight=False)
    for v in views_written:
        console.print(f"view: {v}")


def _make_bench_backend(backend: str, model: Optional[str], api_base: Optional[str]):
    from ..reasoner import make_backend

    return make_backend(backend, model=model, api_base=api_base)


@reason_app.command("bench")
def bench(backend: str = typer.Option("offline", "--backend"),
          model: Optional[str] = typer.Option(None, "--model"),
          api_base: Optional[str] = typer.Option(None, "--api-base"),
          ablate: bool = typer.Option(False, "--ablate", help="The paper's ablation rows too."),
          set_: Optional[Path] = typer.Option(None, "--set", help="Labelled set (default: the packaged one)."),
          split: str = typer.Option("all", "--split", help="Half of the set, split by object: dev (tune on it), "
                                    "test (report it) or all; each row also carries both halves' figures."),
          errors: Optional[str] = typer.Option(None, "--errors", help="Instead of the table: the grasps the default "
                                               "chain gets wrong on coarse, fine, contact or func, with what decided "
                                               "each (study them on --split dev)."),
          json_: bool = typer.Option(False, "--json")):
    """The paper's reasoner table on the labelled set (95 % Wilson intervals), with its dev and test halves."""
    from ..reasoner.bench import (ERROR_FIELDS, bench_errors, format_bench, format_splits, human_agreement, load_bench,
                                  run_bench, select_split)

    rows = load_bench(set_)
    scored = select_split(rows, split)  # a bad --split is one line before any work
    if errors is not None:
        if errors not in ERROR_FIELDS:
            raise ReasonerError(f"--errors {errors!r}: must be one of {', '.join(ERROR_FIELDS)}")
        wrong = bench_errors(errors, _make_bench_backend(backend, model, api_base), rows=rows, split=split)
        if json_:
            print_json({"schema": 1, "split": split, "grasps": len(scored), "field": errors, "errors": wrong})
            return
        console.print(f"{len(wrong)} of {len(scored)} grasps wrong on {errors} ({split})", highlight=False)
        for w in wrong:
            i, lab = w["inputs"], w["labeller"]
            console.print(f"[bold]{w['id']}[/] ({w['split']}): label {w['label']}, answer {w['answer']}"
                          + (f"; error: {w['error']}" if w["error"] else ""), highlight=False)
            console.print(f"  labeller: links {', '.join(lab['links'])}; part {lab['part']}; type {lab['type']}"
                          f" (violated: {', '.join(lab['violated']) or 'none'})", highlight=False)
            console.print("  C: " + ", ".join(f"{k} {v + 0.0:g} mm" for k, v in i["distance_mm"].items())
                          + f"; in contact {', '.join(i['links']) or 'none'}; parts {i['link_parts']}; a* "
                          f"{i['vote_part'] or '-'}", highlight=False)
            console.print(f"  answer: type {w['answer_type']}, part {w['answer_part']}; {w['reasoning']}",
                          highlight=False)
        return
    result = run_bench(_make_bench_backend(backend, model, api_base), ablate=ablate, rows=rows, split=split)
    agree = human_agreement(scored)
    if json_:
        print_json({"schema": 1, "split": split, "grasps": len(scored),
                    "rows": [r.model_dump(mode="json") for r in result], "definitions_vs_person": agree})
        return
    from rich.console import Console

    (console if console.is_terminal else Console(width=140)).print(format_bench(result, split))
    for r in result:
        if len(r.by_split) > 1:
            console.print(format_splits(r), highlight=False)
    if agree.get("n"):
        console.print(f"definitions vs a person's labels from renders ({agree['n']} grasps): coarse "
                      f"{agree['coarse']['value']:.2f}, fine {agree['fine_first']['value']:.2f} (first choice) / "
                      f"{agree['fine_candidates']['value']:.2f} (candidates), contact fingers "
                      f"{agree['contact_fingers']['value']:.2f}")


def attach(app: typer.Typer) -> None:
    app.add_typer(reason_app, name="reason")
