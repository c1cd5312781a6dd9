"""omnidex grasp: a run end to end on a tiny checkpoint, and bad input as one line with exit status 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from graspnet_scenes import one_line_error, run_cli

TEXT = "pinch the mug's handle with thumb and index finger"


def test_grasp_json_and_out(tmp_path, tiny_checkpoint):
    out = tmp_path / "g.json"
    res = run_cli("grasp", "--hand", "leap", "--checkpoint", tiny_checkpoint, "--object", "mug_000", "--text", TEXT,
                  "--n", 3, "--refine", 2, "--out", out, "--json")
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    assert set(doc["instructed_fingers"]) == {"thumb", "index"} and len(doc["grasps"]) == 3
    assert sorted(doc["best"]) == [0, 1, 2]
    for g in doc["grasps"]:
        assert len(g["grasp_qpos"]) == 7 + 16 and np.isfinite(g["grasp_qpos"]).all()
        assert {"contact_fingers", "contact_links", "palm_contact", "part", "penetration_m"} <= set(g)
    assert json.loads(out.read_text())["grasps"] == doc["grasps"]


def _ply(path, pts):
    pts = np.asarray(pts, np.float32).reshape(-1, 3)
    head = f"ply\nformat ascii 1.0\nelement vertex {len(pts)}\nproperty float x\nproperty float y\nproperty float z\n" \
           "end_header\n"
    path.write_text(head + "".join(f"{x} {y} {z}\n" for x, y, z in pts))
    return path


def test_grasp_from_points(tmp_path, tiny_checkpoint):
    rng = np.random.default_rng(0)
    p = _ply(tmp_path / "c.ply", rng.normal(scale=0.03, size=(200, 3)))
    res = run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", p, "--text", TEXT, "--n", 2, "--json")
    assert res.exit_code == 0, res.output
    assert len(json.loads(res.output)["grasps"]) == 2


def test_unknown_hand(tiny_checkpoint):
    one_line_error(run_cli("grasp", "--hand", "robotiq_9000", "--object", "mug_000", "--text", TEXT),
                   "unknown hand 'robotiq_9000'", "leap")


def test_checkpoint_of_another_hand(tiny_checkpoint):
    one_line_error(run_cli("grasp", "--hand", "dlr_hit2", "--checkpoint", tiny_checkpoint, "--object", "mug_000",
                           "--text", TEXT), str(tiny_checkpoint), "'leap'", "'dlr_hit2'")


def test_not_a_checkpoint(tmp_path):
    bad = tmp_path / "x.pt"
    bad.write_bytes(b"not a checkpoint")
    one_line_error(run_cli("grasp", "--checkpoint", bad, "--object", "mug_000", "--text", TEXT), str(bad))


@pytest.mark.parametrize("text", ["", "   "])
def test_empty_text(tiny_checkpoint, text):
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--object", "mug_000", "--text", text),
                   "--text", "empty")


def test_empty_and_nan_clouds(tmp_path, tiny_checkpoint):
    empty = _ply(tmp_path / "e.ply", np.zeros((0, 3)))
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", empty, "--text", TEXT),
                   str(empty))
    pts = np.random.default_rng(0).normal(scale=0.03, size=(50, 3))
    pts[3, 1] = np.nan
    nan = _ply(tmp_path / "n.ply", pts)
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", nan, "--text", TEXT),
                   str(nan), "NaN")
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", tmp_path / "missing.ply",
                           "--text", TEXT), "missing.ply")


def test_one_source_and_validate_needs_a_surface(tmp_path, tiny_checkpoint):
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--text", TEXT), "--object")
    p = _ply(tmp_path / "c.ply", np.random.default_rng(0).normal(scale=0.03, size=(50, 3)))
    one_line_error(run_cli("grasp", "--checkpoint", tiny_checkpoint, "--points", p, "--text", TEXT, "--validate"),
                   "--validate")


def test_train_bad_input(tmp_path, tiny_data):
    one_line_error(run_cli("graspnet", "train", tiny_data, "--hand", "nohand", "--out", tmp_path / "x.pt"),
                   "unknown hand")
    one_line_error(run_cli("graspnet", "train", tiny_data, "--hand", "dlr_hit2", "--out", tmp_path / "x.pt"),
                   "'leap'", "'dlr_hit2'")
    one_line_error(run_cli("graspnet", "train", tmp_path, "--hand", "leap", "--out", tmp_path / "x.pt"),
                   "graspnet data")
    for bad in ("wrist=2", "translation=x", "translation=-1",
                "translation=0,rotation=0,joints=0,squeeze=0,pregrasp=0,backoff=0"):
        one_line_error(run_cli("graspnet", "train", tiny_data, "--hand", "leap", "--out", tmp_path / "x.pt",
                               "--loss-weights", bad), "--loss-weights")
    assert not (tmp_path / "x.pt").exists()
