"""Batched forward kinematics + world-frame surface points for every registered hand (CPU, 1 torch thread).

    python benchmarks/bench_hand_fk.py [--batch 1024] [--repeats 20] [--grad] [--distance 64,256,1024] [--smoke]

Prints, per hand: milliseconds (median of the repeats) for one ``HandModel.forward`` on ``batch`` random
configurations (wrist pose + joints within limits) returning link poses, surface points, contact points and
normals, fingertips and self-collision spheres; with ``--grad`` also forward + backward of a scalar loss.
``--distance N,...``: forward (no surface samples) + ``HandModel.signed_distance`` to N points per configuration
around the fingertips, forward and backward (the optimiser's object-into-hand and vote terms; use ``--batch 8``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch
from _suite import Figure, add_suite_args, write_figures


def bench(hand, batch: int, repeats: int, grad: bool) -> dict:
    g = torch.Generator().manual_seed(0)
    q = hand.random_q(batch, g)
    pos = torch.randn(batch, 3, generator=g) * 0.1
    r6 = torch.randn(batch, 6, generator=g)
    hand.forward(pos, r6, q)  # warm-up
    fwd, bwd = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        with torch.no_grad():
            st = hand.forward(pos, r6, q)
        fwd.append((time.perf_counter() - t0) * 1e3)
        if grad:
            qq, pp, rr = (x.clone().requires_grad_(True) for x in (q, pos, r6))
            t0 = time.perf_counter()
            s = hand.forward(pp, rr, qq)
            (s.surface_points.square().sum() + s.fingertips.sum()).backward()
            bwd.append((time.perf_counter() - t0) * 1e3)
    return {"points": st.surface_points.shape[1], "links": len(hand.link_names), "fwd_ms": statistics.median(fwd),
            "fwd_bwd_ms": statistics.median(bwd) if bwd else None}


def bench_distance(hand, batch: int, n: int, repeats: int) -> float:
    """Median ms of forward kinematics + signed distance of n points per configuration, forward and backward."""
    g = torch.Generator().manual_seed(0)
    q, pos, r6 = hand.random_q(batch, g), torch.randn(batch, 3, generator=g) * 0.1, torch.randn(batch, 6, generator=g)
    with torch.no_grad():
        tips = hand.forward(pos, r6, q, with_surface=False).fingertips
    pts = tips.mean(1, keepdim=True) + 0.06 * torch.randn(batch, n, 3, generator=g)
    qq, pp, rr = (x.clone().requires_grad_(True) for x in (q, pos, r6))
    times = []
    for i in range(repeats + 3):  # the first three warm up
        t0 = time.perf_counter()
        hand.signed_distance(hand.forward(pp, rr, qq, with_surface=False), pts).sum().backward()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times[3:])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--grad", action="store_true", help="also time forward + backward")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--distance", default="", help="comma-separated point counts: also time FK + signed distance, "
                    "forward and backward")
    add_suite_args(ap)
    args = ap.parse_args()
    if args.smoke:
        args.batch, args.repeats = 16, 2
    torch.set_num_threads(1)
    from omnidex_core.plugins import registry

    reg = registry()
    figures = []
    print(f"batch {args.batch}, torch {torch.__version__}, threads {torch.get_num_threads()}, device {args.device}")
    for entry in reg.entries("hands"):
        if not entry.available:
            print(f"{entry.name:10s} skipped: {entry.reason}")
            continue
        hand = entry.create().to(args.device)
        r = bench(hand, args.batch, args.repeats, args.grad)
        extra = f"   fwd+bwd {r['fwd_bwd_ms']:8.1f} ms" if r["fwd_bwd_ms"] is not None else ""
        print(f"{entry.name:10s} {r['links']:3d} links {r['points']:5d} surface pts   FK+surface {r['fwd_ms']:8.1f} ms"
              + extra)
        figures.append(Figure("hand FK", f"{entry.name}: FK + point sets, {args.batch} configurations",
                              f"{r['fwd_ms']:.1f} ms", "reported (1 thread)"))
        if r["fwd_bwd_ms"] is not None:
            figures.append(Figure("hand FK", f"{entry.name}: forward + backward", f"{r['fwd_bwd_ms']:.1f} ms",
                                  "reported (1 thread)"))
        for n in (int(x) for x in args.distance.split(",") if x.strip()):
            print(f"{'':10s} FK + signed distance to {n} points, forward + backward: "
                  f"{bench_distance(hand, args.batch, n, args.repeats):8.2f} ms")
    write_figures(args, figures)


if __name__ == "__main__":
    main()
