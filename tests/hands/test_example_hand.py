"""The third-party example package (examples/omnidex-example-hand) adds the Allegro hand through entry points only.

Needs ``pip install -e examples/omnidex-example-hand`` (which pulls ``example-robot-data``); skipped otherwise.
The shared contract suite (test_hand_contract.py, test_sim_agreement.py) is parametrized over every registered
hand, so it runs on ``allegro`` too (``pytest tests/hands -k allegro``).
"""

from __future__ import annotations

import importlib.metadata as md
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from omnidex_core.plugins import discover

REPO = Path(__file__).resolve().parents[2]
DIST = "omnidex-example-hand"

try:
    md.distribution(DIST)
except md.PackageNotFoundError:  # pragma: no cover - depends on the environment
    pytest.skip(f"{DIST} is not installed: pip install -e examples/omnidex-example-hand", allow_module_level=True)


@pytest.fixture(scope="module")
def entry():
    reg = discover()
    assert not [f for f in reg.failures if f.distribution == DIST], reg.failures
    return reg.get("hands", "allegro")


@pytest.fixture(scope="module")
def hand(entry):
    return entry.create(dtype=torch.float64)


def test_entry_point_is_declared_by_the_example_distribution():
    eps = [ep for ep in md.entry_points(group="omnidex") if ep.name == "example_hand"]
    assert len(eps) == 1
    assert eps[0].dist.name == DIST
    assert eps[0].value == "omnidex_example_hand.plugin"


def test_registered_from_the_example_distribution(entry):
    assert entry.distribution == DIST
    assert entry.plugin == "example_hand"
    assert entry.available


def test_not_found_with_entry_points_off():
    """The hand comes from the entry point, nothing in the core knows it."""
    assert not discover(load_entrypoints=False).has("hands", "allegro")


def test_urdf_is_read_from_example_robot_data_not_copied(hand):
    dist_root = Path(str(md.distribution("example-robot-data").locate_file(""))).resolve()
    urdf = hand.description.urdf_path.resolve()
    assert urdf.name == "allegro_right_hand.urdf"
    assert dist_root in urdf.parents
    vendored = []
    for root, dirs, files in os.walk(REPO):  # the checkout, not the venv or caches
        dirs[:] = [d for d in dirs if not d.startswith(".") and d not in ("build", "dist", "__pycache__")]
        vendored += [os.path.join(root, f) for f in files
                     if "allegro" in f.lower() and f.lower().endswith((".urdf", ".stl", ".dae", ".obj"))]
    assert not vendored


def test_structure(hand):
    assert hand.n_dof == 16 and hand.n_joints == 16
    assert hand.fingers == ("index", "middle", "ring", "thumb")
    assert list(hand.joint_names) == [f"joint_{i}.0" for i in range(16)]
    # limits come from the URDF: thumb rotation [0.263, 1.396]
    k = hand.joint_names.index("joint_12.0")
    assert hand.lower[k].item() == pytest.approx(0.263) and hand.upper[k].item() == pytest.approx(1.396)


def test_fingertips_at_zero_from_the_urdf_numbers(hand):
    """Index/middle tips at q = 0 (thumb rotation at its lower limit) from the URDF's joint origins by hand:
    each long finger is a straight chain 16.4 + 54 + 38.4 + 26.7 mm (+ 12 mm to the tip sphere's end) along
    its base frame's z, rolled +-5 deg about x for index/ring."""
    q = hand.pose("open")[None]
    tips = hand.fingertips_base(q)[0].numpy()
    length = 0.0164 + 0.054 + 0.0384 + 0.0267 + 0.012
    a = 0.08726646255
    np.testing.assert_allclose(tips[0], [0, 0.0435 + length * np.sin(a), -0.001542 + length * np.cos(a)], atol=1e-6)
    np.testing.assert_allclose(tips[1], [0, 0, 0.0007 + length], atol=1e-6)
    np.testing.assert_allclose(tips[2], [0, -0.0435 - length * np.sin(a), -0.001542 + length * np.cos(a)], atol=1e-6)


def test_contract_suite_is_parametrized_over_the_example_hand():
    out = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider",
                          "tests/hands/test_hand_contract.py", "tests/hands/test_sim_agreement.py", "-k", "allegro"],
                         cwd=REPO, capture_output=True, text=True, timeout=120)
    collected = [ln for ln in out.stdout.splitlines() if "::" in ln]
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    assert any("test_hand_contract.py" in ln for ln in collected)
    assert any("test_sim_agreement.py" in ln for ln in collected)
