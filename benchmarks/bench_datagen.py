"""DataGen end to end against the DataGen issue's targets: ``omnidex generate`` (sampling, optimisation, MuJoCo
``fc`` validation), then ``omnidex metrics``; prints the throughput, the metrics and each target met or not.

    python benchmarks/bench_datagen.py                      # the demo's job: 3 objects, every LEAP type, 2 each
    python benchmarks/bench_datagen.py -- --hand dlr_hit2 --objects all --per-type 8 --out out/dlr
    python benchmarks/bench_datagen.py --smoke              # one unit of one grasp, 2 optimisation steps
    python benchmarks/bench_datagen.py --device cuda -- ...   # synthesis on the GPU (benchmarks/gpu/check.sh)

Everything after ``--`` goes to ``omnidex generate`` as it is (the same flags, spelled the same; without ``--out``
the dataset goes to a temporary folder); without it the job is ``make demo``'s. The throughput is generate's own
(validated grasps over its wall time, all workers: the target is for 2 CPU cores), so resuming an interrupted run
counts only the units done in that run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

from _suite import Figure, add_suite_args, write_figures

#: make demo's job (scripts/demo.sh)
DEMO_JOB = ("--objects", "mug_000,bottle_000,hammer_000", "--types", "all", "--per-type", "2")
SMOKE_JOB = ("--objects", "mug_000", "--types", "2", "--per-type", "1", "--batch", "1", "--steps", "2",
             "--workers", "1")
#: (metric field, comparison, threshold, label, value format, target as printed): the DataGen issue's targets
TARGETS = (
    ("success_rate", ">=", 0.75, "fc success of optimised grasps (before filtering)", "{:.1%}", ">= 75 %"),
    ("mean_penetration_mm", "<", 1.0, "mean penetration", "{:.2f} mm", "< 1 mm"),
    ("kl_type", "<=", 0.05, "KL(type)", "{:.3f}", "<= 0.05"),
    ("kl_affordance", "<=", 0.06, "KL(affordance)", "{:.3f}", "<= 0.06"),
    ("fingers_match_rate_kept", ">=", 0.90, "realised fingers match (kept)", "{:.1%}", ">= 90 %"),
    ("affordance_match_rate_kept", ">=", 0.90, "realised affordance matches (kept)", "{:.1%}", ">= 90 %"),
)
RATE_TARGET = 2.0  # validated grasps per second on 2 CPU cores


def omnidex(*args: str, device: str | None = None) -> dict:
    """Run the omnidex CLI of this interpreter with --json (and the stack's ``device``); its JSON output."""
    root = ["--set", f"device={device}"] if device else []
    cmd = [sys.executable, "-c", "from omnidex_core.cli.main import main; main()", *root, *args, "--json"]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        sys.exit(f"omnidex {' '.join(args)} failed (exit status {proc.returncode})")
    return json.loads(proc.stdout)


def _ok(v, op: str, thr: float) -> bool:
    return v is not None and {"<=": v <= thr, "<": v < thr, ">=": v >= thr}[op]


def main() -> None:
    argv = sys.argv[1:]
    job = argv[argv.index("--") + 1:] if "--" in argv else []
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default=None, help="where the workers synthesise (the stack config's device: "
                    "cpu, cuda, auto; default: the config's); the simulators run on the CPU")
    add_suite_args(ap)
    args = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    job = list(job or (SMOKE_JOB if args.smoke else DEMO_JOB))
    with tempfile.TemporaryDirectory(prefix="omnidex-bench-") as tmp:
        if "--out" not in job and "-o" not in job:
            job += ["--out", os.path.join(tmp, "dataset")]
        out = job[job.index("--out" if "--out" in job else "-o") + 1]
        print(f"omnidex generate {' '.join(job)}", flush=True)
        run = omnidex("generate", *job, device=args.device)
        metrics = omnidex("metrics", out)["metrics"]
    rate = run["validated"] / run["elapsed_s"] if run["elapsed_s"] else 0.0
    print(f"{run['grasps']} grasps ({run['validated']} validated) in {run['elapsed_s']:.0f} s: {rate:.2f} validated "
          f"grasps/s ({os.cpu_count()} CPUs); stage seconds summed over workers: "
          f"{json.dumps({k: round(v, 1) for k, v in (run.get('stage_seconds') or {}).items()})}")
    figures = [Figure("DataGen end to end", f"validated grasps/s ({run['validated']} grasps, {os.cpu_count()} CPUs)",
                      f"{rate:.2f} /s", f">= {RATE_TARGET:g} /s on 2 cores", rate >= RATE_TARGET)]
    for key, op, thr, label, fmt, target in TARGETS:
        v = metrics.get(key)
        ok = _ok(v, op, thr)
        shown = "-" if v is None else fmt.format(v)
        print(f"{'met    ' if ok else 'not met'}  {label}: {shown} (target {target})")
        figures.append(Figure("DataGen end to end", label, shown, target, ok))
    write_figures(args, figures)


if __name__ == "__main__":
    main()
