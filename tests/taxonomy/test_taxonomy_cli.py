"""``omnidex taxonomy list|show`` in-process."""

from __future__ import annotations

import json
import types

import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.hookspecs import hookimpl

runner = CliRunner()


@pytest.fixture
def reg(make_registry):
    class Tri:
        finger_names = ["thumb", "index", "middle"]

    ns = types.SimpleNamespace()
    ns.register_hands = hookimpl(lambda register: register("tri", Tri))
    return make_registry(ns)


def test_list_json_has_every_type(reg):
    r = runner.invoke(app, ["taxonomy", "list", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["schema"] == 1 and data["hand"] is None
    assert [t["id"] for t in data["types"]] == list(range(1, 34))
    t7 = data["types"][6]
    assert t7 == {"id": 7, "name": "Prismatic 3 Finger", "coarse": "precision", "opposition": "pad",
                  "thumb": "abducted", "vf1": ["thumb"], "vf2": ["index", "middle", "ring"], "vf3": [],
                  "feasible": None, "mapping": None, "reason": None}


def test_list_for_leap_falls_back_to_kb_fingers(reg):
    r = runner.invoke(app, ["taxonomy", "list", "--hand", "leap", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["hand"] == {"name": "leap", "fingers": ["thumb", "index", "middle", "ring"],
                            "fingers_source": "knowledge_base"}
    bad = [t["id"] for t in data["types"] if not t["feasible"]]
    assert bad == [6]
    assert all("little" not in t["mapping"]["vf2"] for t in data["types"] if t["feasible"])


def test_list_for_a_plugin_hand_and_text_output(reg):
    r = runner.invoke(app, ["taxonomy", "list", "--hand", "tri", "--json"])
    data = json.loads(r.stdout)
    assert data["hand"]["fingers_source"] == "plugin" and data["hand"]["fingers"] == ["thumb", "index", "middle"]
    r = runner.invoke(app, ["taxonomy", "list", "--hand", "dlr_hit2"])
    assert r.exit_code == 0 and "33 of 33 types feasible on dlr_hit2" in r.output


def test_show_text_and_json(reg):
    r = runner.invoke(app, ["taxonomy", "show", "lateral_tripod"])
    assert r.exit_code == 0, r.output
    assert "Grasp type 25: Lateral Tripod" in r.output and "Decision on thumb" in r.output
    r = runner.invoke(app, ["taxonomy", "show", "7", "--json"])
    data = json.loads(r.stdout)
    assert data["type"]["name"] == "Prismatic 3 Finger" and data["type"]["feix"]["vf2"] == "2-4"
    assert data["card"].startswith("Grasp type 7: Prismatic 3 Finger")


@pytest.mark.parametrize("args, needle", [
    (["taxonomy", "show", "banana"], "valid ids and names: 1 Large Diameter"),
    (["taxonomy", "list", "--hand", "shadow"], "no finger list for hand 'shadow'"),
])
def test_errors_are_one_line_exit_2(reg, args, needle):
    r = runner.invoke(app, args)
    assert r.exit_code == 2
    assert needle in r.output and "Traceback" not in r.output
