"""``omnidex grasps render DIR``: pick a grasp by id or by object and type, write a captioned PNG; bad picks are
one-line errors (exit 2) that write nothing."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from omnidex_core.cli.main import app  # noqa: E402
from omnidex_core.render import HIGHLIGHT  # noqa: E402
from omnidex_core.render.dataset import DatasetGrasps  # noqa: E402

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_render_by_id_and_by_object_and_type(grasp_dataset, tmp_path):
    out = tmp_path / "pics" / "g.png"
    r = run("grasps", "render", grasp_dataset, "--grasp", "u0/0", "--out", out, "--views", "2", "--width", "120",
            "--height", "90")
    assert r.exit_code == 0, r.output
    img = np.asarray(Image.open(out).convert("RGB"))
    assert img.shape[1] == 240 and img.shape[0] > 90  # two views side by side under the caption
    hl = np.asarray(HIGHLIGHT[:3]) / max(HIGHLIGHT[:3])
    px = img.reshape(-1, 3).astype(float)
    ratio = px / np.maximum(px.max(1, keepdims=True), 1)
    assert ((px.max(1) > 80) & (np.abs(ratio - hl).max(1) < 0.04)).sum() > 10  # its contact links highlighted
    r = run("grasps", "render", grasp_dataset, "--object", "two_part_cylinder", "--type", "small diameter",
            "--out", tmp_path / "t.png", "--views", "1", "--width", "64", "--height", "48")
    assert r.exit_code == 0, r.output
    assert "u1/0" in r.output and (tmp_path / "t.png").stat().st_size > 500
    r = run("grasps", "render", grasp_dataset, "--type", "1", "--held", "--out", tmp_path / "h.png", "--views", "1",
            "--width", "64", "--height", "48")
    assert r.exit_code == 0 and "u0/0" in r.output, r.output  # u1/1 is of type 1 too, but not validated


def test_caption_names_the_semantics_and_the_verdict(grasp_dataset):
    grasps = DatasetGrasps.open(grasp_dataset)
    text = grasps.caption(grasps.get("u1/0"))
    for word in ("Feix 2 Small Diameter", "two_part_cylinder/handle", "HandleGrasp", "fingertip_2",
                 "mujoco fc: dropped"):
        assert word in text, (word, text)
    assert "held" in grasps.caption(grasps.get("u0/0"))
    assert "mujoco" not in grasps.caption(grasps.get("u1/1"))  # not validated


@pytest.mark.parametrize("args, message", [
    (["--grasp", "nope/0"], "no grasp 'nope/0'"),
    (["--object", "mug_000"], "objects: two_part_cylinder"),
    (["--type", "3"], "types: 1, 2"),
    (["--type", "no such type"], "--type"),
    (["--grasp", "u0/0", "--type", "1"], "--grasp"),
    (["--type", "1", "--index", "5"], "--index 5: only 2"),
    (["--type", "2", "--held"], "none of the matching grasps was held"),
])
def test_bad_picks_are_one_line_errors(grasp_dataset, tmp_path, args, message):
    out = tmp_path / "x.png"
    r = run("grasps", "render", grasp_dataset, *args, "--out", out)
    assert r.exit_code == 2, r.output
    assert message in r.stderr and r.stderr.startswith("error:"), r.stderr
    assert not out.exists()


def test_out_must_be_png(grasp_dataset, tmp_path):
    r = run("grasps", "render", grasp_dataset, "--out", tmp_path / "x.jpg")
    assert r.exit_code == 2 and "--out" in r.stderr
