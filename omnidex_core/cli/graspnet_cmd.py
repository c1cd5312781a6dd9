"""``omnidex graspnet data | train | critic | eval``: GraspNet's training data, training, its grasp critic, and
evaluation."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..graspnet import CANDIDATES, GUIDANCE, REFINE_STEPS
from ._common import UsageError, check_output_dir, check_output_file, console, err_console, print_json

DEVICES = ("cpu", "cuda")


def _bar(label: str, disable: bool) -> Progress:
    return Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[info]}"),
                    TimeElapsedColumn(), TimeRemainingColumn(), console=err_console, disable=disable,
                    transient=True)  # gone when done, so an error stays the only line


def _names(value: str | None, flag: str) -> tuple[str, ...]:
    if value is None:
        return ()
    names = tuple(v.strip() for v in value.split(",") if v.strip())
    if not names:
        raise UsageError(f"{flag}: give comma-separated object names")
    return names


def _device(device: str) -> str:
    if device not in DEVICES:
        raise UsageError(f"--device {device!r}: choose {' or '.join(DEVICES)}")
    if device == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise UsageError("--device cuda: no CUDA device is available here; use --device cpu")
    return device


def attach(app: typer.Typer) -> None:
    grp = typer.Typer(help="GraspNet: grasps from a partial point cloud and an instruction (data, train, eval).",
                      no_args_is_help=True)
    app.add_typer(grp, name="graspnet")

    @grp.command("data")
    def data(
        datasets: list[Path] = typer.Argument(..., help="DataGen dataset directories with a reasoning table."),
        out: Path = typer.Option(..., "--out", "-o", help="Output directory (grasps.parquet, clouds.parquet, "
                                 "meta.json)."),
        test_objects: Optional[str] = typer.Option(None, "--test-objects", help="Comma-separated held-out "
                                                   "objects (the test split)."),
        val_fraction: float = typer.Option(0.1, "--val-fraction", min=0.0, max=0.95,
                                           help="Share of the other grasps kept for validation."),
        clouds: int = typer.Option(16, "--clouds", min=1, help="Partial point clouds per object."),
        points: int = typer.Option(1024, "--points", min=16, help="Points per cloud."),
        noise: float = typer.Option(0.002, "--noise", min=0.0, max=0.05, help="Depth noise (m, std)."),
        heldout_instructions: int = typer.Option(1, "--heldout-instructions", min=0,
                                                 help="Descriptions per grasp held out of training."),
        sim: Optional[str] = typer.Option(None, "--sim", help="Validation table's simulator (default: mujoco, "
                                          "else the first)."),
        seed: int = typer.Option(0, "--seed"),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary."),
    ):
        """Turn every validated, described grasp into training rows: partial clouds, instructions, labels."""
        from ..graspnet.data import DataParams, build_data, check_sources

        check_output_dir(out, "--out")
        sources = check_sources(datasets, sim)
        params = DataParams(test_objects=_names(test_objects, "--test-objects"), val_fraction=val_fraction,
                            clouds=clouds, n_points=points, noise_std=noise,
                            heldout_instructions=heldout_instructions, sim=sim, seed=seed)
        with _bar("point clouds", json_) as bar:
            task = bar.add_task("clouds", total=None, info="")
            meta = build_data(datasets, out, params, sources=sources,
                              progress=lambda d, t: bar.update(task, completed=d, total=t))
        if json_:
            print_json(meta)
        else:
            r = meta["rows"]
            console.print(f"{out}: {sum(r.values())} grasps of hand {meta['hand']} "
                          f"(train {r['train']}, val {r['val']}, test {r['test']}) on "
                          f"{len({o for v in meta['objects'].values() for o in v})} objects")

    @grp.command("train")
    def train(
        ctx: typer.Context,
        data: Path = typer.Argument(..., help="Directory made by omnidex graspnet data."),
        hand: str = typer.Option(..., "--hand", help="Hand plugin (one model per hand)."),
        out: Path = typer.Option(..., "--out", "-o", help="Checkpoint file (.pt); resumed when its .state exists."),
        epochs: int = typer.Option(40, "--epochs", min=1),
        batch: int = typer.Option(64, "--batch", min=1),
        lr: float = typer.Option(1e-3, "--lr", min=1e-7, max=1.0),
        repeats: int = typer.Option(1, "--repeats", min=1, help="Passes over the training grasps per epoch."),
        device: str = typer.Option("cpu", "--device", help="cpu | cuda"),
        seed: int = typer.Option(0, "--seed"),
        encoder: Optional[str] = typer.Option(None, "--encoder", help="Point-cloud encoder plugin (default: the "
                                              "config's encoders.pointcloud)."),
        d_model: int = typer.Option(128, "--width", min=16, max=1024, help="Transformer width."),
        layers: int = typer.Option(4, "--layers", min=1, max=24),
        prediction: str = typer.Option("sample", "--prediction", help="sample (the clean pose; it held more often "
                                       "than epsilon on the same rows) | epsilon (the noise)"),
        weights: Optional[str] = typer.Option(None, "--loss-weights", help="Weights of pose slices in the loss "
                                              "(1 for those not named; default: graspnet.LOSS_WEIGHTS, "
                                              "translation=10,rotation=4,joints=2; 'uniform': all 1)."),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary."),
    ):
        """Train (or resume) a checkpoint with EMA weights; per-epoch losses go to CKPT.log.jsonl."""
        from ..graspnet.train import TrainConfig, log_path
        from ..graspnet.train import train as run_train
        from ..plugins import registry

        from ..graspnet.data import data_meta

        hand_name = registry().get("hands", hand).name
        meta = data_meta(data)
        if meta["hand"] != hand_name:
            raise UsageError(f"--hand {hand_name}: {data} holds grasps of hand {meta['hand']!r}, not {hand_name!r}")
        check_output_file(out, "--out", (".pt",))
        dev = _device(device)
        if prediction not in ("epsilon", "sample"):
            raise UsageError(f"--prediction {prediction!r}: choose epsilon or sample")
        from ._common import state
        from ..graspnet import LOSS_WEIGHTS
        from ..graspnet.model import parse_loss_weights

        try:
            loss_weights = dict(LOSS_WEIGHTS) if weights is None else parse_loss_weights(weights)
        except ValueError as exc:
            raise UsageError(f"--loss-weights {weights!r}: {exc}") from None
        enc = encoder or state(ctx).config().encoders.pointcloud
        registry().get("encoders", enc)
        cfg = TrainConfig(epochs=epochs, batch=batch, lr=lr, repeats=repeats, seed=seed)
        with _bar("training", json_) as bar:
            task = bar.add_task("train", total=None, info="")

            def progress(done, total, info):
                bar.update(task, completed=done, total=total,
                           info=f"epoch {info['epoch']}/{epochs} loss {info['loss']:.3f}")

            info = run_train(data, hand, out, cfg, {"point_encoder": enc, "d_model": d_model, "layers": layers,
                                                     "prediction": prediction, "loss_weights": loss_weights},
                             device=dev, progress=progress)
        if json_:
            print_json(info)
        else:
            last = info["log"][-1]
            fmt = lambda v: "–" if v is None else f"{v:.4f}"  # noqa: E731
            console.print(f"{out}: {info['epochs']} epochs; train loss {fmt(last['train_loss'])}, val "
                          f"{fmt(last['val_loss'])}, held-out instructions {fmt(last['instruction_loss'])}, "
                          f"held-out objects {fmt(last['test_loss'])}; log {log_path(out)}")

    @grp.command("critic")
    def critic(
        datasets: list[Path] = typer.Argument(..., help="DataGen dataset directories with an fc validation table."),
        hand: str = typer.Option(..., "--hand", help="Hand plugin (one critic per hand)."),
        out: Path = typer.Option(..., "--out", "-o", help="Critic file (.pt)."),
        epochs: int = typer.Option(60, "--epochs", min=1, max=10000),
        sim: str = typer.Option("mujoco", "--sim", help="Simulator of the validation table."),
        seed: int = typer.Option(0, "--seed"),
        json_: bool = typer.Option(False, "--json", help="Machine-readable summary."),
    ):
        """Train the grasp critic (graspnet.critic): which refined grasps hold, learned from DataGen's grasps."""
        from ..graspnet.critic import save_critic, train_critic
        from ..plugins import registry

        hand_name = registry().get("hands", hand).name
        check_output_file(out, "--out", (".pt",))
        for d in datasets:
            if not d.is_dir():
                raise UsageError(f"{d}: no such dataset directory")
        with _bar("critic", json_) as bar:
            task = bar.add_task("critic", total=None, info="")
            model, info = train_critic(datasets, hand_name, epochs=epochs, seed=seed, sim=sim,
                                       progress=lambda d, t: bar.update(task, completed=d, total=t))
        save_critic(out, model, info)
        if json_:
            print_json(info)
        else:
            fmt = lambda v: "–" if v is None else f"{v:.3f}"  # noqa: E731
            console.print(f"{out}: {info['examples']} grasps on {len(info['objects'])} objects ({info['held']:.1%} "
                          f"held); split-by-object AUC {fmt(info['cv_auc'])}, within a unit "
                          f"{fmt(info['cv_within_unit_auc'])}")

    @grp.command("eval")
    def evaluate(
        ckpt: Path = typer.Argument(..., help="Checkpoint file."),
        data: Optional[Path] = typer.Option(None, "--data", help="Data directory (default: the checkpoint's)."),
        objects: Optional[str] = typer.Option(None, "--objects", help="Comma-separated held-out objects "
                                              "(default: the data's test split)."),
        rows: int = typer.Option(40, "--rows", min=1, help="Instructions evaluated (a seeded sample)."),
        skip_rows: int = typer.Option(0, "--skip-rows", min=0, help="Leave out the first k rows of the seeded "
                                      "order (those --rows k evaluates): tuning rows apart from an evaluation."),
        n: int = typer.Option(4, "--n", min=1, help="Grasps per instruction and method."),
        refine: int = typer.Option(REFINE_STEPS, "--refine", min=0, help="Steps of DataGen's optimiser from each "
                                   "learned method's grasps (graspnet.refine.optimise_from)."),
        candidates: int = typer.Option(CANDIDATES, "--candidates", min=1, max=64, help="Candidates per grasp "
                                       "for the learned methods: k x n refined, the n the grasp critic rates best "
                                       "kept (1: no ranking)."),
        critic: Optional[Path] = typer.Option(None, "--critic", help="Grasp critic (default: the one shipped "
                                              "for the hand)."),
        methods: str = typer.Option(",".join(("graspnet", "no_text", "retrieval", "datagen")), "--methods"),
        sim: str = typer.Option("mujoco", "--sim"),
        guidance: float = typer.Option(GUIDANCE, "--guidance", min=0.0, max=20.0, help="Classifier-free guidance."),
        seed: int = typer.Option(0, "--seed"),
        markdown: bool = typer.Option(False, "--markdown", help="Print the table as Markdown."),
        json_: bool = typer.Option(False, "--json", help="Machine-readable result."),
    ):
        """GSR, ACC_FC / ACC_GT / ACC_FA, penetration, diversity on held-out objects, with the baselines."""
        from ..graspnet.evaluate import evaluate as run_eval
        from ..graspnet.evaluate import format_table, markdown_table
        from ..plugins import registry

        registry().get("sims", sim)
        with _bar("evaluating", json_) as bar:
            task = bar.add_task("eval", total=None, info="")
            res = run_eval(ckpt, data, objects=_names(objects, "--objects") or None, rows=rows, n=n,
                           refine_steps=refine, sim=sim, seed=seed, guidance=guidance,
                           methods=_names(methods, "--methods"), candidates=candidates, critic=critic,
                           skip_rows=skip_rows,
                           progress=lambda d, t: bar.update(task, completed=d, total=t))
        if json_:
            print_json(res)
        elif markdown:
            console.print(markdown_table(res), markup=False, highlight=False)
        else:
            console.print(format_table(res))
