"""The prepared GPU check (benchmarks/gpu/) carries the library versions the CPU figures were measured with."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _pins(path: Path) -> dict[str, str]:
    out = {}
    for line in path.read_text().splitlines():
        m = re.match(r"\s*([A-Za-z0-9_.-]+)==([^\s;]+)", line)
        if m:
            out[m.group(1).lower().replace("_", "-")] = m.group(2)
    return out


def test_gpu_wheels_match_the_constraints_and_cover_what_the_image_lacks():
    wheels = _pins(ROOT / "benchmarks" / "gpu" / "wheels.txt")
    constraints = _pins(ROOT / "constraints.txt")
    shared = set(wheels) & set(constraints)
    assert {k: wheels[k] for k in shared} == {k: constraints[k] for k in shared}
    # the image has torch, numpy and scipy; DataGen with MuJoCo validation needs these besides
    for name in ("pydantic", "pytorch-kinematics", "trimesh", "mujoco", "mujoco-core", "embreex", "manifold3d",
                 "coacd"):
        assert name in wheels, name
