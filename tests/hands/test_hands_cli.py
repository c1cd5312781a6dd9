"""``omnidex hands list/show/render`` driven in-process."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.plugins import registry

runner = CliRunner()


def run(*args):
    return runner.invoke(app, list(args))


def test_list_shows_every_registered_hand():
    r = run("hands", "list")
    assert r.exit_code == 0, r.output
    for name in registry().names("hands"):
        assert name in r.output


def test_list_json_shape():
    r = run("hands", "list", "--json")
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["schema"] == 1
    names = [h["name"] for h in data["hands"]]
    assert names == registry().names("hands") and "leap" in names
    assert {"name", "description", "distribution", "available", "reason"} <= set(data["hands"][0])


def test_show_leap_text():
    r = run("hands", "show", "leap")
    assert r.exit_code == 0, r.output
    for word in ("if_mcp", "th_ipl", "index", "thumb", "fingertip", "couplings: none", "0.1301"):
        assert word in r.output


def test_show_json_tips_follow_q():
    r = run("hands", "show", "leap", "--json")
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["schema"] == 1 and data["name"] == "leap" and data["n_dof"] == 16
    assert [j["name"] for j in data["joints"]][:4] == ["if_mcp", "if_rot", "if_pip", "if_dip"]
    index = next(f for f in data["fingers"] if f["name"] == "index")
    assert index["links"] == ["mcp_joint", "pip", "dip", "fingertip"]
    assert np.allclose(index["tip_position"], [0.130105, 0.007658, -0.019522], atol=5e-4)
    q = ",".join(["0.5"] + ["0"] * 15)
    bent = json.loads(run("hands", "show", "leap", "--q", q, "--json").stdout)
    tip = next(f for f in bent["fingers"] if f["name"] == "index")["tip_position"]
    assert tip[2] < index["tip_position"][2] - 0.02  # flexing the MCP moves the tip towards the palm side
    assert bent["joints"][0]["value"] == 0.5


def test_show_wrong_q_length_is_a_clear_error():
    r = run("hands", "show", "leap", "--q", "0.1,0.2")
    assert r.exit_code == 2
    assert "16 actuated joints" in r.stderr and "got 2" in r.stderr and "if_mcp" in r.stderr
    r = run("hands", "show", "leap", "--q", "a,b")
    assert r.exit_code == 2 and "comma-separated numbers" in r.stderr


def test_unknown_hand_lists_available():
    r = run("hands", "show", "no_such_hand")
    assert r.exit_code == 2 and "available:" in r.stderr and "leap" in r.stderr


def test_render_writes_a_png(tmp_path, monkeypatch):
    pytest.importorskip("mujoco")
    monkeypatch.setenv("MUJOCO_GL", "egl")
    out = tmp_path / "leap.png"
    r = run("hands", "render", "leap", "--pose", "power_pregrasp", "--out", str(out), "--width", "160",
            "--height", "120")
    assert r.exit_code == 0, r.output
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 1000
    r = run("hands", "render", "leap", "--pose", "fist", "--out", str(out))
    assert r.exit_code == 2 and "poses: open, pad_pregrasp" in r.stderr
