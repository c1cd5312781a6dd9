"""GraspNet sampling speed: milliseconds per grasp in batches of 64 with the 10-step samplers, on the CPU (one
torch thread unless --threads), from the checkpoint shipped for the hand; plus the point encoders' time per cloud.

    python benchmarks/bench_graspnet.py                     # LEAP's shipped checkpoint, DDIM and DPM-Solver++
    python benchmarks/bench_graspnet.py --checkpoint ck.pt --batch 64 --steps 10 --repeats 5
    python benchmarks/bench_graspnet.py --smoke             # a tiny untrained model, one batch of 4
    python benchmarks/bench_graspnet.py --refine 600 --refine-n 16   # refinement seconds per grasp (the default)

The time per grasp is the wall time of ``infer.generate`` (encode the cloud and the instruction once, sample the
batch with classifier-free guidance: 2 x batch rows per step, decode the poses) over the batch size, best of
``--repeats`` after one warm-up. Target (the GraspNet issue): <= 20 ms per grasp. Refinement (``infer.refine``:
DataGen's optimiser for ``--refine`` steps from ``--refine-n`` samples, then DataGen's pregrasp and squeeze) is
timed once on the same cloud and reported, without a target, and so is the grasp critic's scoring of the refined
samples (``infer.critic_scores``: their realised semantics and the MLP), which ``--candidates`` adds.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from _suite import Figure, add_suite_args, write_figures

TARGET_MS = 20.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hand", default="leap")
    ap.add_argument("--checkpoint", default=None, help="default: the one shipped for the hand")
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--object", default="mug_000")
    ap.add_argument("--refine", type=int, default=None,
                    help="refinement steps timed (default: graspnet.REFINE_STEPS; 0: skip)")
    ap.add_argument("--refine-n", type=int, default=16, help="samples refined in one call")
    add_suite_args(ap)
    args = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", str(args.threads))
    import torch

    torch.set_num_threads(args.threads)
    from omnidex_core.graspnet import REFINE_STEPS, default_checkpoint
    from omnidex_core.graspnet.encoders import point_encoder
    from omnidex_core.graspnet.infer import generate, object_cloud
    from omnidex_core.graspnet.model import GraspDiffusion, ModelConfig
    from omnidex_core.graspnet.pose import PoseCodec
    from omnidex_core.graspnet.train import load_checkpoint
    from omnidex_core.objects.source import find_object
    from omnidex_core.plugins import registry

    hand = registry().create("hands", args.hand)
    args.refine = REFINE_STEPS if args.refine is None else args.refine
    if args.smoke:
        codec = PoseCodec(hand)
        model = GraspDiffusion(ModelConfig(hand=hand.name, pose_dim=codec.dim, d_model=32, layers=1)).eval()
        args.batch, args.repeats, source = 4, 1, "untrained (smoke)"
        args.refine, args.refine_n = min(args.refine, 3), min(args.refine_n, 2)
    else:
        ck = args.checkpoint or default_checkpoint(hand.name)
        model, codec, _ = load_checkpoint(ck, hand=hand.name)
        source = str(ck)
    n_params = sum(p.numel() for p in model.parameters())
    asset = find_object(args.object)
    cloud = object_cloud(asset, seed=0)
    text = f"pinch the {args.object.split('_')[0]}'s handle with thumb and index finger"
    print(f"checkpoint {source}: {n_params / 1e6:.2f} M parameters, point encoder {model.cfg.point_encoder}; "
          f"{args.threads} thread(s); batch {args.batch}, {args.steps} steps, guidance on")
    figures = []
    for sampler in ("ddim", "dpm"):
        generate(model, codec, cloud, text, args.batch, steps=args.steps, sampler=sampler)  # warm-up
        best = float("inf")
        for r in range(args.repeats):
            t0 = time.perf_counter()
            generate(model, codec, cloud, text, args.batch, steps=args.steps, sampler=sampler, seed=r)
            best = min(best, time.perf_counter() - t0)
        ms = 1000 * best / args.batch
        ok = ms <= TARGET_MS
        print(f"  {sampler:5s} {ms:6.2f} ms per grasp ({1000 * best:.0f} ms per batch)  target <= {TARGET_MS:.0f} "
              f"ms: {'met' if ok else 'MISSED'}")
        figures.append(Figure("graspnet", f"{sampler} {args.steps} steps, batch {args.batch}: ms / grasp",
                              f"{ms:.2f}", f"<= {TARGET_MS:.0f}", ok))
    for name in ("pointnet", "pointnet2"):
        enc = point_encoder(name).eval()
        x = torch.as_tensor(cloud[None].repeat(16, 0), dtype=torch.float32)
        with torch.no_grad():
            enc(x)
            t0 = time.perf_counter()
            enc(x)
        print(f"  encoder {name:9s} {1000 * (time.perf_counter() - t0) / 16:6.2f} ms per {len(cloud)}-point cloud "
              "(batch 16)")
    if args.refine > 0:
        from omnidex_core.graspnet.critic import default_critic, load_critic
        from omnidex_core.graspnet.infer import critic_scores
        from omnidex_core.graspnet.refine import instructed_part, instructed_type, optimise_with_energies

        grasps = generate(model, codec, cloud, text, args.refine_n, steps=args.steps)
        t0 = time.perf_counter()
        out, energies, active = optimise_with_energies(hand, asset, grasps, grasp_type=instructed_type(text),
                                                       part=instructed_part(text, asset), steps=args.refine)
        sec = (time.perf_counter() - t0) / args.refine_n
        print(f"  refine {args.refine} steps: {sec:.2f} s per grasp ({args.refine_n} samples in one call)")
        figures.append(Figure("graspnet", f"refine {args.refine} steps: s / grasp", f"{sec:.2f}"))
        critic_file = default_critic(hand.name)
        if critic_file.is_file():
            critic = load_critic(critic_file, hand=hand.name)[0]
            t0 = time.perf_counter()
            critic_scores(hand, asset, out, energies, active, critic)
            ms = 1000 * (time.perf_counter() - t0) / args.refine_n
            print(f"  grasp critic (semantics + MLP): {ms:.1f} ms per refined grasp; --candidates k costs k x "
                  "(refine + critic) per returned grasp")
            figures.append(Figure("graspnet", "grasp critic: ms / refined grasp", f"{ms:.1f}"))
    write_figures(args, figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
