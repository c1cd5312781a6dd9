"""``omnidex grasp``: grasps for an object (or a mesh, or a point cloud) and an instruction, from GraspNet."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from ..graspnet import CANDIDATES, GUIDANCE, REFINE_STEPS, SAMPLER_STEPS
from ._common import UsageError, check_output_file, console, print_json


def _rank(results: list[dict], fingers: tuple[str, ...]) -> list[int]:
    """Best first: held in simulation (when validated), then the grasp critic's probability of holding (when
    ranked), then touching the instructed fingers, then shallower."""
    def key(i):
        r = results[i]
        held = r.get("success")
        match = set(fingers) <= set(r["contact_fingers"]) if fingers else bool(r["contact_fingers"])
        pen = r["penetration_m"] if r["penetration_m"] is not None else 0.0
        p = r.get("p_hold")
        return (0 if held in (True, None) else 1, -(p if p is not None else 0.0), 0 if match else 1,
                -len(r["contact_fingers"]), pen)

    return sorted(range(len(results)), key=key)


def attach(app: typer.Typer) -> None:
    @app.command("grasp")
    def grasp(
        ctx: typer.Context,
        hand: Optional[str] = typer.Option(None, "--hand", help="Hand plugin (default: the config's)."),
        object_: Optional[str] = typer.Option(None, "--object", help="A library object by name."),
        mesh: Optional[Path] = typer.Option(None, "--mesh", help="A mesh file (OBJ, STL, PLY, GLB), metres."),
        points: Optional[Path] = typer.Option(None, "--points", help="A point cloud (.ply), object frame, metres."),
        text: Optional[str] = typer.Option(None, "--text", help="The instruction, e.g. \"pinch the mug's handle "
                                           "with thumb and index finger\"."),
        n: int = typer.Option(16, "--n", min=1, max=1024, help="Grasps to generate."),
        refine: int = typer.Option(REFINE_STEPS, "--refine", min=0, max=2000, help="Steps of DataGen's optimiser from "
                                   "the samples, under the type and part the text names; then DataGen's pregrasp "
                                   "and squeeze (with --points: energy steps on the points). 0: none."),
        candidates: Optional[int] = typer.Option(None, "--candidates", min=1, max=64, help="Samples per returned "
                                                 f"grasp: k x n refined, the n the grasp critic rates likeliest "
                                                 f"to hold kept (default {CANDIDATES} with --object / --mesh, "
                                                 "--refine > 0 and a critic for the hand, else 1)."),
        critic: Optional[Path] = typer.Option(None, "--critic", help="Grasp critic for --candidates (default: "
                                              "the one shipped for the hand)."),
        validate: bool = typer.Option(False, "--validate", help="Run the fc protocol in the simulator."),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="Write the grasps and their semantics "
                                           "(.json)."),
        png: Optional[Path] = typer.Option(None, "--png", help="Render the best grasps (.png; needs --object or "
                                           "--mesh)."),
        top: int = typer.Option(4, "--top", min=1, max=16, help="Grasps in the render."),
        checkpoint: Optional[Path] = typer.Option(None, "--checkpoint", help="GraspNet checkpoint (default: the "
                                                  "one shipped for the hand)."),
        steps: int = typer.Option(SAMPLER_STEPS, "--steps", min=1, max=1000, help="Sampler steps."),
        guidance: float = typer.Option(GUIDANCE, "--guidance", min=0.0, max=20.0, help="Classifier-free guidance."),
        sampler: str = typer.Option("ddim", "--sampler", help="ddim | dpm (DPM-Solver++)."),
        sim: str = typer.Option("mujoco", "--sim", help="Simulator for --validate."),
        seed: int = typer.Option(0, "--seed"),
        json_: bool = typer.Option(False, "--json", help="Machine-readable output."),
    ):
        """Generate grasps that follow an instruction; report what each touches (and whether it holds)."""
        import json

        from ..graspnet import default_checkpoint
        from ..graspnet.infer import (check_text, generate, instructed_fingers, object_cloud, read_ply_points,
                                      realised, refine as run_refine, refine_ranked,
                                      validate as run_validate)
        from ..graspnet.model import SAMPLERS
        from ..graspnet.train import load_checkpoint
        from ._common import state

        st = state(ctx)
        hand_name = hand or st.config().hand
        hand_model = st.registry.create("hands", hand_name)  # unknown names list the hands
        given = [f for f, v in (("--object", object_), ("--mesh", mesh), ("--points", points)) if v is not None]
        if len(given) != 1:
            raise UsageError("give exactly one of --object NAME, --mesh FILE, --points FILE.ply"
                             + (f" (got {', '.join(given)})" if given else ""))
        text = check_text(text)
        if sampler not in SAMPLERS:
            raise UsageError(f"--sampler {sampler!r}: choose {' or '.join(SAMPLERS)}")
        if out is not None:
            check_output_file(out, "--out", (".json",))
        if png is not None:
            check_output_file(png, "--png", (".png",))
        if points is not None and (validate or png is not None):
            raise UsageError(f"{'--validate' if validate else '--png'} needs the object's surface: give --object "
                             "or --mesh instead of --points")
        if candidates is not None and candidates > 1 and (points is not None or not refine):
            raise UsageError(f"--candidates {candidates}: the grasp critic ranks grasps refined on the object's "
                             "surface; give --object or --mesh and --refine > 0 (or --candidates 1)")
        if validate:
            st.registry.get("sims", sim)
        ckpt = checkpoint or default_checkpoint(hand_model.name)
        if checkpoint is None and not ckpt.is_file():
            raise UsageError(f"--hand {hand_model.name}: no GraspNet checkpoint ships for this hand; train one "
                             "(omnidex graspnet train) and pass --checkpoint")
        model, codec, _ = load_checkpoint(ckpt, hand=hand_model.name)
        k = candidates if candidates is not None else (CANDIDATES if points is None and refine else 1)
        grasp_critic = None
        if k > 1:
            from ..graspnet.critic import default_critic, load_critic

            path = critic or default_critic(hand_model.name)
            if critic is None and not path.is_file():
                if candidates is not None:
                    raise UsageError(f"--hand {hand_model.name}: no grasp critic ships for this hand; train one "
                                     "(omnidex graspnet critic) and pass --critic")
                k = 1
            else:
                grasp_critic = load_critic(path, hand=hand_model.name)[0]

        asset = None
        if object_ is not None:
            from ..objects.source import find_object

            asset = find_object(object_)
        elif mesh is not None:
            from ..objects.importer import import_mesh

            if not mesh.is_file():
                raise UsageError(f"--mesh {mesh}: no such file")
            asset = import_mesh(mesh, mesh.stem.lower().replace("-", "_").replace(" ", "_") or "mesh")
        cloud = object_cloud(asset, seed=seed) if asset is not None else read_ply_points(points)

        grasps = generate(model, codec, cloud, text, n * k, steps=steps, guidance=guidance, sampler=sampler,
                          seed=seed)
        fingers = instructed_fingers(text, hand_model.fingers)
        p_hold = None
        if grasp_critic is not None:
            grasps, p_hold = refine_ranked(hand_model, grasps, asset=asset, critic=grasp_critic, keep=n, text=text,
                                           steps=refine, seed=seed)
        elif refine:
            grasps = run_refine(hand_model, grasps, cloud=cloud, asset=asset, text=text, fingers=fingers or None,
                                steps=refine, seed=seed)
        sem = realised(hand_model, grasps.grasp, asset=asset, cloud=cloud)
        verdicts = run_validate(hand_model.name, asset, grasps, sim=sim) if validate else None
        results = []
        for i in range(n):
            r = {"index": i, **sem[i], "success": None if verdicts is None else bool(verdicts[i]["success"]),
                 "p_hold": None if p_hold is None else float(p_hold[i]),
                 "pregrasp_qpos": grasps.pregrasp[i].tolist(), "grasp_qpos": grasps.grasp[i].tolist(),
                 "squeeze_qpos": grasps.squeeze[i].tolist()}
            results.append(r)
        order = _rank(results, fingers)
        doc = {"schema": 1, "hand": hand_model.name, "object": asset.name if asset is not None else str(points),
               "text": text, "instructed_fingers": list(fingers), "checkpoint": str(ckpt), "refine": refine,
               "candidates": k,
               "validated": validate, "best": order, "grasps": results}
        if out is not None:
            from ..objects.paths import atomic_write_bytes

            atomic_write_bytes(out, (json.dumps(doc, indent=2) + "\n").encode())
        if png is not None:
            import numpy as np
            from PIL import Image

            from ..objects.paths import atomic_write_bytes
            from ..render.grasp import compose_views, render_grasp_views

            best = order[:top]
            views = [render_grasp_views(hand_model, asset, results[i]["grasp_qpos"], n_views=1,
                                        highlight_links=results[i]["contact_links"])[0] for i in best]
            img = compose_views(views, f"{asset.name}: {text}")
            import io

            buf = io.BytesIO()
            Image.fromarray(np.asarray(img)).save(buf, format="PNG")
            atomic_write_bytes(png, buf.getvalue())
        if json_:
            print_json(doc)
            return
        t = Table(title=f"{n} grasps{f' (the critic best of {n * k})' if k > 1 else ''}: {text!r} on "
                        f"{doc['object']} ({hand_model.name})")
        for col in ("#", "contact fingers", "palm", "part", "pen mm", *(("p(hold)",) if p_hold is not None else ()),
                    *(("held",) if validate else ())):
            t.add_column(col)
        for i in order:
            r = results[i]
            pen = "–" if r["penetration_m"] is None else f"{1000 * r['penetration_m']:.1f}"
            t.add_row(str(i), ", ".join(r["contact_fingers"]) or "–", "yes" if r["palm_contact"] else "",
                      r["part"] or "–", pen, *((f"{r['p_hold']:.2f}",) if p_hold is not None else ()),
                      *(("yes" if r["success"] else "no",) if validate else ()))
        console.print(t)
        if validate:
            held = sum(bool(r["success"]) for r in results)
            console.print(f"held in {sim} (fc): {held} / {n}")
        for f, what in ((out, "grasps"), (png, "render")):
            if f is not None:
                console.print(f"{what}: {f}")
